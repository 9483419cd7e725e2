"""Karpel's minimum-state fit (M. Karpel, "Design for active flutter suppression and gust
alleviation using state-space aeroelastic modeling", J. Aircraft 19(3), 1982, 221-227).

``Q(p) ~ sum_t Q_t p^t + D (p I + diag(beta))^-1 E p`` with ``D`` m x n and ``E`` n x m:
for fixed ``E`` every row of ``[Q_t, D]`` is a linear least-squares problem, for fixed ``D``
every column of ``[Q_t, E]``; the two alternate until the residual stops falling, and the
``beta`` are refined by variable projection over that alternation.

Holds: :func:`fit_minimum_state`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ._fit import entry_scale, lag_basis

__all__ = ["fit_minimum_state"]

_SWEEPS = 60


def _solve(A: np.ndarray, y: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real least squares of complex equations ``A x = y`` weighted by ``w`` (per equation);
    the solution and the weighted real residual."""
    Ar = np.vstack([A.real, A.imag]) * np.concatenate([w, w])[:, None]
    yr = np.concatenate([y.real, y.imag]) * np.concatenate([w, w])
    x, *_ = np.linalg.lstsq(Ar, yr, rcond=None)
    return x, yr - Ar @ x


def _alternate(k: np.ndarray, q: np.ndarray, betas: np.ndarray, terms: Sequence[int], D: np.ndarray,
               E: np.ndarray, wt: np.ndarray) -> tuple[dict[int, np.ndarray], np.ndarray, np.ndarray, np.ndarray]:
    """Alternating least squares from ``(D, E)``; returns the polynomial terms, D, E and the
    weighted residual vector of the last sweep."""
    K, m, _ = q.shape
    n, T = betas.size, len(terms)
    P = lag_basis(k, terms, ())  # (K, T)
    L = lag_basis(k, (), betas)  # (K, n)
    cost_old = np.inf
    poly = np.zeros((T, m, m))
    resid = np.zeros(0)
    for _ in range(_SWEEPS):
        parts = []
        for r in range(m):  # rows: unknowns Q_t[r, :] (T m) and D[r, :] (n)
            A = np.zeros((K, m, T * m + n), dtype=complex)
            for c in range(m):
                A[:, c, [t * m + c for t in range(T)]] = P
                A[:, c, T * m:] = L * E[:, c]
            x, _ = _solve(A.reshape(K * m, -1), q[:, r, :].reshape(-1), wt[:, r, :].reshape(-1))
            poly[:, r, :] = x[:T * m].reshape(T, m)
            D[r] = x[T * m:]
        for c in range(m):  # columns: unknowns Q_t[:, c] (T m) and E[:, c] (n)
            A = np.zeros((K, m, T * m + n), dtype=complex)
            for r in range(m):
                A[:, r, [t * m + r for t in range(T)]] = P
                A[:, r, T * m:] = L * D[r]
            x, res = _solve(A.reshape(K * m, -1), q[:, :, c].reshape(-1), wt[:, :, c].reshape(-1))
            poly[:, :, c] = x[:T * m].reshape(T, m)
            E[:, c] = x[T * m:]
            parts.append(res)
        resid = np.concatenate(parts)
        cost = float(resid @ resid)
        scale = np.linalg.norm(E, axis=1)
        scale[scale == 0] = 1.0
        E /= scale[:, None]
        D *= scale[None, :]
        if cost >= cost_old * (1 - 1e-10):
            break
        cost_old = cost
    return {t: poly[i].copy() for i, t in enumerate(terms)}, D, E, resid


def _start(full: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Rank-one parts ``u s v^T`` of the Roger lag coefficients: D = [u s], E = [v^T]."""
    m = full[0].shape[0]
    D = np.zeros((m, len(full)))
    E = np.zeros((len(full), m))
    for j, Dj in enumerate(full):
        u, s, vt = np.linalg.svd(Dj)
        D[:, j] = u[:, 0] * s[0]
        E[j] = vt[0]
    return D, E


def fit_minimum_state(k: np.ndarray, q: np.ndarray, betas: np.ndarray, terms: Sequence[int],
                      poly: dict[int, np.ndarray], full: Sequence[np.ndarray], w: np.ndarray | None,
                      optimise: bool) -> tuple[np.ndarray, dict[int, np.ndarray], list[Any]]:
    """The minimum-state fit started from a Roger fit (``full`` lag coefficients at ``betas``).

    Returns the lag coefficients, the polynomial terms and the lag items ``(E_j, F_j, beta_j)``
    (``E_j = d_j`` m x 1, ``F_j = e_j`` 1 x m) ready for :func:`wingrs.lags.as_lags`.
    """
    from scipy.optimize import least_squares

    del poly  # the alternation recomputes the polynomial terms
    inv = 1.0 / entry_scale(np.abs(q).max(axis=0))
    wk = np.ones(k.size) if w is None else w
    wt = wk[:, None, None] * inv[None, :, :]
    D0, E0 = _start(full)

    def run(b: np.ndarray) -> tuple[dict[int, np.ndarray], np.ndarray, np.ndarray, np.ndarray]:
        return _alternate(k, q, b, terms, D0.copy(), E0.copy(), wt)

    if optimise:
        kp = k[k > 0]
        bounds = (np.log(kp.min() * 1e-2), np.log(kp.max() * 1e2))
        x0 = np.clip(np.log(betas), bounds[0] + 1e-9, bounds[1] - 1e-9)

        def resid(logb: np.ndarray) -> np.ndarray:
            return run(np.exp(logb))[3]

        r0 = resid(x0)
        sol = least_squares(resid, x0, bounds=bounds, xtol=1e-10, ftol=1e-12, max_nfev=60)
        if sol.cost < 0.5 * float(r0 @ r0):
            betas = np.exp(sol.x)
    order = np.argsort(betas)
    betas = betas[order]
    D0, E0 = D0[:, order], E0[order]
    polyd, D, E, _ = run(betas)
    items = [(D[:, [j]], E[[j], :], float(b)) for j, b in enumerate(betas)]
    return betas, polyd, items
