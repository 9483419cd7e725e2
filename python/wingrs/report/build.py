"""``wingrs reproduce`` and ``wingrs report``: compute first, then write.

Holds: :func:`reproduce` (the thesis reproduction), :func:`model_report` (a report for any
wing model and its designs), :class:`ReproductionReport`, the output checks done before
any long work, and the writing of HTML, Markdown, JSON and PNGs.
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import os
import platform
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._blas import one_blas_thread
from .._progress import Stages
from .._validation import as_int
from ..errors import InputError
from ..model import WingModel
from ..thesis.checks import Verdict, computed_values, verdict_table
from ._forked import ForkedCall
from .beyond import V_MAX, BeyondData, compute_beyond, scheduled_flutter
from .claims import Claim, check_claims
from .data import DisturbanceModel, ReproductionData, compute_all
from .document import Block, Cell, Document, Paragraph, Section, Table
from .figures import Rendering, render_all
from .plots import thesis_figures, tradeoff_figure
from .study import ModelStudy, StudySettings, Units, study_model
from .study_doc import study_sections, study_summary
from .study_plots import study_figures
from .thesis_doc import Reproduction, thesis_document
from .unsteady import Turbulence, UnsteadyStudy, study_unsteady
from .unsteady_doc import unsteady_figures, unsteady_json, unsteady_section, unsteady_summary
from .writers import figure_path, to_html, to_markdown

__all__ = ["ReproductionReport", "reproduce", "model_report", "check_output", "THESIS_UNITS"]

log = logging.getLogger("wingrs.report")

#: Section 3.1: 100 % deflection is 0.254 mm, 100 % force is 444.8 N; speeds in m/s.
THESIS_UNITS = Units("m/s", "% of 0.254 mm", "% of 444.8 N", 100.0,
                     "section 3.1: the largest force at each edge, f_l = f_t = 444.8 N, is 100 % in the model's units")


@dataclass
class ReproductionReport:
    """What :func:`reproduce` or :func:`model_report` produced."""

    out_dir: Path
    report_path: Path
    figures: dict[str, Path]
    verdicts: list[Verdict]
    claims: list[Claim]
    data: ReproductionData | None
    study: ModelStudy | None = None
    document: Document | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def counts(self) -> dict[str, int]:
        """Number of printed values per verdict."""
        out: dict[str, int] = {}
        for v in self.verdicts:
            out[v.verdict] = out.get(v.verdict, 0) + 1
        return out


def check_output(out_dir: str | Path, fmt: str, runs: Any) -> tuple[Path, int]:
    """Refuse, before any work, an output the report could not write.

    Parameters
    ----------
    out_dir : str or Path
        Output directory (created if missing; must not be a file, must be writable).
    fmt : str
        ``"html"`` or ``"md"``.
    runs : int
        Monte Carlo runs (>= 2).

    Returns
    -------
    Path, int
        The directory and the checked run count.
    """
    if fmt not in ("html", "md"):
        raise InputError(f"`format` must be 'html' or 'md'; got {fmt!r}")
    n = as_int(runs, "runs", minimum=2)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"output path {str(out)!r} is a file, not a directory")
    parent = out if out.exists() else next((p for p in out.parents if p.exists()), Path("."))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"output directory {str(out)!r} is not writable")
    try:
        (out / "figures").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the output directory {str(out)!r}: {exc.strerror}") from None
    return out, n


def _warning_section(caught: list[warnings.WarningMessage]) -> Section:
    """Every warning raised while the report was computed, once each with its count (none is silent)."""
    counts: dict[tuple[str, str], int] = {}
    for w in caught:
        key = (w.category.__name__, str(w.message))
        counts[key] = counts.get(key, 0) + 1
    rows: list[list[Cell]] = [[cat, msg, str(n)] for (cat, msg), n in sorted(counts.items())]
    blocks: list[Block] = [Paragraph(f"{len(caught)} warnings ({len(counts)} different) were raised while this report "
                                     "was computed; each is listed once with how often it was raised." if caught else
                                     "No warning was raised while this report was computed.")]
    if rows:
        blocks.append(Table(["warning", "message", "times"], rows, css="warnings"))
    return Section("Warnings raised while computing", blocks, anchor="warnings")


def _versions() -> str:
    from .._core import __version__

    return f"wingrs {__version__}, numpy {np.__version__}, Python {platform.python_version()}"


def _stamp(what: str, seed: int, runs: int, timestamp: bool) -> str:
    base = f"wingrs {what} (seed {seed}, {runs} runs)"
    if not timestamp:
        return base
    return f"Generated {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} by {base}"


def _write(doc: Document, out: Path, fmt: str, summary: dict[str, Any],
           early: dict[str, bytes] | None = None, workers: int | None = None) -> tuple[Path, dict[str, Path]]:
    figs = doc.figures()
    done = early or {}
    late = render_all([f.spec for f in figs if f.spec.key not in done], workers)
    it = iter(late)
    pngs = [done[f.spec.key] if f.spec.key in done else next(it) for f in figs]
    paths: dict[str, Path] = {}
    for f, png in zip(figs, pngs, strict=True):
        path = out / figure_path(f)
        path.write_bytes(png)
        paths[f.spec.key] = path
    text = to_html(doc, {f.spec.key: p for f, p in zip(figs, pngs, strict=True)}) if fmt == "html" \
        else to_markdown(doc)
    report = out / ("report.html" if fmt == "html" else "report.md")
    report.write_text(text, encoding="utf-8")
    (out / "report.json").write_text(json.dumps(summary, indent=1, default=float) + "\n", encoding="utf-8")
    return report, paths


def _thesis_study(data: ReproductionData, lqg: Any, runs: int, seed: int) -> ModelStudy:
    c = data.cases
    assert c.na is not None
    settings = StudySettings(v_design=0.0, speeds=(0.0, 20.0, 40.0), v_max=V_MAX, vg_points=101,
                             runs=runs, seed=seed, disturbance=data.energy.model, reduced=False, units=THESIS_UNITS)
    return study_model(c.model, {"least effort": c.ch5, "Nyquist array": c.na, "LQG": lqg}, settings)


def _json(r: Reproduction) -> dict[str, Any]:
    E = r.data.energy
    return {
        "seed": r.seed, "runs": r.runs,
        "verdicts": [{"key": v.printed.key, "source": v.printed.source, "printed": v.printed.text,
                      "computed": v.computed, "verdict": v.verdict, "cause": v.printed.cause,
                      "rounding": v.printed.rounding if not v.exact_agrees else ""} for v in r.verdicts],
        "claims": [cl.__dict__ for cl in r.claims],
        "energy": {lab: {"E_u": E.mean(lab)[0], "E_4.10": E.mean(lab, "inner")[0] if lab in E.inner else None}
                   for lab in E.results},
        "designs": {k: {"suppression": d.suppression.tolist(), "flutter": d.flutter.speed,
                        "peak_force_step": float(d.effort.peak.max()),
                        "disk_margin": {w: m.disk_margin for w, m in d.margins.items()}}
                    for k, d in r.study.designs.items()},
        "figures": sorted(r.figures),
    }


def reproduce(out_dir: str | Path = "wingrs-report", runs: int = 2000, seed: int = 0, fmt: str = "html",
              progress: bool | None = None, disturbance: DisturbanceModel | None = None, timestamp: bool = True,
              workers: int | None = None) -> ReproductionReport:
    """Regenerate the thesis figure by figure, check every printed number and claim, and write the report.

    Parameters
    ----------
    out_dir : str or Path, optional
        Output directory (created).
    runs : int, optional
        Monte Carlo runs per energy curve (>= 2); the model study uses a quarter of them per cell.
    seed : int, optional
        Seed of the random disturbances; the same seed gives the same report.
    fmt : {"html", "md"}, optional
        One self-contained HTML file (images embedded), or Markdown with the PNGs beside it.
    progress : bool or None, optional
        A bar of the stages: True always, False never, None (default) only when stderr is a terminal.
        Each stage is also one ``logging`` line (logger ``wingrs.report``; INFO, DEBUG while a bar shows).
    disturbance : DisturbanceModel, optional
        Random disturbance of the energy studies.
    timestamp : bool, optional
        Put the generation time in the report header (its only non-deterministic line).
    workers : int, optional
        Processes drawing the figures (default: the CPU count; 1 draws everything in this process).
        The report is the same for any number.

    Returns
    -------
    ReproductionReport
    """
    out, runs = check_output(out_dir, fmt, runs)
    n_workers = as_int(workers, "workers", minimum=1) if workers is not None else (os.cpu_count() or 1)
    stages = Stages("reproduce", 6, progress, log)
    r: Reproduction | None = None
    try:
        with one_blas_thread(), warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            r = _compute(runs, seed, disturbance, stages, n_workers)
        doc = thesis_document(r, _stamp("reproduce", seed, runs, timestamp), _versions())
        doc.sections.insert(len(doc.sections) - 1, _warning_section(caught))
        path, paths = _write(doc, out, fmt, _json(r), _drawn(r.extra["drawing"]), n_workers)
        stages("")
    finally:
        for _, rendering in (r.extra["drawing"] if r is not None else []):
            rendering.close()
        stages.close()
    _report_warnings(caught)
    return ReproductionReport(out, path, paths, r.verdicts, r.claims, r.data, r.study, doc, {"beyond": r.beyond})


def _report_warnings(caught: list[warnings.WarningMessage]) -> None:
    if caught:
        log.warning("%d warnings while computing, listed in the report (section 'Warnings raised while computing')",
                    len(caught))


def _verdicts(model: WingModel) -> list[Verdict]:
    return verdict_table(model, computed_values(model))


def _scheduled(model: WingModel, ch5: Any, lqg: Any) -> dict[str, Any]:
    return scheduled_flutter(model, ch5, lqg)


def _designs_alone(cases: Any, disturbance: DisturbanceModel, runs: int, seed: int, lqg: Any = None
                   ) -> tuple[list[Verdict], BeyondData]:
    """What needs only the designs: the printed numbers' verdicts and the chapter beyond the thesis.

    ``cases`` and ``lqg`` None make the thesis's designs and the LQG baseline here (in a forked
    process: they are the caller's too, the same computations, so the same numbers); their warnings
    are the caller's to report, so they are not recorded here.
    """
    from ..thesis.cases import lqg_baseline, thesis_cases

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if cases is None:
            cases = thesis_cases()
        if lqg is None:
            lqg = lqg_baseline(cases.ch5, model=cases.model)
    verdicts = _verdicts(cases.model)
    scheduled = _scheduled(cases.model, cases.ch5, lqg)
    return verdicts, compute_beyond(cases, disturbance, lqg, runs=runs, seed=seed, scheduled=scheduled)


def _compute(runs: int, seed: int, disturbance: DisturbanceModel | None, say: Callable[[str], None],
             workers: int) -> Reproduction:
    """Everything ``reproduce`` shows, with figures still being drawn (``r.extra["drawing"]``).

    With more than one worker, a forked process computes the printed numbers and the chapter beyond the
    thesis (they need only the designs) while this one runs the Monte Carlo energy study; forked workers
    draw the chapters' figures once that is done, and the others as soon as they are known. Within
    each process every part is computed in one thread: the report records the warnings raised while it
    is computed, and ``warnings.catch_warnings`` (process-wide state) cannot tell a second thread's
    warnings apart. The forked process's warnings are raised again here (:class:`ForkedCall`), so the
    report is the same for any number of workers.
    """
    from ..thesis.cases import lqg_baseline, thesis_cases

    say("designs")
    dm = disturbance or DisturbanceModel()
    side_runs = max(50, runs // 8)
    # Forked first: the designs are made there too (the same computation, so the same designs), on the
    # core this process leaves idle while it makes its own. With one worker it is computed here, below.
    side = ForkedCall(_designs_alone, None, dm, side_runs, seed) if workers > 1 else None
    cases = thesis_cases()
    drawing: Rendering | None = None
    rest: Rendering | None = None
    try:
        data = compute_all(runs=runs, seed=seed, disturbance=dm, progress=say, cases=cases)
        chapters = thesis_figures(data)
        # The chapters' figures are drawn by forked workers (matplotlib only) while the rest is computed.
        drawing = Rendering(list(chapters.values()), workers if workers > 1 else 0)
        lqg = lqg_baseline(data.cases.ch5, model=data.cases.model)
        say("printed numbers")  # the verdicts are the forked process's
        claims = check_claims(data)
        say("beyond the thesis")
        study = _thesis_study(data, lqg, max(50, runs // 4), seed)
        studied = study_figures(study)
        # The study's figures start drawing now, in forked workers too, while the rest is computed.
        rest = Rendering(list(studied.values()), workers if workers > 1 else 0)
        verdicts, beyond = side.get() if side is not None else _designs_alone(cases, dm, side_runs, seed, lqg)
        J = data.cases.ch5.J
        minimisers = [float(x) for x in getattr(J, "minimisers", [])]
        last = {"B.1": tradeoff_figure(beyond.tradeoff, data.cases.ch5.n, minimisers)}
        say("figures and report")
        final = Rendering(list(last.values()), 1 if workers > 1 else 0)  # drawn while the document is built
    except BaseException:  # an error or Ctrl-C: no process is left behind
        if side is not None:
            side.close()
        for rendering in (drawing, rest):
            if rendering is not None:
                rendering.close()
        raise
    figures = {**chapters, **last, **studied}
    r = Reproduction(data, verdicts, claims, beyond, study, figures, runs, seed)
    r.extra = {"drawing": [(list(chapters), drawing), (list(studied), rest), (list(last), final)]}
    return r


def _drawn(drawing: list[tuple[list[str], Rendering]]) -> dict[str, bytes]:
    """Figure key -> PNG of figures being drawn (waits for them)."""
    return {k: png for keys, rendering in drawing for k, png in zip(keys, rendering.get(), strict=True)}


def model_report(model: WingModel, out_dir: str | Path, designs: Mapping[str, Any], settings: StudySettings,
                 fmt: str = "html", timestamp: bool = True, skipped: Mapping[str, str] | None = None,
                 progress: bool | None = None, frequency_model: Any = None, turbulence: Turbulence | None = None,
                 ) -> ReproductionReport:
    """A report for any wing model and its designs (the generic part of :func:`reproduce`).

    Parameters
    ----------
    model : WingModel
        The wing.
    out_dir : str or Path
        Output directory (created).
    designs : mapping
        Label -> design with ``closed_loop(v, reduced=, disturbance=)``.
    settings : StudySettings
        Speeds, runs, seed, units.
    fmt : {"html", "md"}, optional
        Output format.
    timestamp : bool, optional
        Put the generation time in the header.
    skipped : mapping, optional
        Designs that could not be made, with the reason (listed in the summary).
    progress : bool or None, optional
        A bar of the stages: True always, False never, None (default) only when stderr is a terminal;
        each stage is also one ``logging`` line (logger ``wingrs.report``).
    frequency_model : FrequencyModel, optional
        For a model with aerodynamic lags: a frequency-domain model of the same wing for a second p-k
        diagram beside the state space (e.g. :func:`wingrs.models.theodorsen_section`, the exact
        Theodorsen function). The p-k method on the model's own aerodynamics is always shown.
    turbulence : Turbulence, optional
        The model's gust input: adds the response RMS under Dryden and von Karman turbulence.

    Returns
    -------
    ReproductionReport
    """
    out, _ = check_output(out_dir, fmt, settings.runs)
    stages = Stages("report", 2, progress, log)
    stages("model and designs")
    try:
        with one_blas_thread(), warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            study = study_model(model, designs, settings)
            unsteady = study_unsteady(model, {k: designs[k] for k in study.designs}, settings,
                                      frequency_model, turbulence)
        stages("figures and report")
        doc, path, paths = _model_write(model, study, unsteady, out, fmt, timestamp, skipped, caught)
        stages("")
    finally:
        stages.close()
    _report_warnings(caught)
    return ReproductionReport(out, path, paths, [], [], None, study, doc)


def _model_write(model: WingModel, study: ModelStudy, unsteady: UnsteadyStudy | None, out: Path, fmt: str,
                 timestamp: bool, skipped: Mapping[str, str] | None, caught: list[warnings.WarningMessage],
                 ) -> tuple[Document, Path, dict[str, Path]]:
    settings = study.settings
    figs = study_figures(study)
    u = settings.units
    summary = study_summary(study, dict(skipped or {}))
    secs = study_sections(study, figs)
    if unsteady is not None:
        ufigs = unsteady_figures(study, unsteady)
        secs.insert(1, unsteady_section(study, unsteady, ufigs))
        summary.blocks.insert(1, unsteady_summary(study, unsteady))
    title = f"Flutter-suppression report: {model.name or 'wing model'} (m = {model.size})"
    doc = Document(title, _stamp("report", settings.seed, settings.runs, timestamp), summary,
                   [*secs, _warning_section(caught)])
    js = {"model": model.name, "m": model.size, "units": u.__dict__,
          "flutter": study.flutter.speed, "divergence": study.divergence.speed,
          "designs": {k: {"suppression": d.suppression.tolist(), "flutter": d.flutter.speed}
                      for k, d in study.designs.items()}}
    if unsteady is not None:
        js["unsteady"] = unsteady_json(unsteady)
    return (doc, *_write(doc, out, fmt, js))
