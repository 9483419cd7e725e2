"""The report's choices for a user's wing: its default designs and study settings, in one place.

Holds: :func:`default_designs` (least effort, Nyquist array and LQG designs for any model,
each skipped with its reason where it does not apply) and :func:`default_settings`. These
are choices of ``wingrs report``, not library defaults: pass your own designs and
:class:`~wingrs.report.study.StudySettings` to :func:`wingrs.report.model_report`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import DesignError, InputError
from ..model import WingModel
from .runs import DisturbanceModel
from .study import StudySettings, Units

__all__ = ["default_designs", "default_settings", "REPORT_CHOICES"]

#: The designs ``wingrs report`` makes when none are given.
REPORT_CHOICES = {
    "least effort": "m = 2 only: zero at s = -1, b0 for a closed-loop damping of 0.5 on the least damped branch, "
                    "the optimal gain ratio, Ss = I, f = 0",
    "Nyquist array": "precompensator G(0)^-1, loop gains 0.1 on every channel, reference gain for unit DC gain",
    "LQG": "LQR weight q = 1e4 on the deflections, control weight rho = 1e-4, Kalman estimator with a 0.1 rad/s "
           "output-disturbance model",
}


def default_designs(model: WingModel, v: float = 0.0) -> tuple[dict[str, Any], dict[str, str]]:
    """The designs of :data:`REPORT_CHOICES` on ``model`` at speed ``v``.

    Parameters
    ----------
    model : WingModel
        The wing.
    v : float, optional
        Design speed.

    Returns
    -------
    designs, skipped : dict
        Label -> design, and label -> why it was not made.
    """
    from ..design import design_wing, nyquist_design
    from ..design.lqg import lqg_design

    m = model.size
    makers = {
        "least effort": lambda: design_wing(model, v, x=1.0, zeta=0.5, Ss=np.eye(m), F=0.0) if m == 2 else None,
        "Nyquist array": lambda: nyquist_design(model=model, v=v, gains=(0.1,) * m),
        "LQG": lambda: lqg_design(model.state_space(v, reduced=True), 1e4, model=model, v=v),
    }
    designs: dict[str, Any] = {}
    skipped: dict[str, str] = {}
    for label, make in makers.items():
        try:
            d = make()
        except (DesignError, InputError) as exc:
            skipped[label] = str(exc)
            continue
        if d is None:
            skipped[label] = f"the exact least-effort search is for m = 2 (this model has m = {m})"
        else:
            designs[label] = d
    return designs, skipped


def default_settings(model: WingModel, runs: int = 500, seed: int = 0, v_max: float | None = None) -> StudySettings:
    """Study settings for a model: speeds up to 1.5 times its flutter speed (or ``v_max``).

    The design speed is 0, or for a model with aerodynamic lags (whose reduced plant is undefined at
    v = 0, where the lag roots ``-beta v / b`` meet the origin) the second of the three study speeds.

    Parameters
    ----------
    model : WingModel
        The wing.
    runs, seed : int, optional
        Monte Carlo runs per cell and noise seed.
    v_max : float, optional
        Upper end of the speed range (default: 1.5 x the flutter speed found below 1000, else 100).

    Returns
    -------
    StudySettings
    """
    if v_max is None:
        b = model.flutter_speed(v_max=1000.0)
        v_max = 1.5 * b.speed if b.found and b.speed else 100.0
    speeds = tuple(float(x) for x in np.round(np.linspace(0.0, 0.6 * v_max, 3), 6))
    u = getattr(model, "units", {}) or {}
    units = Units(speed=u.get("speed", "model units"), deflection=u.get("length", "model units"))
    v_design = speeds[1] if model.lags else 0.0
    return StudySettings(v_design=v_design, speeds=speeds, v_max=float(v_max), runs=runs, seed=seed,
                         disturbance=DisturbanceModel(), units=units)
