"""``wingrs analyze``: the open-loop picture of a wing model (a user's file, or the thesis wing when asked).

``--model FILE`` or ``--thesis`` is required: nothing falls back to the thesis wing unasked. A model's
gust input is printed with it; a beam or modal file's ``[flutter]`` table adds its p-k analysis (the SOL
145-style summary with ``--pk-table``) and the flutter-margin verdict.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

#: Speeds reported for the thesis wing when none are given (its chapters 7-9 use them).
THESIS_SPEEDS = [0.0, 5.0, 10.0, 15.0, 20.0]


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the subcommand."""
    p = sub.add_parser("analyze", help="open-loop analysis of a wing model (--model FILE or --thesis)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--model", metavar="FILE", default=None,
                   help="wing model file (.toml or .npz; `wingrs init` writes a template)")
    g.add_argument("--thesis", action="store_true",
                   help="the thesis wing (Frazer, Duncan & Collar data, thesis equations 3.4-3.5)")
    p.add_argument("--velocities", type=float, nargs="+", default=None,
                   help="air speeds to report (default: five over the model's speed_range; "
                        "0 5 10 15 20 for the thesis wing)")
    p.add_argument("--v-max", type=float, default=None,
                   help="upper end of the flutter and divergence search (default: the top of the model's "
                        "speed_range, else 200)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.add_argument("--pk-table", action="store_true",
                   help="print the whole p-k table (NASTRAN flutter-summary layout) of a [flutter] table")
    p.set_defaults(func=run)


def model_from_args(args: argparse.Namespace) -> tuple[Any, str]:
    """The model to analyse, and a line saying which one it is."""
    from ._args import load_model

    model = load_model(args)
    if args.thesis:
        return model, "model: the thesis wing (Frazer, Duncan & Collar data, thesis equations 3.4-3.5)"
    return model, f"model: {model.name} (m = {model.size}) from {args.model}"


def _flutter(args: argparse.Namespace) -> Any:
    """The ``[flutter]`` analysis of a beam or modal file: ``(summary, margin)``, or None."""
    if args.thesis:
        return None
    from ..loader import load_model

    loaded = load_model(args.model)
    if loaded.flutter is None or loaded.system is None:
        return None
    return loaded.flutter.run(loaded.system)


def _state_space(model: Any, velocities: Any, v_max: Any, has_pk: bool) -> tuple[Any, str]:
    """The open-loop analysis, or (with a p-k analysis to fall back on) why the core could not give it."""
    from ..errors import ConvergenceError

    try:
        return model.analyze(velocities, v_max=v_max), ""
    except ConvergenceError as exc:
        if not has_pk:
            raise
        return None, f"state-space analysis not available ({exc}); the p-k analysis below is the flutter answer"


def run(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    model, which = model_from_args(args)
    velocities = args.velocities
    if velocities is None and args.thesis:
        velocities = THESIS_SPEEDS
    pk = _flutter(args)
    res, why = _state_space(model, velocities, args.v_max, pk is not None)
    if args.json:
        out = res.to_dict() if res is not None else {"state_space": why}
        out["which_model"] = which
        if pk is not None:
            out["pk"] = pk[0].to_dict()
            out["flutter_margin"] = None if pk[1] is None else pk[1].to_dict()
        from ..gustinput import gust_to_dict

        g = getattr(model, "gust", None)
        out["gust"] = None if g is None else gust_to_dict(g, plain=True)
        json.dump(out, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(which)
        units = model.units
        if units:
            print("units: " + ", ".join(f"{k} {v}" for k, v in units.items()))
        lags = (f", {len(model.lags)} aerodynamic lag terms ({model.n_states} states, reference length "
                f"{model.reference_length:g})" if model.lags else "")
        print(f"{model.name}: m = {model.size}{lags}")
        g = getattr(model, "gust", None)
        if g is not None:
            print(f"gust input: force {[float(f'{x:.6g}') for x in g.force]} per unit gust angle of attack per v^2 "
                  f"({'Kussner build-up' if g.kussner else 'quasi-steady'}), sigma_w {g.sigma_w:g}, L_w {g.L_w:g} "
                  f"({g.form}); `wingrs report --model` compares Dryden and von Karman turbulence")
        print(res.to_text() if res is not None else why)
        if pk is not None:
            print(pk[0].to_text() if args.pk_table else pk[0].describe())
            for c in pk[0].crossings:
                print(f"  {c.describe()} [condition {c.condition + 1}: {pk[0].conditions[c.condition].label()}]")
            if pk[1] is not None:
                print(pk[1].describe())
        print(f"(computed in {time.perf_counter() - t0:.3f} s)")
    return 0
