"""Sweep cells (design x speed), the chunk task that simulates a slice of a cell's runs, and the row.

A chunk of a cell runs global run indices ``first_run .. first_run + runs - 1`` (run ``i`` draws
from noise stream ``i`` of the seed) and is reduced at once to exact moments
(:class:`~wingrs.sweep._exact.ExactMoments`), so a cell's row is the same whatever the chunking
and whichever process ran each chunk. :func:`simulate_chunk` is the only call into the engine.

Holds: the columns, :class:`SweepSpec`, :class:`ChunkTask`, :class:`Cell`, :class:`ChunkStats`,
:func:`run_chunk`, :func:`build_cells`, :func:`cell_row`.
"""

from __future__ import annotations

import contextlib
import math
import threading
import warnings
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_int
from ..analysis import loop_builder
from ..closedloop import ClosedLoop
from ..design.contract import Design
from ..errors import InputError, NumericOverflowError, SimulationWarning
from ..lti import StateSpace
from ..simulate import WhiteNoise, simulate_summary
from ._exact import ExactMoments

#: Columns of every sweep row, whatever the number of channels.
#: ``stable`` is True when ``verdict`` (:func:`wingrs.verdict.stability_verdict` of the loop:
#: ``"stable"``, ``"marginal"`` or ``"unstable"``) is ``"stable"``.
BASE_COLUMNS = ["design", "v", "plant", "disturbance", "runs", "diverged", "stable", "verdict", "energy_mean",
                "energy_ci_low", "energy_ci_high"]
#: Per-channel columns, ``{i}`` the channel: RMS and peak of ``y[i]``, steady-state suppression of ``delta[i]``,
#: RMS and peak of the actuator force ``f[i]`` (RMS and peak are means over the runs that did not diverge).
CHANNEL_COLUMNS = ["rms_y{i}", "peak_y{i}", "suppression_{i}", "rms_f{i}", "peak_f{i}"]
#: Hold time of the default disturbance (seconds).
DEFAULT_HOLD = 0.01
#: 97.5 % quantile of the standard normal (the 95 % confidence interval of the mean energy).
_Z975 = 1.959963984540054


def sweep_columns(m: int) -> list[str]:
    """The columns of a sweep whose designs have at most ``m`` channels.

    Parameters
    ----------
    m : int
        Largest number of channels (>= 1).

    Returns
    -------
    list of str
        :data:`BASE_COLUMNS`, then ``rms_y0 .. rms_y{m-1}``, ``peak_y0 ..``, ``suppression_0 ..``,
        ``rms_f0 ..``, ``peak_f0 ..``.
    """
    mm = as_int(m, "m", minimum=1, maximum=100_000)
    return BASE_COLUMNS + [c.format(i=i) for c in CHANNEL_COLUMNS for i in range(mm)]


@dataclass(frozen=True)
class SweepSpec:
    """Simulation settings shared by every cell of a sweep (``noise`` None: 1 on every ``delta``, held 10 ms)."""

    runs: int
    t_end: float
    dt: float
    noise: WhiteNoise | None
    seed: int


@dataclass(frozen=True)
class ChunkTask:
    """What a worker needs to simulate any chunk of one cell (small; pickled into every task)."""

    system: StateSpace
    noise: WhiteNoise
    energy: tuple[str, ...]
    stats: tuple[str, ...]


@dataclass(frozen=True)
class Cell:
    """One design at one plant speed."""

    design: str
    v: float
    plant: str
    placement: str
    loop: ClosedLoop
    task: ChunkTask


@dataclass(frozen=True)
class ChunkStats:
    """Exact moments of a chunk's runs that did not diverge; chunks of one cell add up."""

    runs: int
    diverged: int
    energy: ExactMoments
    rms: tuple[ExactMoments, ...]
    peak: tuple[ExactMoments, ...]

    def __add__(self, other: ChunkStats) -> ChunkStats:
        return ChunkStats(self.runs + other.runs, self.diverged + other.diverged, self.energy + other.energy,
                          tuple(a + b for a, b in zip(self.rms, other.rms, strict=True)),
                          tuple(a + b for a, b in zip(self.peak, other.peak, strict=True)))


@contextlib.contextmanager
def _engine_warnings_silenced() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SimulationWarning)
        yield


def simulate_chunk(task: ChunkTask, spec: SweepSpec, first_run: int, runs: int,
                   threads: int | None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Energy ``(runs,)``, RMS and peak ``(runs, stats)`` and the diverged mask of one chunk.

    The one place the sweep calls the engine. The sweep warns once for all its diverged runs,
    so on the main thread the engine's per-call warning is silenced here (``catch_warnings``
    changes process-wide state, so other threads, such as Dask's workers, are left alone).
    """
    with _engine_warnings_silenced():
        res = simulate_summary(task.system, t_end=spec.t_end, dt=spec.dt, runs=runs, noise=task.noise,
                               seed=spec.seed, first_run=first_run, energy=list(task.energy),
                               stats=list(task.stats), threads=threads)
    return res.energy, res.rms, res.peak, np.asarray(res.diverged, dtype=bool)


def run_chunk(task: ChunkTask, spec: SweepSpec, first_run: int, runs: int, threads: int | None) -> ChunkStats:
    """Simulate runs ``first_run .. first_run + runs - 1`` of a cell and reduce them (module level: it pickles)."""
    energy, rms, peak, diverged = simulate_chunk(task, spec, first_run, runs, threads)
    ok = ~diverged
    return ChunkStats(int(runs), int(diverged.sum()), ExactMoments.of(energy[ok], squares=True),
                      tuple(ExactMoments.of(rms[ok, i]) for i in range(rms.shape[1])),
                      tuple(ExactMoments.of(peak[ok, i]) for i in range(peak.shape[1])))


def chunks(runs: int, per: int) -> Iterator[tuple[int, int]]:
    """``(first_run, runs)`` of each chunk of a cell, in run order."""
    for first in range(0, runs, per):
        yield first, min(per, runs - first)


def cell_row(cell: Cell, stats: ChunkStats, columns: list[str]) -> dict[str, Any]:
    """The table row of a finished cell (Python scalars only, so rows read back from a file compare equal)."""
    ok = stats.runs - stats.diverged
    # the mean needs one run that did not diverge, the 95 % interval two (``sweep`` warns where it is NaN)
    mean = stats.energy.mean() if ok >= 1 else math.nan
    hw = _Z975 * stats.energy.std(ddof=1) / math.sqrt(ok) if ok >= 2 else math.nan
    verdict = cell.loop.verdict()
    stable = verdict == "stable"
    row: dict[str, Any] = {c: math.nan for c in columns}
    row.update({"design": cell.design, "v": float(cell.v), "plant": cell.plant, "disturbance": cell.placement,
                "runs": int(stats.runs), "diverged": int(stats.diverged), "stable": stable, "verdict": verdict,
                "energy_mean": mean, "energy_ci_low": mean - hw, "energy_ci_high": mean + hw})
    if ok:
        m = len(cell.loop.y_labels)  # the statistics are of y[0..m-1], then of f[0..m-1]
        for j, (r, p) in enumerate(zip(stats.rms, stats.peak, strict=True)):
            what, i = ("y", j) if j < m else ("f", j - m)
            row[f"rms_{what}{i}"] = r.mean()
            row[f"peak_{what}{i}"] = p.mean()
    for i, s in enumerate(cell.loop.suppression() if stable else []):
        row[f"suppression_{i}"] = float(s)
    return row


def _default_noise(loop: ClosedLoop) -> WhiteNoise:
    return WhiteNoise({d: 1.0 for d in loop.delta_labels}, hold=DEFAULT_HOLD)


def build_cells(designs: Mapping[str, Any], vs: np.ndarray, reduced: bool, placement: str,
                noise: WhiteNoise | None) -> list[Cell]:
    """Every design's closed loop at every speed, in the table's order (design-major)."""
    cells = []
    for name, design in designs.items():
        custom = not isinstance(design, Design)
        if custom and not callable(design):
            raise InputError(f"design {name!r} in `designs` must be a wingrs.design.Design or a callable "
                             f"v -> ClosedLoop; got {type(design).__name__}")
        build = loop_builder(design) if custom else loop_builder(design, reduced, placement)
        plant, place = ("custom", "custom") if custom else ("reduced" if reduced else "full", placement)
        for v in vs:
            try:
                cl = build(float(v))
            except NumericOverflowError as exc:
                raise NumericOverflowError(f"`velocities`: design {name!r} at v = {v:g}: {exc}") from None
            if not isinstance(cl, ClosedLoop):
                raise InputError(f"design {name!r} must give a ClosedLoop at v = {v:g}; got {type(cl).__name__}")
            forces = tuple(f"f[{i}]" for i in range(len(cl.y_labels)))
            task = ChunkTask(cl.system, noise or _default_noise(cl), tuple(cl.u_labels), (*cl.y_labels, *forces))
            cells.append(Cell(str(name), float(v), plant, place, cl, task))
    return cells
