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

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..analysis import DiskMargin, closed_loop_flutter, closed_loop_poles, disk_margins, state_matrices
from ..closedloop import ClosedLoop
from ..design import Design
from ..errors import DesignError
from ..model import PoleSweep, StabilityBoundary, WingModel
from ..simulate import SummaryResult, TimeResponse
from .effort import RandomEffort, StepEffort, random_effort, step_effort
from .runs import DisturbanceModel, monte_carlo, steps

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
    """Monte Carlo result of one design at one speed."""

    design: str
    v: float
    stable: bool
    runs: int
    diverged: int
    energy: tuple[float, float]  # mean E_u and 95 % half-width
    suppression: np.ndarray
    rms_y: np.ndarray
    effort: RandomEffort | None
    result: SummaryResult | None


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


def _sweep_cell(label: str, design: Any, v: float, s: StudySettings) -> SweepCell:
    cl = design.closed_loop(float(v), reduced=s.reduced)
    m = len(cl.delta_labels)
    sup = _suppression(cl)
    if not cl.is_stable():
        nan = np.full(m, np.nan)
        return SweepCell(label, float(v), False, 0, 0, (np.nan, np.nan), sup, nan, None, None)
    forces = [f"f[{i}]" for i in range(m)]
    res = monte_carlo(cl, s.disturbance, s.runs, s.seed, energy=cl.u_labels, stats=cl.y_labels + forces,
                      trace=False)
    rms_y = np.array([res.stat(y, "rms")[~res.diverged].mean() for y in cl.y_labels])
    return SweepCell(label, float(v), True, res.runs, int(res.diverged.sum()), res.mean_energy(), sup, rms_y,
                     random_effort(res, forces), res)


def study_model(model: WingModel, designs: Mapping[str, Any], settings: StudySettings) -> ModelStudy:
    """Evaluate a model and its designs.

    Parameters
    ----------
    model : WingModel
        The wing.
    designs : mapping
        Label -> design (an object with ``closed_loop(v, reduced=, disturbance=)``).
    settings : StudySettings
        The choices.

    Returns
    -------
    ModelStudy
    """
    s = settings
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
    cells = [_sweep_cell(label, designs[label], v, s) for label in studies for v in s.speeds]
    return ModelStudy(model, s, sweep, flutter, divergence, studies, cells, skipped)


def speeds_below(values: Sequence[float], limit: float | None) -> list[float]:
    """The speeds up to ``limit`` (all if None)."""
    return [float(v) for v in values if limit is None or v <= limit]
