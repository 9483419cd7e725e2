"""The benchmark's logic (never its speed): structure, interleaving, and agreement on identical noise.

Expected values: ``scipy.signal.lsim`` on the same noise (an independent computation);
RK4 and the exact zero-order hold differ by O((|lambda| dt)^4) per unit time, well below 1e-6 here.
"""

from __future__ import annotations

import numpy as np
import pytest

import wingrs
from wingrs import bench, bench_peers

# numba is compiled once, in its own agreement test below (it takes tens of seconds)
SMALL = dict(runs=24, t_end=0.05, dt=1e-3, subsample=3, numpy_runs=16, repeats=2, roofline_sizes=(),
             peers=("numpy_rk4", "numpy_map", "lsim", "forced_response"))


@pytest.fixture(scope="module")
def report():
    return bench.run_w1(**SMALL)


def test_every_contender_has_a_row_with_median_and_spread(report):
    tools = [r.tool for r in report.rows]
    assert tools[:2] == ["wingrs (1 thread)", f"wingrs ({__import__('os').cpu_count()} threads)"]
    for name in ("numpy batch RK4 (4 stages)", "numpy batch one-step matrix", "scipy.signal.lsim loop",
                 "control.forced_response loop"):
        assert name in tools
    assert "numba prange RK4 (4 stages)" not in tools  # not asked for
    for r in report.rows:
        assert r.ratio_min <= r.ratio <= r.ratio_max
    wall = report.rows[1]
    assert wall.ratio == wall.ratio_min == wall.ratio_max == 1.0
    assert report.repeats == 2
    assert report.info["cores"] >= 1 and "load_before" in report.info and "load_after" in report.info
    text = report.to_text()
    assert "load average" in text and "cores" in text and "repeats" in text and "(min - max)" in text
    d = report.to_dict()
    assert len(d["rows"]) == len(report.rows) and d["repeats"] == 2


def test_every_tool_agrees_with_lsim_on_identical_noise(report):
    for r in report.rows:
        # wingrs included: compared through `inputs=` with the same array, not with itself
        assert np.isfinite(r.max_rel_energy_diff), r.tool
        assert r.max_rel_energy_diff < 1e-6, r.tool
    assert report.row("scipy.signal.lsim loop").max_rel_energy_diff == 0.0


def test_wingrs_reads_the_same_noise_as_the_peers():
    # the engine's own noise (seed) and the exported stream give the same energies
    w = bench._w1(0.05, 1e-3)
    W = bench_peers.noise_runs(3, w.tgrid.size, 1e-3, 0)
    _, own = bench._wingrs(w, 3, 1e-3, 0, 1)
    np.testing.assert_allclose(bench._wingrs_on(w, W, 1e-3), own, rtol=1e-12)


@pytest.mark.parametrize("peer", ["numpy_rk4", "numpy_map"] + (["numba_rk4"] if bench_peers.numba_available() else []))
def test_batch_peers_match_lsim_run_by_run(peer):
    w = bench._w1(0.03, 1e-3)
    W = bench_peers.noise_runs(5, w.tgrid.size, 1e-3, 7)
    _, ref = bench_peers.lsim_loop(w.A, w.B, w.C, w.D, W, w.tgrid, 1e-3)
    _, E = getattr(bench_peers, peer)(w.A, w.B, w.C, w.D, 5, w.n_steps, 1e-3, 7)
    np.testing.assert_allclose(E, ref, rtol=1e-6)


def test_roofline_rows():
    mm, rows = bench.roofline((4, 8), repeats=2, steps=20, work=1e5)
    assert mm > 0
    assert [r.n for r in rows] == [4, 8]
    for r in rows:
        assert r.runs >= 64 and r.steps == 20
        assert r.fraction_min <= r.fraction <= r.fraction_max
        assert r.gflops > 0


def test_stable_systems_are_stable():
    rng = np.random.default_rng(1)
    for n in (12, 24, 48, 96):
        ss = bench._stable_system(n, rng)
        assert np.max(np.linalg.eigvals(ss.A).real) < 0


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="repeats"):
        bench.run_w1(**{**SMALL, "repeats": 0})


def test_cli_refuses_bad_flags_with_status_2(capsys):
    from wingrs.cli import main

    assert main(["bench", "--repeats", "0"]) == 2
    assert "--repeats" in capsys.readouterr().err
    assert main(["bench", "--dt", "-1"]) == 2
    assert "--dt" in capsys.readouterr().err


def test_numba_is_listed_only_when_importable():
    w = bench._w1(0.01, 1e-3)
    W = bench_peers.noise_runs(1, w.tgrid.size, 1e-3, 0)
    names = bench._contenders(w, 2, 2, 1, 1e-3, 0, bench.PEERS, W)
    assert ("numba prange RK4 (4 stages)" in names) == bench_peers.numba_available()
    assert wingrs.bench.run_w1 is bench.run_w1


def test_roofline_in_a_fresh_process_has_the_same_rows():
    # the same systems, runs and steps as in this process (the times differ, the shape does not)
    mm, rows = bench.roofline_fresh((4, 8), repeats=1, steps=20, work=1e5)
    _, here = bench.roofline((4, 8), repeats=1, steps=20, work=1e5)
    assert mm > 0
    assert [(r.n, r.runs, r.steps) for r in rows] == [(r.n, r.runs, r.steps) for r in here]
    assert all(r.gflops > 0 and r.fraction_min <= r.fraction <= r.fraction_max for r in rows)
