"""A study of any wing model and its designs: the numbers a model report shows, computed.

Holds: the report's choices for a model (:class:`Units`, :class:`StudySettings`), the
open-loop picture (poles, damping and frequency against speed, flutter and divergence),
and for each design its gains, its closed loop at the design speed, the closed-loop
poles against speed (V-g), its closed-loop flutter speed, its control effort, its disk
margins at the design speed and across the speeds, and a Monte Carlo sweep over speeds
(energy and suppression with 95 % confidence intervals). :func:`study_model` computes a
:class:`ModelStudy`; writers only read it.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...analysis import DiskMargin, closed_loop_flutter, closed_loop_poles, disk_margins, state_matrices
from ...closedloop import ClosedLoop
from ...design import Design
from ...errors import DesignError, InputError
from ...metrics import StepEffort, step_effort
from ...model import PoleSweep, StabilityBoundary, WingModel
from ...simulate import TimeResponse
from ...sweep import sweep_rows
from .runs import DisturbanceModel, steps

__all__ = ["Units", "StudySettings", "DesignStudy", "SweepCell", "ModelStudy", "study_model", "vg_points"]


@dataclass(frozen=True)
class Units:
    """What the model's numbers mean, for labels and the summary.

    Attributes
    ----------
    speed, deflection, force : str
        Unit of each (the thesis wing: m/s, % of 0.254 mm, % of 444.8 N).
    force_limit : float or None
        Largest admissible actuator force in the model's force units (None: not stated).
    force_limit_text : str
        Where the limit comes from.
    """

    speed: str = "model units"
    deflection: str = "model units"
    force: str = "model units"
    force_limit: float | None = None
    force_limit_text: str = ""


@dataclass(frozen=True)
class StudySettings:
    """The choices of a model study (the model-specific ones in one place).

    Attributes
    ----------
    v_design : float
        Design speed.
    speeds : tuple of float
        Speeds of the step responses and the Monte Carlo sweep.
    v_max : float
        Upper end of the flutter search and of the V-g plots.
    vg_points : int
        Speeds of the V-g plots.
    margin_speeds : int
        Speeds (up to each loop's flutter speed) of the margins across the range.
    t_step, dt : float
        Step-response horizon and step (s).
    runs, seed : int
        Monte Carlo runs per sweep cell and noise seed.
    disturbance : DisturbanceModel
    reduced : bool
        Evaluate on the reduced plant (default: the full plant).
    units : Units
    """

    v_design: float = 0.0
    speeds: tuple[float, ...] = (0.0,)
    v_max: float = 100.0
    vg_points: int = 121
    margin_speeds: int = 13
    t_step: float = 2.0
    dt: float = 1e-3
    runs: int = 500
    seed: int = 0
    disturbance: DisturbanceModel = field(default_factory=DisturbanceModel)
    reduced: bool = False
    units: Units = field(default_factory=Units)


@dataclass
class DesignStudy:
    """One design, evaluated.

    Attributes
    ----------
    label : str
    design : object
        The design (least effort, Nyquist array, LQG, ...).
    gains : dict
        Its gains, name -> matrix.
    loop : ClosedLoop
        Closed at the design speed, output disturbances.
    suppression : ndarray
        Steady-state disturbance suppression of each channel at the design speed, %.
    steps : TimeResponse
        Unit steps on every reference and disturbance at the design speed.
    effort : StepEffort
        Force after unit disturbance steps.
    vg : PoleSweep
        Closed-loop poles against speed (design fixed).
    flutter : StabilityBoundary
        Closed-loop flutter speed.
    margins : dict
        ``"input"``/``"output"`` -> DiskMargin at the design speed.
    margin_speeds : ndarray
    margins_vs_speed : dict
        ``"input"``/``"output"`` -> alpha at each of ``margin_speeds``.
    """

    label: str
    design: Any
    gains: dict[str, np.ndarray]
    loop: ClosedLoop
    suppression: np.ndarray
    steps: TimeResponse
    effort: StepEffort
    vg: PoleSweep
    flutter: StabilityBoundary
    margins: dict[str, DiskMargin]
    margin_speeds: np.ndarray
    margins_vs_speed: dict[str, np.ndarray]


@dataclass(frozen=True)
class SweepCell:
    """Monte Carlo result of one design at one speed (a row of :func:`wingrs.sweep.sweep_rows`).

    Attributes
    ----------
    design : str
    v : float
    stable : bool
        The loop is stable (an unstable one is not simulated: its other fields are NaN, 0 or None).
    runs, diverged : int
    energy : (float, float)
        Mean ``E_u`` and the half-width of its 95 % interval.
    suppression : ndarray
        Steady-state suppression of each channel, %.
    rms_y : ndarray
        Mean RMS of each deflection.
    peak_f, rms_f : ndarray or None
        Mean peak ``|f_i|`` and mean RMS of each actuator force.
    """

    design: str
    v: float
    stable: bool
    runs: int
    diverged: int
    energy: tuple[float, float]
    suppression: np.ndarray
    rms_y: np.ndarray
    peak_f: np.ndarray | None
    rms_f: np.ndarray | None


@dataclass
class ModelStudy:
    """Everything a model report shows."""

    model: WingModel
    settings: StudySettings
    open_loop: PoleSweep
    flutter: StabilityBoundary
    divergence: StabilityBoundary
    designs: dict[str, DesignStudy]
    sweep: list[SweepCell]
    skipped: dict[str, str] = field(default_factory=dict)

    def cell(self, design: str, v: float) -> SweepCell:
        """The sweep cell of a design at a speed.

        Parameters
        ----------
        design : str
            Design label.
        v : float
            Speed (one of the settings' speeds).
        """
        return next(c for c in self.sweep if c.design == design and c.v == v)


def vg_points(sweep: PoleSweep) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Speed, damping ratio and frequency of every oscillatory pole (upper half plane) of a sweep.

    Parameters
    ----------
    sweep : PoleSweep
        Poles against speed.

    Returns
    -------
    v, zeta, omega : ndarray
        Flat arrays, one entry per pole and speed.
    """
    p = np.asarray(sweep.poles)
    v = np.repeat(np.asarray(sweep.velocities)[:, None], p.shape[1], axis=1)
    ok = np.isfinite(p) & (p.imag > 1e-9)
    q = p[ok]
    return v[ok], -q.real / np.abs(q), np.abs(q.imag)


def _closer(design: Any, reduced: bool, disturbance: str = "output") -> Any:
    return lambda v: design.closed_loop(float(v), reduced=reduced, disturbance=disturbance)


def _suppression(loop: ClosedLoop) -> np.ndarray:
    """:meth:`ClosedLoop.suppression`, NaN for a loop that is not stable (it has no steady state)."""
    return loop.suppression() if loop.is_stable() else np.full(len(loop.delta_labels), np.nan)


def _design_study(label: str, design: Design, s: StudySettings, lags: bool = False) -> DesignStudy:
    build = _closer(design, s.reduced)
    loop = build(s.v_design)
    inputs = list(loop.controller.references) + loop.delta_labels
    resp = steps(loop, inputs, s.t_step, s.dt)
    forces = [f"f[{i}]" for i in range(len(loop.delta_labels))]
    vs = np.linspace(0.0, s.v_max, s.vg_points)
    fast = state_matrices(build, s.v_max)  # every speed from three builds where the loop is quadratic in v
    vg = closed_loop_poles(fast, vs)
    # With aerodynamic lags the lag poles -beta v / b sit at s = 0 when v = 0: the search starts just above.
    v_min = 1e-3 * s.v_max if lags else 0.0
    flutter = closed_loop_flutter(fast, s.v_max, v_min=v_min, scan=max(20, s.vg_points // 2))
    top = flutter.speed if flutter.found and flutter.speed is not None else s.v_max
    mspeeds = np.linspace(0.0, 0.98 * top, s.margin_speeds)
    force = _closer(design, s.reduced, "force")
    vs_m: dict[str, list[float]] = {"input": [], "output": []}
    for v in mspeeds:
        cl = build(v)
        mm = disk_margins(cl, force(v))
        for k in vs_m:
            vs_m[k].append(mm[k].disk_margin)
    margins = disk_margins(loop, force(s.v_design))
    return DesignStudy(label, design, design.gain_table(), loop, _suppression(loop), resp,
                       step_effort(resp, forces, loop.delta_labels), vg, flutter, margins, mspeeds,
                       {k: np.array(v) for k, v in vs_m.items()})


def _sweep(label: str, design: Design, s: StudySettings) -> list[SweepCell]:
    """The design's Monte Carlo cells at the study's speeds: :func:`wingrs.sweep.sweep_rows` where the loop is
    stable (an unstable loop is not simulated: its runs would only diverge)."""
    loops = {float(v): design.closed_loop(float(v), reduced=s.reduced) for v in s.speeds}
    stable = [v for v, cl in loops.items() if cl.is_stable()]
    rows: dict[float, dict[str, Any]] = {}
    if stable:
        dm = s.disturbance
        noise = dm.noise(loops[stable[0]].delta_labels)
        with _sweep_lines_in_verbose_only():
            got, _ = sweep_rows({label: design}, stable, runs=s.runs, t_end=dm.t_end, dt=dm.dt, disturbance=noise,
                                seed=s.seed, reduced=s.reduced, progress=False)
        rows = {float(r["v"]): r for r in got}
    cells = []
    for v, cl in loops.items():
        m = len(cl.delta_labels)
        r = rows.get(v)
        if r is None:
            nan = np.full(m, np.nan)
            cells.append(SweepCell(label, v, False, 0, 0, (np.nan, np.nan), _suppression(cl), nan, None, None))
            continue
        per = [[float(r[f"{c}{i}"]) for i in range(m)] for c in ("rms_y", "peak_f", "rms_f")]
        cells.append(SweepCell(label, v, True, int(r["runs"]), int(r["diverged"]),
                               (float(r["energy_mean"]), float(r["energy_ci_high"] - r["energy_mean"])),
                               _suppression(cl), *(np.array(x) for x in per)))
    return cells


@contextlib.contextmanager
def _sweep_lines_in_verbose_only() -> Iterator[None]:
    """The sweep is one stage of the report: its own stage lines (INFO) show only when the report's do at DEBUG."""
    report = logging.getLogger("wingrs.report")

    def keep(record: logging.LogRecord) -> bool:
        return record.levelno > logging.INFO or report.isEnabledFor(logging.DEBUG)

    log = logging.getLogger("wingrs.sweep")
    log.addFilter(keep)
    try:
        yield
    finally:
        log.removeFilter(keep)


def study_model(model: WingModel, designs: Mapping[str, Any], settings: StudySettings) -> ModelStudy:
    """Evaluate a model and its designs.

    Parameters
    ----------
    model : WingModel
        The wing.
    designs : mapping
        Label -> :class:`~wingrs.design.Design`.
    settings : StudySettings
        The choices.

    Returns
    -------
    ModelStudy
    """
    s = settings
    for label, d in designs.items():
        if not isinstance(d, Design):
            raise InputError(f"design {label!r} in `designs` must be a wingrs.design.Design; got {type(d).__name__}")
    flutter = model.flutter_speed(v_max=s.v_max)
    divergence = model.divergence_speed(v_max=s.v_max)
    sweep = model.pole_sweep(np.linspace(0.0, s.v_max, s.vg_points))
    studies: dict[str, DesignStudy] = {}
    skipped: dict[str, str] = {}
    for label, d in designs.items():
        try:
            studies[label] = _design_study(label, d, s, bool(model.lags))
        except DesignError as exc:
            skipped[label] = str(exc)
    cells = [c for label in studies for c in _sweep(label, designs[label], s)]
    return ModelStudy(model, s, sweep, flutter, divergence, studies, cells, skipped)


def speeds_below(values: Sequence[float], limit: float | None) -> list[float]:
    """The speeds up to ``limit`` (all if None)."""
    return [float(v) for v in values if limit is None or v <= limit]
