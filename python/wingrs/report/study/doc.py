"""The sections of a model study: computed numbers turned into tables, text and figures (no computation).

Holds: :func:`study_sections` (open loop, each design and its gains, closed-loop
flutter, control effort, margins, the Monte Carlo sweep) and :func:`design_rows` (the
summary row of each design).
"""

from __future__ import annotations

import numpy as np

from ...analysis import DiskMargin
from ...model import StabilityBoundary
from ..document.blocks import Block, Cell, Figure, Matrix, Paragraph, Section, Table, fmt
from ..document.figures import FigureSpec
from .compute import DesignStudy, ModelStudy

__all__ = ["study_sections", "study_summary", "boundary_text", "effort_rows", "margin_rows"]



def _verdict_word(verdict: str) -> str:
    """A loop's verdict as the report writes it: unstable loops in capitals."""
    return "UNSTABLE" if verdict == "unstable" else verdict

def boundary_text(b: StabilityBoundary, unit: str) -> str:
    """A flutter or divergence speed, or why there is none."""
    if b.found and b.speed is not None:
        if b.kind == "divergence":
            return f"{fmt(b.speed, 5)} {unit}"
        if not b.frequency:
            return f"{fmt(b.speed, 5)} {unit} (a real pole crosses: divergence, not flutter)"
        return f"{fmt(b.speed, 5)} {unit} at {fmt(b.frequency, 4)} rad/s"
    if "already unstable" in b.reason:
        return "unstable already at the lowest speed searched (" + b.reason.split("(")[-1].rstrip(")") + ")"
    return f"none below {b.v_max:g} {unit}"


def _alpha(m: DiskMargin) -> str:
    return fmt(m.disk_margin, 3) if m.disk_margin > 0 else "n/a (unstable loop)"


def _fig(specs: dict[str, FigureSpec], key: str) -> Figure:
    return Figure(specs[key], key)


def _open_loop(s: ModelStudy, specs: dict[str, FigureSpec], prefix: str) -> Section:
    u = s.settings.units.speed
    rows: list[list[Cell]] = [["flutter speed (open loop)", boundary_text(s.flutter, u)],
                              ["divergence speed", boundary_text(s.divergence, u)]]
    return Section("Open loop against speed", [Table(["quantity", "value"], rows), _fig(specs, f"{prefix}.1"),
                                               _fig(specs, f"{prefix}.2")], anchor=f"{prefix}-open-loop")


def _gains(d: DesignStudy) -> Table:
    rows: list[list[Cell]] = [[name, Matrix(v)] for name, v in d.gains.items() if v.size <= 36]
    big = [f"{name} ({v.shape[0]} x {v.shape[-1]})" for name, v in d.gains.items() if v.size > 36]
    if big:
        rows.append(["(not shown)", ", ".join(big)])
    return Table(["gain", "value"], rows, css="gains")


def _designs(s: ModelStudy, specs: dict[str, FigureSpec], prefix: str) -> Section:
    u = s.settings.units
    sec = Section("Designs and their closed loops", [Paragraph(
        f"Every loop is closed on the {'reduced' if s.settings.reduced else 'full'} plant at the speed shown, "
        f"the design fixed at v = {s.settings.v_design:g} {u.speed}. Deflections in {u.deflection}, forces in "
        f"{u.force}.")], anchor=f"{prefix}-designs")
    head = ["design", "closed-loop poles", "least damping", "steady-state suppression (%)",
            f"closed-loop flutter speed ({u.speed})"]
    rows: list[list[Cell]] = []
    for d in s.designs.values():
        p = d.loop.poles()
        z = -p.real / np.abs(p)
        rows.append([d.label, f"{p.size} ({_verdict_word(d.loop.verdict())})", fmt(float(z.min()), 3),
                     " / ".join(fmt(x, 4) for x in d.suppression), boundary_text(d.flutter, u.speed)])
    sec.blocks.append(Table(head, rows))
    for d in s.designs.values():
        sec.children.append(Section(f"Gains: {d.label}", [_gains(d)], anchor=f"{prefix}-gains-{d.label}"))
    sec.blocks.append(_fig(specs, f"{prefix}.3"))
    for key, spec in specs.items():
        first, _, num = key.partition(".")
        if first == prefix and num.isdigit() and int(num) > 6:
            sec.blocks.append(Figure(spec, key))
    for label, why in s.skipped.items():
        sec.blocks.append(Paragraph(f"{label}: not evaluated ({why})."))
    return sec


def effort_rows(s: ModelStudy) -> list[list[Cell]]:
    """Peak and RMS force of each design: unit disturbance step and random disturbances at the design speed."""
    rows: list[list[Cell]] = []
    for d in s.designs.values():
        cell = next((c for c in s.sweep if c.design == d.label and c.v == s.settings.v_design), None)
        peak = cell.peak_f if cell is not None else None
        rms = cell.rms_f if cell is not None else None
        rows.append([d.label, fmt(float(d.effort.peak.max()), 4), fmt(float(d.effort.rms.max()), 4),
                     fmt(float(peak.max()), 4) if peak is not None else "n/a",
                     fmt(float(rms.max()), 4) if rms is not None else "n/a"])
    return rows


def margin_rows(s: ModelStudy) -> list[list[Cell]]:
    """Disk margins of each design at the design speed."""
    rows: list[list[Cell]] = []
    for d in s.designs.values():
        for where in ("input", "output"):
            m = d.margins[where]
            lo, hi = m.gain_margins
            if m.disk_margin <= 0:
                rows.append([d.label, f"plant {where}", "n/a (unstable loop)", "n/a", "n/a", "n/a", "n/a"])
                continue
            rows.append([d.label, f"plant {where}", fmt(m.disk_margin, 3), f"{fmt(lo, 3)} / +{fmt(hi, 3)}",
                         f"+- {fmt(m.phase_margin, 3)}", fmt(m.frequency, 4),
                         fmt(float(np.min(d.margins_vs_speed[where])), 3)])
    return rows


def _effort(s: ModelStudy, specs: dict[str, FigureSpec], prefix: str) -> Section:
    u = s.settings.units
    lim = (f"The force limit is {u.force_limit:g} {u.force} ({u.force_limit_text})." if u.force_limit is not None
           else "The model states no force limit.")
    head = ["design", f"peak |f|, unit step ({u.force})", f"RMS f, unit step ({u.force})",
            f"mean peak |f|, random ({u.force})", f"mean RMS f, random ({u.force})"]
    mhead = ["design", "where", "disk margin alpha", "gain margin (dB)", "phase margin (deg)", "at (rad/s)",
             "smallest alpha across speeds"]
    return Section("Control effort and robustness", [
        Paragraph(f"Largest actuator force over every channel: after a unit step on each disturbance channel "
                  f"(over {s.settings.t_step:g} s) and under the random disturbance ({s.settings.runs} runs) at the "
                  f"design speed. {lim}"),
        Table(head, effort_rows(s)), _fig(specs, f"{prefix}.4"),
        Paragraph("Disk margins from the sensitivities (wingrs.analysis.disk_margins): alpha = 1 / max sigma(S(jw)); "
                  "every loop tolerates simultaneous gain changes in [1/(1 + alpha), 1/(1 - alpha)] or phase changes "
                  "of +-2 arcsin(alpha/2). Input: S_i = (I + K G)^-1, output: S_o = (I + G K)^-1."),
        Table(mhead, margin_rows(s)), _fig(specs, f"{prefix}.5")], anchor=f"{prefix}-effort")


def _sweep(s: ModelStudy, specs: dict[str, FigureSpec], prefix: str) -> Section:
    u = s.settings.units
    head = ["design", f"v ({u.speed})", "stable", "mean E_u [95 % interval]", "suppression (%)",
            f"RMS y ({u.deflection})", f"mean peak |f| ({u.force})", "diverged runs"]
    rows: list[list[Cell]] = []
    for c in s.sweep:
        if not c.stable:
            rows.append([c.design, fmt(c.v, 4), "no", "not simulated (unstable)", "n/a", "n/a", "n/a", "n/a"])
            continue
        e, h = c.energy
        rows.append([c.design, fmt(c.v, 4), "yes", f"{fmt(e, 5)} [{fmt(e - h, 5)}, {fmt(e + h, 5)}]",
                     " / ".join(fmt(x, 4) for x in c.suppression), " / ".join(fmt(x, 3) for x in c.rms_y),
                     fmt(float(c.peak_f.max()), 4) if c.peak_f is not None else "n/a", f"{c.diverged} of {c.runs}"])
    return Section("Monte Carlo sweep over speeds", [
        Paragraph(f"Random disturbance: {s.settings.disturbance.describe()}. {s.settings.runs} runs per cell, the "
                  "same noise for every design and speed (seed " f"{s.settings.seed})."),
        Table(head, rows), _fig(specs, f"{prefix}.6")], anchor=f"{prefix}-sweep")


def study_summary(s: ModelStudy, skipped: dict[str, str] | None = None) -> Section:
    """The opening summary of a model report: the model, its boundaries and every design's headline numbers.

    Parameters
    ----------
    s : ModelStudy
    skipped : dict, optional
        Designs not made, with the reason.

    Returns
    -------
    Section
    """
    u = s.settings.units
    m = s.model
    head = ["design", "stable at the design speed", "suppression (%)", f"closed-loop flutter ({u.speed})",
            f"peak |f|, unit step ({u.force})", "disk margin in / out"]
    rows: list[list[Cell]] = [[d.label, {"stable": "yes", "marginal": "marginal"}.get(d.loop.verdict(), "NO"),
                               " / ".join(fmt(x, 4) for x in d.suppression), boundary_text(d.flutter, u.speed),
                               fmt(float(d.effort.peak.max()), 4),
                               f"{_alpha(d.margins['input'])} / {_alpha(d.margins['output'])}"]
                              for d in s.designs.values()]
    blocks: list[Block] = [
        Paragraph(f"Model: {m.name or 'wing model'}, m = {m.size} degrees of freedom; speeds in {u.speed}, deflections "
                  f"in {u.deflection}, forces in {u.force}. Open-loop flutter: {boundary_text(s.flutter, u.speed)}; "
                  f"divergence: {boundary_text(s.divergence, u.speed)}."),
        Table(head, rows)]
    for label, why in {**s.skipped, **(skipped or {})}.items():
        blocks.append(Paragraph(f"{label}: not designed or not evaluated ({why})."))
    return Section("Summary", blocks, anchor="summary")


def study_sections(s: ModelStudy, specs: dict[str, FigureSpec], prefix: str = "S") -> list[Section]:
    """The sections of a model study.

    Parameters
    ----------
    s : ModelStudy
    specs : dict
        Its figures (:func:`wingrs.report.study.plots.study_figures` with the same ``prefix``).
    prefix : str, optional
        Figure-key prefix.

    Returns
    -------
    list of Section
    """
    return [_open_loop(s, specs, prefix), _designs(s, specs, prefix), _effort(s, specs, prefix),
            _sweep(s, specs, prefix)]
