"""Step-response metrics: disturbance suppression, python-control's ``step_info`` of one channel, and
the control effort of unit disturbance steps (:func:`step_effort`).

:func:`step_info` computes what ``control.step_info(y, T=t, yfinal=...)`` computes for one
output trace (the same definitions, sample by sample, and the same dictionary keys); it
spares the report the import of python-control and scipy.signal (about 2 s), and a test
checks it against ``control.step_info``. A rise never completed within the record gives
a NaN rise time instead of python-control's IndexError. :func:`suppression` is the metric
python-control does not have.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import InputError
from .simulate import TimeResponse

__all__ = ["suppression", "step_info", "StepEffort", "step_effort"]


def suppression(disturbed: float, undisturbed: float = 1.0) -> float:
    """Disturbance suppression in percent: ``100 (1 - |y_ss| / |delta|)``.

    Parameters
    ----------
    disturbed : float
        Steady-state output after a step disturbance.
    undisturbed : float, optional
        The disturbance step (the output without control).

    Returns
    -------
    float
    """
    if not np.isfinite(undisturbed) or undisturbed == 0:
        raise InputError(f"`undisturbed` must be a finite, non-zero step; got {undisturbed}")
    if not np.isfinite(disturbed):
        raise InputError(f"`disturbed` must be finite; got {disturbed}")
    return float(100.0 * (1.0 - abs(disturbed) / abs(undisturbed)))


def step_info(y: np.ndarray, t: np.ndarray, yfinal: float | None = None,
              settling_threshold: float = 0.02, rise_limits: tuple[float, float] = (0.1, 0.9)) -> dict[str, float]:
    """Rise and settling time, overshoot and peak of one step response (``control.step_info``'s definitions).

    Parameters
    ----------
    y : array_like
        The output samples (one channel).
    t : array_like
        Their times, the same length.
    yfinal : float, optional
        The steady-state value (default: the last sample; 0 counts as not given, as in python-control).
    settling_threshold : float, optional
        Settled: within this fraction of ``yfinal`` from then on.
    rise_limits : (float, float), optional
        The rise time runs from the first sample past ``rise_limits[0] * yfinal`` to the first past
        ``rise_limits[1] * yfinal``.

    Returns
    -------
    dict
        ``RiseTime``, ``SettlingTime``, ``SettlingMin``, ``SettlingMax``, ``Overshoot`` (percent),
        ``Undershoot`` (percent), ``Peak``, ``PeakTime``, ``SteadyStateValue``. A rise never completed
        in the record gives a NaN ``RiseTime`` (the other metrics then start from the first sample with
        the final value's sign); a non-finite ``yfinal`` gives NaN metrics, as in python-control.
    """
    yv = np.asarray(y, dtype=float).ravel()
    tv = np.asarray(t, dtype=float).ravel()
    if yv.size == 0 or yv.shape != tv.shape:
        raise InputError(f"`y` and `t` must be non-empty and of one length; got {yv.size} and {tv.size} samples")
    inf = float(yfinal) if yfinal else float(yv[-1])
    out = {"RiseTime": np.nan, "SettlingTime": np.nan, "SettlingMin": np.nan, "SettlingMax": np.nan,
           "Overshoot": np.nan, "Undershoot": np.nan, "Peak": np.inf, "PeakTime": np.inf,
           "SteadyStateValue": np.nan}
    if not np.isfinite(inf):
        return {k: float(x) for k, x in out.items()}
    sgn = np.sign(inf)
    lower = np.flatnonzero(sgn * (yv - rise_limits[0] * inf) >= 0)
    upper = np.flatnonzero(sgn * (yv - rise_limits[1] * inf) >= 0)
    if lower.size and upper.size:
        out["RiseTime"] = tv[upper[0]] - tv[lower[0]]
        start = int(upper[0])
    else:  # python-control raises IndexError; the rest as it computes them with both rise limits at 0
        reached = np.flatnonzero(sgn * yv >= 0)
        start = int(reached[0]) if reached.size else 0
    outside = np.flatnonzero(np.abs(yv / inf - 1) >= settling_threshold)
    settled = 0 if outside.size == 0 else int(outside[-1]) + 1
    if settled < tv.size:
        out["SettlingTime"] = tv[settled]
    out["SettlingMin"] = min(yv[start:].min(), inf)
    out["SettlingMax"] = max(yv[start:].max(), inf)
    dy = abs((sgn * yv).max()) - abs(inf)
    out["Overshoot"] = abs(100.0 * dy / inf) if dy > 0 else 0.0
    y_us = yv[(sgn * yv).argmin()]
    out["Undershoot"] = -100.0 * y_us / inf if sgn * y_us < 0 else 0.0
    k = int(np.abs(yv).argmax())
    out["Peak"], out["PeakTime"] = abs(yv[k]), tv[k]
    out["SteadyStateValue"] = inf
    return {k: float(x) for k, x in out.items()}


@dataclass(frozen=True)
class StepEffort:
    """Actuator force after a unit step on each disturbance channel.

    Attributes
    ----------
    forces, disturbances : list of str
    peak, rms : ndarray, shape (forces, disturbances)
        Largest ``|f_i|`` and RMS of ``f_i`` over the record, for a unit step on ``delta_j``.
    """

    forces: list[str]
    disturbances: list[str]
    peak: np.ndarray
    rms: np.ndarray


def step_effort(resp: TimeResponse, forces: Sequence[str], disturbances: Sequence[str]) -> StepEffort:
    """Peak and RMS force of unit disturbance steps.

    Parameters
    ----------
    resp : TimeResponse
        Responses that include the force outputs and the disturbance inputs.
    forces, disturbances : sequence of str
        Output and input names.

    Returns
    -------
    StepEffort
    """
    peak = np.array([[np.max(np.abs(resp.channel(f, d))) for d in disturbances] for f in forces])
    rms = np.array([[np.sqrt(np.mean(resp.channel(f, d) ** 2)) for d in disturbances] for f in forces])
    return StepEffort(list(forces), list(disturbances), peak, rms)
