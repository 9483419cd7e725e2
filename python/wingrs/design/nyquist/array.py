"""The Nyquist array of a square plant: elements, Gershgorin bands and diagonal dominance.

Holds: :func:`evaluate` (a plant at complex points), :func:`frequency_grid` (a grid that
resolves resonances), :class:`Dominance`, :class:`NyquistArray` (with its m x m plot and the
dominance plot) and :func:`nyquist_array`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._equality import ValueEquality
from ..._validation import as_int, as_matrix, as_positive, as_real_array, check_kwargs
from ...closedloop import ClosedLoop
from ...errors import InputError, SingularMatrixError
from ...lti import StateSpace, TransferMatrix, damping

__all__ = ["evaluate", "frequency_grid", "Dominance", "NyquistArray", "nyquist_array", "poles_of"]


def poles_of(plant: Any) -> np.ndarray:
    """The poles of a plant (none for an object that cannot say)."""
    if isinstance(plant, ClosedLoop):
        return plant.poles()
    if isinstance(plant, TransferMatrix):
        return plant.poles()
    if isinstance(plant, StateSpace):
        return plant.poles()
    if hasattr(plant, "poles"):
        return np.asarray(plant.poles())
    return np.zeros(0, dtype=complex)


def evaluate(plant: Any, s: Any) -> np.ndarray:
    """``G(s)`` of a square plant at complex points, shape (len(s), m, m).

    Accepts a :class:`~wingrs.TransferMatrix`, a :class:`~wingrs.StateSpace`, a
    :class:`~wingrs.ClosedLoop` or a python-control LTI system.
    """
    pts = np.atleast_1d(np.asarray(s, dtype=complex))
    if isinstance(plant, ClosedLoop):
        plant = plant.system
    if isinstance(plant, (TransferMatrix, StateSpace)):
        G = plant(pts)
        if G.ndim == 2:
            G = G[None]
    elif hasattr(plant, "ninputs") and callable(plant):  # python-control
        G = np.moveaxis(np.asarray(plant(pts)).reshape(plant.noutputs, plant.ninputs, pts.size), -1, 0)
    else:
        raise InputError(f"`plant` must be a TransferMatrix, StateSpace, ClosedLoop or python-control system; "
                         f"got {type(plant).__name__}")
    if G.shape[1] != G.shape[2]:
        raise InputError(f"the Nyquist array needs a square plant; got {G.shape[1]} x {G.shape[2]}")
    return G


def frequency_grid(plant: Any = None, w_min: float | None = None, w_max: float | None = None, n: int = 600,
                   refine: int = 400) -> np.ndarray:
    """A frequency grid that resolves the plant's resonances.

    Log-spaced points over ``[w_min, w_max]`` plus ``refine`` points packed
    around the natural frequency of every lightly damped pole (spacing a
    fraction of its half-power bandwidth ``2 zeta wn``).

    Parameters
    ----------
    plant : optional
        System whose poles guide the refinement and the default range.
    w_min, w_max : float, optional
        Range in rad/s (default: two decades around the poles).
    n : int, optional
        Log-spaced points.
    refine : int, optional
        Extra points per lightly damped pole.

    Returns
    -------
    ndarray
        Sorted, unique, positive frequencies.
    """
    npts = as_int(n, "n", minimum=2, maximum=10_000_000)
    nref = as_int(refine, "refine", minimum=0, maximum=10_000_000)
    poles = poles_of(plant) if plant is not None else np.zeros(0)
    wn, zeta = damping(poles) if poles.size else (np.zeros(0), np.zeros(0))
    wn_pos = wn[wn > 0]
    lo = as_positive(w_min, "w_min") if w_min is not None else (wn_pos.min() / 100 if wn_pos.size else 1e-2)
    hi = as_positive(w_max, "w_max") if w_max is not None else (wn_pos.max() * 100 if wn_pos.size else 1e3)
    if not lo < hi:
        raise InputError(f"the frequency range must satisfy 0 < w_min < w_max; got [{lo}, {hi}]")
    grid = [np.logspace(np.log10(lo), np.log10(hi), npts)]
    for w0, z in zip(wn, zeta, strict=True):
        if w0 > 0 and 0 < z < 0.5 and lo <= w0 <= hi:
            bw = max(2 * z * w0, 1e-6 * w0)
            grid.append(w0 + bw * np.linspace(-6, 6, nref))
    g = np.unique(np.concatenate(grid))
    return g[(g > 0) & (g >= lo) & (g <= hi)]


@dataclass(frozen=True, eq=False)
class Dominance(ValueEquality):
    """Diagonal-dominance verdict of one kind (row or column).

    Attributes
    ----------
    kind : str
        ``"row"`` or ``"column"``.
    dominant : bool
        No band contains the origin at any grid frequency (every ratio < 1).
    worst_index : int
        Diagonal element with the largest ratio.
    worst_frequency : float
        Where the largest ratio occurs (rad/s).
    max_ratio : float
        Largest ``radius / |q_ii|`` over elements and frequencies.
    margin : float
        ``1 - max_ratio`` (negative when not dominant).
    """

    kind: str
    dominant: bool
    worst_index: int
    worst_frequency: float
    max_ratio: float
    margin: float


@dataclass(frozen=True, eq=False)
class NyquistArray(ValueEquality):
    """Nyquist-array data of a square plant over frequency.

    Attributes
    ----------
    omega : ndarray, (T,)
        Frequencies (rad/s).
    G : ndarray, (T, m, m)
        Elements ``q_ij(j omega)`` (or of ``Q^-1`` for the inverse array).
    row_radius, col_radius : ndarray, (T, m)
        Gershgorin radii.
    row_ratio, col_ratio : ndarray, (T, m)
        Dominance ratios ``radius / |q_ii|``.
    inverse : bool
        Whether this is the inverse Nyquist array.
    label : str
        A name for plots.
    """

    omega: np.ndarray
    G: np.ndarray
    row_radius: np.ndarray
    col_radius: np.ndarray
    row_ratio: np.ndarray
    col_ratio: np.ndarray
    inverse: bool
    label: str = ""

    @property
    def size(self) -> int:
        """m."""
        return int(self.G.shape[1])

    def diagonal(self, i: int) -> np.ndarray:
        """``q_ii(j omega)``.

        Parameters
        ----------
        i : int
            Diagonal index.
        """
        return self.G[:, i, i]

    def dominance(self, kind: str = "row") -> Dominance:
        """Row or column dominance verdict with the worst frequency and margin.

        Parameters
        ----------
        kind : {"row", "column"}, optional
            Which bands.
        """
        if kind not in ("row", "column"):
            raise InputError(f"`kind` must be 'row' or 'column'; got {kind!r}")
        r = self.row_ratio if kind == "row" else self.col_ratio
        t, i = np.unravel_index(int(np.argmax(r)), r.shape)
        mx = float(r[t, i])
        return Dominance(kind, bool(mx < 1.0), int(i), float(self.omega[t]), mx, 1.0 - mx)

    @property
    def row_dominant(self) -> bool:
        """Row diagonal dominance over the grid."""
        return self.dominance("row").dominant

    @property
    def column_dominant(self) -> bool:
        """Column diagonal dominance over the grid."""
        return self.dominance("column").dominant

    def plot(self, axes: Any = None, bands: str = "row", circles: int = 40, **kwargs: Any) -> Any:
        """Draw the m x m array, with Gershgorin bands on the diagonal (figures 6.1, 6.2).

        Parameters
        ----------
        axes : array of matplotlib Axes, optional
            An m x m grid of axes (new figure if None).
        bands : {"row", "column", "none"}, optional
            Which bands to draw.
        circles : int, optional
            Number of band circles drawn per element.
        **kwargs
            Passed to the element curves.

        Returns
        -------
        ndarray of Axes
        """
        from ...plotting import plot_nyquist_array

        return plot_nyquist_array(self, axes=axes, bands=bands, circles=circles, **kwargs)

    def plot_dominance(self, ax: Any = None, **kwargs: Any) -> Any:
        """Dominance ratios against frequency (dominant while below 1).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Axes to draw on.
        **kwargs
            Passed to ``ax.semilogx``.

        Returns
        -------
        matplotlib Axes
        """
        from ...plotting import plot_dominance

        return plot_dominance(self, ax=ax, **kwargs)


def nyquist_array(plant: Any, omega: Any = None, *, precompensator: Any = None, inverse: bool = False,
                  label: str = "", **kwargs: Any) -> NyquistArray:
    """Elements, Gershgorin bands and dominance ratios of ``Q = G K`` on ``j omega``.

    Parameters
    ----------
    plant : TransferMatrix, StateSpace, ClosedLoop or python-control system
        Square plant ``G(s)``.
    omega : array_like, optional
        Positive frequencies (default: :func:`frequency_grid`).
    precompensator : array_like (m, m), optional
        Constant ``K``; the array is of ``Q = G K``.
    inverse : bool, optional
        Use ``Q^-1(j omega)`` (the inverse Nyquist array).
    label : str, optional
        Name for plots.
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    NyquistArray
    """
    check_kwargs("nyquist_array", kwargs)
    w = frequency_grid(plant) if omega is None else as_real_array(omega, "omega", ndim=1)
    if np.any(w <= 0):
        raise InputError("`omega` must be positive frequencies (rad/s)")
    G = evaluate(plant, 1j * w)
    m = G.shape[1]
    if precompensator is not None:
        K = as_matrix(precompensator, "precompensator", (m, m))
        G = G @ K
    if inverse:
        try:
            G = np.linalg.inv(G)
        except np.linalg.LinAlgError:
            raise SingularMatrixError("Q(j omega) is singular at some grid frequency; no inverse array") from None
    absG = np.abs(G)
    diag = np.abs(np.diagonal(G, axis1=1, axis2=2))
    row_r = absG.sum(axis=2) - diag
    col_r = absG.sum(axis=1) - diag
    with np.errstate(divide="ignore"):
        row_ratio = np.where(diag > 0, row_r / np.where(diag > 0, diag, 1), np.inf)
        col_ratio = np.where(diag > 0, col_r / np.where(diag > 0, diag, 1), np.inf)
    return NyquistArray(w, G, row_r, col_r, row_ratio, col_ratio, bool(inverse), label)


