"""Engine benchmarks (W1, shortened): wingrs against numba, JAX, numpy, scipy and python-control.

``wingrs bench`` runs the full W1 workload (10,000 runs x 10 s), interleaved and repeated, and prints the
median ratios with their spread and the roofline. Here each tool is a pytest-benchmark of a short W1
(CI runs each once with ``--benchmark-disable`` so that they cannot rot); each checks its energies
against ``scipy.signal.lsim`` on the same noise, or (the peers drawing their own normals) against
the engine's mean energy within 4 standard errors.
"""

from __future__ import annotations

import numpy as np
import pytest

import wingrs
from wingrs import bench, bench_peers

T_END, DT = 0.5, 1e-3
W1 = bench._w1(T_END, DT)
M = (W1.A, W1.B, W1.C, W1.D)
RUNS, SUB = 1000, 4
W = bench_peers.noise_runs(SUB, W1.tgrid.size, DT, 0)  # (runs, T, 2)
_, REF = bench_peers.lsim_loop(*M, W, W1.tgrid, DT)
GROUP = f"W1 short: {RUNS} runs x {T_END:g} s"


NO_NUMBA = pytest.mark.skipif(not bench_peers.numba_available(), reason="numba is not installed (wingrs[bench])")
NO_JAX = pytest.mark.skipif(not bench_peers.jax_available(), reason="JAX is not installed (wingrs[bench])")


def _agrees(E):
    np.testing.assert_allclose(E[:SUB], REF, rtol=1e-6)


def _agrees_statistically(E):
    _, engine = bench._wingrs(W1, RUNS, DT, 1, None)
    assert abs(bench._z(E, engine)) < bench.Z_TOL


@pytest.mark.benchmark(group=GROUP)
def test_wingrs_all_threads(benchmark):
    _, E = benchmark(bench._wingrs, W1, RUNS, DT, 0, None)
    _agrees(E)


@pytest.mark.benchmark(group=GROUP)
def test_wingrs_one_thread(benchmark):
    _, E = benchmark(bench._wingrs, W1, RUNS, DT, 0, 1)
    _agrees(E)


def _batch(benchmark, peer):
    # each call times only its kernel or scan (compiled, or loaded from numba's cache, before)
    return benchmark.pedantic(getattr(bench_peers, peer), args=(*M, RUNS, W1.n_steps, DT, 0), rounds=2)[1]


@pytest.mark.benchmark(group=GROUP)
@pytest.mark.parametrize("peer", [pytest.param("numba_rk4", marks=NO_NUMBA), pytest.param("jax_onestep", marks=NO_JAX),
                                  "numpy_rk4", "numpy_map"])
def test_batch_peer_on_the_engines_noise(benchmark, peer):
    _agrees(_batch(benchmark, peer))


@pytest.mark.benchmark(group=GROUP)
@NO_NUMBA
def test_numba_prange_one_step_normals_in_kernel(benchmark):
    E = _batch(benchmark, "numba_onestep")
    _, own = bench_peers.lsim_loop(*M, bench_peers.numba_noise(SUB, W1.tgrid.size, 0), W1.tgrid, DT)
    np.testing.assert_allclose(E[:SUB], own, rtol=1e-6)
    _agrees_statistically(E)


@pytest.mark.benchmark(group=GROUP)
@NO_JAX
def test_jax_scan_one_step_jax_random(benchmark):
    _agrees_statistically(_batch(benchmark, "jax_onestep_random"))


@pytest.mark.benchmark(group=f"W1 per run: {SUB} runs x {T_END:g} s")
def test_lsim_loop(benchmark):
    _, E = benchmark(bench_peers.lsim_loop, *M, W, W1.tgrid, DT)
    np.testing.assert_array_equal(E, REF)


@pytest.mark.benchmark(group=f"W1 per run: {SUB} runs x {T_END:g} s")
def test_forced_response_loop(benchmark):
    _, E = benchmark(bench_peers.forced_response_loop, *M, W, W1.tgrid, DT)
    np.testing.assert_allclose(E, REF, rtol=1e-9)


@pytest.mark.benchmark(group=f"W1 per run: {SUB} runs x {T_END:g} s")
def test_wingrs_on_the_same_explicit_noise(benchmark):
    E = benchmark(bench._wingrs_on, W1, W, DT)
    np.testing.assert_allclose(E, REF, rtol=1e-6)


def test_roofline_small():
    mm, rows = bench.roofline((12, 24), repeats=1, steps=100, work=2e7)
    assert mm > 0 and [r.n for r in rows] == [12, 24]
    print(f"matmul {mm:.1f} GFLOP/s; " + ", ".join(f"n={r.n}: {r.fraction:.1%}" for r in rows))


def test_engine_info():
    assert wingrs.engine_info()["isa"] in ("portable", "avx2+fma", "avx512")
