"""Control effort of a closed loop (computed, no plotting).

Holds: the peak and RMS actuator force for a unit disturbance step (:func:`step_effort`) and
under random disturbances (:func:`random_effort`). The loop's disk margins are
:mod:`wingrs.analysis.margins`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..simulate import SummaryResult, TimeResponse

__all__ = ["StepEffort", "RandomEffort", "step_effort", "random_effort"]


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


@dataclass(frozen=True)
class RandomEffort:
    """Actuator force under the random disturbance, over the runs that did not diverge.

    Attributes
    ----------
    forces : list of str
    peak_mean, peak_max : ndarray, shape (forces,)
        Mean over the runs of each run's largest ``|f_i|``, and the largest over all runs.
    rms_mean, rms_half : ndarray, shape (forces,)
        Mean RMS and the half-width of its 95 % confidence interval.
    """

    forces: list[str]
    peak_mean: np.ndarray
    peak_max: np.ndarray
    rms_mean: np.ndarray
    rms_half: np.ndarray


def random_effort(res: SummaryResult, forces: Sequence[str]) -> RandomEffort:
    """Peak and RMS force from a Monte Carlo summary whose statistics include ``forces``.

    Parameters
    ----------
    res : SummaryResult
        The runs.
    forces : sequence of str
        Force outputs among the statistics.

    Returns
    -------
    RandomEffort
    """
    ok = ~res.diverged
    peak = np.array([res.stat(f, "peak")[ok] for f in forces])
    rms = np.array([res.stat(f, "rms")[ok] for f in forces])
    half = 1.959963984540054 * rms.std(axis=1, ddof=1) / np.sqrt(max(rms.shape[1], 1))
    return RandomEffort(list(forces), peak.mean(axis=1), peak.max(axis=1), rms.mean(axis=1), half)
