"""Benchmark W1: Monte Carlo energy of a thesis-style closed loop, wingrs against the peers.

W1 is the chapter-5 loop (reduced plant at v = 0, the notch compensator of
equation 5.1, the least-effort dual loop with x = 6, b0 = 1, f = 0.55 and
Ss = [[1, 0.1], [0.1, 1]]), driven by white noise of standard deviation 1
held for one step on both output-disturbance channels, energy of ``u1, u2``.
Every tool integrates the same system on the same noise (the engine's
streams, exported with :class:`wingrs.NoiseStream`), in one process.

How it is measured: the contenders run round-robin, one after another within
each repeat and the repeats one after another, so a change of the machine's load
falls on all of them alike; each repeat gives every tool's time per run divided
by wingrs's (all threads) in the same repeat, and the table prints the median of
those ratios and their range (min-max). The load average and core count are
printed with it. The agreement column compares each tool, wingrs included, with
``scipy.signal.lsim`` on identical noise (wingrs reads the same explicit array
through ``inputs=``): the largest relative difference of the run energies.

The roofline: a float64 matrix product (numpy's BLAS, all cores) measured in the
same run, against the engine on random stable systems of n = 12, 24, 48, 96
states with noise on two inputs, energy of two outputs, counting the engine's
useful floating-point work per run and step: ``2 (n + q)(n + p) + 2 q`` (the
one-step matrix on state and input, the outputs, their squares). Each engine call
does 2e10 of it, so that the call's fixed analysis (eigenvalues, step map and
divergence bounds: about 10 ms at n = 96) is amortised as in Monte Carlo use;
the runs are whole passes of two 8-run groups on every core.

Imports: numpy, ``wingrs.closedloop``, ``wingrs.simulate``, ``wingrs.thesis`` (the
W1 loop), ``wingrs.bench_peers``.
"""

from __future__ import annotations

import json
import logging
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import bench_peers as peers_mod
from .closedloop import ClosedLoop
from .lti import StateSpace
from .simulate import WhiteNoise, simulate_summary, time_grid

_log = logging.getLogger("wingrs.bench")
__all__ = ["w1_loop", "BenchRow", "BenchReport", "run_w1", "RooflineRow", "roofline", "roofline_fresh",
           "summary_peak_memory", "PEERS"]

PEERS = ("numba_rk4", "numpy_rk4", "numpy_map", "lsim", "forced_response")


def w1_loop() -> ClosedLoop:
    """The W1 closed loop (12 states: 8 reduced-plant + 4 compensator states)."""
    from .thesis import chapter5_design

    return chapter5_design().closed_loop(0.0, reduced=True)


@dataclass(frozen=True)
class BenchRow:
    """One tool's result on W1 over the repeats."""

    tool: str
    runs_timed: int
    ms_per_run: float  # median over the repeats
    ratio: float  # median over the repeats of (time per run / wingrs all-threads time per run)
    ratio_min: float
    ratio_max: float
    max_rel_energy_diff: float  # against scipy lsim on the same noise (nan: not compared)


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


@dataclass
class BenchReport:
    """Results of :func:`run_w1` (and :func:`roofline`)."""

    runs: int
    t_end: float
    dt: float
    nstates: int
    repeats: int
    rows: list[BenchRow] = field(default_factory=list)
    info: dict[str, Any] = field(default_factory=dict)
    matmul_gflops: float = float("nan")
    roofline: list[RooflineRow] = field(default_factory=list)

    def row(self, tool: str) -> BenchRow:
        """The row of a tool."""
        return next(r for r in self.rows if r.tool == tool)

    def to_text(self) -> str:
        """A table of the results."""
        i = self.info
        lines = [f"W1: {self.runs} runs x {self.t_end:g} s at dt = {self.dt:g} s "
                 f"({int(round(self.t_end / self.dt))} steps), {self.nstates} states, "
                 f"noise std 1 held 1 step on delta[0], delta[1]; energy of u[0], u[1]",
                 f"date {i.get('date', '?')}; {i.get('cores', '?')} cores; load average "
                 f"{i.get('load_before', '?')} before, {i.get('load_after', '?')} after; engine {i.get('isa', '?')}, "
                 f"{i.get('threads', '?')} threads",
                 f"{self.repeats} repeats, contenders interleaved (round-robin per repeat); "
                 "ratio = time per run / wingrs (all threads) time per run in the same repeat",
                 "wingrs's times include generating its noise; the peers' exclude it (generated before each block)",
                 "",
                 f"{'tool':34s} {'runs':>6s} {'ms/run':>10s} {'x wingrs':>9s} {'(min - max)':>17s} "
                 f"{'vs lsim rel dE':>15s}"]
        for r in self.rows:
            spread = f"({r.ratio_min:.3g} - {r.ratio_max:.3g})"
            lines.append(f"{r.tool:34s} {r.runs_timed:6d} {r.ms_per_run:10.4f} {r.ratio:9.3g} {spread:>17s} "
                         f"{r.max_rel_energy_diff:15.2e}")
        if self.roofline:
            lines += ["", f"roofline (in a fresh process): float64 matmul {self.matmul_gflops:.1f} GFLOP/s (median, "
                          "all cores); engine useful GFLOP/s and fraction of it (median, min - max)"]
            lines.append(f"{'n':>4s} {'runs':>7s} {'steps':>6s} {'GFLOP/s':>8s} {'fraction':>9s} {'(min - max)':>15s}")
            for f in self.roofline:
                lines.append(f"{f.n:4d} {f.runs:7d} {f.steps:6d} {f.gflops:8.2f} {f.fraction:9.1%} "
                             f"{f'({f.fraction_min:.1%} - {f.fraction_max:.1%})':>15s}")
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        return {"runs": self.runs, "t_end": self.t_end, "dt": self.dt, "nstates": self.nstates,
                "repeats": self.repeats, "info": self.info, "rows": [r.__dict__ for r in self.rows],
                "matmul_gflops": self.matmul_gflops, "roofline": [f.__dict__ for f in self.roofline]}


@dataclass(frozen=True)
class _W1:
    cl: ClosedLoop
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    d_idx: list[int]
    n_steps: int
    tgrid: np.ndarray
    t_end: float


def _w1(t_end: float, dt: float) -> _W1:
    cl = w1_loop()
    ss = cl.system
    n_steps, tgrid = time_grid(t_end, dt)
    d_idx = [ss.input_index("delta[0]"), ss.input_index("delta[1]")]
    u_idx = [ss.output_index("u[0]"), ss.output_index("u[1]")]
    return _W1(cl, ss.A, ss.B[:, d_idx], ss.C[u_idx], ss.D[np.ix_(u_idx, d_idx)], d_idx, n_steps, tgrid,
               t_end)


_NOISE: dict[int | str, float] = {"delta[0]": 1.0, "delta[1]": 1.0}


def _wingrs(w: _W1, runs: int, dt: float, seed: int, threads: int | None) -> tuple[float, np.ndarray]:
    t0 = time.perf_counter()
    res = simulate_summary(w.cl, t_end=w.t_end, dt=dt, runs=runs, noise=WhiteNoise(_NOISE),
                           energy=["u[0]", "u[1]"], seed=seed, threads=threads, rule="rectangle")
    return time.perf_counter() - t0, res.energy


def _wingrs_on(w: _W1, W: np.ndarray, dt: float) -> np.ndarray:
    """wingrs on an explicit noise array W (runs, T, 2), passed through ``inputs=``."""
    ss = w.cl.system
    u = np.zeros((ss.ninputs, W.shape[0], W.shape[1]))
    u[w.d_idx] = W.transpose(2, 0, 1)
    return simulate_summary(w.cl, timepts=w.tgrid, inputs=u, runs=W.shape[0], energy=["u[0]", "u[1]"],
                            rule="rectangle").energy


def _contenders(w: _W1, runs: int, nr: int, sub: int, dt: float, seed: int, peers: tuple[str, ...],
                W: np.ndarray) -> dict[str, tuple[int, Callable[[], tuple[float, np.ndarray]]]]:
    """Name -> (runs timed, callable returning (seconds, energies of those runs))."""
    m = (w.A, w.B, w.C, w.D)
    c: dict[str, tuple[int, Callable[[], tuple[float, np.ndarray]]]] = {
        "wingrs (1 thread)": (runs, lambda: _wingrs(w, runs, dt, seed, 1)),
        f"wingrs ({os.cpu_count()} threads)": (runs, lambda: _wingrs(w, runs, dt, seed, None)),
    }
    if "numba_rk4" in peers and peers_mod.numba_available():
        c["numba prange RK4 (4 stages)"] = (nr, lambda: peers_mod.numba_rk4(*m, nr, w.n_steps, dt, seed))
    if "numpy_rk4" in peers:
        c["numpy batch RK4 (4 stages)"] = (nr, lambda: peers_mod.numpy_rk4(*m, nr, w.n_steps, dt, seed))
    if "numpy_map" in peers:
        c["numpy batch one-step matrix"] = (nr, lambda: peers_mod.numpy_map(*m, nr, w.n_steps, dt, seed))
    if "lsim" in peers:
        c["scipy.signal.lsim loop"] = (sub, lambda: peers_mod.lsim_loop(*m, W, w.tgrid, dt))
    if "forced_response" in peers:
        c["control.forced_response loop"] = (sub, lambda: peers_mod.forced_response_loop(*m, W, w.tgrid, dt))
    return c


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def run_w1(runs: int = 10_000, t_end: float = 10.0, dt: float = 1e-3, subsample: int = 20, seed: int = 0,
           numpy_runs: int | None = 2000, peers: tuple[str, ...] = PEERS, repeats: int = 5,
           roofline_sizes: tuple[int, ...] = (12, 24, 48, 96), progress: bool = False) -> BenchReport:
    """Time W1 on wingrs (1 thread and all threads) and on the peers, interleaved and repeated.

    Parameters
    ----------
    runs : int, optional
        Runs simulated by wingrs.
    t_end, dt : float, optional
        Horizon and step.
    subsample : int, optional
        Runs simulated by the per-run peers (lsim, forced_response) and compared for agreement.
    seed : int, optional
        Noise seed.
    numpy_runs : int, optional
        Runs in the numpy and numba batches (default 2000; ``None``: ``runs``).
    peers : tuple of str, optional
        Which peers to run, from :data:`PEERS` (numba only when it can be imported).
    repeats : int, optional
        Rounds of all contenders (default 5).
    roofline_sizes : tuple of int, optional
        State dimensions of the roofline measurement (empty: skip it).
    progress : bool, optional
        Print one line per repeat to stderr.

    Returns
    -------
    BenchReport
    """
    from .simulate import engine_info

    if repeats < 1 or runs < 1 or subsample < 1:
        raise ValueError("`repeats`, `runs` and `subsample` must be at least 1")
    w = _w1(t_end, dt)
    sub = min(subsample, runs)
    nr = runs if numpy_runs is None else max(sub, min(numpy_runs, runs))
    info = {**engine_info(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "cores": os.cpu_count(),
            "load_before": _load(), "numba": peers_mod.numba_available()}
    rep = BenchReport(runs, t_end, dt, w.A.shape[0], repeats, info=info)
    W = peers_mod.noise_runs(sub, w.tgrid.size, dt, seed)
    contenders = _contenders(w, runs, nr, sub, dt, seed, peers, W)
    wall = f"wingrs ({os.cpu_count()} threads)"
    per_run: dict[str, list[float]] = {k: [] for k in contenders}
    energies: dict[str, np.ndarray] = {}
    for r in range(repeats):
        for name, (n, fn) in contenders.items():
            el, E = fn()
            per_run[name].append(el / n)
            energies[name] = E
        if progress:
            _log.info("bench: repeat %d/%d done, load %s", r + 1, repeats, _load())
    ref = energies.get("scipy.signal.lsim loop")
    if ref is None:
        _, ref = peers_mod.lsim_loop(w.A, w.B, w.C, w.D, W, w.tgrid, dt)
    agree = {k: float(np.max(np.abs(E[:sub] - ref) / np.abs(ref))) for k, E in energies.items()
             if not k.startswith("wingrs")}
    own = float(np.max(np.abs(_wingrs_on(w, W, dt) - ref) / np.abs(ref)))
    for name, (n, _) in contenders.items():
        ratios = [a / b for a, b in zip(per_run[name], per_run[wall], strict=True)]
        rep.rows.append(BenchRow(name, n, statistics.median(per_run[name]) * 1e3, statistics.median(ratios),
                                 min(ratios), max(ratios), own if name.startswith("wingrs") else agree[name]))
    if roofline_sizes:
        rep.matmul_gflops, rep.roofline = roofline_fresh(roofline_sizes, repeats=repeats, dt=dt, seed=seed)
    rep.info["load_after"] = _load()
    return rep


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
        "from wingrs.bench import roofline\n"
        f"mm, rows = roofline({tuple(int(n) for n in sizes)!r}, repeats={int(repeats)}, dt={float(dt)!r}, "
        f"steps={int(steps)}, work={float(work)!r}, seed={int(seed)})\n"
        "print(json.dumps([mm, [r.__dict__ for r in rows]]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    mm, rows = json.loads(out.strip().splitlines()[-1])
    return float(mm), [RooflineRow(**r) for r in rows]


def summary_peak_memory(runs: int = 100_000, t_end: float = 10.0, dt: float = 1e-3) -> dict[str, float]:
    """Peak resident memory of a fresh process running W1 in summary mode with ``runs`` runs.

    Returns
    -------
    dict
        ``baseline_mb`` (after importing wingrs and building the loop), ``peak_mb`` and ``seconds``.
    """
    # VmHWM (peak RSS of this address space) is reset by exec, unlike ru_maxrss, which a
    # child inherits from the forking parent on Linux.
    code = (
        "import resource, time, wingrs\n"
        "def hwm():\n"
        "    try:\n"
        "        for line in open('/proc/self/status'):\n"
        "            if line.startswith('VmHWM:'):\n"
        "                return int(line.split()[1]) / 1024\n"
        "    except OSError:\n"
        "        pass\n"
        "    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024\n"
        "from wingrs.bench import w1_loop\n"
        "cl = w1_loop()\n"
        "base = hwm()\n"
        "t0 = time.perf_counter()\n"
        f"r = wingrs.simulate_summary(cl, t_end={t_end!r}, dt={dt!r}, runs={runs}, energy=['u[0]', 'u[1]'],\n"
        "    noise=wingrs.WhiteNoise({'delta[0]': 1.0, 'delta[1]': 1.0}))\n"
        "el = time.perf_counter() - t0\n"
        "print(base, hwm(), el)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    return {"runs": runs, "baseline_mb": float(out[0]), "peak_mb": float(out[1]), "seconds": float(out[2])}
