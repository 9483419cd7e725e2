"""The roofline of ``wingrs bench``: the engine's useful floating-point rate against a float64 matmul.

A float64 matrix product (numpy's BLAS, all cores) measured in the same run,
against the engine on random stable systems of n = 12, 24, 48, 96
states with noise on two inputs, energy of two outputs, counting the engine's
useful floating-point work per run and step: ``2 (n + q)(n + p) + 2 q`` (the
one-step matrix on state and input, the outputs, their squares). Each engine call
does 2e10 of it, so that the call's fixed analysis (eigenvalues, step map and
divergence bounds: about 10 ms at n = 96) is amortised as in Monte Carlo use;
the runs are whole passes of two 8-run groups on every core.

Imports: numpy, ``wingrs.lti``, ``wingrs.simulate``.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass

import numpy as np

from .lti import StateSpace
from .simulate import WhiteNoise, simulate_summary

__all__ = ["RooflineRow", "roofline", "roofline_fresh"]


@dataclass(frozen=True)
class RooflineRow:
    """The engine on a random stable system of ``n`` states."""

    n: int
    runs: int
    steps: int
    gflops: float  # median over the repeats
    fraction: float  # median over the repeats of engine GFLOP/s / matmul GFLOP/s
    fraction_min: float
    fraction_max: float



def _stable_system(n: int, rng: np.random.Generator, p: int = 2, q: int = 2) -> StateSpace:
    """A random stable system: eigenvalues of A in the left half plane, |lambda| of order 10."""
    M = rng.standard_normal((n, n)) * (10.0 / np.sqrt(n))
    A = M - (np.max(np.linalg.eigvals(M).real) + 1.0) * np.eye(n)
    return StateSpace(A, rng.standard_normal((n, p)), rng.standard_normal((q, n)), np.zeros((q, p)))


def _matmul_gflops(size: int = 1024) -> float:
    a = np.random.default_rng(0).standard_normal((size, size))
    b = a.T.copy()
    a @ b
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        a @ b
        best = min(best, time.perf_counter() - t0)
    return 2.0 * size**3 / best / 1e9


def roofline(sizes: tuple[int, ...] = (12, 24, 48, 96), repeats: int = 5, dt: float = 1e-3, steps: int = 1000,
             work: float = 2e10, seed: int = 0) -> tuple[float, list[RooflineRow]]:
    """The engine's useful GFLOP/s on random stable systems, and its fraction of a float64 matmul.

    Parameters
    ----------
    sizes : tuple of int, optional
        State dimensions.
    repeats : int, optional
        Rounds (matmul, then every size), the median and range reported.
    dt : float, optional
        Step.
    steps : int, optional
        Steps per run.
    work : float, optional
        Floating-point operations per engine call (sets the runs of each size; large enough
        that the call's fixed analysis, O(n^3), is a small part of it).
    seed : int, optional
        Seed of the systems and the noise.

    Returns
    -------
    (float, list of RooflineRow)
        The median matmul GFLOP/s and one row per size.
    """
    rng = np.random.default_rng(seed)
    p = q = 2
    systems = {n: _stable_system(n, rng, p, q) for n in sizes}
    flops = {n: 2.0 * (n + q) * (n + p) + 2.0 * q for n in sizes}
    # whole passes of two 8-run groups on every thread, so no thread waits on a last short pass
    unit = 16 * max(1, os.cpu_count() or 1)
    nruns = {n: max(2 * unit, int(work / (flops[n] * steps)) // unit * unit) for n in sizes}
    mm: list[float] = []
    got: dict[int, list[float]] = {n: [] for n in sizes}
    for _ in range(repeats):
        mm.append(_matmul_gflops())
        for n in sizes:
            t0 = time.perf_counter()
            simulate_summary(systems[n], t_end=steps * dt, dt=dt, runs=nruns[n], noise=WhiteNoise([1.0] * p),
                             energy=list(range(q)), seed=seed, rule="rectangle")
            got[n].append(nruns[n] * steps * flops[n] / (time.perf_counter() - t0) / 1e9)
    rows = []
    for n in sizes:
        fr = [g / m for g, m in zip(got[n], mm, strict=True)]
        rows.append(RooflineRow(n, nruns[n], steps, statistics.median(got[n]), statistics.median(fr), min(fr),
                                max(fr)))
    return statistics.median(mm), rows


def roofline_fresh(sizes: tuple[int, ...] = (12, 24, 48, 96), repeats: int = 5, dt: float = 1e-3,
                   steps: int = 1000, work: float = 2e10, seed: int = 0) -> tuple[float, list[RooflineRow]]:
    """:func:`roofline` in a fresh process.

    The peers of :func:`run_w1` leave thread pools behind (numba's, the BLAS's) that slow a
    matrix product measured after them in the same process and would flatter the engine's
    fraction; a fresh process measures the matmul and the engine under the same conditions.

    Parameters
    ----------
    sizes, repeats, dt, steps, work, seed
        As for :func:`roofline`.

    Returns
    -------
    (float, list of RooflineRow)
    """
    code = (
        "import json\n"
        "from wingrs.bench_roofline import roofline\n"
        f"mm, rows = roofline({tuple(int(n) for n in sizes)!r}, repeats={int(repeats)}, dt={float(dt)!r}, "
        f"steps={int(steps)}, work={float(work)!r}, seed={int(seed)})\n"
        "print(json.dumps([mm, [r.__dict__ for r in rows]]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    mm, rows = json.loads(out.strip().splitlines()[-1])
    return float(mm), [RooflineRow(**r) for r in rows]
