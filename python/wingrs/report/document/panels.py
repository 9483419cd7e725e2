"""Figure panels both reports draw: time axes, root-locus and Gershgorin-band panels.

Holds: :func:`time_axes`, :func:`root_locus_panels`, :func:`gershgorin_panels`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["time_axes", "root_locus_panels", "gershgorin_panels", "TIME"]

#: The label of every time axis.
TIME = "time (s)"


def time_axes(axes: Any, start: float | None = None) -> None:
    """End the time axes of a figure's panels where the curves do, and label them on the bottom row.

    Without margins the ticks fall on round times (0, 1, ... 5 s), and fewer of them fit the axis.

    Parameters
    ----------
    axes : 2-D array of matplotlib Axes
        The panels (rows, columns); their x axes are time.
    start : float, optional
        Where the axes begin (default: where the earliest curve does).
    """
    grid = np.atleast_2d(np.asarray(axes, dtype=object))
    lo = min(ax.dataLim.x0 for ax in grid.flat) if start is None else start
    hi = max(ax.dataLim.x1 for ax in grid.flat)
    for ax in grid.flat:
        ax.set_xlim(lo, hi)
    for ax in grid[-1]:
        ax.set_xlabel(TIME)


def root_locus_panels(fig: Any, rl: Any, zeta: float | None, title: str) -> None:
    """A root locus framed on the poles and zeros that matter, with the far field beside it.

    Parameters
    ----------
    fig : matplotlib Figure
    rl : RootLocus
    zeta : float or None
        A damping ratio to draw as a line.
    title : str
    """
    ax1, ax2 = fig.subplots(1, 2, gridspec_kw={"width_ratios": [2, 1]})
    rl.plot(ax=ax1)
    pts = np.concatenate([np.roots(rl.den), [-rl.x + 0j]])
    if rl.selected is not None:
        pts = np.concatenate([pts, np.roots(np.polyadd(rl.den, rl.selected * np.array([1.0, rl.x])))])
    span = max(np.abs(pts.real).max(), np.abs(pts.imag).max()) * 1.2
    ax1.set_xlim(min(pts.real.min() * 1.3, -1.0), max(pts.real.max() * 1.3, 0.1 * span))
    ax1.set_ylim(-span, span)
    if zeta is not None:
        r = np.linspace(0, span, 2)
        for sgn in (1, -1):
            ax1.plot(-r * zeta, sgn * r * np.sqrt(1 - zeta**2), "k--", lw=0.8,
                     label=f"damping {zeta:g}" if sgn == 1 else None)
        ax1.legend(fontsize="x-small", loc="lower left")
    ax1.set_title(f"{title}: near the poles", fontsize="small")
    rl.plot(ax=ax2)
    ax2.get_legend().remove()
    ax2.set_title("far field (all gains)", fontsize="small")


def gershgorin_panels(fig: Any, arr: Any, name: str, units: str, titles: Sequence[str]) -> None:
    """The diagonal elements of a Nyquist array with their Gershgorin row bands, one panel each.

    Parameters
    ----------
    fig : matplotlib Figure
    arr : NyquistArray
    name : str
        Element symbol (``"g"``, ``"q"``).
    units : str
        Unit of the elements.
    titles : sequence of str
        One title per panel.
    """
    from matplotlib.collections import LineCollection

    axes = fig.subplots(1, arr.size, squeeze=False)[0]
    th = np.linspace(0, 2 * np.pi, 64)
    circle = np.stack([np.cos(th), np.sin(th)], axis=1)
    idx = np.unique(np.linspace(0, arr.omega.size - 1, 60).astype(int))
    for i, ax in enumerate(axes):
        g = arr.diagonal(i)
        centres = np.stack([g[idx].real, g[idx].imag], axis=1)
        circles = centres[:, None, :] + arr.row_radius[idx, i][:, None, None] * circle[None, :, :]
        ax.add_collection(LineCollection(list(circles), colors="C1", linewidths=0.5, alpha=0.6,
                                         label=f"row-{i + 1} Gershgorin bands"))
        e = f"{name}{i + 1}{i + 1}(jw)"
        ax.plot(g.real, g.imag, "C0", lw=1.3, label=e)
        ax.plot([0], [0], "k+", ms=10, label="origin")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="x-small", loc="best")
        ax.xaxis.set_major_locator(_ticks(5))
        ax.set_xlabel(f"Re {e} ({units})")
        ax.set_ylabel(f"Im {e} ({units})")
        ax.set_title(titles[i], fontsize="small")


def _ticks(n: int) -> Any:
    from matplotlib.ticker import MaxNLocator

    return MaxNLocator(n)
