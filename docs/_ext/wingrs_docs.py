"""Sphinx extension: pages generated from the package before the build reads them.

* ``errata.md``: every printed number of the thesis recomputed from the model
  (``wingrs.thesis.checks.verdict_table``), the errata grouped by their cause, the cause
  once and the affected numbers under it;
* ``api.rst``: the API reference, one autosummary table per public module, listing that
  module's ``__all__`` (so the reference cannot fall out of step with the package).
"""

from __future__ import annotations

import warnings
from collections import defaultdict
from pathlib import Path
from typing import Any


def _fmt(x: float) -> str:
    return f"{x:.10g}"


def errata_markdown() -> str:
    """The errata page as Markdown."""
    from wingrs.thesis import checks, data

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # design warnings about the thesis's chapter-4 loops are in the report
        rows = checks.verdict_table()
    counts: dict[str, int] = defaultdict(int)
    by_cause: dict[str, list[Any]] = defaultdict(list)
    for r in rows:
        counts[r.verdict] += 1
        if r.verdict != data.REPRODUCED:
            by_cause[r.printed.cause or "(no cause)"].append(r)
    out = ["# Errata of the printed thesis", "",
           "This page is generated from `wingrs.thesis` when the documentation is built: every number "
           "printed in chapters 3-9 is recomputed from the model (`wingrs.thesis.checks.verdict_table()`). "
           "A number is *reproduced* when it agrees within half a unit in its last printed digit (widened "
           "only by a stated allowance where the thesis computes with an input it prints rounded); an "
           "*erratum* when it does not and a recomputed cause gives the printed digits; *not reproducible* "
           "when it cannot be computed from what the thesis gives (the reason is stated).", "",
           "| verdict | numbers |", "|---|---|"]
    out += [f"| {k} | {v} |" for k, v in sorted(counts.items())]
    out += [""]
    for key, items in sorted(by_cause.items(), key=lambda kv: kv[1][0].printed.source):
        cause = data.CAUSES.get(key)
        title = key if cause is None else f"{key} ({cause.kind})"
        out += [f"## {title}", "", cause.text if cause is not None else key, "",
                "| source | quantity | printed | computed | verdict |", "|---|---|---|---|---|"]
        for r in items:
            p = r.printed
            out.append(f"| {p.source} | {p.quantity} | {p.text} | {_fmt(r.computed)} | {r.verdict} |")
        out.append("")
    return "\n".join(out)


#: Public modules of the API reference, with a line each.
API_MODULES = [
    ("wingrs", "Models, linear systems, closed loops, the engine and its results, sweeps, errors."),
    ("wingrs.models", "Standard models with published answers: typical sections, the NLEVP wing, beam wings and "
                      "the Goland wing."),
    ("wingrs.modal", "Modal models with tabulated generalised aerodynamic forces: tables, files (npz, CSV, OP4), "
                     "RFA fits."),
    ("wingrs.loader", "Every kind of model file (matrices, beam, modal table) through one loader."),
    ("wingrs.lags", "Aerodynamic lag terms of a wing model and the registry of the forms they are stated in."),
    ("wingrs.aero", "Unsteady aerodynamics (Theodorsen, rational-function fits, p-k and k methods, p-k over "
                    "flight conditions, the flutter margin, the standard atmosphere) and gusts."),
    ("wingrs.design", "The design contract; least effort, the notch compensator and its circuit, the Nyquist array, "
                      "LQG, static gains."),
    ("wingrs.design.registry", "The registry of design methods the command line, sweeps and reports read."),
    ("wingrs.analysis", "Closed-loop flutter (fixed and scheduled), modes, disk margins, state matrices vs speed."),
    ("wingrs.loop", "Aeroservoelastic loops: actuators, sensors, control surfaces, delays, sampled controllers, "
                    "nonlinear elements, the fused system and its per-step program."),
    ("wingrs.loop.describing", "Describing functions, harmonic-balance limit cycles, the level at which a loop "
                               "first saturates."),
    ("wingrs.sweep", "Monte Carlo sweeps of designs x speeds on local cores or Dask."),
    ("wingrs.report", "The thesis reproduction and the report for any model."),
    ("wingrs.thesis", "The thesis as one case: its wing, printed numbers, errata and designs."),
]


def api_rst() -> str:
    """The API reference page as reStructuredText."""
    import importlib
    import inspect

    documented = [name for name, _ in API_MODULES]

    def home(obj: Any) -> str | None:
        """The most specific documented module an object is defined in (it is documented there)."""
        where = getattr(obj, "__module__", None) or ""
        homes = [d for d in documented if where == d or where.startswith(d + ".")]
        return max(homes, key=len) if homes else None

    out = ["API reference", "=============", "",
           "Every public name of wingrs, by module (generated from each module's ``__all__``; a name",
           "re-exported by another module is documented where it is defined).", ""]
    for name, blurb in API_MODULES:
        mod = importlib.import_module(name)
        out += [f"``{name}``", "-" * (len(name) + 4), "", blurb, "", f".. currentmodule:: {name}", ""]
        members = [m for m in getattr(mod, "__all__", []) if not m.startswith("_") and m != "__version__"]
        members = [m for m in members if home(getattr(mod, m)) in (name, None)]
        callables = [m for m in members if inspect.isclass(getattr(mod, m)) or callable(getattr(mod, m))]
        if callables:
            out += [".. autosummary::", "   :toctree: generated", "   :nosignatures:", ""]
            out += [f"   {m}" for m in callables] + [""]
        data = [m for m in members if m not in callables]
        if data:
            out += ["Constants: " + ", ".join(f"``{m}``" for m in data) + ".", ""]
    return "\n".join(out)


def _write_if_changed(path: Path, text: str) -> None:
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def _write(app: Any, config: Any) -> None:
    # on config-inited, before autosummary (builder-inited) reads api.rst
    _write_if_changed(Path(app.srcdir) / "errata.md", errata_markdown())
    _write_if_changed(Path(app.srcdir) / "api.rst", api_rst())


def setup(app: Any) -> dict[str, Any]:
    """Register the generators."""
    app.connect("config-inited", _write)
    return {"parallel_read_safe": True, "version": "1"}
