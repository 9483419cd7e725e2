"""``wingrs reproduce``: the thesis reproduction, computed first (partly in a forked process), then written.

Holds: :func:`reproduce` and :data:`THESIS_UNITS`.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..._blas import one_blas_thread
from ..._progress import Stages
from ..._validation import as_int
from ...model import WingModel
from ...thesis.checks import Verdict, computed_values, verdict_table
from ..document.figures import Rendering
from ..document.output import (
    ReproductionReport,
    check_output,
    log,
    log_warnings,
    stamp,
    versions,
    warning_section,
    write,
)
from ..study.compute import ModelStudy, StudySettings, Units, study_model
from ..study.plots import study_figures
from ._forked import ForkedCall
from .beyond import V_MAX, BeyondData, compute_beyond, scheduled_flutter
from .claims import check_claims
from .data import DisturbanceModel, ReproductionData, compute_all
from .doc import Reproduction, thesis_document
from .plots import thesis_figures, tradeoff_figure

__all__ = ["reproduce", "THESIS_UNITS"]

#: Section 3.1: 100 % deflection is 0.254 mm, 100 % force is 444.8 N; speeds in m/s.
THESIS_UNITS = Units("m/s", "% of 0.254 mm", "% of 444.8 N", 100.0,
                     "section 3.1: the largest force at each edge, f_l = f_t = 444.8 N, is 100 % in the model's units")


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
        doc = thesis_document(r, stamp("reproduce", seed, runs, timestamp), versions())
        doc.sections.insert(len(doc.sections) - 1, warning_section(caught))
        path, paths = write(doc, out, fmt, _json(r), _drawn(r.extra["drawing"]), n_workers)
        stages("")
    finally:
        for _, rendering in (r.extra["drawing"] if r is not None else []):
            rendering.close()
        stages.close()
    log_warnings(caught)
    return ReproductionReport(out, path, paths, r.verdicts, r.claims, r.data, r.study, doc, {"beyond": r.beyond})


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
    from ...thesis.cases import lqg_baseline, thesis_cases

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
    from ...thesis.cases import lqg_baseline, thesis_cases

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


