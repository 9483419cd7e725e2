"""``wingrs report --model MODEL --out DIR``: a report for any wing model.

Holds: the subcommand's arguments and their checks (before any long work: exit 2 with one
line for a bad ``--runs``, ``--format``, output path or model). ``--model thesis`` is the
thesis wing; a file is read by :func:`wingrs.loader.load_model` (matrices, ``[beam]`` or ``[modal]``); a
model's gust input (the ``[gust]`` table) becomes the report's turbulence comparison.
"""

from __future__ import annotations

import argparse
import time

from ._common import EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the subcommand."""
    r = sub.add_parser("report", help="a report for a wing model: poles, flutter, designs, effort, margins, sweep")
    r.add_argument("--model", required=True, help="a model file (wing.toml) or 'thesis' for the thesis wing")
    r.add_argument("--out", default="wingrs-model-report", help="output directory (default: wingrs-model-report)")
    r.add_argument("--runs", default="500", help="Monte Carlo runs per sweep cell, >= 2 (default 500)")
    r.add_argument("--seed", default="0", help="seed of the random disturbances (default 0)")
    r.add_argument("--format", default="html", help="report format: html or md (default html)")
    r.set_defaults(func=run)


def _load(spec: str) -> object:
    from pathlib import Path

    from ..errors import InputError
    from ..model import WingModel

    if spec == "thesis":
        from ..thesis import wing

        return wing()
    path = Path(spec)
    if not path.is_file():
        raise InputError(f"--model {spec!r}: no such file")
    from ..loader import load_model  # matrices, [beam] or [modal]: the loader of every subcommand

    loaded = load_model(path)
    if not isinstance(loaded.wing, WingModel):
        raise InputError(f"--model {spec!r}: a modal model without a wing model (give `density` for the RFA fit)")
    return loaded.wing


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    from .._validation import as_int
    from ..report import Turbulence, check_output, model_report
    from ..report.study.defaults import default_designs, default_settings
    from .reproduce import _int

    out, runs = check_output(args.out, args.format, _int(args.runs, "--runs"))
    seed = as_int(_int(args.seed, "--seed"), "seed", minimum=0)
    model = _load(args.model)
    t0 = time.perf_counter()
    settings = default_settings(model, runs, seed)  # type: ignore[arg-type]
    designs, skipped = default_designs(model, settings.v_design)  # type: ignore[arg-type]
    turbulence = Turbulence.from_model(model)  # type: ignore[arg-type]
    rep = model_report(model, out, designs, settings, fmt=args.format,  # type: ignore[arg-type]
                       skipped=skipped, progress=False if args.quiet else None, turbulence=turbulence)
    if turbulence is None and args.model != "thesis":
        print(f"{args.model}: no [gust] table, so no turbulence comparison (add one with force, sigma_w and L_w; "
              "`wingrs init` writes an example)")
    for label, why in skipped.items():
        print(f"{label}: not designed ({why})")
    print(f"wrote {rep.report_path} ({time.perf_counter() - t0:.1f} s)")
    return EXIT_OK
