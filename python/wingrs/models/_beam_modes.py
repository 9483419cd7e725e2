"""The assumed modes of a cantilevered beam wing and the quadrature that integrates over its span.

Bending: the clamped-free Euler-Bernoulli eigenfunctions
``phi_i(eta) = cosh(beta_i eta) - cos(beta_i eta) - sigma_i (sinh(beta_i eta) - sin(beta_i eta))``,
``cos beta_i cosh beta_i = -1``, ``sigma_i = (cosh beta_i + cos beta_i) / (sinh beta_i + sin beta_i)``
(normalised: the integral of ``phi_i^2`` over ``0 <= eta <= 1`` is 1). The hyperbolic terms are
evaluated in the form ``((1 - sigma) e^x + (1 + sigma) e^-x) / 2`` with ``1 - sigma`` computed
without cancellation, so high modes keep full precision. Torsion: the clamped-free shaft modes
``theta_j(eta) = sqrt(2) sin((2 j - 1) pi eta / 2)``. ``eta = y / L`` is the spanwise station over
the semi-span ``L``.

Holds: :func:`bending_roots`, :func:`bending_modes`, :func:`torsion_modes`, :func:`span_quadrature`.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["bending_roots", "bending_modes", "torsion_modes", "span_quadrature"]


@functools.lru_cache(maxsize=64)
def bending_roots(n: int) -> tuple[float, ...]:
    """The first ``n`` roots of ``cos x cosh x = -1`` (1.8751, 4.6941, 7.8548, ...)."""
    from scipy.optimize import brentq

    out = []
    for i in range(n):
        guess = (2 * i + 1) * np.pi / 2
        # cos x cosh x + 1 = 0  <=>  cos x + 1 / cosh x = 0 (bounded form for large x)
        out.append(float(brentq(lambda x: np.cos(x) + 1.0 / np.cosh(x), guess - 1.0 if i else 1.0, guess + 1.0,
                                xtol=1e-15, rtol=1e-15)))
    return tuple(out)


def bending_modes(eta: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``phi_i(eta)`` and ``phi_i''(eta)`` (derivatives in ``eta``), each (n, len(eta)).

    Parameters
    ----------
    eta : ndarray
        Stations ``0 <= eta <= 1``.
    n : int
        Number of modes.
    """
    eta = np.asarray(eta, dtype=float)
    phi = np.empty((n, eta.size))
    d2 = np.empty((n, eta.size))
    for i, beta in enumerate(bending_roots(n)):
        # sigma = (cosh b + cos b) / (sinh b + sin b); 1 - sigma = (sin b - cos b - e^-b) / (sinh b + sin b)
        em = np.exp(-beta)
        den = 0.5 * (1.0 - em * em) + np.sin(beta) * em  # (sinh b + sin b) e^-b
        one_minus = (np.sin(beta) - np.cos(beta) - em) * em / den
        sigma = 1.0 - one_minus
        x = beta * eta
        # (1 - sigma) e^x = one_minus e^x, written as ((sin - cos - e^-b) e^-b / den) e^x: e^(x - b) is bounded
        grow = (np.sin(beta) - np.cos(beta) - em) * np.exp(x - beta) / den
        decay = (1.0 + sigma) * np.exp(-x)
        hyp_c = 0.5 * (grow + decay)  # cosh x - sigma sinh x
        phi[i] = hyp_c - np.cos(x) + sigma * np.sin(x)
        d2[i] = beta**2 * (hyp_c + np.cos(x) - sigma * np.sin(x))
    return phi, d2


def torsion_modes(eta: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``theta_j(eta)`` and ``theta_j'(eta)`` (derivative in ``eta``), each (n, len(eta)).

    Parameters
    ----------
    eta : ndarray
        Stations ``0 <= eta <= 1``.
    n : int
        Number of modes.
    """
    eta = np.asarray(eta, dtype=float)
    g = (2 * np.arange(1, n + 1) - 1)[:, None] * np.pi / 2
    return np.sqrt(2.0) * np.sin(g * eta), np.sqrt(2.0) * g * np.cos(g * eta)


def span_quadrature(breaks: np.ndarray, points: int) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre nodes and weights over ``[breaks[0], breaks[-1]]``.

    Each interval between consecutive ``breaks`` gets at least 4 nodes and a share of ``points``
    proportional to its length, so piecewise-linear spanwise properties are integrated without a
    kink inside an interval.

    Parameters
    ----------
    breaks : ndarray
        Increasing interval ends.
    points : int
        About the total number of nodes.
    """
    span = breaks[-1] - breaks[0]
    nodes, weights = [], []
    for lo, hi in zip(breaks[:-1], breaks[1:], strict=True):
        q = max(4, int(np.ceil(points * (hi - lo) / span)))
        x, w = np.polynomial.legendre.leggauss(q)
        nodes.append(lo + (x + 1.0) * (hi - lo) / 2.0)
        weights.append(w * (hi - lo) / 2.0)
    return np.concatenate(nodes), np.concatenate(weights)
