"""Each peer of ``wingrs bench`` computes W1 right (never how fast), and the report with every peer.

Expected values: ``scipy.signal.lsim`` (exact zero-order hold) on the same noise, an independent
computation; RK4 and the exact hold differ by O((|lambda| dt)^4) per unit time, well below 1e-6
here. numba's one-step kernel draws its own normals with numba's generator, which is numpy's
legacy ``RandomState`` (the Mersenne Twister and its normal sampler): lsim on
``RandomState(seed).standard_normal`` is its run-by-run reference. JAX's ``jax.random`` variant
is compared with the engine statistically (mean energy within 4 standard errors), with a
negative control that this check rejects a wrong noise level.

numba and JAX are test dependencies (``.[test]``): these tests run wherever the suite runs.
JAX runs in a child process: it makes the process multithreaded (a later ``os.fork`` in another
test warns and may deadlock) and switches JAX to float64 globally.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import wingrs
from wingrs import bench, bench_peers, bench_roofline

NUMBA_BATCH = ["numpy_rk4", "numpy_map", "numba_rk4"]  # batch peers on the engine's noise, in this process
DT = 1e-3
# every peer but python-control's (tests/test_bench.py has it; importing control would slow the child)
ALL = dict(runs=64, t_end=0.05, dt=DT, subsample=3, numpy_runs=64, repeats=2, roofline_sizes=(),
           peers=tuple(p for p in bench.PEERS if p != "forced_response"))

# The child: JAX's energies on the cases below and the bench with every peer, as JSON.
CHILD = f"""
import json, os
import numpy as np
from wingrs import bench, bench_peers as bp, bench_roofline, _jax_scan
out = {{"devices": _jax_scan.devices(), "xla_flags": os.environ["XLA_FLAGS"]}}
w = bench._w1(0.03, {DT})
out["short"] = bp.jax_onestep(w.A, w.B, w.C, w.D, 5, w.n_steps, {DT}, 7)[1].tolist()
w = bench._w1(0.6, {DT})
out["blocks"] = bp.jax_onestep(w.A, w.B, w.C, w.D, 2, w.n_steps, {DT}, 3)[1].tolist()
ss = bench_roofline._stable_system(5, np.random.default_rng(4), p=2, q=4)
out["other"] = bp.jax_onestep(ss.A, ss.B, ss.C, ss.D, 3, 40, {DT}, 1)[1].tolist()
w = bench._w1(0.1, {DT})
E = [bp.jax_onestep_random(w.A, w.B, w.C, w.D, 1024, w.n_steps, {DT}, s)[1] for s in (0, 0, 1)]
out["random"] = [e.tolist() for e in E]
out["random_dtype"] = str(E[0].dtype)
rep = bench.run_w1(**{ALL!r})
out["report"] = rep.to_dict()
out["text"] = rep.to_text()
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def child():
    run = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr[-3000:]
    return json.loads(run.stdout.strip().splitlines()[-1])


def _lsim(A, B, C, D, runs, steps, seed, noise=bench_peers.noise_runs):
    tgrid = np.arange(steps + 1) * DT
    args = (runs, tgrid.size, seed) if noise is bench_peers.numba_noise else (runs, tgrid.size, DT, seed)
    return bench_peers.lsim_loop(A, B, C, D, noise(*args), tgrid, DT)[1]


@pytest.fixture(scope="module")
def engine_energies():
    w = bench._w1(0.1, DT)
    return w, bench._wingrs(w, 4000, DT, 11, None)[1]


# --- the peers on the engine's noise, run by run against lsim

@pytest.mark.parametrize("peer", NUMBA_BATCH)
def test_batch_peers_match_lsim_run_by_run(peer):
    w = bench._w1(0.03, DT)
    _, E = getattr(bench_peers, peer)(w.A, w.B, w.C, w.D, 5, w.n_steps, DT, 7)
    assert E.dtype == np.float64 and E.size >= 5  # numba pads to 32-run groups
    np.testing.assert_allclose(E[:5], _lsim(w.A, w.B, w.C, w.D, 5, w.n_steps, 7), rtol=1e-6)


@pytest.mark.parametrize("peer", NUMBA_BATCH)
def test_batch_peers_carry_the_state_across_noise_blocks(peer):
    # 600 steps: three noise blocks of 250, 250 and 100 steps (BLOCK), the last of another length
    w = bench._w1(0.6, DT)
    assert w.n_steps > 2 * bench_peers.BLOCK and w.n_steps % bench_peers.BLOCK
    _, E = getattr(bench_peers, peer)(w.A, w.B, w.C, w.D, 2, w.n_steps, DT, 3)
    np.testing.assert_allclose(E[:2], _lsim(w.A, w.B, w.C, w.D, 2, w.n_steps, 3), rtol=1e-6)


def test_batch_peers_integrate_another_system():
    # not W1: a random stable system of 5 states, 2 inputs, 4 outputs (the kernels take their sizes from it)
    ss = bench_roofline._stable_system(5, np.random.default_rng(4), p=2, q=4)
    ref = _lsim(ss.A, ss.B, ss.C, ss.D, 3, 40, 1)
    for peer in NUMBA_BATCH + ["numba_onestep"]:
        _, E = getattr(bench_peers, peer)(ss.A, ss.B, ss.C, ss.D, 3, 40, DT, 1)
        own = _lsim(ss.A, ss.B, ss.C, ss.D, 3, 40, 1, bench_peers.numba_noise) if peer == "numba_onestep" else ref
        np.testing.assert_allclose(E[:3], own, rtol=1e-6, err_msg=peer)


def test_jax_scan_matches_lsim_run_by_run(child):
    w = bench._w1(0.03, DT)
    np.testing.assert_allclose(child["short"][:5], _lsim(w.A, w.B, w.C, w.D, 5, w.n_steps, 7), rtol=1e-6)
    w = bench._w1(0.6, DT)  # three noise blocks, the last shorter
    np.testing.assert_allclose(child["blocks"][:2], _lsim(w.A, w.B, w.C, w.D, 2, w.n_steps, 3), rtol=1e-6)
    ss = bench_roofline._stable_system(5, np.random.default_rng(4), p=2, q=4)
    np.testing.assert_allclose(child["other"][:3], _lsim(ss.A, ss.B, ss.C, ss.D, 3, 40, 1), rtol=1e-6)


# --- numba's one-step kernel: its own normals, reproduced

def test_numba_onestep_draws_numpys_legacy_normals_run_by_run():
    w = bench._w1(0.05, DT)
    _, E = bench_peers.numba_onestep(w.A, w.B, w.C, w.D, 40, w.n_steps, DT, 5)
    W = bench_peers.numba_noise(4, w.tgrid.size, 5)
    seeds = bench_peers.run_seeds(4, 5)
    np.testing.assert_array_equal(W[2], np.random.RandomState(seeds[2]).standard_normal((w.tgrid.size, 2)))
    np.testing.assert_allclose(E[:4], _lsim(w.A, w.B, w.C, w.D, 4, w.n_steps, 5, bench_peers.numba_noise), rtol=1e-6)


def test_numba_onestep_runs_do_not_depend_on_threads_or_batch():
    import numba

    w = bench._w1(0.02, DT)
    _, E = bench_peers.numba_onestep(w.A, w.B, w.C, w.D, 70, w.n_steps, DT, 2)
    assert E.size == 96  # three groups of 32, all returned (they were timed)
    _, fewer = bench_peers.numba_onestep(w.A, w.B, w.C, w.D, 20, w.n_steps, DT, 2)
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        _, one = bench_peers.numba_onestep(w.A, w.B, w.C, w.D, 70, w.n_steps, DT, 2)
    finally:
        numba.set_num_threads(threads)
    np.testing.assert_array_equal(fewer, E[:fewer.size])
    np.testing.assert_array_equal(one, E)
    assert len(set(E.tolist())) == E.size  # every run its own stream


# --- the peers drawing their own normals, statistically against the engine

def test_numba_onestep_agrees_with_the_engine_statistically(engine_energies):
    w, ref = engine_energies
    _, E = bench_peers.numba_onestep(w.A, w.B, w.C, w.D, 1024, w.n_steps, DT, 0)
    assert E.size == 1024 and np.all(np.isfinite(E))
    assert abs(bench._z(E, ref)) < bench.Z_TOL


def test_jax_random_agrees_with_the_engine_statistically(child, engine_energies):
    _, ref = engine_energies
    E, again, other = (np.array(e) for e in child["random"])
    assert child["random_dtype"] == "float64" and E.size == 1024 and np.all(np.isfinite(E))
    assert abs(bench._z(E, ref)) < bench.Z_TOL
    np.testing.assert_array_equal(again, E)  # the same seed, the same energies
    assert not np.array_equal(other, E)  # another seed, others


def test_the_statistical_check_rejects_a_wrong_noise_level(engine_energies):
    # negative control: the engine with noise std 1.1 (energy x 1.21) is far outside 4 standard errors
    w, ref = engine_energies
    louder = wingrs.simulate_summary(w.cl, t_end=w.t_end, dt=DT, runs=1024, seed=3, rule="rectangle",
                                     noise=wingrs.WhiteNoise({"delta[0]": 1.1, "delta[1]": 1.1}),
                                     energy=["u[0]", "u[1]"]).energy
    assert bench._z(louder, ref) > 10 * bench.Z_TOL
    same = bench._wingrs(w, 1024, DT, 3, None)[1]
    assert abs(bench._z(same, ref)) < bench.Z_TOL


def test_jax_runs_on_every_core_as_host_devices(child):
    import re

    # the host-device flag took effect: the cores' count unless the environment set its own
    asked = re.search(r"--xla_force_host_platform_device_count=(\d+)", child["xla_flags"])
    assert asked and child["devices"] == int(asked.group(1))
    if "--xla_force_host_platform_device_count" not in os.environ.get("XLA_FLAGS", ""):
        assert child["devices"] == os.cpu_count()


# --- the bench with every peer

def test_the_report_of_every_peer_says_how_each_is_written_and_agrees(child):
    d, text = child["report"], child["text"]
    rows = {r["tool"]: r for r in d["rows"]}
    assert len(rows) == 2 + len(ALL["peers"])
    for key in ALL["peers"]:
        name, noise, _ = bench._PEER_ROWS[key]
        r = rows[name]
        assert r["how"] == bench_peers.HOW[key] and r["how"], name
        assert r["agrees"] and r["noise"] == noise, name
        if noise == "own":
            assert abs(r["mean_energy_z"]) < bench.Z_TOL, name
        else:
            assert r["mean_energy_z"] is None, name  # not computed: None, not NaN, in JSON
        # numba's in-kernel normals are reproduced for lsim; JAX's are compared statistically only
        if key == "jax_onestep_random":
            assert r["max_rel_energy_diff"] is None
        else:
            assert r["max_rel_energy_diff"] < bench.SAME_NOISE_TOL, name
        assert f"  {name}: {r['how']}" in text
    assert rows["numba prange RK4 (4 stages)"]["runs_timed"] == 64  # two 32-run groups, no padding
    assert "how each tool is written:" in text and f"engine {wingrs.engine_info()['isa']}" in text
    assert d["info"]["isa"] == wingrs.engine_info()["isa"] and d["info"]["cores"] == os.cpu_count()
    assert "threads" in d["info"]["numba"] and "CPU devices" in d["info"]["jax"]
    assert f"numba {d['info']['numba']}; jax {d['info']['jax']}" in text
    for k in ("date", "load_before", "load_after"):
        assert d["info"][k], k
