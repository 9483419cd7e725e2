"""Step-response metrics and disturbance suppression."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ._validation import as_real_array
from .errors import InputError

__all__ = ["StepInfo", "step_info", "suppression"]


@dataclass(frozen=True)
class StepInfo:
    """Metrics of one step response (the conventions of MATLAB/python-control ``step_info``).

    Attributes
    ----------
    steady_state : float
        Final value (mean over the last ``tail`` of the record, or as given).
    rise_time : float
        Time from 10 % to 90 % of the steady-state change (NaN if not reached).
    settling_time : float
        Last time the response is outside ``settling`` of the steady-state change.
    overshoot : float
        Percentage by which the peak exceeds the steady state.
    undershoot : float
        Percentage of the largest excursion in the opposite direction.
    peak : float
        Largest absolute value.
    peak_time : float
        When it occurs.
    """

    steady_state: float
    rise_time: float
    settling_time: float
    overshoot: float
    undershoot: float
    peak: float
    peak_time: float

    def to_dict(self) -> dict[str, float]:
        """Plain data."""
        return asdict(self)


def step_info(t: Any, y: Any, y_final: float | None = None, *, initial: float = 0.0,
              settling: float = 0.02, rise: tuple[float, float] = (0.1, 0.9), tail: float = 0.05) -> StepInfo:
    """Rise time, settling time, overshoot and steady state of a step response.

    Parameters
    ----------
    t, y : array_like
        Times and response samples (1-D, same length).
    y_final : float, optional
        Steady-state value; default: the mean over the last ``tail`` fraction of the record.
    initial : float, optional
        Value before the step.
    settling : float, optional
        Settling band as a fraction of ``|y_final - initial|``.
    rise : (float, float), optional
        Rise-time limits as fractions of the change.
    tail : float, optional
        Fraction of the record averaged for the default ``y_final``.

    Returns
    -------
    StepInfo
    """
    tt = as_real_array(t, "t", ndim=1)
    yy = as_real_array(y, "y", ndim=1)
    if tt.size != yy.size or tt.size < 3:
        raise InputError("`t` and `y` must be 1-D arrays of the same length (>= 3)")
    if np.any(np.diff(tt) <= 0):
        raise InputError("`t` must be increasing")
    yf = float(np.mean(yy[-max(1, int(tail * yy.size)):])) if y_final is None else float(y_final)
    change = yf - initial
    if change == 0:
        nan = float("nan")
        k = int(np.argmax(np.abs(yy)))
        return StepInfo(yf, nan, nan, nan, nan, float(np.abs(yy[k])), float(tt[k]))
    sgn = np.sign(change)
    z = (yy - initial) * sgn / abs(change)  # normalised to go 0 -> 1
    lo, hi = rise
    i_lo = np.flatnonzero(z >= lo)
    i_hi = np.flatnonzero(z >= hi)
    if i_lo.size and i_hi.size:
        t_lo = _cross(tt, z, i_lo[0], lo)
        t_hi = _cross(tt, z, i_hi[0], hi)
        tr = float(t_hi - t_lo)
    else:
        tr = float("nan")
    outside = np.flatnonzero(np.abs(z - 1.0) > settling)
    ts = float(tt[outside[-1] + 1] if outside.size and outside[-1] + 1 < tt.size else
               (tt[-1] if outside.size else tt[0]))
    if outside.size and outside[-1] == tt.size - 1:
        ts = float("nan")  # never settles within the record
    os_ = float(max(0.0, (z.max() - 1.0) * 100.0))
    us = float(max(0.0, -z.min() * 100.0))
    k = int(np.argmax(np.abs(yy)))
    return StepInfo(yf, tr, ts, os_, us, float(np.abs(yy[k])), float(tt[k]))


def _cross(t: np.ndarray, z: np.ndarray, i: int, level: float) -> float:
    if i == 0:
        return float(t[0])
    z0, z1 = z[i - 1], z[i]
    return float(t[i - 1] + (level - z0) / (z1 - z0) * (t[i] - t[i - 1]))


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
