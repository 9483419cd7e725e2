"""Theodorsen's function, its classical rational approximations and a least-squares fit.

* :func:`theodorsen` -- the exact ``C(k) = H1(k) / (H1(k) + i H0(k))`` with Hankel functions
  of the second kind (T. Theodorsen, NACA Report 496, 1935);
* :data:`JONES` -- R. T. Jones' two-lag approximation ``C ~ 1 - 0.165 p / (p + 0.0455) -
  0.335 p / (p + 0.3)`` (``p = i k``; R. T. Jones, NACA Report 681, 1940; the Laplace
  transform of W. P. Jones' approximation of Wagner's function, as used by Lee, Jiang &
  Wong 1999);
* :data:`KUSSNER` -- the approximation ``psi(tau) ~ 1 - 0.5 e^(-0.13 tau) - 0.5 e^(-tau)``
  of Kussner's sharp-edged-gust function (Bisplinghoff, Ashley & Halfman, *Aeroelasticity*,
  1955, section 5-7);
* :func:`fit_theodorsen` -- a least-squares fit ``C(ik) ~ 1 - sum_j A_j p / (p + beta_j)``
  with any number of lags (``C(0) = 1`` exactly), the form of :data:`JONES`.

Holds those and :class:`LagApproximation` (the ``(A_j, beta_j)`` pairs of such a form).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_int, as_real_array
from ..errors import InputError
from ._fit import lag_basis, optimise_roots

__all__ = ["theodorsen", "LagApproximation", "TheodorsenFit", "JONES", "KUSSNER", "fit_theodorsen", "DEFAULT_FIT_K"]


def _reduced_frequencies(k: Any, name: str = "k") -> np.ndarray:
    arr = as_real_array(k, name)
    if np.any(arr < 0):
        raise InputError(f"`{name}` (reduced frequency) must be >= 0; got {arr[arr < 0].flat[0]}")
    return arr


def theodorsen(k: Any) -> np.ndarray:
    """Theodorsen's function ``C(k) = H1(k) / (H1(k) + i H0(k))`` (Hankel functions of the
    second kind, ``scipy.special.hankel2``).

    Parameters
    ----------
    k : float or array_like
        Reduced frequencies ``k = omega b / U >= 0``; ``C(0) = 1`` (the limit).

    Returns
    -------
    complex or ndarray of complex
        Same shape as ``k``.

    Examples
    --------
    >>> from wingrs.aero import theodorsen
    >>> c = theodorsen(0.1)
    >>> round(c.real, 4), round(c.imag, 4)
    (0.8319, -0.1723)
    """
    from scipy.special import hankel2

    arr = _reduced_frequencies(np.atleast_1d(k) if np.ndim(k) == 0 else k)
    out = np.ones(arr.shape, dtype=complex)
    pos = arr > 0
    h1, h0 = hankel2(1, arr[pos]), hankel2(0, arr[pos])
    out[pos] = h1 / (h1 + 1j * h0)
    return complex(out[0]) if np.ndim(k) == 0 else out  # type: ignore[return-value]


@dataclass(frozen=True)
class LagApproximation:
    """A rational approximation ``F(p) ~ 1 - sum_j A_j p / (p + beta_j)`` (``p = i k``).

    Attributes
    ----------
    amplitudes : tuple of float
        The ``A_j``.
    betas : tuple of float
        The lag coefficients ``beta_j > 0``.
    name : str
        Where it comes from.
    """

    amplitudes: tuple[float, ...]
    betas: tuple[float, ...]
    name: str = ""

    def __call__(self, k: Any) -> np.ndarray:
        """The approximation at reduced frequencies ``k`` (complex, the shape of ``k``).

        Parameters
        ----------
        k : float or array_like
            Reduced frequencies (>= 0).
        """
        kk = _reduced_frequencies(np.atleast_1d(k) if np.ndim(k) == 0 else k)
        p = 1j * kk
        out = np.ones(kk.shape, dtype=complex)
        for a, b in zip(self.amplitudes, self.betas, strict=True):
            out -= a * p / (p + b)
        return complex(out[0]) if np.ndim(k) == 0 else out  # type: ignore[return-value]

    def time_response(self, tau: Any) -> np.ndarray:
        """The matching indicial function ``1 - sum_j A_j exp(-beta_j tau)`` (Wagner's or
        Kussner's function for :data:`JONES` / :data:`KUSSNER`), at reduced times ``tau = U t / b``.

        Parameters
        ----------
        tau : array_like
            Reduced times (>= 0).
        """
        t = as_real_array(tau, "tau")
        out = np.ones(t.shape)
        for a, b in zip(self.amplitudes, self.betas, strict=True):
            out -= a * np.exp(-b * t)
        return out


#: R. T. Jones' approximation of Theodorsen's function.
JONES = LagApproximation((0.165, 0.335), (0.0455, 0.3), "R. T. Jones (NACA Report 681)")
#: The classical approximation of Kussner's function (its Laplace form, ``Psi(0) = 1``, ``Psi(inf) = 0``).
KUSSNER = LagApproximation((0.5, 0.5), (0.13, 1.0), "Kussner (Bisplinghoff, Ashley & Halfman 1955)")
#: Reduced frequencies of :func:`fit_theodorsen`: 0 to 2, denser at low ``k`` (60 points).
DEFAULT_FIT_K = np.concatenate([[0.0], np.geomspace(0.005, 2.0, 59)])


@dataclass(frozen=True)
class TheodorsenFit:
    """A fit of Theodorsen's function by :func:`fit_theodorsen`.

    Attributes
    ----------
    approximation : LagApproximation
        ``1 - sum A_j p / (p + beta_j)``.
    k : ndarray
        The reduced frequencies fitted.
    max_error : float
        ``max |C_fit(k) - C(k)|`` over ``k``.
    rms_error : float
        Root-mean-square of ``|C_fit - C|`` over ``k``.
    """

    approximation: LagApproximation
    k: np.ndarray
    max_error: float
    rms_error: float


def fit_theodorsen(lags: int = 2, k: Any = None) -> TheodorsenFit:
    """Least-squares fit ``C(ik) ~ 1 - sum_j A_j p / (p + beta_j)`` to the exact function.

    ``C(0) = 1`` holds exactly (every lag term vanishes at ``p = 0``). For given ``beta_j``
    the ``A_j`` solve a linear least-squares problem on the real and imaginary parts; the
    ``beta_j`` minimise the remaining residual (variable projection, ``scipy.optimize``),
    started from a geometric spread over the fitted ``k``.

    Parameters
    ----------
    lags : int, optional
        Number of lag terms (1 .. 8).
    k : array_like, optional
        Reduced frequencies to fit (>= 0, at least ``lags + 1`` distinct positive values);
        default :data:`DEFAULT_FIT_K`.

    Returns
    -------
    TheodorsenFit

    Examples
    --------
    >>> from wingrs.aero import fit_theodorsen
    >>> fit = fit_theodorsen(2)
    >>> fit.max_error < 0.015
    True
    """
    n = as_int(lags, "lags", minimum=1, maximum=8)
    kk = DEFAULT_FIT_K if k is None else _reduced_frequencies(k)
    kk = np.asarray(kk, dtype=float).ravel()
    if np.unique(kk[kk > 0]).size < n + 1:
        raise InputError(f"`k` needs at least lags + 1 = {n + 1} distinct positive reduced frequencies; "
                         f"got {np.unique(kk[kk > 0]).size}")
    target = (theodorsen(kk) - 1.0).reshape(-1, 1)  # fit C - 1 = sum c_j p / (p + beta_j), c_j = -A_j
    betas, coef = optimise_roots(kk, target, n, terms=())
    fitted = lag_basis(kk, (), betas) @ coef
    err = np.abs(fitted[:, 0] - target[:, 0])
    approx = LagApproximation(tuple(float(-c) for c in coef[:, 0]), tuple(float(b) for b in betas),
                              f"least-squares fit of Theodorsen's function, {n} lags")
    return TheodorsenFit(approx, kk, float(err.max()), float(np.sqrt(np.mean(err**2))))
