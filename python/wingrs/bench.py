"""Benchmark W1: Monte Carlo energy of a thesis-style closed loop, wingrs against the peers.

W1 is the chapter-5 loop (reduced plant at v = 0, the notch compensator of
equation 5.1, the least-effort dual loop with x = 6, b0 = 1, f = 0.55 and
Ss = [[1, 0.1], [0.1, 1]]), driven by white noise of standard deviation 1
held for one step on both output-disturbance channels, energy of ``u1, u2``.
Every tool integrates the same system in one process; most on the same noise (the engine's
streams, exported with :class:`wingrs.NoiseStream`), two (numba's one-step kernel and JAX
with ``jax.random``) on normals they draw themselves inside their timing.

How it is measured: the contenders run round-robin, one after another within
each repeat and the repeats one after another, so a change of the machine's load
falls on all of them alike; each repeat gives every tool's time per run divided
by wingrs's (all threads) in the same repeat, and the table prints the median of
those ratios and their range (min-max). The load average and core count are
printed with it, and the instruction set the engine ran on. The agreement columns
compare each tool, wingrs included, with ``scipy.signal.lsim`` on identical noise (wingrs
reads the same explicit array through ``inputs=``; numba's in-kernel normals are reproduced
with numpy's ``RandomState``): the largest relative difference of the run energies; and a
tool drawing its own normals with the engine statistically: ``z``, the difference of the
mean energies in standard errors (agreement: ``|z| < 4``).

The roofline is :mod:`wingrs.bench_roofline`'s.

Imports: numpy, ``wingrs.closedloop``, ``wingrs.simulate``, ``wingrs.thesis`` (the
W1 loop), ``wingrs.bench_peers`` (numba and JAX only through it, when installed), ``wingrs.bench_roofline``.
"""

from __future__ import annotations

import functools
import logging
import os
import statistics
import subprocess
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import bench_peers as peers_mod
from .bench_roofline import RooflineRow, roofline, roofline_fresh
from .closedloop import ClosedLoop
from .simulate import WhiteNoise, simulate_summary, time_grid

_log = logging.getLogger("wingrs.bench")
__all__ = ["w1_loop", "BenchRow", "BenchReport", "run_w1", "RooflineRow", "roofline", "roofline_fresh",
           "summary_peak_memory", "PEERS"]

PEERS = ("numba_rk4", "numba_onestep", "jax_onestep", "jax_onestep_random", "numpy_rk4", "numpy_map", "lsim",
         "forced_response")

#: Largest relative energy difference from lsim on identical noise (RK4 against the exact hold: ~1e-10 at W1).
SAME_NOISE_TOL = 1e-6
#: Largest difference of mean energies from the engine's, in standard errors, for tools drawing their own noise.
Z_TOL = 4.0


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
    mean_energy_z: float = float("nan")  # (mean E - engine's mean E) / its standard error (nan: not compared)
    noise: str = "engine"  # "engine": the engine's noise; "own": drawn by the tool inside its timing
    how: str = ""  # how the tool is written, one line
    agrees: bool = True  # rel. difference below SAME_NOISE_TOL and |z| below Z_TOL, where compared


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
                 "wingrs's times include generating its noise; noise 'engine': the peer's excludes it (generated "
                 "before each block); 'own': drawn inside the peer's timing",
                 f"peers: {_versions(i)}",
                 "",
                 f"{'tool':44s} {'runs':>6s} {'ms/run':>10s} {'x wingrs':>9s} {'(min - max)':>17s} {'noise':>6s} "
                 f"{'vs lsim rel dE':>15s} {'z vs engine':>11s}"]
        for r in self.rows:
            spread = f"({r.ratio_min:.3g} - {r.ratio_max:.3g})"
            lines.append(f"{r.tool:44s} {r.runs_timed:6d} {r.ms_per_run:10.4f} {r.ratio:9.3g} {spread:>17s} "
                         f"{r.noise:>6s} {_num(r.max_rel_energy_diff, '.2e'):>15s} {_num(r.mean_energy_z, '.2f'):>11s}"
                         + ("" if r.agrees else "  DISAGREES"))
        lines += ["", "how each tool is written:"] + [f"  {r.tool}: {r.how}" for r in self.rows]
        if self.roofline:
            lines += ["", f"roofline (in a fresh process, engine {i.get('isa', '?')}, {i.get('cores', '?')} cores, "
                          f"load {i.get('roofline_load_before', '?')} before, "
                          f"{i.get('roofline_load_after', '?')} after): "
                          f"float64 matmul {self.matmul_gflops:.1f} GFLOP/s (median, all cores); engine useful "
                          "GFLOP/s and fraction of it (median, min - max)"]
            lines.append(f"{'n':>4s} {'runs':>7s} {'steps':>6s} {'GFLOP/s':>8s} {'fraction':>9s} {'(min - max)':>15s}")
            for f in self.roofline:
                lines.append(f"{f.n:4d} {f.runs:7d} {f.steps:6d} {f.gflops:8.2f} {f.fraction:9.1%} "
                             f"{f'({f.fraction_min:.1%} - {f.fraction_max:.1%})':>15s}")
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        return {**_plain({"runs": self.runs, "t_end": self.t_end, "dt": self.dt, "nstates": self.nstates,
                          "repeats": self.repeats, "matmul_gflops": self.matmul_gflops}),
                "info": self.info, "rows": [_plain(r.__dict__) for r in self.rows],
                "roofline": [f.__dict__ for f in self.roofline]}


def _num(x: float, fmt: str) -> str:
    return "-" if x != x else format(x, fmt)


def _plain(d: dict[str, Any]) -> dict[str, Any]:
    """A row as JSON-safe data: a value not computed (nan) is None."""
    return {k: None if isinstance(v, float) and v != v else v for k, v in d.items()}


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


@dataclass(frozen=True)
class _Contender:
    fn: Callable[[], tuple[float, np.ndarray]]  # () -> (seconds, energies of the runs timed, padding included)
    how: str
    noise: str = "engine"


#: Peer key -> (row name, "engine" or "own" noise, the library it needs or None).
_PEER_ROWS = {
    "numba_rk4": ("numba prange RK4 (4 stages)", "engine", "numba"),
    "numba_onestep": ("numba prange one-step, normals in kernel", "own", "numba"),
    "jax_onestep": ("JAX lax.scan one-step matrix", "engine", "jax"),
    "jax_onestep_random": ("JAX lax.scan one-step matrix, jax.random", "own", "jax"),
    "numpy_rk4": ("numpy batch RK4 (4 stages)", "engine", None),
    "numpy_map": ("numpy batch one-step matrix", "engine", None),
    "lsim": ("scipy.signal.lsim loop", "engine", None),
    "forced_response": ("control.forced_response loop", "engine", None),
}
_WINGRS_HOW = ("the engine: simulate_summary(rule='rectangle'), RK4 one-step map in SIMD lanes over runs, "
               "its ChaCha8 + Box-Muller noise generated inside the timing")


def _available(lib: str | None) -> bool:
    return lib is None or (peers_mod.numba_available() if lib == "numba" else peers_mod.jax_available())


def _contenders(w: _W1, runs: int, nr: int, sub: int, dt: float, seed: int, peers: tuple[str, ...],
                W: np.ndarray) -> dict[str, _Contender]:
    """Row name -> contender, wingrs first, then the requested peers that can be imported."""
    m = (w.A, w.B, w.C, w.D)
    c = {"wingrs (1 thread)": _Contender(lambda: _wingrs(w, runs, dt, seed, 1), _WINGRS_HOW + ", 1 thread"),
         f"wingrs ({os.cpu_count()} threads)": _Contender(lambda: _wingrs(w, runs, dt, seed, None), _WINGRS_HOW)}
    for key, (name, noise, lib) in _PEER_ROWS.items():
        if key not in peers or not _available(lib):
            continue
        if key in ("lsim", "forced_response"):
            loop = peers_mod.lsim_loop if key == "lsim" else peers_mod.forced_response_loop
            fn: Callable[[], tuple[float, np.ndarray]] = functools.partial(loop, *m, W, w.tgrid, dt)
        else:
            fn = functools.partial(getattr(peers_mod, key), *m, nr, w.n_steps, dt, seed)
        c[name] = _Contender(fn, peers_mod.HOW[key], noise)
    return c


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def _peer_info(peers: tuple[str, ...]) -> dict[str, Any]:
    """numba's and JAX's versions, threads and devices; None: not installed, "not used": no peer asked needs it."""
    used = {_PEER_ROWS[k][2] for k in peers}
    out: dict[str, Any] = {"numba": None, "jax": None}
    if peers_mod.numba_available():
        out["numba"] = "not used"
        if "numba" in used:
            import numba

            out["numba"] = f"{numba.__version__}, {numba.get_num_threads()} threads"
    if peers_mod.jax_available():
        out["jax"] = "not used"
        if "jax" in used:
            import jax

            from . import _jax_scan

            out["jax"] = f"{jax.__version__}, {_jax_scan.devices()} CPU devices"
    return out


def _versions(info: dict[str, Any]) -> str:
    return "; ".join(f"{k} {info.get(k) or 'not installed'}" for k in ("numba", "jax"))


def _z(E: np.ndarray, ref: np.ndarray) -> float:
    """The difference of the mean energies in standard errors (independent samples)."""
    se = np.sqrt(np.var(E, ddof=1) / E.size + np.var(ref, ddof=1) / ref.size)
    return float((np.mean(E) - np.mean(ref)) / se)


def _rel(E: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(E[:ref.size] - ref) / np.abs(ref)))


def run_w1(runs: int = 10_000, t_end: float = 10.0, dt: float = 1e-3, subsample: int = 20, seed: int = 0,
           numpy_runs: int | None = 2048, peers: tuple[str, ...] = PEERS, repeats: int = 5,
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
        Runs in the numpy, numba and JAX batches (default 2048; ``None``: ``runs``); numba pads
        them to whole groups of 32 runs and JAX to a multiple of its devices, and the padding
        runs are timed and counted.
    peers : tuple of str, optional
        Which peers to run, from :data:`PEERS` (numba and JAX only when they can be imported).
    repeats : int, optional
        Rounds of all contenders (default 5).
    roofline_sizes : tuple of int, optional
        State dimensions of the roofline measurement (empty: skip it).
    progress : bool, optional
        Print one line per repeat to stderr.

    Returns
    -------
    BenchReport
        A peer that disagrees (energies off lsim's on the same noise by more than
        :data:`SAME_NOISE_TOL`, or mean energy off the engine's by :data:`Z_TOL` standard
        errors or more) is flagged in its row and warned about.
    """
    from .simulate import engine_info

    if repeats < 1 or runs < 1 or subsample < 1:
        raise ValueError("`repeats`, `runs` and `subsample` must be at least 1")
    unknown = sorted(set(peers) - set(PEERS))
    if unknown:
        raise ValueError(f"unknown peers {unknown}; valid: {', '.join(PEERS)}")
    w = _w1(t_end, dt)
    sub = min(subsample, runs)
    nr = runs if numpy_runs is None else max(sub, min(numpy_runs, runs))
    info = {**engine_info(), "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "cores": os.cpu_count(),
            "load_before": _load(), **_peer_info(peers)}
    rep = BenchReport(runs, t_end, dt, w.A.shape[0], repeats, info=info)
    W = peers_mod.noise_runs(sub, w.tgrid.size, dt, seed)
    contenders = _contenders(w, runs, nr, sub, dt, seed, peers, W)
    wall = f"wingrs ({os.cpu_count()} threads)"
    per_run: dict[str, list[float]] = {k: [] for k in contenders}
    energies: dict[str, np.ndarray] = {}
    for r in range(repeats):
        for name, con in contenders.items():
            el, E = con.fn()
            per_run[name].append(el / E.size)
            energies[name] = E
        if progress:
            _log.info("bench: repeat %d/%d done, load %s", r + 1, repeats, _load())
    rep.info["load_after"] = _load()
    ref = energies.get("scipy.signal.lsim loop")
    if ref is None:
        _, ref = peers_mod.lsim_loop(w.A, w.B, w.C, w.D, W, w.tgrid, dt)
    own = _rel(_wingrs_on(w, W, dt), ref)
    engine = energies[wall]
    for name, con in contenders.items():
        E = energies[name]
        if name.startswith("wingrs"):
            rel, z = own, float("nan")
        elif con.noise == "engine":
            rel, z = _rel(E, ref), float("nan")
        else:
            rel, z = float("nan"), _z(E, engine)
            if name.startswith("numba"):  # numba's normals are numpy's RandomState: the same noise for lsim
                _, ref_own = peers_mod.lsim_loop(w.A, w.B, w.C, w.D, peers_mod.numba_noise(sub, w.tgrid.size, seed),
                                                 w.tgrid, dt)
                rel = _rel(E, ref_own)
        agrees = not (rel >= SAME_NOISE_TOL or abs(z) >= Z_TOL)  # nan: not compared
        if not agrees:
            warnings.warn(f"wingrs bench: {name} disagrees (rel. energy difference from lsim {rel:.2e}, "
                          f"mean energy {z:.2f} standard errors from the engine's)", RuntimeWarning, stacklevel=2)
        ratios = [a / b for a, b in zip(per_run[name], per_run[wall], strict=True)]
        rep.rows.append(BenchRow(name, int(E.size), statistics.median(per_run[name]) * 1e3,
                                 statistics.median(ratios), min(ratios), max(ratios), rel, z, con.noise, con.how,
                                 agrees))
    if roofline_sizes:
        rep.info["roofline_load_before"] = _load()
        rep.matmul_gflops, rep.roofline = roofline_fresh(roofline_sizes, repeats=repeats, dt=dt, seed=seed)
        rep.info["roofline_load_after"] = _load()
    return rep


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
