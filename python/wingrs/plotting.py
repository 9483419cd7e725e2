"""Plotting helpers. matplotlib is imported only when a plot is drawn."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["get_axes", "plot_pole_sweep"]


def get_axes(ax: Any = None, **subplot_kw: Any) -> Any:
    """Return ``ax``, or a new Axes on a new figure."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(**subplot_kw)
    return ax


def plot_pole_sweep(sweep: Any, ax: Any = None, kind: str = "locus", **kwargs: Any) -> Any:
    """Draw a :class:`wingrs.model.PoleSweep` (see its ``plot`` method)."""
    ax = get_axes(ax)
    v = np.asarray(sweep.velocities)
    p = np.asarray(sweep.poles)
    if kind == "locus":
        vv = np.repeat(v[:, None], p.shape[1], axis=1)
        sc = ax.scatter(p.real.ravel(), p.imag.ravel(), c=vv.ravel(), s=kwargs.pop("s", 6),
                        cmap=kwargs.pop("cmap", "viridis"), **kwargs)
        ax.axvline(0.0, color="k", lw=0.8)
        ax.set_xlabel("real part (1/s)")
        ax.set_ylabel("imaginary part (rad/s)")
        ax.figure.colorbar(sc, ax=ax, label="air speed v")
    elif kind == "real":
        ax.plot(v, np.sort(p.real, axis=1), **kwargs)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel("air speed v")
        ax.set_ylabel("real part of poles (1/s)")
    else:
        from .errors import InputError

        raise InputError(f"`kind` must be 'locus' or 'real'; got {kind!r}")
    ax.grid(True, alpha=0.3)
    return ax
