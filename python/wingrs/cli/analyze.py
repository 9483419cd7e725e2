"""``wingrs analyze``: the open-loop picture of a wing model (a user's file, or the thesis wing when asked).

``--model FILE`` or ``--thesis`` is required: nothing falls back to the thesis wing unasked. A model's
gust input is printed with it.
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
    p.set_defaults(func=run)


def model_from_args(args: argparse.Namespace) -> tuple[Any, str]:
    """The model to analyse, and a line saying which one it is."""
    from ._args import load_model

    model = load_model(args)
    if args.thesis:
        return model, "model: the thesis wing (Frazer, Duncan & Collar data, thesis equations 3.4-3.5)"
    return model, f"model: {model.name} (m = {model.size}) from {args.model}"


def run(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    model, which = model_from_args(args)
    velocities = args.velocities
    if velocities is None and args.thesis:
        velocities = THESIS_SPEEDS
    res = model.analyze(velocities, v_max=args.v_max)
    if args.json:
        out = res.to_dict()
        out["which_model"] = which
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
        print(res.to_text())
        print(f"(computed in {time.perf_counter() - t0:.3f} s)")
    return 0
