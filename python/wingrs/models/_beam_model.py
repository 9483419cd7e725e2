"""The matrices of a beam wing's state-space model from its generalised strip loads.

With the generalised load matrices ``M_nc``, ``B_nc``, ``K_nc``, ``K_c``, ``D_c`` (already times the
density) and Theodorsen's function replaced by ``C(p) = 1`` or ``1 - sum_j A_j p / (p + beta_j)``
(``p = s b / V``), the circulatory loads ``C(p) (V^2 K_c + V s D_c)`` take Roger's form
(``V s p / (p + beta) = V s - (beta V^2 / b) p / (p + beta)``): ``B = B_nc + (1 - sum A_j) D_c``,
``C = K_nc + K_c`` and lags ``D_j = A_j (beta_j D_c / b - K_c)``; the same rule gives a flap's
columns of ``E(s, v)`` (:mod:`wingrs.surfaces`).

Holds: :func:`assemble`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..aero.functions import LagApproximation

__all__ = ["assemble"]


def _terms(ld: dict[str, np.ndarray], aero: str, approx: LagApproximation | None,
           b: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[tuple[np.ndarray, float]]]:
    """The inertia, damping (times v) and stiffness (times v^2) parts and the lags of one set of loads."""
    zero = np.zeros_like(ld["Kc"])
    if aero == "steady":
        return zero, zero, ld["Knc"] + ld["Kc"], []
    if approx is None:  # quasi-steady
        return ld["Mnc"], ld["Bnc"] + ld["Dc"], ld["Knc"] + ld["Kc"], []
    total = sum(approx.amplitudes)
    lags = [(amp * (beta * ld["Dc"] / b - ld["Kc"]), beta)
            for amp, beta in zip(approx.amplitudes, approx.betas, strict=True)]
    return ld["Mnc"], ld["Bnc"] + (1.0 - total) * ld["Dc"], ld["Knc"] + ld["Kc"], lags


def assemble(M: np.ndarray, K: np.ndarray, loads: dict[str, np.ndarray], flaps: list[dict[str, np.ndarray]],
             aero: str, approx: LagApproximation | None, b: float) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The :class:`wingrs.WingModel` keyword arguments and the flaps' control-surface columns.

    Parameters
    ----------
    M, K : ndarray (m, m)
        Generalised structural mass and stiffness.
    loads : dict of ndarray (m, m)
        Generalised strip loads times the density.
    flaps : list of dict of ndarray (m,)
        Each flap's generalised loads times the density.
    aero : str
        The aerodynamic model.
    approx : LagApproximation or None
        The lag approximation of ``C(k)`` (None: steady or quasi-steady).
    b : float
        The lag reference length (the semichord).
    """
    A, Bv, Cv, lags = _terms(loads, aero, approx, b)
    mats: dict[str, Any] = {"A0": M + A, "A1": 0, "A2": K, "B": Bv, "C": Cv}
    if lags:
        mats.update(lags=lags, reference_length=b)
    cols = []
    for f in flaps:
        fa, fb, fc, flags = _terms(f, aero, approx, b)
        col: dict[str, Any] = {"E0": fa, "EB": fb, "EC": fc}
        if lags:
            col["lags"] = [d for d, _ in flags]
        cols.append(col)
    return mats, cols
