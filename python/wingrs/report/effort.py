"""Control effort and stability margins of a closed loop (computed, no plotting).

Holds: the peak and RMS actuator force for a unit disturbance step
(:func:`step_effort`) and under random disturbances (:func:`random_effort`), and
singular-value (disk) margins at the plant input and output from the loop's
sensitivities (:func:`loop_margins`).

Margins: with ``S`` the sensitivity at a loop-breaking point (output:
``S_o = (I + G K)^-1``, the response of ``y`` to an output disturbance; input:
``S_i = (I + K G)^-1``, the total plant force ``f + delta`` for a force disturbance
``delta``), ``alpha = 1 / max_w sigma_max(S(jw))`` is the radius of the disk around
``-1`` that the loop keeps clear of. Every loop can then take simultaneous gain changes
in ``[1/(1 + alpha), 1/(1 - alpha)]`` or phase changes of ``+-2 arcsin(alpha/2)``
without losing stability (for one loop this is python-control's ``disk_margins`` with
``skew=1``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..closedloop import ClosedLoop
from ..lti import StateSpace
from ..simulate import SummaryResult, TimeResponse

__all__ = ["StepEffort", "RandomEffort", "Margin", "step_effort", "random_effort", "sensitivity_margin",
           "loop_margins", "margin_grid"]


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


@dataclass(frozen=True)
class Margin:
    """The singular-value disk margin at one loop-breaking point.

    Attributes
    ----------
    where : str
        ``"input"`` or ``"output"``.
    alpha : float
        ``1 / max_w sigma_max(S(jw))`` (0 for an unstable loop).
    frequency : float
        Where the sensitivity peaks (rad/s).
    """

    where: str
    alpha: float
    frequency: float

    @property
    def gain_margin_db(self) -> tuple[float, float]:
        """Simultaneous gain change the loop tolerates, in dB (decrease, increase)."""
        a = self.alpha
        lo = -20 * np.log10(1 + a)
        hi = 20 * np.log10(1 / (1 - a)) if a < 1 else np.inf
        return float(lo), float(hi)

    @property
    def phase_margin_deg(self) -> float:
        """Simultaneous phase change the loop tolerates, +- degrees."""
        return float(np.degrees(2 * np.arcsin(min(self.alpha, 2.0) / 2)))


def sensitivity_margin(S: np.ndarray, omega: np.ndarray, where: str) -> Margin:
    """The disk margin from samples of a sensitivity.

    Parameters
    ----------
    S : ndarray, shape (K, m, m)
        ``S(j omega_k)``.
    omega : ndarray, shape (K,)
        Frequencies (rad/s).
    where : str
        Label of the loop-breaking point.

    Returns
    -------
    Margin
    """
    peaks = np.linalg.svd(S, compute_uv=False)[:, 0]
    k = int(np.argmax(peaks))
    return Margin(where, float(1.0 / peaks[k]), float(omega[k]))


def loop_margins(output_loop: ClosedLoop, force_loop: ClosedLoop, omega: np.ndarray) -> dict[str, Margin]:
    """Disk margins at the plant output and input of a loop.

    Parameters
    ----------
    output_loop : ClosedLoop
        The loop with output disturbances (``S_o``: ``delta -> y``).
    force_loop : ClosedLoop
        The same loop with force disturbances (``S_i = I + (delta -> f)``).
    omega : ndarray
        Frequency grid (rad/s).

    Returns
    -------
    dict
        ``{"output": Margin, "input": Margin}``; alpha 0 where the loop is unstable.
    """
    if not output_loop.is_stable():
        nan = float("nan")
        return {"output": Margin("output", 0.0, nan), "input": Margin("input", 0.0, nan)}
    so, si = output_loop.system, force_loop.system
    d_o = [so.input_index(d) for d in output_loop.delta_labels]
    d_i = [si.input_index(d) for d in force_loop.delta_labels]
    ys = [so.output_index(y) for y in output_loop.y_labels]
    fs = [si.output_index(f"f[{i}]") for i in range(len(d_i))]
    s = 1j * np.asarray(omega, dtype=float)
    So = _response(so, s, ys, d_o)
    Si = np.eye(len(d_i)) + _response(si, s, fs, d_i)
    return {"output": sensitivity_margin(So, omega, "output"), "input": sensitivity_margin(Si, omega, "input")}


def _response(sys: StateSpace, s: np.ndarray, outputs: list[int], inputs: list[int]) -> np.ndarray:
    """``C_o (s I - A)^-1 B_i + D_oi`` at every point of ``s`` in one batched solve, shape (K, outputs, inputs).

    The loop is stable (checked by the caller), so ``s I - A`` is regular on the imaginary axis.
    """
    n = sys.A.shape[0]
    B = np.broadcast_to(sys.B[:, inputs], (s.size, n, len(inputs)))
    X = np.linalg.solve(s[:, None, None] * np.eye(n) - sys.A, B)
    return sys.C[outputs] @ X + sys.D[np.ix_(outputs, inputs)]


def margin_grid(poles: np.ndarray, n: int = 400) -> np.ndarray:
    """A frequency grid covering the loop's dynamics, refined around its poles.

    Parameters
    ----------
    poles : ndarray
        Closed-loop poles.
    n : int, optional
        Log-spaced points.

    Returns
    -------
    ndarray
    """
    mags = np.abs(poles[np.abs(poles) > 0])
    lo = max(1e-3, 0.05 * mags.min()) if mags.size else 1e-2
    hi = 20 * mags.max() if mags.size else 1e3
    base = np.logspace(np.log10(lo), np.log10(hi), n)
    near = np.abs(poles.imag[poles.imag > 0])
    extra = (near[:, None] * (1 + np.linspace(-0.05, 0.05, 21))[None, :]).ravel()
    return np.unique(np.concatenate([[0.0], base, extra]))
