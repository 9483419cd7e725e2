"""``wingrs design``: a design of any registered method on a wing model, printed or written as JSON.

Holds: the subcommand's parser and :func:`run`.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from .._plain import plain
from ._args import add_design_arguments, add_model_arguments, build_designs, check_output, load_model, positive_float
from ._common import EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the subcommand."""
    from ..design.registry import METHODS

    p = sub.add_parser("design", help="design a controller for a wing model (--method " + ", ".join(METHODS) + ")")
    add_model_arguments(p)
    p.add_argument("--method", required=True, choices=list(METHODS), help="the design method")
    add_design_arguments(p)
    p.add_argument("--v-max", type=positive_float, default=None,
                   help="also search the closed-loop flutter speed up to this speed")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.add_argument("--out", default=None, help="also write the design as JSON to this .json file")
    p.set_defaults(func=run)


def design_report(design: Any, method: str, model: Any, flutter: Any) -> dict[str, Any]:
    """The design as plain data: the model, the method and the design's own :meth:`~wingrs.design.Design.summary`."""
    out: dict[str, Any] = {"model": getattr(model, "name", "wing"), "m": int(model.size), "method": method,
                           "v": design.v, **design.summary()}
    if flutter is not None:
        out["closed_loop_flutter"] = flutter.to_dict()
    return plain(out)


def _text(rep: dict[str, Any], design: Any) -> str:
    import numpy as np

    lines = [f"{rep['model']}: m = {rep['m']}, {rep['method']} design at v = {rep['v']:g}", design.describe()]
    lines += [f"{key} = {plain(np.asarray(val).tolist())}" for key, val in design.gain_table().items()]
    lines.append(f"stability: {design.stability.describe()}")
    if "closed_loop_flutter" in rep:
        fl = rep["closed_loop_flutter"]
        lines.append("closed-loop flutter speed: " + (f"{fl['speed']:.6g} ({fl['frequency']:.4g} rad/s)"
                                                      if fl["speed"] is not None else fl["reason"]))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Check every flag and the output path, then design."""
    out = check_output(args.out, "--out", (".json",))
    model = load_model(args)
    design = build_designs(args, model, [args.method])[args.method]
    flutter = None
    if args.v_max is not None:
        from ..analysis import closed_loop_flutter

        flutter = closed_loop_flutter(design, args.v_max, reduced=bool(args.reduced))
    rep = design_report(design, args.method, model, flutter)
    if out is not None:
        out.write_text(json.dumps(rep, indent=2) + "\n")
    if args.json:
        json.dump(rep, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(_text(rep, design))
        if out is not None:
            print(f"wrote {out}")
    return EXIT_OK
