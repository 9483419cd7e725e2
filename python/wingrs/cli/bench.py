"""``wingrs bench``: workload W1 against the peers, interleaved and repeated, and the roofline."""

from __future__ import annotations

import argparse
import json
import sys


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the subcommand."""
    b = sub.add_parser("bench", help="benchmark W1 against numba, JAX, numpy, scipy and python-control")
    b.add_argument("--runs", type=int, default=10_000, help="runs for wingrs (default 10000)")
    b.add_argument("--t-end", type=float, default=10.0, help="horizon in s (default 10)")
    b.add_argument("--dt", type=float, default=1e-3, help="step in s (default 0.001)")
    b.add_argument("--subsample", type=int, default=20,
                   help="runs for the lsim/forced_response loops and the agreement check (default 20)")
    b.add_argument("--numpy-runs", type=int, default=2048,
                   help="runs for the numpy, numba and JAX batches (default 2048)")
    b.add_argument("--repeats", type=int, default=5, help="rounds of all contenders (default 5)")
    b.add_argument("--peers", default=None,
                   help="comma-separated peers to run (default all: numba_rk4, numba_onestep, jax_onestep, "
                        "jax_onestep_random, numpy_rk4, numpy_map, lsim, forced_response)")
    b.add_argument("--no-roofline", action="store_true", help="skip the roofline measurement")
    b.add_argument("--memory-runs", type=int, default=100_000,
                   help="runs of the summary-mode memory check (0 to skip; default 100000)")
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--json", action="store_true", help="print JSON")
    b.set_defaults(func=run)


def _peers(args: argparse.Namespace) -> tuple[str, ...]:
    from ..bench import PEERS

    return PEERS if args.peers is None else tuple(p.strip() for p in args.peers.split(",") if p.strip())


def _check(args: argparse.Namespace) -> str | None:
    from ..bench import PEERS

    unknown = [p for p in _peers(args) if p not in PEERS]
    if unknown:
        return f"--peers: unknown {', '.join(unknown)}; valid: {', '.join(PEERS)}"
    for name in ("runs", "subsample", "numpy_runs", "repeats"):
        if getattr(args, name) < 1:
            return f"--{name.replace('_', '-')} must be at least 1, got {getattr(args, name)}"
    if args.memory_runs < 0:
        return f"--memory-runs must be at least 0, got {args.memory_runs}"
    for name in ("t_end", "dt"):
        v = getattr(args, name)
        if not v > 0 or v == float("inf"):
            return f"--{name.replace('_', '-')} must be a positive finite number, got {v}"
    return None


def run(args: argparse.Namespace) -> int:
    from ..bench import run_w1, summary_peak_memory
    from ._common import EXIT_USAGE

    problem = _check(args)
    if problem:
        print(f"wingrs bench: {problem}", file=sys.stderr)
        return EXIT_USAGE
    rep = run_w1(runs=args.runs, t_end=args.t_end, dt=args.dt, subsample=args.subsample, seed=args.seed,
                 numpy_runs=args.numpy_runs, repeats=args.repeats, peers=_peers(args),
                 roofline_sizes=() if args.no_roofline else (12, 24, 48, 96), progress=not args.json)
    mem = summary_peak_memory(args.memory_runs, args.t_end, args.dt) if args.memory_runs else None
    if args.json:
        d = rep.to_dict()
        d["summary_memory"] = mem
        json.dump(d, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    print(rep.to_text())
    one = rep.row("wingrs (1 thread)")
    allt = next(r for r in rep.rows if r.tool.startswith("wingrs (") and r.tool != "wingrs (1 thread)")
    print(f"\nthread scaling: {one.ratio:.2f}x (median; {one.ratio_min:.2f} - {one.ratio_max:.2f}) "
          f"({allt.tool} against 1 thread)")
    missing = [lib for lib in ("numba", "jax") if not rep.info.get(lib)]
    if missing:
        print(f"{' and '.join(missing)} not installed: no peer of theirs (pip install 'wingrs[bench]')")
    if mem:
        print(f"summary mode, {mem['runs']} runs: peak RSS {mem['peak_mb']:.0f} MB "
              f"(after import {mem['baseline_mb']:.0f} MB), {mem['seconds']:.1f} s")
    return 0
