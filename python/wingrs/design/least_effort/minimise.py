"""The least-effort gain ratios of an m x m plant (any m >= 2), by the analytic gradient of J.

Holds: :class:`EffortMinimum` and :func:`minimise_effort`.

``J(k)`` (see :mod:`.effort`) is a ratio of quartic forms, so it depends only on the
direction of ``k``: the search runs over directions. It evaluates ``J`` on a cover of the
half-sphere of directions (a Fibonacci lattice for m = 3, an even grid of angles for m = 2,
seeded Gaussian directions for m >= 4), takes the ``starts`` lowest points that lie apart
from each other, and descends from each by BFGS on ``log J`` with its exact gradient, in the
chart ``k_j = 1`` of the largest entry (switching chart when another entry grows larger).
The minimisers are then written with ``k_1 = 1``. A minimum with ``k_1 = 0`` (``n`` infinite)
that no finite ratio matches is refused.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..._equality import ValueEquality
from ..._validation import as_int, as_positive, as_real
from ...errors import DesignError
from ...lti import TransferMatrix
from .effort import effort_parts, first_degree_numerator, log_effort

__all__ = ["EffortMinimum", "minimise_effort"]

_GOLDEN = np.pi * (3.0 - np.sqrt(5.0))


@dataclass(frozen=True, eq=False)
class EffortMinimum(ValueEquality):
    """The minimum of ``J(k)`` over ``k = [1, n_2, ..., n_m]`` for an m x m plant.

    Attributes
    ----------
    k : ndarray
        ``[1, n_2, ..., n_m]`` at the minimum.
    J : float
        The minimum value.
    starts : int
        Number of descents.
    candidates : ndarray
        Distinct local minima found, sorted by J (rows: n_2..n_m, then J).
    samples : int
        Directions evaluated to choose the starting points.
    b0 : float
        Scale used (J is proportional to ``b0^2``).
    """

    k: np.ndarray
    J: float
    starts: int
    candidates: np.ndarray
    samples: int = 0
    b0: float = 1.0

    @property
    def J_opt(self) -> float:
        """The minimum value (as :attr:`EffortIndex.J_opt`)."""
        return self.J


def _directions(m: int, count: int, rng: np.random.Generator) -> np.ndarray:
    """Unit vectors covering the half-sphere of directions in R^m, plus the axes."""
    i = np.arange(count) + 0.5
    if m == 2:
        th = np.pi * i / count
        K = np.column_stack([np.cos(th), np.sin(th)])
    elif m == 3:
        z = i / count
        r = np.sqrt(1.0 - z * z)
        phi = _GOLDEN * i
        K = np.column_stack([r * np.cos(phi), r * np.sin(phi), z])
    else:
        K = np.vstack([rng.normal(size=(min(20_000, count - i), m)) for i in range(0, count, 20_000)])
        K /= np.linalg.norm(K, axis=1, keepdims=True)
    return np.vstack([np.eye(m), K])


def _spread_lowest(K: np.ndarray, vals: np.ndarray, count: int, cos_min: float = 0.995) -> list[np.ndarray]:
    """The ``count`` lowest finite points of ``K`` that are at least ``acos(cos_min)`` apart."""
    picked = np.empty((count, K.shape[1]))
    n = 0
    for idx in np.argsort(vals):
        if not np.isfinite(vals[idx]) or n == count:
            break
        k = K[idx]
        if n and np.max(np.abs(picked[:n] @ k)) > cos_min:
            continue
        picked[n] = k
        n += 1
    return list(picked[:n])


def _sampled_values(K: np.ndarray, D: np.ndarray, N1: np.ndarray, chunk: int = 20_000) -> np.ndarray:
    """``log J`` at every row of ``K``, in chunks (no single long call: Ctrl-C is seen at once)."""
    out = np.empty(K.shape[0])
    for i in range(0, K.shape[0], chunk):
        out[i:i + chunk] = log_effort(K[i:i + chunk], D, N1)
    return out


def _descend(k0: np.ndarray, D: np.ndarray, N1: np.ndarray, charts: int = 6) -> tuple[np.ndarray, float]:
    """BFGS on ``log J`` from the direction ``k0``; returns the direction (unit) and ``log J``."""
    from scipy.optimize import minimize

    k = k0 / np.linalg.norm(k0)
    val = float(log_effort(k[None, :], D, N1)[0])
    for _ in range(charts):
        j = int(np.argmax(np.abs(k)))
        base = k / k[j]
        free = np.delete(np.arange(k.size), j)

        def f(z: np.ndarray, j: int = j, free: np.ndarray = free) -> tuple[float, np.ndarray]:
            kk = np.insert(z, j, 1.0)
            v, g = log_effort(kk[None, :], D, N1, gradient=True)
            return float(v[0]), g[0, free]

        res = minimize(f, base[free], jac=True, method="BFGS", options={"gtol": 1e-11, "maxiter": 2000})
        if not np.isfinite(res.fun) or res.fun > val:
            break
        knew = np.insert(res.x, j, 1.0)
        k, val = knew / np.linalg.norm(knew), float(res.fun)
        if np.max(np.abs(res.x)) <= 1.0 + 1e-12:  # still the largest entry: converged in a valid chart
            break
    return k, val


def _distinct(found: list[tuple[np.ndarray, float]], tol: float = 1e-6) -> list[tuple[np.ndarray, float]]:
    out: list[tuple[np.ndarray, float]] = []
    for k, v in sorted(found, key=lambda t: t[1]):
        if all(abs(float(k @ q)) < 1.0 - tol for q, _ in out):
            out.append((k, v))
    return out


def minimise_effort(plant: TransferMatrix, x: float, b0: float = 1.0, *, starts: int = 25, seed: int = 0,
                    samples: int | None = None) -> EffortMinimum:
    """Minimise ``J(k) = |k|^2 |h(k)|^2`` over ``k = [1, n_2, ..., n_m]`` (any m >= 2).

    Parameters
    ----------
    plant : TransferMatrix
        m x m plant with a first-degree numerator.
    x : float
        Controller zero at ``s = -x``.
    b0 : float, optional
        Gain of ``b(s) = b0 (s + x)`` (scales ``J`` by ``b0^2``; the minimiser does not change).
    starts : int, optional
        Number of gradient descents, from the lowest well-separated sampled directions (>= 1).
    seed : int, optional
        Seed of the sampled directions for m >= 4 (m = 2, 3 use a fixed lattice).
    samples : int, optional
        Directions evaluated to choose the starts (default ``max(2000, 100 starts)``).

    Returns
    -------
    EffortMinimum

    Raises
    ------
    DesignError
        If the plant has fewer than two inputs, ``Q(k)`` is singular for every sampled ``k``,
        or ``J`` is smallest at ``k_1 = 0`` (no finite gain ratio).
    """
    N0, N1 = first_degree_numerator(plant)
    m = N0.shape[0]
    if m < 2:
        raise DesignError("least-effort design needs at least two inputs (`plant` is 1 x 1)")
    nst = as_int(starts, "starts", minimum=1, maximum=100_000)
    sd = as_int(seed, "seed", minimum=0)
    P = max(2000, 100 * nst) if samples is None else as_int(samples, "samples", minimum=1, maximum=10_000_000)
    xv = as_real(x, "x")
    scale = as_positive(b0, "b0")
    D, N = effort_parts(N0, N1, xv)
    K = _directions(m, P, np.random.default_rng(sd))
    vals = _sampled_values(K, D, N)
    picks = _spread_lowest(K, vals, nst)
    if not picks:
        raise DesignError("Q(k) is singular at every sampled direction k; the plant has no least-effort design")
    found = _distinct([_descend(k0, D, N) for k0 in picks])
    finite = [(k / k[0], v) for k, v in found if abs(k[0]) > 1e-9]
    if not finite:
        raise DesignError("J(k) is smallest where k_1 = 0 (the gain ratios are infinite); choose `n` explicitly")
    best_any = found[0][1]
    if finite[0][1] > best_any + 1e-9:
        raise DesignError(f"J(k) is smallest where k_1 = 0 (J = {scale**2 * np.exp(best_any):.6g}, the best "
                          f"finite ratio gives {scale**2 * np.exp(finite[0][1]):.6g}); choose `n` explicitly")
    cand = np.array([np.concatenate([k[1:], [scale**2 * np.exp(v)]]) for k, v in finite])
    return EffortMinimum(finite[0][0].copy(), float(cand[0, -1]), len(picks), cand, int(K.shape[0]), scale)
