"""Rosenbrock's stability theorem and Ostrowski's bands for a diagonally dominant plant.

Holds: :func:`encirclements` (winding numbers over the Nyquist contour),
:class:`RosenbrockStability` and :func:`rosenbrock_stability`, :class:`OstrowskiBands` and
:func:`ostrowski_bands`.

Open-loop poles are counted by the rule of :func:`wingrs.verdict.stability_verdict`: ``P0``
counts the unstable ones, and a plant with poles on the imaginary axis (an undamped wing) makes
the theorem inapplicable (the contour would need indentations), never a wrong count.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._equality import ValueEquality
from ..._validation import as_int, as_matrix, as_positive, as_vector
from ...closedloop import axis_distances, stability_verdict
from ...errors import InputError
from .array import evaluate, nyquist_array, poles_of

__all__ = ["encirclements", "RosenbrockStability", "rosenbrock_stability", "OstrowskiBands", "ostrowski_bands"]


def _winding(f: Any, w_max: float, n0: int = 4000) -> float:
    """Anticlockwise winding number of ``f(j w)`` around 0 for ``w`` from -w_max to w_max, closed through
    large |s| (``f`` proper, so the arc maps near ``f(inf)``)."""
    w = np.concatenate([-np.logspace(np.log10(w_max), -6, n0), [0.0], np.logspace(-6, np.log10(w_max), n0)])
    vals = f(1j * w)
    for _ in range(12):  # refine where the phase jumps too much
        ph = np.angle(vals)
        jump = np.abs(np.angle(np.exp(1j * np.diff(ph))))
        bad = np.flatnonzero(jump > np.pi / 8)
        if bad.size == 0:
            break
        mids = 0.5 * (w[bad] + w[bad + 1])
        w = np.sort(np.concatenate([w, mids]))
        vals = f(1j * w)
    ph = np.unwrap(np.angle(vals))
    total = ph[-1] - ph[0]
    # close the contour: from f(j w_max) back to f(-j w_max) through f at large |s|
    total += np.angle(vals[0] / vals[-1])
    return float(total / (2 * np.pi))


def encirclements(curve: Any, point: complex, w_max: float = 1e5) -> int:
    """Clockwise encirclements of ``point`` by ``curve(j w)`` over the Nyquist contour.

    Parameters
    ----------
    curve : callable
        ``curve(s)`` for complex ``s`` (array in, array out), proper, no poles on the axis.
    point : complex
        The critical point.
    w_max : float, optional
        Extent of the imaginary-axis part of the contour.

    Returns
    -------
    int
    """
    if not callable(curve):
        raise InputError(f"`curve` must be a callable curve(s); got {type(curve).__name__}")
    try:
        pt = complex(point)
    except (TypeError, ValueError):
        raise InputError(f"`point` must be a complex number; got {point!r}") from None
    if not (np.isfinite(pt.real) and np.isfinite(pt.imag)):
        raise InputError(f"`point` must be finite; got {point!r}")
    n = -_winding(lambda s: curve(s) - pt, as_positive(w_max, "w_max"))
    return int(np.rint(n))


@dataclass(frozen=True, eq=False)
class RosenbrockStability(ValueEquality):
    """Closed-loop stability by Rosenbrock's theorem.

    Attributes
    ----------
    gains : ndarray
        Loop gains ``k_i``.
    critical_points : ndarray
        ``-1/k_i``.
    bands_exclude_critical : ndarray of bool
        Whether band ``i`` keeps clear of ``-1/k_i`` (and of the origin).
    encirclements : ndarray of int
        Clockwise encirclements ``N_i`` of ``-1/k_i`` by ``q_ii``.
    open_loop_rhp_poles : int
        ``P0``.
    applicable : bool
        Dominance holds and every band excludes its critical point.
    stable : bool or None
        The verdict (None when the theorem does not apply).
    reason : str
    """

    gains: np.ndarray
    critical_points: np.ndarray
    bands_exclude_critical: np.ndarray
    encirclements: np.ndarray
    open_loop_rhp_poles: int
    applicable: bool
    stable: bool | None
    reason: str


def rosenbrock_stability(plant: Any, gains: Any, *, precompensator: Any = None, kind: str = "row",
                         omega: Any = None, open_loop_rhp_poles: int | None = None) -> RosenbrockStability:
    """Rosenbrock's stability test of ``u = K_p diag(k) (r - y)`` around a dominant ``Q = G K_p``.

    Parameters
    ----------
    plant : TransferMatrix, StateSpace, ClosedLoop or python-control system
        Square plant.
    gains : array_like, (m,)
        Loop gains ``k_i`` (non-zero).
    precompensator : array_like, optional
        ``K_p``.
    kind : {"row", "column"}, optional
        Which bands.
    omega : array_like, optional
        Grid for the band test.
    open_loop_rhp_poles : int, optional
        ``P0`` (default: counted from the plant's poles).

    Returns
    -------
    RosenbrockStability
    """
    if kind not in ("row", "column"):
        raise InputError(f"`kind` must be 'row' or 'column'; got {kind!r}")
    arr = nyquist_array(plant, omega, precompensator=precompensator)
    m = arr.size
    k = as_vector(gains, "gains", m)
    if np.any(k == 0):
        raise InputError("loop `gains` must be non-zero (the critical point is -1/k)")
    crit = -1.0 / k
    radius = arr.row_radius if kind == "row" else arr.col_radius
    dist = np.abs(np.diagonal(arr.G, axis1=1, axis2=2) - crit[None, :])
    clear = np.all(dist > radius, axis=0)
    dom = arr.dominance(kind)
    p = np.asarray(poles_of(plant), dtype=complex)
    on_axis = stability_verdict(p) == "marginal"
    if open_loop_rhp_poles is None:
        P0 = int(np.sum(axis_distances(p) > 0))
    else:
        P0 = as_int(open_loop_rhp_poles, "open_loop_rhp_poles", minimum=0)
    Kp = np.eye(m) if precompensator is None else as_matrix(precompensator, "precompensator", (m, m))

    def q_ii(i: int) -> Any:
        return lambda s: (evaluate(plant, s) @ Kp)[:, i, i]

    w_top = float(arr.omega.max()) * 100
    N = np.array([encirclements(q_ii(i), crit[i], w_top) for i in range(m)])
    applicable = bool(dom.dominant and np.all(clear) and not on_axis)
    if applicable:
        stable = bool(N.sum() == -P0)
        reason = f"sum N_i = {N.sum()}, -P0 = {-P0}"
    else:
        stable = None
        why = [] if dom.dominant else [f"Q is not {kind} dominant (ratio {dom.max_ratio:.3g} at "
                                       f"{dom.worst_frequency:.4g} rad/s)"]
        why += [f"band {i} reaches its critical point {crit[i]:.4g}" for i in range(m) if not clear[i]]
        if on_axis:
            worst = p[int(np.argmax(p.real))]
            why.append(f"the plant has poles on the imaginary axis (marginal, worst {worst:.6g}): the Nyquist "
                       "contour passes through them")
        reason = "; ".join(why)
    return RosenbrockStability(k, crit, clear, N, P0, applicable, stable, reason)


@dataclass(frozen=True, eq=False)
class OstrowskiBands(ValueEquality):
    """Ostrowski bands of the closed loop ``u = K_p diag(k) (r - y)`` in the inverse plane.

    Attributes
    ----------
    omega : ndarray, (T,)
        Frequencies.
    centres : ndarray, (T, m)
        ``hhat_ii = qhat_ii / k_i + 1``.
    radii : ndarray, (T, m)
        ``phi_i d_i``.
    dominant : bool
        ``Hhat`` is row dominant on the grid (the bands are valid).
    """

    omega: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    dominant: bool


def ostrowski_bands(plant: Any, gains: Any, *, precompensator: Any = None, omega: Any = None) -> OstrowskiBands:
    """Ostrowski's bands for the closed loop with loop gains ``k_i``.

    With ``Q = G K_p`` and ``Qhat = Q^-1``, the loop ``u = K_p diag(k) (r - y)`` has
    ``H = (I + Q diag(k))^-1 Q diag(k)`` from ``r`` to ``y`` and
    ``Hhat = H^-1 = diag(k)^-1 Qhat + I``. When ``Hhat`` is row dominant, Ostrowski's
    theorem puts ``1 / h_ii`` (the inverse of the i-th diagonal element of ``H``,
    every other loop closed) within ``phi_i d_i`` of ``hhat_ii``, where
    ``d_i = sum_{j != i} |hhat_ij|`` and ``phi_i = max_{j != i} d_j / |hhat_jj|``.

    Parameters
    ----------
    plant : square plant
        As :func:`nyquist_array`.
    gains : array_like (m,)
        Loop gains (non-zero).
    precompensator : array_like, optional
        ``K_p``.
    omega : array_like, optional
        Frequencies.

    Returns
    -------
    OstrowskiBands
    """
    inv = nyquist_array(plant, omega, precompensator=precompensator, inverse=True)
    m = inv.size
    k = as_vector(gains, "gains", m)
    if np.any(k == 0):
        raise InputError("loop `gains` must be non-zero")
    Hhat = inv.G / k[None, :, None] + np.eye(m)[None]
    absH = np.abs(Hhat)
    diag = np.abs(np.diagonal(Hhat, axis1=1, axis2=2))
    d = absH.sum(axis=2) - diag
    ratio = d / diag
    phi = np.zeros_like(d)
    for i in range(m):
        others = [j for j in range(m) if j != i]
        if others:
            phi[:, i] = ratio[:, others].max(axis=1)
    return OstrowskiBands(inv.omega, np.diagonal(Hhat, axis1=1, axis2=2).copy(), phi * d,
                          bool(np.all(ratio < 1)))


