"""The effort index J of the least-effort inner loop (thesis equations 4.7-4.13).

Holds: the first-degree numerator ``G(s) = (N_1 s + N_0) / Delta(s)`` of a plant, the
coefficient matrix ``Q(k)``, the inner-loop row ``h`` solving ``Q h = b0 [x; 1]``, the
closed form of ``J(k) = |k|^2 |h(k)|^2`` for any m, and the exact rational ``J(n)`` of a
2 x 2 plant with its global minimum (:class:`EffortIndex`).

For ``k = [1, n_2, ..., n_m]`` write ``a = N_0 k`` and ``c = N_1 k``: ``Q = [a^T; c^T]`` and the
minimum-norm ``h`` (the only one for m = 2) gives

    J(k) = b0^2 |k|^2 |u|^2 / (|u|^2 |w|^2 - (u . w)^2),   u = (N_0 - x N_1) k,  w = N_1 k,

a ratio of two quartic forms in ``k`` (so ``J`` does not depend on the scale of ``k``); the
denominator is the Gram determinant of ``Q`` and vanishes where ``Q`` loses rank.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.polynomial import Polynomial

from ..._equality import ValueEquality
from ..._validation import as_real, as_vector
from ...errors import DesignError
from ...lti import TransferMatrix

__all__ = ["first_degree_numerator", "q_matrix", "inner_gains", "effort_value", "EffortIndex", "effort_index"]


def first_degree_numerator(plant: TransferMatrix) -> tuple[np.ndarray, np.ndarray]:
    """``(N_0, N_1)`` of a square plant whose numerator is at most first degree.

    Parameters
    ----------
    plant : TransferMatrix
        Square plant.

    Returns
    -------
    (ndarray, ndarray)
        The constant and the ``s`` coefficient matrices.

    Raises
    ------
    DesignError
        If the plant is not square, or some entry has a term of degree 2 or more.
    """
    if not isinstance(plant, TransferMatrix):
        raise DesignError(f"`plant` must be a wingrs.TransferMatrix; got {type(plant).__name__}")
    num = plant.num
    p, m = plant.shape
    if p != m:
        raise DesignError(f"least-effort design needs a square `plant`; got {p} x {m}")
    L = num.shape[2]
    if L > 2 and np.any(num[:, :, : L - 2] != 0):
        raise DesignError(
            "the `plant` numerator is of degree above one; least-effort design needs a first-degree "
            "numerator (use the reduced model, WingModel.transfer_matrix(v, reduced=True))"
        )
    N0 = num[:, :, -1]
    N1 = num[:, :, -2] if L >= 2 else np.zeros((m, m))
    return N0, N1


def q_matrix(plant: TransferMatrix, k: Any) -> np.ndarray:
    """The coefficient matrix ``Q`` of equation 4.13 for an input direction ``k``.

    Parameters
    ----------
    plant : TransferMatrix
        Square plant with a first-degree numerator.
    k : array_like, (m,)
        Input direction (``[1, n]`` in the thesis).

    Returns
    -------
    ndarray, shape (2, m)
        Row 0 multiplies ``s^0``, row 1 ``s^1``; column ``i`` multiplies ``h_i``.
    """
    N0, N1 = first_degree_numerator(plant)
    kv = as_vector(k, "k", length=N0.shape[0])
    return np.vstack([N0 @ kv, N1 @ kv])


def inner_gains(plant: TransferMatrix, k: Any, x: float, b0: float) -> np.ndarray:
    """The feedback row ``h`` solving ``Q h = b0 [x; 1]`` (minimum norm for m >= 3).

    Parameters
    ----------
    plant : TransferMatrix
        Square plant with a first-degree numerator.
    k : array_like, (m,)
        Input direction ``[1, n, ...]``.
    x : float
        Controller zero at ``s = -x``.
    b0 : float
        Gain of ``b(s) = b0 (s + x)``.

    Returns
    -------
    ndarray, (m,)

    Raises
    ------
    DesignError
        If ``Q`` is singular at this ``k``.
    """
    Q = q_matrix(plant, k)
    rhs = as_real(b0, "b0") * np.array([as_real(x, "x"), 1.0])
    s = np.linalg.svd(Q, compute_uv=False)
    if s[0] == 0 or s[-1] <= 1e-12 * s[0]:
        raise DesignError(f"Q(n) is singular at k = {np.asarray(k).tolist()} (singular values {s}); "
                          "choose another gain ratio `n`")
    if Q.shape[1] == 2:
        return np.linalg.solve(Q, rhs)
    return np.linalg.lstsq(Q, rhs, rcond=None)[0]


def effort_parts(N0: np.ndarray, N1: np.ndarray, x: float) -> tuple[np.ndarray, np.ndarray]:
    """``(N_0 - x N_1, N_1)``: the two matrices the closed form of ``J`` is written in."""
    return N0 - float(x) * N1, N1


def log_effort(K: np.ndarray, D: np.ndarray, N1: np.ndarray, gradient: bool = False) -> Any:
    """``log(J / b0^2)`` at the rows of ``K`` (and its gradient in ``k``), ``inf`` where ``Q`` is singular.

    Parameters
    ----------
    K : ndarray, (P, m)
        Input directions, one per row.
    D, N1 : ndarray, (m, m)
        From :func:`effort_parts`.
    gradient : bool, optional
        Also return the gradient with respect to ``k``, shape (P, m).
    """
    u = K @ D.T
    w = K @ N1.T
    kk = np.einsum("ij,ij->i", K, K)
    uu = np.einsum("ij,ij->i", u, u)
    ww = np.einsum("ij,ij->i", w, w)
    uw = np.einsum("ij,ij->i", u, w)
    g = uu * ww - uw * uw
    scale = uu * ww
    ok = (g > 1e-13 * scale) & (kk > 0) & (uu > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        val = np.where(ok, np.log(np.where(ok, kk * uu, 1.0)) - np.log(np.where(ok, g, 1.0)), np.inf)
        if not gradient:
            return val
        Du, Dw, Nu, Nw = u @ D, w @ D, u @ N1, w @ N1
        gk = 2.0 * K / kk[:, None] + 2.0 * Du / uu[:, None]
        gg = 2.0 * Du * ww[:, None] + 2.0 * Nw * uu[:, None] - 2.0 * uw[:, None] * (Dw + Nu)
        grad = np.where(ok[:, None], gk - gg / np.where(ok, g, 1.0)[:, None], 0.0)
    return val, grad


def effort_value(plant: TransferMatrix, k: Any, x: float, b0: float = 1.0) -> float:
    """``J(k) = |k|^2 |h(k)|^2`` by the closed form of the module docstring (``inf`` where ``Q`` is singular).

    Parameters
    ----------
    plant : TransferMatrix
        m x m plant with a first-degree numerator.
    k : array_like, (m,)
        Input direction.
    x : float
        Controller zero at ``s = -x``.
    b0 : float, optional
        Gain of ``b(s)`` (``J`` scales with ``b0^2``).

    Returns
    -------
    float
    """
    N0, N1 = first_degree_numerator(plant)
    kv = as_vector(k, "k", length=N0.shape[0])
    D, N = effort_parts(N0, N1, x)
    return float(float(b0) ** 2 * np.exp(log_effort(kv[None, :], D, N)[0]))


@dataclass(frozen=True, eq=False)
class EffortIndex(ValueEquality):
    """The effort index ``J(n) = (1 + n^2) |h(n)|^2`` of a 2 x 2 plant as an exact rational function.

    Attributes
    ----------
    numerator, denominator : numpy.polynomial.Polynomial
        ``J = numerator / denominator``; ``denominator = det Q(n)^2``.
    det : Polynomial
        ``det Q(n)``.
    derivative_numerator : Polynomial
        ``N' D - N D'`` (the numerator of ``dJ/dn`` over ``D^2``, as the thesis forms it).
    stationary : Polynomial
        ``S = N' det - 2 N det'``: ``dJ/dn = S / det^3``; its real roots are the extrema.
    minima, maxima : ndarray
        Real roots of ``S`` classified by the sign of ``dJ/dn`` around them.
    singular : ndarray
        Real roots of ``det Q``, where ``J`` is infinite.
    n_opt : float
        The global minimiser (among equal minima, the smallest ``|n|``).
    J_opt : float
        ``J(n_opt)``.
    minimisers : ndarray
        All global minimisers (equal ``J`` within 1e-9 relative).
    asymptote : float
        ``lim J(n)`` as ``n -> +-inf``.
    b0 : float
        Scale used (J is proportional to ``b0^2``).
    """

    numerator: Polynomial
    denominator: Polynomial
    det: Polynomial
    derivative_numerator: Polynomial
    stationary: Polynomial
    minima: np.ndarray
    maxima: np.ndarray
    singular: np.ndarray
    n_opt: float
    J_opt: float
    minimisers: np.ndarray
    asymptote: float
    b0: float

    def __call__(self, n: Any) -> Any:
        """Evaluate ``J`` (inf at singular ``n``)."""
        n = np.asarray(n, dtype=float)
        d = self.denominator(n)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(d != 0, self.numerator(n) / np.where(d != 0, d, 1.0), np.inf)

    def derivative(self, n: Any) -> Any:
        """``dJ/dn``.

        Parameters
        ----------
        n : float or array_like
            Gain ratios.
        """
        n = np.asarray(n, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.stationary(n) / self.det(n) ** 3

    def coefficients(self, normalise: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator coefficients, highest power first.

        Parameters
        ----------
        normalise : bool, optional
            Divide both by the denominator's leading coefficient (removes the
            constant factor the thesis leaves out).
        """
        num = self.numerator.coef[::-1]
        den = self.denominator.coef[::-1]
        if normalise:
            num, den = num / den[0], den / den[0]
        return num, den

    def plot(self, ax: Any = None, n: Any = None, **kwargs: Any) -> Any:
        """Plot ``J(n)`` with its minimum (figures 4.7 and 5.3).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Axes to draw on.
        n : array_like, optional
            Gain ratios to draw (default: around the minimisers).
        **kwargs
            Passed to ``ax.plot``.

        Returns
        -------
        matplotlib Axes
        """
        from ...plotting import plot_effort_index

        return plot_effort_index(self, ax=ax, n=n, **kwargs)


def _poly_roots_real(p: Polynomial, tol: float = 1e-7) -> np.ndarray:
    r = p.trim().roots() if p.degree() > 0 else np.zeros(0)
    real = r[np.abs(np.imag(r)) <= tol * np.maximum(1.0, np.abs(r))].real
    return np.sort(real)


def _trim_rel(p: Polynomial, rtol: float = 1e-12) -> Polynomial:
    c = p.coef.copy()
    scale = np.max(np.abs(c)) if c.size else 0.0
    while c.size > 1 and abs(c[-1]) <= rtol * scale:
        c = c[:-1]
    return Polynomial(c)


def _classify(S: Polynomial, det: Polynomial, singular: np.ndarray) -> tuple[list[float], list[float]]:
    """Real roots of ``S`` that are minima and maxima of ``J`` (sign of ``S / det^3`` on each side)."""
    minima, maxima = [], []
    for r in _poly_roots_real(S):
        if np.any(np.abs(r - singular) < 1e-9 * max(1.0, abs(r))):
            continue
        eps = 1e-6 * max(1.0, abs(r))
        left = S(r - eps) / det(r - eps) ** 3
        right = S(r + eps) / det(r + eps) ** 3
        if left < 0 < right:
            minima.append(float(r))
        elif left > 0 > right:
            maxima.append(float(r))
    return minima, maxima


def _asymptote(num: Polynomial, den: Polynomial) -> float:
    num_t, den_t = num.trim(), den.trim()
    if num_t.degree() == den_t.degree():
        return float(num_t.coef[-1] / den_t.coef[-1])
    return float(np.inf if num_t.degree() > den_t.degree() else 0.0)


def effort_index(plant: TransferMatrix, x: float, b0: float = 1.0) -> EffortIndex:
    """``J(n)`` of a 2 x 2 plant with a first-degree numerator, and its global minimum.

    Parameters
    ----------
    plant : TransferMatrix
        2 x 2 plant.
    x : float
        Controller zero at ``s = -x``.
    b0 : float, optional
        Gain of ``b(s) = b0 (s + x)`` (J scales with ``b0^2``).

    Returns
    -------
    EffortIndex

    Raises
    ------
    DesignError
        If the plant is not 2 x 2, or ``J`` has no finite minimiser.
    """
    return index_of(plant, x, b0, strict=True)


def index_of(plant: TransferMatrix, x: float, b0: float, strict: bool) -> EffortIndex:
    """:func:`effort_index`; with ``strict=False`` a ``J(n)`` without a finite minimiser is returned
    with ``n_opt = J_opt = NaN`` instead of refused (for a design whose ``n`` the user gives)."""
    N0, N1 = first_degree_numerator(plant)
    if N0.shape != (2, 2):
        raise DesignError(f"the exact J(n) is for 2 x 2 plants; use minimise_effort for m = {N0.shape[0]}")
    x = as_real(x, "x")
    b0 = as_real(b0, "b0")
    P = Polynomial
    # Q(n) = Q0 + n Q1, entries linear in n: q[r][i] = N_r[i, 0] + n N_r[i, 1]
    q = [[P([Nr[i, 0], Nr[i, 1]]) for i in range(2)] for Nr in (N0, N1)]
    det = q[0][0] * q[1][1] - q[0][1] * q[1][0]
    # adj(Q) [x; 1] b0
    h1 = b0 * (x * q[1][1] - q[0][1])
    h2 = b0 * (q[0][0] - x * q[1][0])
    num = P([1.0, 0.0, 1.0]) * (h1 * h1 + h2 * h2)
    den = det * det
    dnum = num.deriv() * den - num * den.deriv()
    S = _trim_rel(num.deriv() * det - 2.0 * num * det.deriv())
    singular = _poly_roots_real(det)
    minima, maxima = _classify(S, det, singular)
    asym = _asymptote(num, den)
    parts = (num, den, det, dnum, S, np.array(minima), np.array(maxima), singular)
    probe = EffortIndex(*parts, np.nan, np.nan, np.zeros(0), asym, b0)
    if not strict and not minima:
        return probe
    if not minima:
        raise DesignError("J(n) has no finite minimum (it decreases towards n -> +-inf); choose `n` explicitly")
    vals = np.array([float(probe(r)) for r in minima])
    best = vals.min()
    if best > asym * (1 + 1e-12):
        if not strict:
            return probe
        raise DesignError(f"J(n) is smallest as n -> +-inf (J -> {asym:.6g} < {best:.6g}); choose `n` explicitly")
    ties = np.array(minima)[np.abs(vals - best) <= 1e-9 * abs(best)]
    n_opt = float(ties[np.argmin(np.abs(ties))])
    return EffortIndex(*parts, n_opt, float(probe(n_opt)), np.sort(ties), asym, b0)
