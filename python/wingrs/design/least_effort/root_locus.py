"""The inner-loop root locus ``Delta(s) + b0 (s + x) = 0`` (equation 4.9, figures 4.5 and 4.6).

Holds: :class:`RootLocus` and :func:`root_locus` (branches tracked over gains),
:class:`LocusBranch` and :func:`locus_branches` (the oscillatory branches, numbered), and
:func:`gain_for_damping` (the gain at which a chosen branch reaches a damping ratio).

Branch numbering (the rule ``branch=`` follows everywhere): the branches that start at an
oscillatory open-loop pole (positive imaginary part; its conjugate mirrors it) are numbered
from 0 in order of increasing open-loop damping ratio, so branch 0 starts at the least damped
pole pair. A branch can also be named by the open-loop pole it starts from (a complex number;
the nearest pole is taken).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._equality import ValueEquality
from ..._validation import as_positive, as_real, as_real_array
from ...errors import DesignError, InputError
from ...lti import damping

__all__ = ["RootLocus", "root_locus", "LocusBranch", "locus_branches", "gain_for_damping"]


@dataclass(frozen=True, eq=False)
class LocusBranch(ValueEquality):
    """One oscillatory branch of the inner-loop root locus.

    Attributes
    ----------
    index : int
        Its number (0: the least damped open-loop pole pair).
    pole : complex
        The open-loop pole it starts from (upper half plane).
    wn, zeta : float
        Natural frequency and damping ratio of that pole.
    """

    index: int
    pole: complex
    wn: float
    zeta: float


def locus_branches(den: Any) -> list[LocusBranch]:
    """The oscillatory branches of ``Delta(s) + b0 (s + x)``, least damped first.

    Parameters
    ----------
    den : array_like
        ``Delta(s)``, highest power first.

    Returns
    -------
    list of LocusBranch
        Empty when every root of ``Delta`` is real.
    """
    d = as_real_array(den, "den", ndim=1)
    if not np.any(d):
        raise InputError("`den` is the zero polynomial")
    p0 = np.roots(d)
    upper = p0[p0.imag > 1e-12 * max(1.0, float(np.abs(p0).max(initial=0.0)))]
    wn, zeta = damping(upper)
    order = np.lexsort((wn, zeta))
    return [LocusBranch(i, complex(upper[j]), float(wn[j]), float(zeta[j])) for i, j in enumerate(order)]


def _branch_pole(den: np.ndarray, branch: Any) -> complex:
    """The open-loop pole a ``branch`` argument names (None: branch 0)."""
    branches = locus_branches(den)
    if not branches:
        raise DesignError("Delta has no complex poles; there is no oscillatory branch")
    if branch is None:
        return branches[0].pole
    if isinstance(branch, (bool, np.bool_)):
        raise InputError(f"`branch` must be a branch number or an open-loop pole; got {branch!r}")
    if isinstance(branch, (int, np.integer)):
        if not 0 <= int(branch) < len(branches):
            raise InputError(f"`branch` must be between 0 and {len(branches) - 1} (the number of oscillatory "
                             f"branches is {len(branches)}, see locus_branches); got {branch}")
        return branches[int(branch)].pole
    try:
        pole = complex(branch)
    except (TypeError, ValueError):
        raise InputError(f"`branch` must be a branch number or an open-loop pole; got {branch!r}") from None
    if not np.isfinite(pole.real) or not np.isfinite(pole.imag):
        raise InputError(f"`branch` must be finite; got {branch!r}")
    return pole


@dataclass(frozen=True, eq=False)
class RootLocus(ValueEquality):
    """Roots of ``Delta(s) + b0 (s + x)`` over a range of gains (equation 4.9).

    Attributes
    ----------
    gains : ndarray, (G,)
    roots : ndarray, (G, deg Delta)
        Roots at each gain, tracked continuously from ``b0 -> 0``; column ``j`` starts at the
        ``j``-th root of ``Delta`` as ``numpy.roots`` orders them.
    den : ndarray
        ``Delta`` (highest power first).
    x : float
        Zero at ``s = -x``.
    selected : float or None
        A chosen gain (marked on the plot).
    """

    gains: np.ndarray
    roots: np.ndarray
    den: np.ndarray
    x: float
    selected: float | None = None

    def branches(self) -> list[LocusBranch]:
        """The oscillatory branches, numbered as ``branch=`` counts them (see :func:`locus_branches`)."""
        return locus_branches(self.den)

    def branch(self, branch: Any = None) -> np.ndarray:
        """The roots along one branch, shape (G,).

        Parameters
        ----------
        branch : int or complex, optional
            Branch number or starting pole (default 0, the least damped pair).
        """
        pole = _branch_pole(self.den, branch)
        start = int(np.argmin(np.abs(np.roots(self.den) - pole)))
        return self.roots[:, start].copy()

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw the branches, the open-loop poles (x), the zero (o) and the selected gain.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Axes to draw on.
        **kwargs
            Passed to ``ax.plot``.

        Returns
        -------
        matplotlib Axes
        """
        from ...plotting import plot_root_locus

        return plot_root_locus(self, ax=ax, **kwargs)


def char_poly(den: np.ndarray, x: float, b0: float) -> np.ndarray:
    """``Delta(s) + b0 (s + x)``, highest power first."""
    return np.polyadd(den, b0 * np.array([1.0, x]))


def _roots_of_all(den: np.ndarray, x: float, gains: np.ndarray) -> list[np.ndarray]:
    """``np.roots(char_poly(den, x, g))`` for every gain, with the eigenvalues of all the companion
    matrices in one call (the same matrices, so the same roots, as one ``np.roots`` per gain)."""
    polys = [char_poly(den, x, g) for g in gains]
    n = len(polys[0]) if polys else 0
    plain = n > 1 and all(len(p) == n and p[0] != 0 and p[-1] != 0 for p in polys)
    if not plain:  # leading or trailing zeros: np.roots' own handling
        return [np.roots(p) for p in polys]
    A = np.zeros((len(polys), n - 1, n - 1))
    idx = np.arange(n - 2)
    A[:, idx + 1, idx] = 1.0  # ones below the diagonal, as np.roots builds it
    for k, p in enumerate(polys):
        A[k, 0, :] = -p[1:] / p[0]
    w = np.linalg.eigvals(A)
    # np.roots gives real roots when a matrix's eigenvalues are all real
    return [wk.real if not np.any(wk.imag) else wk for wk in w]


def _track(den: np.ndarray, x: float, gains: np.ndarray) -> np.ndarray:
    prev = np.roots(den)
    out = np.empty((gains.size, prev.size), dtype=complex)
    for i, r in enumerate(_roots_of_all(den, x, gains)):
        # assign each previous root its nearest new root (greedy, unique; the first of equal distances)
        order = np.empty(prev.size, dtype=int)
        free = list(range(r.size))
        dist = np.abs(r[None, :] - prev[:, None]).tolist()
        for j in np.argsort(-np.abs(prev.imag)).tolist():
            row = dist[j]
            order[j] = free.pop(min(range(len(free)), key=lambda k: row[free[k]]))
        prev = r[order]
        out[i] = prev
    return out


def root_locus(den: Any, x: float, gains: Any = None, selected: float | None = None) -> RootLocus:
    """Closed-loop inner-loop poles, the roots of ``Delta(s) + b0 (s + x)``.

    Parameters
    ----------
    den : array_like
        ``Delta(s)``, highest power first.
    x : float
        Zero at ``s = -x``.
    gains : array_like, optional
        Gains ``b0`` (default: 400 log-spaced values over a range set by ``Delta``).
    selected : float, optional
        A gain to mark.

    Returns
    -------
    RootLocus
    """
    d = as_real_array(den, "den", ndim=1)
    xv = as_real(x, "x")
    if gains is None:
        scale = (abs(d[-1]) if d[-1] != 0 else float(np.max(np.abs(d)))) / max(abs(xv), 1.0)
        gains = np.logspace(np.log10(scale) - 6, np.log10(scale) + 3, 400)
    g = as_real_array(gains, "gains", ndim=1)
    if np.any(g < 0):
        raise InputError("`gains` must be >= 0")
    return RootLocus(g, _track(d, xv, g), d, xv, selected)


def gain_for_damping(den: Any, x: float, zeta: float, branch: Any = None, gain_max: float | None = None) -> float:
    """The smallest gain ``b0`` at which a branch of the root locus reaches damping ``zeta``.

    Parameters
    ----------
    den : array_like
        ``Delta(s)``, highest power first.
    x : float
        Zero at ``s = -x``.
    zeta : float
        Target damping ratio in (0, 1).
    branch : int or complex, optional
        Branch number (0: the least damped open-loop pole pair, the default; see
        :func:`locus_branches`) or the open-loop pole the branch starts from.
    gain_max : float, optional
        Largest gain searched (> 0).

    Returns
    -------
    float
        0 when the open-loop pole already has damping ``zeta`` or more.

    Raises
    ------
    DesignError
        If the branch never reaches ``zeta``.
    """
    from scipy.optimize import brentq

    d = as_real_array(den, "den", ndim=1)
    xv = as_real(x, "x")
    z = as_positive(zeta, "zeta")
    if z >= 1:
        raise InputError(f"`zeta` must be in (0, 1); got {z}")
    pole = _branch_pole(d, branch)
    p0 = np.roots(d)
    start = int(np.argmin(np.abs(p0 - pole)))
    gmax = as_positive(gain_max, "gain_max") if gain_max is not None else abs(d[-1]) / max(abs(xv), 1e-3) * 1e4
    gains = np.concatenate([[0.0], np.logspace(np.log10(gmax) - 10, np.log10(gmax), 3000)])
    tr = _track(d, xv, gains)[:, start]
    zs = damping(tr)[1]
    zs = np.where(np.abs(tr.imag) > 1e-12, zs, np.nan)  # damping of a branch on the real axis: undefined
    above = np.flatnonzero(zs >= z)
    if above.size and above[0] == 0:
        return 0.0  # the open-loop pole already has this damping
    if above.size == 0:
        raise DesignError(f"the branch from the pole {complex(p0[start]):.4g} does not reach damping {z} "
                          f"(largest {np.nanmax(zs):.4g} for gains up to {gmax:.3g})")
    i = int(above[0])
    lo, hi = gains[i - 1], gains[i]

    def f(g: float) -> float:
        r = np.roots(char_poly(d, xv, g))
        near = r[np.argmin(np.abs(r - tr[i]))]
        return float(damping(np.array([near]))[1][0] - z)

    return float(brentq(f, lo, hi, xtol=1e-12 * hi, rtol=1e-14))
