"""The report's choices for a user's wing: its default designs and study settings, in one place.

Holds: :func:`default_designs` (the report default of every method of
:mod:`wingrs.design.registry` that has one, each skipped with its reason where it does not
apply), :func:`report_choices` and :func:`default_settings`. These
are choices of ``wingrs report``, not library defaults: pass your own designs and
:class:`~wingrs.report.study.compute.StudySettings` to :func:`wingrs.report.model_report`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...design.registry import METHODS
from ...errors import DesignError, InputError
from ...model import WingModel
from .compute import StudySettings, Units
from .runs import DisturbanceModel

__all__ = ["default_designs", "default_settings", "report_choices"]

def report_choices() -> dict[str, str]:
    """The designs ``wingrs report`` makes when none are given: label -> the choices, in one sentence.

    Every method of :mod:`wingrs.design.registry` with a report default (its ``report``), in its order.

    Returns
    -------
    dict
    """
    return {m.label: m.report_choice for m in METHODS.values() if m.report is not None}


def default_designs(model: WingModel, v: float = 0.0) -> tuple[dict[str, Any], dict[str, str]]:
    """The report's default design of every registered method (:func:`report_choices`) on ``model`` at ``v``.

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
    designs: dict[str, Any] = {}
    skipped: dict[str, str] = {}
    for method in METHODS.values():
        if method.report is None:
            continue
        try:
            designs[method.label] = method.report(model, v)
        except (DesignError, InputError) as exc:
            skipped[method.label] = str(exc)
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
