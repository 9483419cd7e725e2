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


def plot_effort_index(J: Any, ax: Any = None, n: Any = None, **kwargs: Any) -> Any:
    """Draw ``J(n)`` with its minimisers and singular points (figures 4.7, 5.3)."""
    ax = get_axes(ax)
    if n is None:
        c = float(J.n_opt)
        n = np.linspace(c - 1.0, c + 1.0, 2001)
    n = np.asarray(n, dtype=float)
    vals = np.asarray(J(n), dtype=float)
    top = np.nanpercentile(vals[np.isfinite(vals)], 90) if np.any(np.isfinite(vals)) else 1.0
    vals = np.where(vals > 50 * top, np.nan, vals)
    ax.plot(n, vals, label=kwargs.pop("label", "J(n)"), **kwargs)
    for m in np.atleast_1d(J.minimisers):
        ax.plot([m], [J(m)], "o", color="C3")
        ax.annotate(f"n = {m:.4f}", (m, J(m)), textcoords="offset points", xytext=(5, 8))
    for s in np.atleast_1d(J.singular):
        if n.min() <= s <= n.max():
            ax.axvline(s, color="k", ls=":", lw=0.8)
    ax.set_xlabel("gain ratio n")
    ax.set_ylabel("J(n)")
    ax.grid(True, alpha=0.3)
    return ax


def plot_root_locus(rl: Any, ax: Any = None, **kwargs: Any) -> Any:
    """Draw a :class:`wingrs.design.RootLocus` (figures 4.5, 4.6)."""
    ax = get_axes(ax)
    r = np.asarray(rl.roots)
    for j in range(r.shape[1]):
        ax.plot(r[:, j].real, r[:, j].imag, lw=1.2, **kwargs)
    p0 = np.roots(rl.den)
    ax.plot(p0.real, p0.imag, "kx", ms=8, label="open-loop poles")
    ax.plot([-rl.x], [0.0], "ko", mfc="none", ms=8, label="zero")
    if rl.selected is not None:
        sel = np.roots(np.polyadd(rl.den, rl.selected * np.array([1.0, rl.x])))
        ax.plot(sel.real, sel.imag, "r^", ms=7, label=f"b0 = {rl.selected:.4g}")
    ax.axvline(0.0, color="k", lw=0.6)
    ax.set_xlabel("real part (1/s)")
    ax.set_ylabel("imaginary part (rad/s)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return ax
