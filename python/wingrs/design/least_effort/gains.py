"""Outer-loop, conventional and distributed gains of the least-effort design (equations 4.3-4.6, 5.11-5.16).

Holds: :func:`outer_gain` (``P``), :func:`conventional_gains` (``K``, ``H``),
:class:`DistributedGains` and :func:`distribute_gains` (gains moved between the forward and
feedback paths by a factor), and :func:`diag_f` (the outer feedback gain as a matrix).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._equality import ValueEquality
from ..._validation import as_matrix, as_positive, as_real, as_square, as_vector
from ...closedloop import StaticController
from ...errors import DesignError, InputError

__all__ = ["outer_gain", "conventional_gains", "DistributedGains", "distribute_gains", "diag_f"]


def diag_f(F: Any, m: int) -> np.ndarray:
    """``F`` (a scalar ``f``, a vector ``f_i`` or a diagonal matrix) as ``diag(f_1, ..., f_m)``, each in [0, 1).

    Parameters
    ----------
    F : float or array_like (m,) or (m, m)
        Outer feedback gain(s).
    m : int
        Number of channels.
    """
    if np.ndim(F) == 0:
        f = np.full(m, as_real(F, "F"))
    elif np.ndim(F) == 1:
        f = as_vector(F, "F", m)
    else:
        Fm = as_matrix(F, "F", (m, m))
        if np.any(Fm - np.diag(np.diag(Fm))):
            raise DesignError("`F` must be diagonal (F = diag(f_1, ..., f_m))")
        f = np.diag(Fm).copy()
    if np.any(f < 0) or np.any(f >= 1):
        raise DesignError(f"each outer-loop gain in `F` must satisfy 0 <= f < 1 (the thesis: 0 < f < 1); got {f}")
    return np.diag(f)


def outer_gain(G0: Any, k: Any, h: Any, Ss: Any, F: Any) -> np.ndarray:
    """``P = [G^-1(0) + k h] Ss [I - F Ss]^-1`` (equation 4.3).

    Parameters
    ----------
    G0 : array_like, (m, m)
        Plant DC gain ``G(0)``.
    k, h : array_like, (m,)
        Inner-loop gains.
    Ss : array_like, (m, m)
        Required closed-loop DC gain from ``r`` to ``y``.
    F : float or array_like (m,) or (m, m) diagonal
        Outer feedback gain, each ``f_i`` in ``[0, 1)``.

    Returns
    -------
    ndarray, (m, m)

    Raises
    ------
    DesignError
        For a singular ``G(0)``, ``f`` outside ``[0, 1)`` or singular ``I - F Ss``.
    """
    G0m = as_square(G0, "G0")
    m = G0m.shape[0]
    kv, hv = as_vector(k, "k", m), as_vector(h, "h", m)
    S = as_matrix(Ss, "Ss", (m, m))
    Fm = diag_f(F, m)
    if np.linalg.cond(G0m) > 1e12:
        raise DesignError("G(0) is singular; the outer loop needs G^-1(0)")
    IFS = np.eye(m) - Fm @ S
    if np.linalg.cond(IFS) > 1e12:
        raise DesignError("I - F Ss is singular; choose another `F` or `Ss`")
    return (np.linalg.inv(G0m) + np.outer(kv, hv)) @ S @ np.linalg.inv(IFS)


def conventional_gains(P: Any, k: Any, h: Any, F: Any) -> tuple[np.ndarray, np.ndarray]:
    """``K = P`` and ``H = P^-1 k h + F`` (equations 4.5 and 4.6).

    Parameters
    ----------
    P : array_like, (m, m)
        Outer-loop forward gain.
    k, h : array_like, (m,)
        Inner-loop gains.
    F : float or array_like
        Outer feedback gain(s) in ``[0, 1)``.

    Returns
    -------
    (ndarray, ndarray)
        ``K`` and ``H``.
    """
    Pm = as_matrix(P, "P")
    m = Pm.shape[0]
    if np.linalg.cond(Pm) > 1e12:
        raise DesignError("`P` is singular; the conventional structure needs P^-1")
    return Pm.copy(), np.linalg.solve(Pm, np.outer(as_vector(k, "k", m), as_vector(h, "h", m))) + diag_f(F, m)


@dataclass(frozen=True, eq=False)
class DistributedGains(ValueEquality):
    """Gains moved between forward and feedback paths by a factor ``alpha`` (figures 5.5, 5.7).

    ``u = k (rbar - h y) + (P / alpha) (alpha r - alpha F y)`` for the dual loop,
    ``u = (K / alpha) (alpha r - alpha H y)`` for the conventional one: the forward
    gain is divided by ``alpha``, the feedback gain multiplied by it, and the
    reference passes a prefilter gain ``alpha`` (the thesis: ``alpha = 100``).

    Attributes
    ----------
    alpha : float
    forward : ndarray
        ``P / alpha`` (or ``K / alpha``).
    feedback : ndarray
        ``alpha F`` (or ``alpha H``).
    prefilter : float
        ``alpha``.
    k, h : ndarray or None
        Inner-loop gains (dual loop only).
    """

    alpha: float
    forward: np.ndarray
    feedback: np.ndarray
    prefilter: float
    k: np.ndarray | None = None
    h: np.ndarray | None = None

    def controller(self) -> StaticController:
        """The control law of the distributed implementation."""
        m = self.forward.shape[0]
        Ky = self.forward @ self.feedback
        if self.k is not None and self.h is not None:
            Ky = Ky + np.outer(self.k, self.h)
        return StaticController(self.forward * self.prefilter, Ky, [f"r[{i}]" for i in range(m)],
                                "distributed", {"alpha": self.alpha, "forward": self.forward,
                                                "feedback": self.feedback})


def distribute_gains(forward: Any, feedback: Any, alpha: float, k: Any = None, h: Any = None) -> DistributedGains:
    """Divide the forward gain by ``alpha`` and multiply the feedback gain by it.

    Parameters
    ----------
    forward : array_like, (m, m)
        ``P`` (dual loop) or ``K`` (conventional).
    feedback : float or array_like
        ``F`` (dual loop) or ``H`` (conventional).
    alpha : float
        The factor (> 0).
    k, h : array_like, optional
        Inner-loop gains of a dual loop (unchanged).

    Returns
    -------
    DistributedGains
    """
    a = as_positive(alpha, "alpha")
    Pm = as_matrix(forward, "forward")
    m = Pm.shape[0]
    if np.ndim(feedback) == 0:
        Fm = as_real(feedback, "feedback") * np.eye(m)
    else:
        Fm = as_matrix(feedback, "feedback", (m, m))
    kv = None if k is None else as_vector(k, "k", m)
    hv = None if h is None else as_vector(h, "h", m)
    if (kv is None) != (hv is None):
        raise InputError("give both `k` and `h` (a dual loop) or neither (a conventional loop)")
    return DistributedGains(a, Pm / a, a * Fm, a, kv, hv)
