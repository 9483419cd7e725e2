"""Stability verdicts of a spectrum: the one rule of the design layer, the closed loops, the
closed-loop flutter scans and the sweeps.

The rule is the model layer's (:data:`wingrs.stability.AXIS_TOL`, the tolerance of
:meth:`wingrs.WingModel.flutter_speed`): a pole ``p`` is unstable when ``Re p > axis_tol |p|``
and on the imaginary axis when ``|Re p| <= axis_tol |p|``; a spectrum is ``"stable"`` (every
pole clearly left of the axis), ``"marginal"`` (none unstable, some on the axis: an undamped
structure, a lag state at ``v = 0``) or ``"unstable"``. A pole whose modulus is below
``axis_tol`` times the largest modulus of its spectrum counts as at the origin (rounding of a
zero eigenvalue), so on the axis.

Holds: :data:`VERDICTS`, :func:`axis_distances`, :func:`axis_margin`, :func:`stability_verdict`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import InputError
from .stability import AXIS_TOL, axis_tolerance

__all__ = ["VERDICTS", "axis_distances", "axis_margin", "stability_verdict"]

#: The three verdicts of :func:`stability_verdict`, best first.
VERDICTS = ("stable", "marginal", "unstable")


def _split(poles: Any, axis_tol: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Poles, their distance ``Re p - tol |p|`` past the threshold, the at-origin mask and the tolerance."""
    tol = axis_tolerance(axis_tol)
    try:
        p = np.asarray(poles, dtype=complex).ravel()
    except (TypeError, ValueError):
        raise InputError(f"`poles` must be an array of complex numbers; got {type(poles).__name__}") from None
    if not np.all(np.isfinite(p)):
        raise InputError(f"`poles` must be finite; got {p[~np.isfinite(p)][:3]}")
    mod = np.abs(p)
    origin = mod <= tol * (float(mod.max()) if p.size else 0.0)
    return p, p.real - tol * mod, origin, tol


def axis_distances(poles: Any, axis_tol: float = AXIS_TOL) -> np.ndarray:
    """``Re p - axis_tol |p|`` per pole (``-inf`` for a pole at the origin): > 0 marks an unstable pole.

    Parameters
    ----------
    poles : array_like of complex
        A spectrum (finite).
    axis_tol : float, optional
        Relative distance from the imaginary axis below which a pole counts as on it.

    Returns
    -------
    ndarray of float
        One entry per pole, in the order given.
    """
    _, margin, origin, _ = _split(poles, axis_tol)
    margin[origin] = -np.inf
    return margin


def axis_margin(poles: Any, axis_tol: float = AXIS_TOL) -> float:
    """``max (Re p - axis_tol |p|)`` over the poles not at the origin: > 0 exactly when the verdict is unstable.

    Parameters
    ----------
    poles : array_like of complex
        A spectrum (finite).
    axis_tol : float, optional
        Relative distance from the imaginary axis below which a pole counts as on it
        (default :data:`wingrs.stability.AXIS_TOL`).

    Returns
    -------
    float
        ``-inf`` for an empty spectrum or one whose poles are all at the origin.
    """
    d = axis_distances(poles, axis_tol)
    return float(d.max()) if d.size else -np.inf


def stability_verdict(poles: Any, axis_tol: float = AXIS_TOL) -> str:
    """``"stable"``, ``"marginal"`` or ``"unstable"``: the rule of :mod:`wingrs.verdict` on a spectrum.

    Parameters
    ----------
    poles : array_like of complex
        A spectrum (finite).
    axis_tol : float, optional
        Relative distance from the imaginary axis below which a pole counts as on it
        (default :data:`wingrs.stability.AXIS_TOL`, the model layer's).

    Returns
    -------
    str
        ``"unstable"`` when some pole has ``Re p > axis_tol |p|`` (and is not at the origin),
        else ``"marginal"`` when some pole has ``|Re p| <= axis_tol |p|`` or is at the origin,
        else ``"stable"`` (also for an empty spectrum).

    Examples
    --------
    >>> stability_verdict([-1 + 2j, -1 - 2j])
    'stable'
    >>> stability_verdict([4e-17 + 1.318j, 4e-17 - 1.318j, -0.5])
    'marginal'
    >>> stability_verdict([1e-3 + 1j, 1e-3 - 1j])
    'unstable'
    """
    p, margin, origin, tol = _split(poles, axis_tol)
    if np.any((margin > 0) & ~origin):
        return "unstable"
    if np.any(origin | (np.abs(p.real) <= tol * np.abs(p))):
        return "marginal"
    return "stable"
