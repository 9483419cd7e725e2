"""``wingrs report``: the report of any wing model and its designs (the model study and its unsteady part).

Holds: :func:`model_report`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .._blas import one_blas_thread
from .._progress import Stages
from ..model import WingModel
from .document.blocks import Document
from .document.output import ReproductionReport, check_output, log, log_warnings, stamp, warning_section, write
from .study.compute import ModelStudy, StudySettings, study_model
from .study.doc import study_sections, study_summary
from .study.plots import study_figures
from .unsteady.compute import Turbulence, UnsteadyStudy, study_unsteady
from .unsteady.doc import unsteady_figures, unsteady_json, unsteady_section, unsteady_summary

__all__ = ["model_report"]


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
        Label -> :class:`~wingrs.design.Design`.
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
    log_warnings(caught)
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
    doc = Document(title, stamp("report", settings.seed, settings.runs, timestamp), summary,
                   [*secs, warning_section(caught)])
    js = {"model": model.name, "m": model.size, "units": u.__dict__,
          "flutter": study.flutter.speed, "divergence": study.divergence.speed,
          "designs": {k: {"suppression": d.suppression.tolist(), "flutter": d.flutter.speed}
                      for k, d in study.designs.items()}}
    if unsteady is not None:
        js["unsteady"] = unsteady_json(unsteady)
    return (doc, *write(doc, out, fmt, js))
