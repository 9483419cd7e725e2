"""The peers of ``wingrs bench``: W1 integrated by scipy, python-control, numpy, numba and JAX.

Each peer integrates ``x' = A x + B w``, ``z = C x + D w`` and returns the energy
``dt sum_k |z_k|^2`` over the steps ``k = 0 .. n_steps - 1`` of every run, with the seconds
spent integrating (the numba and JAX peers pad the runs to their groups or devices and return
the padding runs too: they were timed). Most peers run on the engine's noise (:class:`wingrs.NoiseStream`, so
run ``r`` sees the same values in every tool; generating it is not timed); the numba
one-step kernel and the JAX ``jax.random`` variant draw their own normals inside the timed
kernel (the same distribution, compared with the engine statistically). They are written as
a user who knows the tools would write them: contiguous noise blocks, the state of all runs
as one array, the one-step matrix of the output and the state applied as one product per
step; the compiled ones are compiled before they are timed. :data:`HOW` says in one line
how each is written.

Imports: numpy, scipy, control, ``wingrs.lti``, ``wingrs.simulate``, ``wingrs._numba_kernels`` (only when numba
is used), ``wingrs._jax_scan`` (only when JAX is used).
"""

from __future__ import annotations

import importlib.util
import time
from typing import Any

import numpy as np

from .lti import StateSpace
from .simulate import NoiseStream, step_map

__all__ = ["lsim_loop", "forced_response_loop", "numpy_rk4", "numpy_map", "numba_rk4", "numba_onestep",
           "jax_onestep", "jax_onestep_random", "numba_available", "jax_available", "noise_runs", "run_seeds",
           "numba_noise", "HOW"]

#: How each peer is written, one line each (printed with the bench's table and JSON).
HOW = {
    "numba_rk4": "numba njit(parallel, fastmath=True), prange over threads, 32 runs in SIMD lanes, classic 4-stage "
                 "RK4 on the engine's noise, sizes compile-time constants, preallocated scratch, energy fused",
    "numba_onestep": "numba njit(parallel, fastmath=True), prange over threads, 32 runs in SIMD lanes, the RK4 "
                     "one-step matrix, np.random.standard_normal drawn in the kernel (seeded per run), energy fused",
    "jax_onestep": "JAX jit + lax.scan over steps, one float64 product [X, W_k] M for all runs per step, runs "
                   "sharded over the cores (host devices), the engine's noise put on the devices untimed",
    "jax_onestep_random": "as the JAX scan, jax.random.normal (threefry) drawn inside the compiled program per "
                          "block of 250 steps, inside an outer scan",
    "numpy_rk4": "numpy, all runs as one (runs, n) array, classic 4-stage RK4, matrix products per stage",
    "numpy_map": "numpy, all runs as one array, the RK4 one-step matrix as one matmul per step (out=), energy "
                 "by einsum",
    "lsim": "scipy.signal.lsim(interp=False) (exact zero-order hold), one call per run",
    "forced_response": "control.forced_response on the zero-order-hold sampled system, one call per run",
}

BLOCK = 250  # time steps per noise block of the batch peers


def noise_runs(runs: int, n_points: int, dt: float, seed: int) -> np.ndarray:
    """The engine's noise of runs ``0 .. runs - 1`` on both channels: shape (runs, n_points, 2)."""
    return np.ascontiguousarray(NoiseStream([1.0, 1.0], dt, runs=runs, seed=seed).take(n_points).transpose(1, 2, 0))


def run_seeds(runs: int, seed: int) -> np.ndarray:
    """The per-run seeds (uint32) of the numba one-step kernel's generator."""
    return np.random.SeedSequence(seed).generate_state(runs, dtype=np.uint32)


def numba_noise(runs: int, n_points: int, seed: int, channels: int = 2) -> np.ndarray:
    """The normals the numba one-step kernel draws for runs ``0 .. runs - 1``: shape (runs, n_points, channels).

    Numba's generator is numpy's legacy ``RandomState`` (the Mersenne Twister and its normal
    sampler), so this reproduces the kernel's noise outside it, for the comparison with lsim.
    """
    return np.stack([np.random.RandomState(s).standard_normal((n_points, channels)) for s in run_seeds(runs, seed)])


def lsim_loop(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, W: np.ndarray, tgrid: np.ndarray,
              dt: float) -> tuple[float, np.ndarray]:
    """``scipy.signal.lsim(interp=False)`` (exact zero-order hold) run by run on ``W`` (runs, T, 2)."""
    from scipy import signal

    sys = signal.StateSpace(A, B, C, D)
    E = np.empty(W.shape[0])
    t0 = time.perf_counter()
    for r in range(W.shape[0]):
        _, y, _ = signal.lsim(sys, W[r], tgrid, interp=False)
        y = np.asarray(y).reshape(tgrid.size, -1)
        E[r] = np.sum(y[:-1] ** 2) * dt
    return time.perf_counter() - t0, E


def forced_response_loop(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, W: np.ndarray,
                         tgrid: np.ndarray, dt: float) -> tuple[float, np.ndarray]:
    """``control.forced_response`` on the zero-order-hold sampled system, run by run."""
    import control

    sysd = control.sample_system(control.ss(A, B, C, D), dt, method="zoh")
    E = np.empty(W.shape[0])
    t0 = time.perf_counter()
    for r in range(W.shape[0]):
        out = np.asarray(control.forced_response(sysd, tgrid, W[r].T).outputs).reshape(-1, tgrid.size)
        E[r] = np.sum(out[:, :-1] ** 2) * dt
    return time.perf_counter() - t0, E


def _blocks(runs: int, n_steps: int, dt: float, seed: int, layout: str, lanes: int = 1) -> Any:
    """Noise blocks, contiguous: (m, runs, 2) for ``layout="steps"``, (runs / lanes, m, 2, lanes) for ``"lanes"``."""
    stream = NoiseStream([1.0, 1.0], dt, runs=runs, seed=seed)
    k = 0
    while k < n_steps:
        m = min(BLOCK, n_steps - k)
        w = stream.take(m)  # (2, runs, m)
        if layout == "steps":
            yield np.ascontiguousarray(w.transpose(2, 1, 0))
        else:
            yield np.ascontiguousarray(w.reshape(2, runs // lanes, lanes, m).transpose(1, 3, 0, 2))
        k += m


def numpy_rk4(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, runs: int, n_steps: int, dt: float,
              seed: int) -> tuple[float, np.ndarray]:
    """All runs at once, classic four-stage RK4 (the input held over the step)."""
    X = np.zeros((runs, A.shape[0]))
    E = np.zeros(runs)
    AT, BT = np.ascontiguousarray(A.T), np.ascontiguousarray(B.T)
    CDT = np.ascontiguousarray(np.vstack([C.T, D.T]))
    elapsed = 0.0
    for Wb in _blocks(runs, n_steps, dt, seed, "steps"):
        t0 = time.perf_counter()
        for w in Wb:
            z = np.hstack([X, w]) @ CDT
            E += np.einsum("ij,ij->i", z, z)
            bw = w @ BT
            k1 = X @ AT + bw
            k2 = (X + (0.5 * dt) * k1) @ AT + bw
            k3 = (X + (0.5 * dt) * k2) @ AT + bw
            k4 = (X + dt * k3) @ AT + bw
            X += (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
        elapsed += time.perf_counter() - t0
    return elapsed, E * dt


def numpy_map(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, runs: int, n_steps: int, dt: float,
              seed: int) -> tuple[float, np.ndarray]:
    """All runs at once, the RK4 one-step matrix: ``[x_{k+1}, z_k] = [x_k, w_k] M``, one product per step."""
    n, p = B.shape
    Phi, Gam = step_map(StateSpace(A, B, C, D), dt)
    M = np.ascontiguousarray(np.block([[Phi.T, C.T], [Gam.T, D.T]]))  # (n + p, n + q)
    Z = np.zeros((runs, n + p))
    R = np.empty((runs, M.shape[1]))
    E = np.zeros(runs)
    elapsed = 0.0
    for Wb in _blocks(runs, n_steps, dt, seed, "steps"):
        t0 = time.perf_counter()
        for w in Wb:
            Z[:, n:] = w
            np.matmul(Z, M, out=R)
            z = R[:, n:]
            E += np.einsum("ij,ij->i", z, z)
            Z[:, :n] = R[:, :n]
        elapsed += time.perf_counter() - t0
    return elapsed, E * dt


def numba_available() -> bool:
    """Whether numba is installed (the optional extra ``wingrs[bench]``); found without importing it."""
    return importlib.util.find_spec("numba") is not None


def jax_available() -> bool:
    """Whether JAX is installed (the optional extra ``wingrs[bench]``); found without importing it."""
    return importlib.util.find_spec("jax") is not None


def _one_step_matrix(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, dt: float) -> np.ndarray:
    """``[[Phi, Gamma], [C, D]]``, the engine's RK4 one-step map of the state and the output."""
    Phi, Gam = step_map(StateSpace(A, B, C, D), dt)
    return np.ascontiguousarray(np.block([[Phi, Gam], [C, D]]))


def _padded(runs: int, unit: int) -> int:
    return -(-runs // unit) * unit


def numba_rk4(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, runs: int, n_steps: int, dt: float,
              seed: int) -> tuple[float, np.ndarray]:
    """The numba ``prange`` RK4 kernel (``wingrs._numba_kernels``) on the engine's noise.

    The runs are padded to whole groups of ``LANES``: the padding runs (the next runs of the
    same noise stream) are integrated, timed and returned too. The kernel is compiled (or
    loaded from numba's cache) before timing.
    """
    import numba

    from ._numba_kernels import LANES, kernels

    A, B, C, D = (np.ascontiguousarray(a, dtype=float) for a in (A, B, C, D))
    (n, p), q = B.shape, C.shape[0]
    rk4, _ = kernels(n, p, q)
    groups = _padded(runs, LANES) // LANES
    chunks = min(numba.get_num_threads(), groups)
    X, E = np.zeros((groups, n, LANES)), np.zeros((groups, LANES))
    S, Z = np.zeros((chunks, 5, n, LANES)), np.zeros((chunks, q + 1, LANES))
    rk4(np.zeros((1, n, LANES)), np.zeros((1, LANES)), np.zeros((1, 1, p, LANES)), A, B, C, D, dt, S[:1], Z[:1])
    elapsed = 0.0
    for Wb in _blocks(groups * LANES, n_steps, dt, seed, "lanes", LANES):
        t0 = time.perf_counter()
        rk4(X, E, Wb, A, B, C, D, dt, S, Z)
        elapsed += time.perf_counter() - t0
    return elapsed, E.reshape(-1)


def numba_onestep(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, runs: int, n_steps: int, dt: float,
                  seed: int) -> tuple[float, np.ndarray]:
    """The numba ``prange`` one-step kernel, its normals drawn inside it (seeds :func:`run_seeds`).

    Padded to whole groups of ``LANES`` runs (all returned) as :func:`numba_rk4`;
    :func:`numba_noise` reproduces the noise of its runs.
    """
    import numba

    from ._numba_kernels import LANES, kernels

    A, B, C, D = (np.ascontiguousarray(a, dtype=float) for a in (A, B, C, D))
    (n, p), q = B.shape, C.shape[0]
    _, onestep = kernels(n, p, q)
    M = _one_step_matrix(A, B, C, D, dt)
    groups = _padded(runs, LANES) // LANES
    chunks = min(numba.get_num_threads(), groups)
    seeds = run_seeds(groups * LANES, seed).reshape(groups, LANES)
    E = np.zeros((groups, LANES))
    Sa, Sb, Se = np.zeros((chunks, n + p, LANES)), np.zeros((chunks, n + q, LANES)), np.zeros((chunks, LANES))
    N = np.zeros((chunks, n_steps, p, LANES))
    onestep(np.zeros((1, LANES)), seeds[:1], M, 1, dt, Sa[:1], Sb[:1], Se[:1], np.zeros((1, 1, p, LANES)))
    t0 = time.perf_counter()
    onestep(E, seeds, M, n_steps, dt, Sa, Sb, Se, N)
    return time.perf_counter() - t0, E.reshape(-1)


def jax_onestep(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, runs: int, n_steps: int, dt: float,
                seed: int) -> tuple[float, np.ndarray]:
    """The JAX ``lax.scan`` of the one-step matrix (``wingrs._jax_scan.Fed``) on the engine's noise.

    Each block of noise is put on the devices before its scan is timed; the runs are padded
    to a multiple of the devices (all returned).
    """
    import jax

    from . import _jax_scan

    n = A.shape[0]
    padded = _padded(runs, _jax_scan.devices())
    scan = _jax_scan.Fed(_one_step_matrix(A, B, C, D, dt).T, n)
    X, E = scan.put(np.zeros((padded, n))), scan.put(np.zeros(padded))
    elapsed = 0.0
    for Wb in _blocks(padded, n_steps, dt, seed, "steps"):
        W = jax.block_until_ready(scan.put(Wb))
        scan.compile(X, E, W)
        t0 = time.perf_counter()
        X, E = jax.block_until_ready(scan(X, E, W))
        elapsed += time.perf_counter() - t0
    return elapsed, np.asarray(E) * dt


def jax_onestep_random(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, runs: int, n_steps: int,
                       dt: float, seed: int) -> tuple[float, np.ndarray]:
    """The JAX ``lax.scan`` of the one-step matrix with ``jax.random`` normals (``wingrs._jax_scan.random``).

    Compiled before timing; the runs are padded to a multiple of the devices (all returned).
    """
    import jax

    from . import _jax_scan

    n, p = B.shape
    padded = _padded(runs, _jax_scan.devices())
    run = _jax_scan.random(_one_step_matrix(A, B, C, D, dt).T, n, p, padded, n_steps, seed)
    t0 = time.perf_counter()
    E = jax.block_until_ready(run())
    return time.perf_counter() - t0, np.asarray(E) * dt
