"""Disk margins of a closed loop at the plant input and output, in python-control's vocabulary.

Holds: :class:`DiskMargin`, :func:`disk_margins` (both loop-breaking points of a wing loop),
:func:`sensitivity_disk_margin` (one point, from samples of its sensitivity) and :func:`margin_grid`.

With ``S`` the sensitivity at a loop-breaking point (output: ``S_o = (I + G K)^-1``, the response of
``y`` to an output disturbance; input: ``S_i = (I + K G)^-1``, the total plant force ``f + delta`` for
a force disturbance ``delta``), the disk margin ``alpha = 1 / max_w sigma_max(S(jw))`` is the radius of
the disk around ``-1`` that the loop keeps clear of: every loop can take simultaneous gain changes in
``[1/(1 + alpha), 1/(1 - alpha)]`` or phase changes of ``+-2 arcsin(alpha/2)`` without losing stability.
For one loop these are python-control's ``disk_margins(L, omega, skew=1)``: ``DM``, ``DGM`` (the gain
change tolerated both ways, dB) and ``DPM`` (degrees).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..closedloop import ClosedLoop
from ..errors import InputError
from ..lti import StateSpace

__all__ = ["DiskMargin", "disk_margins", "sensitivity_disk_margin", "margin_grid"]

#: The two loop-breaking points.
WHERE = ("output", "input")


@dataclass(frozen=True)
class DiskMargin:
    """The disk margin at one loop-breaking point (python-control's ``disk_margins`` with ``skew=1``).

    Attributes
    ----------
    where : str
        ``"input"`` or ``"output"``.
    disk_margin : float
        ``alpha = 1 / max_w sigma_max(S(jw))`` (python-control's ``DM``; 0 for a loop that is not stable).
    frequency : float
        Where the sensitivity peaks (rad/s; NaN for a loop that is not stable).
    """

    where: str
    disk_margin: float
    frequency: float

    @property
    def gain_margin(self) -> float:
        """The simultaneous gain change tolerated both ways, in dB: the smaller of the two of
        :attr:`gain_margins` (python-control's ``DGM``, ``20 log10 min(1 + alpha, 1 / (1 - alpha))``)."""
        a = self.disk_margin
        return float(20 * np.log10(min(1 + a, 1 / (1 - a)))) if a < 1 else float("inf")

    @property
    def gain_margins(self) -> tuple[float, float]:
        """The simultaneous gain change the loop tolerates, in dB: (decrease, increase)."""
        a = self.disk_margin
        return float(-20 * np.log10(1 + a)), float(20 * np.log10(1 / (1 - a))) if a < 1 else float("inf")

    @property
    def phase_margin(self) -> float:
        """The simultaneous phase change the loop tolerates, +- degrees (python-control's ``DPM``)."""
        return float(np.degrees(2 * np.arcsin(min(self.disk_margin, 2.0) / 2)))


def sensitivity_disk_margin(S: np.ndarray, omega: np.ndarray, where: str) -> DiskMargin:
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
    DiskMargin
    """
    peaks = np.linalg.svd(S, compute_uv=False)[:, 0]
    k = int(np.argmax(peaks))
    return DiskMargin(where, float(1.0 / peaks[k]), float(omega[k]))


def disk_margins(output_loop: ClosedLoop, force_loop: ClosedLoop, omega: Any = None) -> dict[str, DiskMargin]:
    """Disk margins at the plant output and input of a loop.

    Parameters
    ----------
    output_loop : ClosedLoop
        The loop with output disturbances (``S_o``: ``delta -> y``), e.g. ``design.closed_loop(v)``.
    force_loop : ClosedLoop
        The same loop with force disturbances (``S_i = I + (delta -> f)``),
        ``design.closed_loop(v, disturbance="force")``.
    omega : array_like, optional
        Frequency grid (rad/s; default :func:`margin_grid` of the loop's poles).

    Returns
    -------
    dict
        ``{"output": DiskMargin, "input": DiskMargin}``; margin 0 where the loop is not stable.
    """
    for name, loop in (("output_loop", output_loop), ("force_loop", force_loop)):
        if not isinstance(loop, ClosedLoop):
            raise InputError(f"`{name}` must be a ClosedLoop; got {type(loop).__name__}")
    if (output_loop.disturbance, force_loop.disturbance) != ("output", "force"):
        raise InputError("`output_loop` must have output disturbances and `force_loop` force disturbances; got "
                         f"{output_loop.disturbance!r} and {force_loop.disturbance!r}")
    if not output_loop.is_stable():
        nan = float("nan")
        return {w: DiskMargin(w, 0.0, nan) for w in WHERE}
    w = margin_grid(output_loop.poles()) if omega is None else np.asarray(omega, dtype=float)
    so, si = output_loop.system, force_loop.system
    d_o = [so.input_index(d) for d in output_loop.delta_labels]
    d_i = [si.input_index(d) for d in force_loop.delta_labels]
    ys = [so.output_index(y) for y in output_loop.y_labels]
    fs = [si.output_index(f"f[{i}]") for i in range(len(d_i))]
    s = 1j * w
    So = _response(so, s, ys, d_o)
    Si = np.eye(len(d_i)) + _response(si, s, fs, d_i)
    return {"output": sensitivity_disk_margin(So, w, "output"), "input": sensitivity_disk_margin(Si, w, "input")}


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
