"""The ``wingrs`` command line."""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence

__all__ = ["main"]


def _cmd_analyze(args: argparse.Namespace) -> int:
    from .model import WingModel

    t0 = time.perf_counter()
    model = WingModel.frazer()
    res = model.analyze(args.velocities, v_max=args.v_max)
    if args.json:
        json.dump(res.to_dict(), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(f"{model.name}: m = {model.size}")
        print(res.to_text())
        print(f"(computed in {time.perf_counter() - t0:.3f} s)")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``wingrs`` command."""
    parser = argparse.ArgumentParser(prog="wingrs", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("analyze", help="open-loop analysis of the built-in wing model")
    p.add_argument("--velocities", type=float, nargs="+", default=[0.0, 5.0, 10.0, 15.0, 20.0],
                   help="air speeds to report (default: 0 5 10 15 20)")
    p.add_argument("--v-max", type=float, default=200.0,
                   help="upper end of the flutter and divergence search (default: 200)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=_cmd_analyze)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wingrs`` command."""
    from .errors import WingrsError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except WingrsError as exc:
        print(f"wingrs: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
