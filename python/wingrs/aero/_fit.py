"""Least-squares machinery shared by the rational-function fits of :mod:`wingrs.aero`.

The model of one tabulated complex function ``y(k)`` is ``sum_t c_t (ik)^t + sum_j d_j
ik / (ik + beta_j)`` with real coefficients: linear in the coefficients for given lag roots
``beta_j``, which are then chosen by variable projection (the residual of the linear fit,
minimised over ``log beta`` by ``scipy.optimize.least_squares``).

Holds: :func:`lag_basis`, :func:`linear_fit`, :func:`optimise_roots`, :func:`entry_errors`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["lag_basis", "linear_fit", "optimise_roots", "entry_errors", "entry_scale", "NOISE_FLOOR"]

#: Entries whose peak is below this fraction of the largest entry's are rounding noise (an entry that
#: is zero in exact arithmetic): they are scaled by the floor, not up to unit peak, so their noise
#: does not outweigh every real entry.
NOISE_FLOOR = 1e-10


def entry_scale(peak: np.ndarray) -> np.ndarray:
    """The scale of each entry for the fits: its peak magnitude, at least :data:`NOISE_FLOOR` times the largest."""
    top = float(np.max(peak)) if peak.size else 0.0
    floor = NOISE_FLOOR * top if top > 0 else 1.0
    return np.maximum(peak, floor)


def lag_basis(k: np.ndarray, terms: Sequence[int], betas: Sequence[float] | np.ndarray) -> np.ndarray:
    """The complex basis ``[(ik)^t for t in terms] + [ik / (ik + beta) for beta in betas]``, (K, P)."""
    p = 1j * np.asarray(k, dtype=float)
    cols = [p**t for t in terms] + [p / (p + b) for b in betas]
    return np.stack(cols, axis=1) if cols else np.zeros((p.size, 0), dtype=complex)


def linear_fit(basis: np.ndarray, y: np.ndarray, w: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Real coefficients ``c`` minimising ``sum_k w_k^2 |basis c - y|^2`` for every column of ``y``.

    Returns ``(c, residual)`` with ``c`` (P, N) and the stacked real residual (2K, N).
    """
    wk = np.ones(basis.shape[0]) if w is None else w
    A = np.vstack([basis.real, basis.imag]) * np.concatenate([wk, wk])[:, None]
    Y = np.vstack([y.real, y.imag]) * np.concatenate([wk, wk])[:, None]
    if A.shape[1] == 0:
        return np.zeros((0, y.shape[1])), Y
    c, *_ = np.linalg.lstsq(A, Y, rcond=None)
    return c, Y - A @ c


def _starts(k: np.ndarray, n: int) -> list[np.ndarray]:
    kp = np.unique(k[k > 0])
    lo, hi = kp[0], kp[-1]
    base = np.geomspace(max(lo, hi * 1e-3), hi, n) if n > 1 else np.array([np.sqrt(lo * hi)])
    return [base, base / 3.0, base * 3.0, np.geomspace(lo, hi / 3.0, n) if n > 1 else base / 10.0]


def optimise_roots(k: np.ndarray, y: np.ndarray, n: int, terms: Sequence[int],
                   w: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Lag coefficients ``beta`` (n, ascending) and the linear coefficients (P, N) of the best fit.

    The columns of ``y`` are scaled to unit peak magnitude for the search (every entry above
    the rounding-noise floor of :func:`entry_scale`
    weighs the same, whatever its size); the returned coefficients fit the unscaled data.
    """
    from scipy.optimize import least_squares

    scale = entry_scale(np.abs(y).max(axis=0))
    ys = y / scale
    kp = k[k > 0]
    bounds = (np.log(kp.min() * 1e-2), np.log(kp.max() * 1e2))

    def resid(logb: np.ndarray) -> np.ndarray:
        _, r = linear_fit(lag_basis(k, terms, np.exp(logb)), ys, w)
        return r.ravel()

    best: tuple[float, np.ndarray] | None = None
    for x0 in _starts(k, n):
        x0 = np.clip(np.log(x0), bounds[0] + 1e-9, bounds[1] - 1e-9)
        sol = least_squares(resid, x0, bounds=bounds, xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=400)
        cost = float(sol.cost)
        if best is None or cost < best[0]:
            best = (cost, np.sort(np.exp(sol.x)))
    assert best is not None
    betas = best[1]
    coef, _ = linear_fit(lag_basis(k, terms, betas), y, w)
    return betas, coef


def entry_errors(fitted: np.ndarray, data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per entry: the relative RMS error ``||fit - data|| / ||data||`` over ``k`` (the absolute
    RMS error where the data are zero) and the largest absolute error. Arrays (K, m, m) in."""
    diff = np.abs(fitted - data)
    rms = np.sqrt(np.mean(diff**2, axis=0))
    norm = np.sqrt(np.mean(np.abs(data) ** 2, axis=0))
    rel = np.where(norm > 0, rms / np.where(norm > 0, norm, 1.0), rms)
    return rel, diff.max(axis=0)
