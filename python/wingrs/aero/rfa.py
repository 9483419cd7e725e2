"""Rational-function approximation of tabulated generalised aerodynamic forces.

A doublet-lattice or CFD code gives the generalised aerodynamic force matrix ``Q(ik)``
(``m x m``, complex) at reduced frequencies ``k = omega b / U``. :func:`fit_rfa` fits

``Q(p) ~ Q0 + Q1 p + Q2 p^2 + sum_j D_j p / (p + beta_j)``,   ``p = i k``

either in Roger's form (K. L. Roger, AGARD CP-228, 1977: a full ``D_j`` per lag, ``m``
lag states each) or in Karpel's minimum-state form (M. Karpel, J. Aircraft 19(3), 1982:
``D (pI + diag(beta))^-1 E p`` with ``D`` m x n and ``E`` n x m, one state per lag; it is
Roger's form with rank-one ``D_j = d_j e_j``), and returns a :class:`RationalAero` that
builds the :class:`wingrs.WingModel` with the lag terms (:meth:`RationalAero.wing_model`).

Convention: the structure obeys ``A0 q'' + A1 q' + A2 q = q_inf Q(ik) q + f`` with the
dynamic pressure ``q_inf = dynamic_pressure * v^2`` (``rho / 2`` in SI units, 1 for a
nondimensional model whose ``Q`` already holds the factor).

Holds: :func:`fit_rfa`, :class:`RationalAero`.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import MAX_DOF, as_int, as_positive, as_real_array
from ..errors import InputError
from ..lags import AeroLag, as_beta, as_lags
from ..model import WingModel
from ._fit import entry_errors, lag_basis, linear_fit, optimise_roots

__all__ = ["fit_rfa", "RationalAero", "FIT_METHODS"]

#: The forms :func:`fit_rfa` fits.
FIT_METHODS = ("roger", "minimum-state")


@dataclass(frozen=True, eq=False)
class RationalAero(ValueEquality):
    """``Q(p) ~ Q0 + Q1 p + Q2 p^2 + sum_j D_j p / (p + beta_j)`` fitted by :func:`fit_rfa`.

    Attributes
    ----------
    Q0, Q1, Q2 : ndarray, shape (m, m)
        The polynomial terms (zero where not fitted).
    lags : tuple of AeroLag
        The lag terms (``beta_j`` and ``D_j = E_j F_j``; full for Roger, rank one for
        minimum-state).
    k : ndarray
        The reduced frequencies fitted.
    rms_error : ndarray, shape (m, m)
        Per entry, the RMS of ``|Q_fit - Q|`` over ``k`` relative to the RMS of ``|Q|``
        (absolute where ``Q`` is zero).
    max_error : ndarray, shape (m, m)
        Per entry, the largest ``|Q_fit - Q|``.
    method : str
        ``"roger"`` or ``"minimum-state"``.
    """

    Q0: np.ndarray
    Q1: np.ndarray
    Q2: np.ndarray
    lags: tuple[AeroLag, ...]
    k: np.ndarray
    rms_error: np.ndarray
    max_error: np.ndarray
    method: str

    @property
    def size(self) -> int:
        """Degrees of freedom m."""
        return int(self.Q0.shape[0])

    @property
    def n_lag_states(self) -> int:
        """Lag states the fit adds to a wing model."""
        return sum(lag.states for lag in self.lags)

    def __call__(self, k: Any) -> np.ndarray:
        """The fitted ``Q(ik)`` at reduced frequencies ``k``, shape (K, m, m).

        Parameters
        ----------
        k : array_like
            Reduced frequencies (>= 0).
        """
        kk = _frequencies(k)
        p = (1j * kk)[:, None, None]
        out = self.Q0 + p * self.Q1 + p**2 * self.Q2
        for lag in self.lags:
            out = out + lag.forces(1j * kk)
        return np.asarray(out)

    def wing_model(self, A0: Any, A1: Any, A2: Any, *, dynamic_pressure: float = 1.0,
                   reference_length: float = 1.0, **meta: Any) -> WingModel:
        """The wing model ``A0 s^2 + A1 s + A2 - q_inf Q(s b / v)`` with the fitted lags.

        With ``q_inf = c v^2`` (``c`` = ``dynamic_pressure``) and ``p = s b / v``:
        ``c v^2 Q2 p^2 = c b^2 Q2 s^2``, ``c v^2 Q1 p = c b v Q1 s``, so the model has inertia
        ``A0 - c b^2 Q2``, aerodynamic damping ``B = -c b Q1``, aerodynamic stiffness
        ``C = -c Q0`` and lags ``(-c D_j, beta_j)``, reference length ``b``.

        Parameters
        ----------
        A0, A1, A2 : array_like (m, m)
            Structural inertia, damping (or 0) and stiffness.
        dynamic_pressure : float, optional
            ``c`` in ``q_inf = c v^2`` (``rho / 2`` in SI units); > 0.
        reference_length : float, optional
            The ``b`` of ``k = omega b / v`` used when the forces were tabulated; > 0.
        **meta
            Passed to :class:`wingrs.WingModel` (``name``, ``dofs``, ``units``, ...).

        Returns
        -------
        WingModel
        """
        c = as_positive(dynamic_pressure, "dynamic_pressure")
        b = as_positive(reference_length, "reference_length")
        for key in ("B", "C", "lags", "reference_length"):
            if key in meta:
                raise TypeError(f"wing_model() got the keyword {key!r}; the fit provides it")
        a0 = as_real_array(A0, "A0", ndim=2)
        if a0.shape != self.Q0.shape:
            raise InputError(f"`A0` must be {self.size} x {self.size} like the fitted forces; got shape {a0.shape}")
        lags = [(lag.E * -c, lag.F, lag.beta) if not lag.full else (-c * lag.E, lag.beta) for lag in self.lags]
        return WingModel(a0 - c * b * b * self.Q2, A1, A2, -c * b * self.Q1, -c * self.Q0, lags=lags,
                         reference_length=b, **meta)


def _frequencies(k: Any) -> np.ndarray:
    kk = as_real_array(k, "k", ndim=1)
    if np.any(kk < 0):
        raise InputError(f"`k` (reduced frequencies) must be >= 0; got {kk[kk < 0][0]}")
    return kk


def _forces(Q: Any, K: int) -> np.ndarray:
    try:
        q = np.asarray(Q)
    except Exception as exc:
        raise InputError(f"`Q` cannot be read as an array: {exc}") from None
    if q.dtype.kind not in "fiuc":
        raise InputError(f"`Q` must be numeric (complex); got dtype {q.dtype}")
    q = q.astype(complex)
    if q.ndim == 1 and K == q.shape[0]:
        q = q.reshape(K, 1, 1)
    if q.ndim != 3 or q.shape[0] != K or q.shape[1] != q.shape[2]:
        raise InputError(f"`Q` must have shape (len(k), m, m) = ({K}, m, m); got {q.shape}")
    if q.shape[1] > MAX_DOF:
        raise InputError(f"`Q` is {q.shape[1]} x {q.shape[1]}; at most {MAX_DOF} degrees of freedom are supported")
    if not np.all(np.isfinite(q)):
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(q))[0])
        raise InputError(f"`Q` has a non-finite entry at index {bad}")
    return q


def _terms(terms: Any) -> tuple[int, ...]:
    if isinstance(terms, (str, bytes)) or not isinstance(terms, Sequence):
        raise InputError(f"`terms` must be a subset of (0, 1, 2) (the powers of p fitted); got {terms!r}")
    out = tuple(sorted({as_int(t, "terms", minimum=0, maximum=2) for t in terms}))
    if len(out) != len(terms):
        raise InputError(f"`terms` must not repeat a power; got {tuple(terms)!r}")
    return out


def _lag_spec(lags: Any) -> tuple[int, np.ndarray | None]:
    if isinstance(lags, numbers.Integral) and not isinstance(lags, bool):
        return as_int(lags, "lags", minimum=1, maximum=12), None
    if isinstance(lags, (str, bytes)) or not isinstance(lags, (Sequence, np.ndarray)) or len(lags) == 0:
        raise InputError(f"`lags` must be a number of lags (1 .. 12) or a list of lag coefficients beta > 0; "
                         f"got {lags!r}")
    betas = np.array([as_beta(b, f"lags[{j}]") for j, b in enumerate(lags)])
    if np.unique(betas).size != betas.size:
        raise InputError(f"`lags` must be distinct lag coefficients; got {betas.tolist()}")
    return betas.size, np.sort(betas)


def fit_rfa(k: Any, Q: Any, lags: Any = 2, *, method: str = "roger", terms: Sequence[int] = (0, 1, 2),
            weights: Any = None) -> RationalAero:
    """Fit a rational function in ``p = ik`` to tabulated generalised aerodynamic forces.

    For given lag coefficients ``beta_j`` the coefficients solve a linear least-squares
    problem on the real and imaginary parts of every entry (each entry scaled to unit peak,
    so small entries weigh as much as large ones); when only the number of lags is given,
    the ``beta_j`` (shared by all entries) minimise the remaining residual (variable
    projection, ``scipy.optimize.least_squares``, started from geometric spreads over the
    tabulated ``k``). The minimum-state fit alternates between ``D`` (rows) and ``E``
    (columns), each a linear least-squares problem, started from the rank-one parts of the
    Roger fit with the same ``beta_j``, and then refines the ``beta_j`` the same way.

    Parameters
    ----------
    k : array_like, shape (K,)
        Reduced frequencies ``omega b / v`` (>= 0), at least ``len(terms) + lags`` of them.
    Q : array_like, shape (K, m, m) (or (K,) for m = 1)
        The complex forces ``Q(ik)``.
    lags : int or sequence of float, optional
        The number of lags (their ``beta_j`` are optimised), or the ``beta_j`` themselves (> 0).
    method : {"roger", "minimum-state"}, optional
        The form fitted.
    terms : sequence of int, optional
        The powers of ``p`` in the polynomial part (a subset of ``(0, 1, 2)``); e.g. ``(0, 1)``
        when the apparent-mass term belongs to the structure.
    weights : array_like, shape (K,), optional
        Weights per reduced frequency (>= 0).

    Returns
    -------
    RationalAero
        With the fit error per entry (``rms_error`` relative, ``max_error`` absolute).

    Examples
    --------
    >>> import numpy as np
    >>> from wingrs.aero import fit_rfa, theodorsen
    >>> k = np.linspace(0.0, 2.0, 30)
    >>> fit = fit_rfa(k, theodorsen(k), lags=2, terms=(0,))
    >>> bool(fit.max_error[0, 0] < 0.02)
    True
    """
    kk = _frequencies(k)
    q = _forces(Q, kk.size)
    tt = _terms(terms)
    n, fixed = _lag_spec(lags)
    if method not in FIT_METHODS:
        raise InputError(f"`method` must be one of {list(FIT_METHODS)}; got {method!r}")
    need = len(tt) + n
    if np.unique(kk).size < need or np.count_nonzero(kk > 0) < n:
        raise InputError(f"`k` needs at least len(terms) + lags = {need} distinct reduced frequencies "
                         f"(and {n} positive ones); got {np.unique(kk).size}")
    w = None if weights is None else as_real_array(weights, "weights", ndim=1)
    if w is not None and (w.size != kk.size or np.any(w < 0)):
        raise InputError(f"`weights` must be {kk.size} values >= 0 (one per k)")
    K, m = kk.size, q.shape[1]
    y = q.reshape(K, m * m)
    if fixed is None:
        betas, coef = optimise_roots(kk, y, n, tt, w)
    else:
        betas = fixed
        coef, _ = linear_fit(lag_basis(kk, tt, betas), y, w)
    poly = {t: coef[i].reshape(m, m) for i, t in enumerate(tt)}
    full = [coef[len(tt) + j].reshape(m, m) for j in range(n)]
    if method == "roger":
        lag_items: list[Any] = [(d, b) for d, b in zip(full, betas, strict=True)]
    else:
        from ._minstate import fit_minimum_state

        betas, poly, lag_items = fit_minimum_state(kk, q, betas, tt, poly, full, w, optimise=fixed is None)
    zero = np.zeros((m, m))
    built, _ = as_lags(lag_items, m, 1.0)
    fit = RationalAero(poly.get(0, zero), poly.get(1, zero), poly.get(2, zero), built, kk, zero, zero, method)
    rms, mx = entry_errors(fit(kk), q)
    return RationalAero(fit.Q0, fit.Q1, fit.Q2, built, kk, rms, mx, method)
