"""The thesis reproduction as a document: summary, chapters, printed numbers, errata by cause, claims.

Holds: :func:`thesis_document`, which turns the computed :class:`Reproduction` (thesis data,
verdicts, claims, beyond, model study) into a :class:`~wingrs.report.document.blocks.Document`,
and the builders of each part. Formatting only: every number comes from the data.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...thesis.cases import SPEEDS
from ...thesis.checks import Verdict
from ...thesis.data import CAUSES, FRAZER_MATRICES
from ...thesis.printed import ERRATUM, NOT_REPRODUCIBLE, REPRODUCED, Interval, format_like
from ..document.blocks import Badge, Cell, Document, Figure, Link, Matrix, Paragraph, Section, Table, fmt, slug
from ..document.figures import FigureSpec
from ..study.compute import ModelStudy
from ..study.doc import boundary_text, study_sections
from .beyond import V_MAX, BeyondData
from .claims import Claim
from .data import ReproductionData

__all__ = ["Reproduction", "thesis_document"]


@dataclass
class Reproduction:
    """Everything ``wingrs reproduce`` computed, before anything is written."""

    data: ReproductionData
    verdicts: list[Verdict]
    claims: list[Claim]
    beyond: BeyondData
    study: ModelStudy
    figures: dict[str, FigureSpec]
    runs: int
    seed: int
    extra: dict[str, Any] = field(default_factory=dict)


def _fig(r: Reproduction, key: str) -> Figure:
    return Figure(r.figures[key], key)


def _num(x: float | Interval | None, text: str) -> str:
    if x is None:
        return "n/a"
    if isinstance(x, Interval):
        return f"[{format_like(x.low, text)}, {format_like(x.high, text)}]"
    return fmt(x, 7)


def _counts(r: Reproduction) -> dict[str, int]:
    out: dict[str, int] = {}
    for v in r.verdicts:
        out[v.verdict] = out.get(v.verdict, 0) + 1
    return out


def _design_table(r: Reproduction) -> Table:
    c, E, s = r.data.cases, r.data.energy, r.study
    u = s.settings.units
    labels = {f"least effort, n = {c.ch5.n:.4f} (optimum)": "least effort", "Nyquist array": "Nyquist array"}
    head = ["design", "suppression delta1 / delta2 (%)", "E_u, 10 s", "E_4.10, 10 s",
            f"peak |f|, unit step ({u.force}; limit {u.force_limit:g})", f"closed-loop flutter ({u.speed})",
            "disk margin in / out"]
    rows: list[list[Cell]] = []
    for lab, key in labels.items():
        d = s.designs[key]
        mu, hw = E.mean(lab)
        inner = f"{fmt(E.mean(lab, 'inner')[0], 4)}" if lab in E.inner else "n/a (no inner loop)"
        rows.append([lab, " / ".join(fmt(x, 4) for x in d.suppression), f"{fmt(mu, 4)} +- {fmt(hw, 2)}", inner,
                     fmt(float(d.effort.peak.max()), 4), boundary_text(d.flutter, u.speed),
                     f"{fmt(d.margins['input'].disk_margin, 3)} / {fmt(d.margins['output'].disk_margin, 3)}"])
    d = s.designs["LQG"]
    cell = s.cell("LQG", s.settings.v_design)
    rows.append(["LQG baseline (beyond the thesis)", " / ".join(fmt(x, 4) for x in d.suppression),
                 f"{fmt(cell.energy[0], 4)} +- {fmt(cell.energy[1], 2)} (full plant, {cell.runs} runs)",
                 "n/a (no inner loop)", fmt(float(d.effort.peak.max()), 4), boundary_text(d.flutter, u.speed),
                 f"{fmt(d.margins['input'].disk_margin, 3)} / {fmt(d.margins['output'].disk_margin, 3)}"])
    return Table(head, rows, css="summary")


def _force_sentence(r: Reproduction) -> str:
    u = r.study.settings.units
    lim = u.force_limit or 1.0
    worst = {k: float(d.effort.peak.max()) / lim for k, d in r.study.designs.items()}
    over = ", ".join(f"{k} {fmt(x, 3)} times" for k, x in worst.items())
    return (f"Force limit: {u.force_limit:g} {u.force} ({u.force_limit_text}). A unit (1 %) disturbance step asks for "
            f"peak forces of {over} the limit; see the control effort section.")


def _summary(r: Reproduction) -> Section:
    d, s = r.data, r.study
    counts = _counts(r)
    rounded = sum(1 for v in r.verdicts if v.verdict == REPRODUCED and not v.exact_agrees)
    claim_rows: list[list[Cell]] = [[cl.source, cl.statement, Badge(cl.verdict)] for cl in r.claims]
    return Section("Summary", [
        Paragraph(f"Model: the Frazer-Duncan-Collar wing of the thesis (equations 3.4 and 3.5), 2 degrees of "
                  f"freedom; speeds in m/s, deflections in {s.settings.units.deflection}, forces in "
                  f"{s.settings.units.force} (section 3.1). Open-loop flutter: "
                  f"{boundary_text(d.flutter, 'm/s')}; divergence: {boundary_text(d.divergence, 'm/s')}."),
        Paragraph("Designs, recomputed from the model (suppression and energies at v = 0 on the reduced plant, as "
                  f"the thesis, {d.energy.runs} runs; effort, flutter and margins on the full plant, the design "
                  "fixed at v = 0):"),
        _design_table(r),
        Paragraph(_force_sentence(r)),
        Paragraph(f"Printed numbers checked: {len(r.verdicts)}. Reproduced to their printed digits: "
                  f"{counts.get(REPRODUCED, 0)} ({rounded} of them only with a rounded input the thesis prints); "
                  f"errata with a recomputed cause: {counts.get(ERRATUM, 0)}; not reproducible: "
                  f"{counts.get(NOT_REPRODUCIBLE, 0)}; unexplained: {counts.get('unexplained', 0)}.",
                  (Link("errata by cause", "errata"), Link("every printed number", "printed-numbers"))),
        Paragraph("Claims of chapters 7 to 11:", (Link("details", "claims"),)),
        Table(["source", "claim", "verdict"], claim_rows, css="claims"),
    ], anchor="summary")


def _chapter3(r: Reproduction) -> Section:
    m = r.data.cases.model
    mats: list[list[Cell]] = [[k, Matrix(v)] for k, v in FRAZER_MATRICES.items()]
    t2: list[list[Cell]] = []
    for v in SPEEDS:
        n = m.numerator(v, reduced=True)
        den = m.determinant(v)
        t2.append([fmt(v, 3), *[f"{fmt(n[i, j, 0], 5)} s + {fmt(n[i, j, 1], 5)}" for i in range(2) for j in range(2)],
                   Matrix(den[None, :], 6)])
    return Section("Chapter 3: the wing and its open loop", [
        Paragraph("M(s, v) q = f + delta with M(s, v) = A0 s^2 + (A1 + v B) s + (A2 + v^2 C) (equations 3.2-3.5):"),
        Table(["matrix", "value"], mats, css="matrices"),
        Paragraph("Table 2, computed: the reduced numerators (first-degree) and Delta(s) (coefficients of s^4 ... s^0) "
                  "at 0 to 20 m/s."),
        Table(["v (m/s)", "n11", "n12", "n21", "n22", "Delta(s)"], t2, css="table2"),
        _fig(r, "3.2-3.3")], anchor="chapter-3")


def _gain_table(pairs: list[tuple[str, Any]]) -> Table:
    return Table(["gain", "value"], [[k, v if isinstance(v, str) else Matrix(np.asarray(v, dtype=float))]
                                     for k, v in pairs], css="gains")


def _chapter4(r: Reproduction) -> Section:
    c = r.data.cases
    d4 = c.ch4
    return Section("Chapter 4: least effort, before compensation", [
        Paragraph(f"Zero at -{d4.x:g}, 0.0575875 b0 = {fmt(d4.b0 / d4.plant.den[0], 5)} (damping 0.456), gain ratio "
                  f"n = {fmt(d4.n, 5)} (the minimum of J), Ss = 0.1 I."),
        _gain_table([("k", d4.k), ("h", d4.h), ("P (f = 0, eq. 4.17)", d4.P), ("P (f = 0.5, eq. 4.18)", c.ch4_f05.P)]),
        _fig(r, "4.5-4.6"), _fig(r, "4.7-5.3"), _fig(r, "7.3-7.5")], anchor="chapter-4")


def _table1(r: Reproduction) -> Table:
    f, fp = r.data.table1["computed"], r.data.table1["from printed coefficients"]
    printed = {"a1": "25.5", "a2": "162.5", "b1": "0.895", "b2": "161.5", "R1": "1.96078", "R2": "5", "R3": "79.96801",
               "R4": "3.0769", "R5": "10", "R6": "9.842", "R7": "9.842", "R8": "0.2501", "R9": "100", "C1": "20",
               "C2": "20"}
    rows: list[list[Cell]] = [[name, unit, printed[name], fmt(vp, 7), fmt(val, 7)]
                              for (name, val, unit), (_, vp, _) in zip(f.as_table(), fp.as_table(), strict=True)]
    return Table(["component", "unit", "printed", "from the printed coefficients", "computed"], rows)


def _chapter5(r: Reproduction) -> Section:
    c = r.data.cases
    d5, n = c.ch5, c.notch
    rnd: list[list[Cell]] = []
    for series, rf in r.data.rounded.items():
        e, z = rf.coefficient_error, rf.zero_shift[0]
        rnd.append([series, *[f"{100 * e[k]:+.3g} %" for k in ("a1", "a2", "b1", "b2")], f"{fmt(z.real, 3)} "
                    f"{'+' if z.imag >= 0 else '-'} {fmt(abs(z.imag), 3)}j"])
    return Section("Chapter 5: the notch compensator and the compensated design", [
        Paragraph(f"C(s) = (s^2 + {fmt(n.b1, 5)} s + {fmt(n.b2, 5)}) / (s^2 + {fmt(n.a1, 4)} s + {fmt(n.a2, 4)}) "
                  "(equation 5.1): zeros on the slow open-loop pole pair at v = 0, poles -12.5 and -13."),
        Paragraph("Table 1, the filter components (figure 5.1): the free choices as printed; the other resistors "
                  "from equations 5.2 and 5.3."),
        _table1(r),
        Paragraph("Every resistor rounded to a preferred series: the coefficient errors and the upper notch zero."),
        Table(["series", "a1", "a2", "b1", "b2", "notch zero"], rnd),
        Paragraph(f"Design (section 5.1): zero at -{d5.x:g}, b0 = {d5.b0:g}, n = {fmt(d5.n, 5)} (the minimum of the "
                  "correct J; the thesis prints 0.3521), Ss = [[1, 0.1], [0.1, 1]], f = 0.55."),
        _gain_table([("k", d5.k), ("h", d5.h), ("P (eq. 5.10)", d5.P), ("K = P (eq. 5.13)", d5.K),
                     ("H (eq. 5.14)", d5.H)]),
        _fig(r, "7.6"), _fig(r, "7.7"), _fig(r, "8.1")], anchor="chapter-5")


def _chapter6(r: Reproduction) -> Section:
    na = r.data.cases.na
    assert na is not None
    return Section("Chapters 6 and 9: the Nyquist-array design", [
        Paragraph("Precompensator G0(0)^-1, loop gains k1 = k2 = 0.1 and the reference gain that gives a unit steady "
                  "state (equations 6.2 and 6.3)."),
        _gain_table([("K_p = G0(0)^-1", na.Kp), ("loop gains", na.gains), ("reference gain", na.prefilter)]),
        _fig(r, "6.1-6.2"), _fig(r, "6.x"), _fig(r, "9.1-9.2"), _fig(r, "9.3-9.4")], anchor="chapter-6")


def _energy(r: Reproduction) -> Section:
    E = r.data.energy
    rows: list[list[Cell]] = []
    for lab in E.results:
        mu, hw = E.mean(lab)
        inner = (lambda m: f"{fmt(m[0], 5)} +- {fmt(m[1], 2)}")(E.mean(lab, "inner")) if lab in E.inner else "n/a"
        rms = E.results[lab].rms.mean(axis=0)
        rows.append([lab, f"{fmt(mu, 6)} +- {fmt(hw, 2)}", inner, " / ".join(fmt(x, 4) for x in rms)])
    return Section("Chapters 8 and 9: control energy under random disturbances", [
        Paragraph(f"Random disturbance: {E.model.describe()}. E_u = integral of u1^2 + u2^2 (the controller output); "
                  "E_4.10 = integral of sum k_i^2 sum h_j^2 y_j^2 (the inner-loop index of equation 4.10). Means over "
                  f"{E.runs} runs with 95 % half-widths; every design sees the same noise."),
        Table(["design", "E_u", "E_4.10", "RMS y[0] / y[1] (% of 0.254 mm)"], rows),
        _fig(r, "8.2"), _fig(r, "9.5")], anchor="energy")


def _beyond(r: Reproduction) -> Section:
    b = r.beyond
    rows: list[list[Cell]] = [[d, p, mode, boundary_text(bd, "m/s")] for (d, p, mode), bd in b.flutter.items()]
    hid: list[list[Cell]] = []
    for name, modes in b.hidden.items():
        for md in [m for m in modes if m.pole.imag > 0][:3]:
            cc = md.controllability
            hid.append([name, f"{fmt(md.pole.real, 5)} + {fmt(md.pole.imag, 6)}j", fmt(md.zeta, 3),
                        fmt(cc["references"], 2), fmt(cc["output disturbances"], 2),
                        fmt(cc.get("force disturbances", float("nan")), 2),
                        fmt(float("nan") if md.observability is None else md.observability, 2)])
    place: list[list[Cell]] = [[p["design"], p["plant"], p["disturbance"], f"{fmt(p['energy'][0], 4)}",
                                " / ".join(fmt(x, 3) for x in p["rms"]), f"{p['diverged']} of {p['runs']}"]
                               for p in b.placement]
    sec = Section("Beyond the thesis", [
        Paragraph(f"Closed-loop flutter speed: the lowest speed (up to {V_MAX:g} m/s) with a closed-loop pole in the "
                  "right half plane; 'fixed' keeps the design of v = 0 while the plant varies, 'scheduled' redesigns "
                  "at every speed. The reduced plant is the model the designs were made on; the full plant is the "
                  f"physical model. The LQG baseline is tuned to the least-effort design's mean suppression, "
                  f"{fmt(b.lqg_target, 4)} % (q = {fmt(b.lqg.q, 4)})."),
        Table(["design", "plant", "design", "closed-loop flutter speed"], rows),
        Paragraph("Least damped closed-loop modes at v = 0 and how visible they are (|w^H B| / (|w| |B|), 0 = hidden): "
                  "the notch zeros cancel the slow pole pair, so references and output disturbances cannot excite "
                  "it, but force disturbances can."),
        Table(["design", "pole", "damping", "from references", "from output dist.", "from force dist.",
               "observability"], hid),
        Paragraph("Output against force disturbances at v = 0 (same noise):"),
        Table(["design", "plant", "disturbance", "mean E_u", "RMS y[0] / y[1]", "diverged"], place),
        Figure(r.figures["B.1"], "B.1")], anchor="beyond")
    sec.children = study_sections(r.study, r.figures, "S")
    return sec


def _printed(r: Reproduction) -> Section:
    rows: list[list[Cell]] = []
    for v in r.verdicts:
        p = v.printed
        note: Cell = ""
        if v.verdict == REPRODUCED and not v.exact_agrees and v.rounding is not None:
            note = f"with {v.rounding.key}: {_num(v.rounded, p.text)} (allowance {fmt(v.allowance, 2)})"
        elif v.cause is not None:
            note = Link(v.cause.key, f"cause-{slug(v.cause.key)}")
        rows.append([p.source, p.quantity, p.text, fmt(v.computed, 7), f"+- {fmt(p.half_unit, 2)}", Badge(v.verdict),
                     note])
    return Section("Every printed number", [
        Paragraph("Reproduced means the model gives the printed digits: within half a unit of the last printed digit "
                  "(the tolerance column). Where the thesis computes with an input it prints rounded, the number is "
                  "also recomputed from that input and counts as reproduced if that gives it; the allowance is the "
                  "difference the rounding makes."),
        Table(["source", "quantity", "printed", "computed", "tolerance", "verdict", "rounded input or cause"], rows,
              css="verdicts")], anchor="printed-numbers")


def _errata(r: Reproduction) -> Section:
    sec = Section("Errata, grouped by cause", [Paragraph(
        "Each cause is stated once; under it every printed number it explains, beside the value the model gives "
        "and the value the cause gives, recomputed (the tests check the last column against the printed digits).")],
        anchor="errata")
    order: list[str] = []
    for v in r.verdicts:
        if v.verdict in (ERRATUM, NOT_REPRODUCIBLE) and v.printed.cause not in order:
            order.append(v.printed.cause)
    for key in order:
        cause = CAUSES[key]
        rows: list[list[Cell]] = [[v.printed.source, v.printed.quantity, v.printed.text, fmt(v.computed, 7),
                                   _num(v.from_cause, v.printed.text) if cause.kind != "not reproducible" else "n/a"]
                                  for v in r.verdicts if v.printed.cause == key]
        sec.children.append(Section(f"{key} ({cause.kind})", [
            Paragraph(cause.text), Table(["source", "quantity", "printed", "computed", "from the cause"], rows)],
            anchor=f"cause-{slug(key)}"))
    return sec


def _claims(r: Reproduction) -> Section:
    rows: list[list[Cell]] = [[cl.source, cl.statement, cl.measure, cl.computed, Badge(cl.verdict), cl.explanation]
                              for cl in r.claims]
    return Section("Claims of chapters 7 to 11", [
        Table(["source", "claim", "what was computed", "computed", "verdict", "explanation"], rows, css="claims")],
        anchor="claims")


def _settings(r: Reproduction, version: str) -> Section:
    s = r.study.settings
    rows: list[list[Cell]] = [
        ["step responses", "RK4 on the wingrs engine, dt = 1 ms; chapters 3-9: the reduced plant at the stated speed, "
         "the design fixed at v = 0 (as the thesis)"],
        ["random disturbance", r.data.energy.model.describe()],
        ["Monte Carlo", f"{r.runs} runs per energy curve, {s.runs} per sweep cell, seed {r.seed}, common random "
         "numbers across designs; 95 % normal confidence intervals of the mean"],
        ["force limit", f"{s.units.force_limit:g} {s.units.force}: {s.units.force_limit_text}"],
        ["software", version]]
    return Section("Settings and software", [Table(["item", "value"], rows)], anchor="settings")


def thesis_document(r: Reproduction, stamp: str, version: str) -> Document:
    """The thesis reproduction as a document.

    Parameters
    ----------
    r : Reproduction
        What was computed.
    stamp : str
        The header line (generation time, seed, runs).
    version : str
        Software versions.

    Returns
    -------
    Document
    """
    sections = [_chapter3(r), _chapter4(r), _chapter5(r), _chapter6(r), _energy(r), _beyond(r), _printed(r),
                _errata(r), _claims(r), _settings(r, version)]
    return Document("Reproduction of the least-effort flutter-suppression thesis", stamp, _summary(r), sections)
