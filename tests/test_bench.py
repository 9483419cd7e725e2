"""The benchmark's logic (never its speed): structure, interleaving, agreement on identical noise, the report.

Expected values: ``scipy.signal.lsim`` on the same noise (an independent computation);
RK4 and the exact zero-order hold differ by O((|lambda| dt)^4) per unit time, well below 1e-6 here.
Each peer's own correctness, and the report with every peer, are tests/test_bench_peers.py's.
"""

from __future__ import annotations

import numpy as np
import pytest

import wingrs
from wingrs import bench, bench_peers, bench_roofline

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
    assert f"engine {wingrs.engine_info()['isa']}" in text
    assert "how each tool is written:" in text and all(f"  {r.tool}: {r.how}" in text and r.how for r in report.rows)
    assert "jax not used" in text or "jax not installed" in text  # no JAX peer asked for: not imported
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


def test_a_disagreeing_peer_is_flagged_and_warned(monkeypatch):
    real = bench_peers.numpy_map

    def off(*args):
        el, E = real(*args)
        return el, E * (1 + 1e-3)

    monkeypatch.setattr(bench_peers, "numpy_map", off)
    with pytest.warns(RuntimeWarning, match="numpy batch one-step matrix disagrees"):
        rep = bench.run_w1(**{**SMALL, "repeats": 1})
    assert not rep.row("numpy batch one-step matrix").agrees
    assert rep.row("numpy batch RK4 (4 stages)").agrees
    assert "DISAGREES" in rep.to_text()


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
        ss = bench_roofline._stable_system(n, rng)
        assert np.max(np.linalg.eigvals(ss.A).real) < 0


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="repeats"):
        bench.run_w1(**{**SMALL, "repeats": 0})
    with pytest.raises(ValueError, match="unknown peers.*numbaa"):
        bench.run_w1(**{**SMALL, "peers": ("numbaa",)})


def test_cli_refuses_bad_flags_with_status_2(capsys):
    from wingrs.cli import main

    assert main(["bench", "--repeats", "0"]) == 2
    assert "--repeats" in capsys.readouterr().err
    assert main(["bench", "--dt", "-1"]) == 2
    assert "--dt" in capsys.readouterr().err
    assert main(["bench", "--peers", "numba,lsim"]) == 2
    err = capsys.readouterr().err
    assert "--peers" in err and "numba_rk4" in err and len(err.strip().splitlines()) == 1


def test_numba_and_jax_are_listed_only_when_importable(monkeypatch):
    w = bench._w1(0.01, 1e-3)
    W = bench_peers.noise_runs(1, w.tgrid.size, 1e-3, 0)
    names = bench._contenders(w, 2, 2, 1, 1e-3, 0, bench.PEERS, W)
    assert len(names) == 2 + len(bench.PEERS)  # both installed here (test dependencies)
    monkeypatch.setattr(bench_peers, "numba_available", lambda: False)
    monkeypatch.setattr(bench_peers, "jax_available", lambda: False)
    names = bench._contenders(w, 2, 2, 1, 1e-3, 0, bench.PEERS, W)
    assert not any(n.startswith(("numba", "JAX")) for n in names)
    assert "numpy batch one-step matrix" in names
    assert wingrs.bench.run_w1 is bench.run_w1


def test_roofline_in_a_fresh_process_has_the_same_rows():
    # the same systems, runs and steps as in this process (the times differ, the shape does not)
    mm, rows = bench.roofline_fresh((4, 8), repeats=1, steps=20, work=1e5)
    _, here = bench.roofline((4, 8), repeats=1, steps=20, work=1e5)
    assert mm > 0
    assert [(r.n, r.runs, r.steps) for r in rows] == [(r.n, r.runs, r.steps) for r in here]
    assert all(r.gflops > 0 and r.fraction_min <= r.fraction <= r.fraction_max for r in rows)
