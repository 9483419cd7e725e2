"""Figures of a model study (any wing): V-g and V-omega, poles, effort, margins and the Monte Carlo sweep.

Holds: :func:`study_figures`, the specs drawn from a :class:`~wingrs.report.study.compute.ModelStudy`;
labels carry the study's units.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

from ..document.figures import FigureSpec
from ..document.panels import gershgorin_panels, root_locus_panels, time_axes
from .compute import ModelStudy, vg_points

__all__ = ["study_figures"]


def _speed(s: ModelStudy) -> str:
    return f"air speed v ({s.settings.units.speed})"


def _vg(fig: Any, s: ModelStudy) -> None:
    sweeps = [("open loop", s.open_loop)] + [(f"closed loop: {k}", d.vg) for k, d in s.designs.items()]
    axes = fig.subplots(len(sweeps), 2, squeeze=False, sharex=True)
    v0, z0, w0 = vg_points(s.open_loop)
    for row, (name, sw) in enumerate(sweeps):
        v, z, w = vg_points(sw)
        for ax, y, y0, lab in ((axes[row, 0], z, z0, "damping ratio zeta (dimensionless)"),
                               (axes[row, 1], w, w0, "frequency |Im p| (rad/s)")):
            if row:
                ax.scatter(v0, y0, s=2, color="0.75", label="open loop")
            ax.scatter(v, y, s=3, color="C0" if row == 0 else "C1", label=name)
            ax.set_ylabel(lab, fontsize="x-small")
            ax.grid(True, alpha=0.3)
        if row:  # the open loop against this design's closed loop (both columns alike); row 0 is its title
            axes[row, 0].legend(fontsize="x-small", loc="best", markerscale=3)
        axes[row, 0].axhline(0.0, color="k", lw=0.8)
        axes[row, 0].set_ylim(max(-0.5, float(np.nanmin(z)) - 0.05), min(1.05, float(np.nanmax(z)) + 0.05))
        axes[row, 0].set_title(f"V-g: {name}", fontsize="small")
        axes[row, 1].set_title(f"V-omega: {name}", fontsize="small")
    for ax in axes[-1]:
        ax.set_xlabel(_speed(s))


def _poles(fig: Any, s: ModelStudy) -> None:
    ax1, ax2 = fig.subplots(1, 2)
    sw = s.open_loop
    vv = np.repeat(sw.velocities[:, None], sw.poles.shape[1], axis=1)
    sc = ax1.scatter(sw.poles.real.ravel(), sw.poles.imag.ravel(), c=vv.ravel(), s=3, cmap="viridis")
    ax1.axvline(0.0, color="k", lw=0.8)
    ax1.set_xlabel("real part (1/s)")
    ax1.set_ylabel("imaginary part (rad/s)")
    ax1.set_title("open-loop poles, coloured by speed", fontsize="small")
    fig.colorbar(sc, cax=ax1.inset_axes((1.03, 0.0, 0.04, 1.0)), label=_speed(s))
    ax2.plot(sw.velocities, sw.max_real, "k", lw=1.2, label="open loop")
    for k, d in s.designs.items():
        ax2.plot(d.vg.velocities, np.nanmax(d.vg.poles.real, axis=1), lw=1.0, label=k)
    for b, ls in ((s.flutter, "--"), (s.divergence, ":")):
        if b.found and b.speed is not None:
            ax2.axvline(b.speed, color="k", ls=ls, lw=0.8, label=f"open-loop {b.kind} {b.speed:.2f}")
    ax2.axhline(0.0, color="k", lw=0.6)
    ax2.set_ylim(-4, 4)
    ax2.set_xlabel(_speed(s))
    ax2.set_ylabel("largest real part of the poles (1/s)")
    ax2.set_title("stability against speed (design fixed)", fontsize="small")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    ax2.legend(fontsize="x-small")


def _steps(fig: Any, s: ModelStudy) -> None:
    designs = list(s.designs.values())
    d0 = designs[0]
    inputs = d0.steps.trace_keys or []
    ys = d0.loop.y_labels
    axes = fig.subplots(len(ys), len(inputs), squeeze=False, sharex=True)
    for i, y in enumerate(ys):
        for j, inp in enumerate(inputs):
            ax = axes[i, j]
            for d in designs:
                if inp in (d.steps.trace_keys or []):
                    ax.plot(d.steps.time, d.steps.channel(y, inp), lw=1.0, label=d.label)
            ax.set_title(f"{y} after a unit step on {inp}", fontsize="x-small")
            ax.set_ylabel(f"{y} ({s.settings.units.deflection})", fontsize="x-small")
            ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize="xx-small")  # every panel draws the designs in the same colours
    time_axes(axes)


def _force(fig: Any, s: ModelStudy) -> None:
    designs = list(s.designs.values())
    deltas = designs[0].loop.delta_labels
    axes = fig.subplots(1, len(deltas), squeeze=False)[0]
    lim = s.settings.units.force_limit
    for ax, dl in zip(axes, deltas, strict=True):
        for d in designs:
            for i in range(len(deltas)):
                ax.plot(d.steps.time, np.abs(d.steps.channel(f"f[{i}]", dl)), lw=1.0, ls="-" if i == 0 else "--",
                        label=f"{d.label}: |f[{i}]|")
        if lim is not None:
            ax.axhline(lim, color="k", lw=1.2, label=f"force limit {lim:g}")
        ax.set_yscale("log")
        ax.set_ylim(bottom=max(1e-3, ax.get_ylim()[0]))
        ax.set_ylabel(f"|force| ({s.settings.units.force})", fontsize="small")
        ax.set_title(f"actuator forces after a unit step on {dl}", fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize="xx-small", loc="best")  # the same curves in every panel
    time_axes(axes[None, :])


def _margins(fig: Any, s: ModelStudy) -> None:
    axes = fig.subplots(1, 2, sharey=True)
    for ax, where in zip(axes, ("input", "output"), strict=True):
        for d in s.designs.values():
            ax.plot(d.margin_speeds, d.margins_vs_speed[where], "o-", ms=3, lw=1.0, label=d.label)
        ax.set_xlabel(_speed(s))
        ax.set_title(f"at the plant {where}, up to each loop's flutter speed", fontsize="small")
        ax.set_ylim(0, 1.05)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("disk margin alpha = 1 / max sigma(S) (dimensionless)", fontsize="x-small")  # shared
    axes[0].legend(fontsize="x-small")  # the same designs in both panels


def _sweep(fig: Any, s: ModelStudy) -> None:
    ax1, ax2 = fig.subplots(1, 2)
    for k in s.designs:
        cells = [c for c in s.sweep if c.design == k and c.stable]
        v = np.array([c.v for c in cells])
        e = np.array([c.energy[0] for c in cells])
        h = np.array([c.energy[1] for c in cells])
        ax1.errorbar(v, e, yerr=h, fmt="o-", ms=3, capsize=3, label=k)
        sup = np.array([np.mean(c.suppression) for c in cells])
        ax2.plot(v, sup, "o-", ms=3, label=k)
    ax1.set_yscale("log")
    ax1.set_ylabel("mean E_u with 95 % interval (model units)", fontsize="small")
    ax1.set_title(f"control energy, {s.settings.runs} runs per point", fontsize="small")
    ax2.set_ylabel("mean steady-state suppression (%)", fontsize="small")
    ax2.set_title("disturbance suppression (design fixed)", fontsize="small")
    for ax in (ax1, ax2):
        ax.set_xlabel(_speed(s))
        ax.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize="x-small")  # the same designs in both panels


def _rl_drawer(rl: Any) -> Callable[[Any], None]:
    return lambda f: root_locus_panels(f, rl, None, f"x = {rl.x:g}")


def _gb_drawer(arr: Any) -> Callable[[Any], None]:
    return lambda f: gershgorin_panels(f, arr, "q", "model units",
                                       [f"row-{i + 1} Gershgorin bands" for i in range(arr.size)])


def study_figures(s: ModelStudy, prefix: str = "S") -> dict[str, FigureSpec]:
    """The figures of a model study, keyed ``<prefix>.<n>``."""
    n = len(s.designs)
    specs: list[tuple[str, Callable[[Any], None], tuple[float, float]]] = [
        ("Open-loop poles against speed, and the largest real part of the open- and closed-loop poles",
         lambda f: _poles(f, s), (10.0, 4.0)),
        ("Damping ratio and frequency of every oscillatory pole against speed (V-g and V-omega): the open loop "
         "and each design's closed loop, the design fixed", lambda f: _vg(f, s), (10.0, 2.6 * (n + 1))),
        ("Unit-step responses of every design at the design speed", lambda f: _steps(f, s), (11.0, 5.2)),
        ("Actuator forces after a unit disturbance step, against the force limit (log scale)",
         lambda f: _force(f, s), (10.0, 4.2)),
        ("Disk margins at the plant input and output against speed", lambda f: _margins(f, s), (10.0, 4.0)),
        ("Monte Carlo sweep over speeds: control energy with 95 % intervals and disturbance suppression",
         lambda f: _sweep(f, s), (10.0, 4.0)),
    ]
    for label, d in s.designs.items():
        rl = getattr(d.design, "root_locus", None)
        if rl is not None:
            specs.append((f"Root locus of the {label} design's inner loop, with its chosen gain", _rl_drawer(rl),
                          (9.5, 4.4)))
        arr = getattr(d.design, "array", None)
        if arr is not None:
            specs.append((f"Gershgorin row bands of the {label} design's precompensated plant", _gb_drawer(arr),
                          (9.5, 4.4)))
    out = {f"{prefix}.{i}": FigureSpec(f"{prefix}.{i}", t, dr, sz) for i, (t, dr, sz) in enumerate(specs, 1)}
    out[f"{prefix}.1"] = dataclasses.replace(out[f"{prefix}.1"], gaps=(1.9, 0.75))  # room for the colour bar
    return out
