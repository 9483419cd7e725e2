"""``wingrs reproduce``: the thesis reproduction report.

Holds: the subcommand's arguments and their checks (all before any long work: a bad
``--runs``, ``--format`` or output path exits 2 with one line).
"""

from __future__ import annotations

import argparse
import time

from ._common import EXIT_FAILED, EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the subcommand."""
    r = sub.add_parser("reproduce", help="regenerate the thesis figure by figure with a verdict on every number")
    r.add_argument("--out", default="wingrs-report", help="output directory (default: wingrs-report)")
    r.add_argument("--runs", default="2000", help="Monte Carlo runs per energy curve, >= 2 (default 2000)")
    r.add_argument("--seed", default="0", help="seed of the random disturbances (default 0)")
    r.add_argument("--format", default="html", help="report format: html or md (default html)")
    r.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    from .._validation import as_int
    from ..report import check_output, reproduce

    check_output(args.out, args.format, _int(args.runs, "--runs"))
    seed = as_int(_int(args.seed, "--seed"), "seed", minimum=0)
    t0 = time.perf_counter()
    rep = reproduce(args.out, runs=_int(args.runs, "--runs"), seed=seed, fmt=args.format,
                    progress=False if args.quiet else None)
    counts = rep.counts()
    print(f"wrote {rep.report_path} and {len(rep.figures)} figures in {rep.out_dir / 'figures'} "
          f"({time.perf_counter() - t0:.1f} s)")
    print("printed numbers: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    kinds = sorted({c.verdict for c in rep.claims})
    print("claims: " + ", ".join(f"{k} {sum(1 for c in rep.claims if c.verdict == k)}" for k in kinds))
    return EXIT_FAILED if counts.get("unexplained") else EXIT_OK


def _int(text: str, flag: str) -> int:
    from ..errors import InputError

    try:
        return int(text)
    except (TypeError, ValueError):
        raise InputError(f"`{flag}` must be a whole number; got {text!r}") from None
