"""The unsteady-aerodynamics and turbulence part of a model report: figure, tables and text (no computation).

Holds: :func:`unsteady_figures` (V-g and V-omega of the state space with lag states beside the p-k
method, on the same axes), :func:`unsteady_section` and :func:`unsteady_summary` (the flutter speeds of
both methods for the report's summary), :func:`unsteady_json`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...aero import FlutterDiagram
from ..document.blocks import Block, Cell, Figure, Paragraph, Section, Table, fmt
from ..document.figures import FigureSpec
from ..study.compute import ModelStudy
from .compute import UnsteadyStudy

__all__ = ["unsteady_figures", "unsteady_section", "unsteady_summary", "unsteady_json"]


def _freq_unit(s: ModelStudy) -> str:
    t = (getattr(s.model, "units", {}) or {}).get("time")
    return f"rad per {t}" if t and t != "s" else "rad/s"


def _speed_text(d: FlutterDiagram, unit: str, funit: str) -> str:
    b = d.flutter
    if b.found and b.speed is not None:
        return f"{fmt(b.speed, 5)} {unit} at {fmt(b.frequency or 0.0, 4)} {funit}"
    return f"none below {fmt(float(np.nanmax(d.speed)), 4)} {unit}"


def _draw_vg(fig: Any, s: ModelStudy, u: UnsteadyStudy, ss: FlutterDiagram) -> None:
    ax_g, ax_w = fig.subplots(1, 2)
    for j in range(ss.n_modes):
        c = f"C{j}"
        ax_g.plot(ss.speed[:, j], ss.g[:, j], color=c, lw=1.4, label=f"state space, mode {j + 1}")
        ax_w.plot(ss.speed[:, j], ss.frequency[:, j], color=c, lw=1.4, label=f"state space, mode {j + 1}")
    for d, mark, name in ((u.pk, "o", "p-k, same aerodynamics"), (u.exact, "x", f"p-k, {u.exact_label}")):
        if d is None:
            continue
        step = max(1, d.speed.shape[0] // 20)  # every marker would hide the lines
        for j in range(d.n_modes):
            lab = name if j == 0 else None
            ax_g.plot(d.speed[::step, j], d.g[::step, j], mark, ms=4, mfc="none", color="0.25", label=lab)
            ax_w.plot(d.speed[::step, j], d.frequency[::step, j], mark, ms=4, mfc="none", color="0.25", label=lab)
    ax_g.axhline(0.0, color="k", lw=0.8)
    for ax, d in ((ax_g, ss), (ax_w, ss)):
        if d.flutter.found and d.flutter.speed is not None:
            ax.axvline(d.flutter.speed, color="C3", ls="--", lw=0.8)
    speed = f"air speed v ({s.settings.units.speed})"
    ax_g.set(xlabel=speed, ylabel="damping g = 2 Re p / Im p (dimensionless)", title="V-g")
    ax_w.set(xlabel=speed, ylabel=f"frequency Im p ({_freq_unit(s)})", title="V-omega")
    g = ss.g[np.isfinite(ss.g)]
    if g.size:
        ax_g.set_ylim(max(-1.0, float(g.min()) - 0.05), min(0.5, float(g.max()) + 0.05))
    for ax in (ax_g, ax_w):
        ax.grid(True, alpha=0.3)
    ax_g.legend(fontsize="x-small", loc="lower left")


def unsteady_figures(s: ModelStudy, u: UnsteadyStudy, prefix: str = "U") -> dict[str, FigureSpec]:
    """The figure of the unsteady part.

    Parameters
    ----------
    s : ModelStudy
    u : UnsteadyStudy
    prefix : str, optional
        Figure-key prefix.

    Returns
    -------
    dict
    """
    ss = u.state_space
    if ss is None:
        return {}
    key = f"{prefix}.1"
    title = ("Damping and frequency against speed: the state space with its aerodynamic lag states (lines) and the "
             "p-k method (markers) on the same axes; the dashed line is the state-space flutter speed")
    return {key: FigureSpec(key, title, lambda fig: _draw_vg(fig, s, u, ss), size=(9.0, 3.8))}


def _flutter_rows(s: ModelStudy, u: UnsteadyStudy, ss: FlutterDiagram) -> list[list[Cell]]:
    unit = s.settings.units.speed
    ref = ss.flutter.speed
    rows: list[list[Cell]] = []
    for name, d in (("state space with lag states (eigenvalues)", ss),
                    ("p-k method, the model's own aerodynamic terms at s = i k v / b", u.pk),
                    (f"p-k method, {u.exact_label}", u.exact)):
        if d is None:
            continue
        b = d.flutter
        diff = (f"{fmt(100 * (b.speed - ref) / ref, 3)} %" if b.found and b.speed is not None and ref else "")
        rows.append([name, (f"{fmt(b.speed, 6)} {unit}" if b.found and b.speed is not None else
                            f"none below {fmt(float(np.nanmax(d.speed)), 4)} {unit}"),
                     fmt(b.frequency, 5) if b.found and b.frequency is not None else "", diff])
    return rows


def _gust_blocks(s: ModelStudy, u: UnsteadyStudy) -> list[Block]:
    t = u.turbulence
    if t is None:
        return [Paragraph("No gust input was given with this model, so there is no turbulence comparison. Add a "
                          "[gust] table to the model file (force = the m gust forces per unit gust angle of attack "
                          "per v^2, sigma_w, L_w; `wingrs init` writes an example, the format is in "
                          "wingrs.modelfile), or pass turbulence=wingrs.report.Turbulence(...) to "
                          "wingrs.report.model_report.")]
    units = s.settings.units
    length = (getattr(s.model, "units", {}) or {}).get("length", "model length units")
    head = ["system", f"speed ({units.speed})", "spectrum", "RMS of the outputs", "RMS of w_g (check)"]
    rows: list[list[Cell]] = []
    for r in u.gust:
        val = ", ".join(f"{o} {fmt(x, 4)}" for o, x in zip(r.outputs, r.rms, strict=True)) if r.stable \
            else "not asymptotically stable (unstable or marginal): no stationary response"
        rows.append([r.system, fmt(r.v, 4), r.spectrum, val, fmt(r.w_g_rms, 5) if r.stable else ""])
    text = (f"Vertical gust of intensity sigma_w = {fmt(t.sigma_w, 4)} ({units.speed}) and scale length L_w = "
            f"{fmt(t.L_w, 4)} ({length}; {t.form} convention), shaped from white noise by the Dryden filter and by the "
            "third-order rational approximation of the von Karman spectrum, driving the model's force inputs "
            "through the given gust loads (force disturbances of each closed loop). Every RMS is the stationary "
            "value from the Lyapunov equation of the loop with the filter appended (exact for the linear model). "
            "The last column is the RMS of w_g from the same equation: sigma_w for Dryden; the von Karman "
            "approximation keeps slightly less variance than its exact spectrum.")
    return [Paragraph(text), Table(head, rows, css="gust")]


def unsteady_section(s: ModelStudy, u: UnsteadyStudy, specs: dict[str, FigureSpec], prefix: str = "U") -> Section:
    """The section: flutter speeds of both methods, the V-g / V-omega figure, the turbulence comparison.

    Parameters
    ----------
    s : ModelStudy
    u : UnsteadyStudy
    specs : dict
        :func:`unsteady_figures` of the same study.
    prefix : str, optional
        Figure-key prefix.

    Returns
    -------
    Section
    """
    gust = Section("Turbulence: Dryden against von Karman", _gust_blocks(s, u), anchor="turbulence")
    if u.state_space is None or u.pk is None:
        return gust
    intro = Paragraph(f"The model has {u.lags} aerodynamic lag term(s), realised as lag states whose poles scale "
                      "with speed. The flutter speed is found twice: from the eigenvalues of the state space with "
                      "the lag states, and by the p-k method, which iterates p on the aerodynamic terms evaluated "
                      "at harmonic motion; on the same aerodynamics the two agree at the crossing.")
    flutter = Table(["method", "flutter speed", f"frequency at flutter ({_freq_unit(s)})", "against the state space"],
                    _flutter_rows(s, u, u.state_space))
    key = f"{prefix}.1"
    return Section("Unsteady aerodynamics: state space and p-k", [intro, flutter, Figure(specs[key], key)],
                   [gust], anchor="unsteady")


def unsteady_summary(s: ModelStudy, u: UnsteadyStudy) -> Paragraph:
    """One paragraph for the report's summary: the flutter speeds of both methods (or the turbulence)."""
    unit, funit = s.settings.units.speed, _freq_unit(s)
    if u.state_space is None or u.pk is None:
        t = u.turbulence
        what = "" if t is None else f" (sigma_w = {fmt(t.sigma_w, 4)} {unit}, L_w = {fmt(t.L_w, 4)})"
        return Paragraph(f"Turbulence{what}: the stationary RMS response of the open loop and of each design under "
                         "Dryden and von Karman gusts is in the turbulence section.")
    parts = [f"state space with lag states {_speed_text(u.state_space, unit, funit)}",
             f"p-k on the same aerodynamics {_speed_text(u.pk, unit, funit)}"]
    if u.exact is not None:
        parts.append(f"p-k with {u.exact_label} {_speed_text(u.exact, unit, funit)}")
    return Paragraph(f"Unsteady aerodynamics ({u.lags} lag terms), flutter: " + "; ".join(parts) + ".")


def unsteady_json(u: UnsteadyStudy) -> dict[str, Any]:
    """The numbers of the unsteady part for ``report.json``."""
    return {"lags": u.lags,
            "flutter_state_space": None if u.state_space is None else u.state_space.flutter.speed,
            "flutter_pk": None if u.pk is None else u.pk.flutter.speed,
            "flutter_pk_exact": None if u.exact is None else u.exact.flutter.speed,
            "gust": [{"system": r.system, "v": r.v, "spectrum": r.spectrum, "stable": r.stable,
                      "rms": dict(zip(r.outputs, r.rms.tolist(), strict=True)), "w_g_rms": r.w_g_rms}
                     for r in u.gust]}
