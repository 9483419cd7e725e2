"""The stability vocabulary: the verdict of a spectrum (the one rule of the design layer, the closed
loops, the closed-loop flutter scans and the sweeps) and :class:`Mode`, one pole and what is known of it.

The rule is the model layer's (:data:`wingrs.stability.AXIS_TOL`, the tolerance of
:meth:`wingrs.WingModel.flutter_speed`): a pole ``p`` is unstable when ``Re p > axis_tol |p|``
and on the imaginary axis when ``|Re p| <= axis_tol |p|``; a spectrum is ``"stable"`` (every
pole clearly left of the axis), ``"marginal"`` (none unstable, some on the axis: an undamped
structure, a lag state at ``v = 0``) or ``"unstable"``. A pole whose modulus is below
``axis_tol`` times the largest modulus of its spectrum counts as at the origin (rounding of a
zero eigenvalue), so on the axis.

Holds: :data:`VERDICTS`, :func:`axis_distances`, :func:`axis_margin`, :func:`stability_verdict` and
:class:`Mode` (the engine's record of a system, :class:`wingrs.Stability`, lists its unstable and marginal
modes; :func:`wingrs.analysis.modal_analysis` gives each mode of a loop with its visibility).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InputError
from .lti import damping
from .stability import AXIS_TOL, axis_tolerance

__all__ = ["VERDICTS", "axis_distances", "axis_margin", "stability_verdict", "Mode"]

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


@dataclass(frozen=True)
class Mode:
    """One mode of a linear system: a pole (an eigenvalue of its state matrix) and what is known of it.

    Attributes
    ----------
    eigenvalue : complex
        The pole.
    multiplier : float or None
        ``|mu|``, the factor by which one integration step multiplies the mode (the engine's record;
        None where no step was taken).
    controllability : mapping of str to float
        Input group -> ``|w^H B| / (|w| |B|)`` (0: uncontrollable from that group; empty: not measured).
    observability : float or None
        ``|C_y v| / (|C_y| |v|)`` from the deflections (0: unobservable; None: not measured).
    """

    eigenvalue: complex
    multiplier: float | None = None
    controllability: Mapping[str, float] = field(default_factory=dict, hash=False)
    observability: float | None = None

    @property
    def pole(self) -> complex:
        """The pole (:attr:`eigenvalue`)."""
        return self.eigenvalue

    @property
    def wn(self) -> float:
        """Natural frequency ``|p|``."""
        return float(damping(np.array([self.eigenvalue]))[0][0])

    @property
    def zeta(self) -> float:
        """Damping ratio ``-Re p / |p|``."""
        return float(damping(np.array([self.eigenvalue]))[1][0])

    @property
    def frequency(self) -> float:
        """``|Im p|`` in rad per time unit."""
        return abs(self.eigenvalue.imag)

    @property
    def growth_rate(self) -> float:
        """``Re p`` in 1 per time unit."""
        return self.eigenvalue.real

    def hidden(self, tol: float = 1e-6) -> list[str]:
        """Input groups from which this mode is (nearly) uncontrollable, and ``"y"`` if it is unobservable.

        Parameters
        ----------
        tol : float, optional
            Threshold below which a measure counts as zero.
        """
        from ._validation import as_positive

        t = as_positive(tol, "tol", allow_zero=True)
        out = [g for g, c in self.controllability.items() if c < t]
        if self.observability is not None and self.observability < t:
            out.append("y")
        return out

    def __str__(self) -> str:
        lam = self.eigenvalue
        return (f"eigenvalue {lam.real:.6g}{lam.imag:+.6g}j ({self.frequency:.6g} rad/s, "
                f"growth rate {self.growth_rate:.6g} 1/s)")
