"""``wingrs sweep``: a Monte Carlo sweep of designs x speeds on a wing model, written as CSV or Parquet.

Holds: the subcommand's parser, the checks made before any work (flags, output path, Dask
scheduler) and :func:`run`.
"""

from __future__ import annotations

import argparse
from typing import Any

from ._args import (
    UsageError,
    add_design_arguments,
    add_model_arguments,
    as_flags,
    build_designs,
    check_output,
    load_model,
    nonneg_float,
    nonneg_int,
    positive_float,
    positive_int,
)
from ._common import EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the subcommand."""
    from ..design.registry import METHODS

    w = sub.add_parser("sweep", help="Monte Carlo sweep of designs x speeds on a wing model, as CSV or Parquet")
    add_model_arguments(w)
    default = [name for name, m in METHODS.items() if m.default]
    w.add_argument("--designs", nargs="+", choices=list(METHODS), default=default,
                   help=f"the design methods (default: {' '.join(default)})")
    add_design_arguments(w)
    w.add_argument("--velocities", type=nonneg_float, nargs="+", default=None,
                   help="plant speeds (default: under --thesis the speeds of the thesis chapters 7-9, "
                        "0 5 10 15 20; for a model file 5 speeds over its speed_range)")
    w.add_argument("--runs", type=positive_int, default=1000)
    w.add_argument("--t-end", type=positive_float, default=10.0)
    w.add_argument("--dt", type=positive_float, default=1e-3)
    w.add_argument("--std", type=nonneg_float, default=1.0,
                   help="disturbance standard deviation on every channel (default 1)")
    w.add_argument("--hold", type=positive_float, default=0.01, help="disturbance hold time in s (default 0.01)")
    w.add_argument("--placement", choices=("output", "force"), default="output")
    w.add_argument("--seed", type=nonneg_int, default=0, help="seed of the noise streams (default 0)")
    w.add_argument("--backend", choices=("local", "dask"), default="local")
    w.add_argument("--scheduler", default=None, help="dask scheduler address (default: a local cluster)")
    w.add_argument("--chunk-runs", type=positive_int, default=None,
                   help="runs per engine call or Dask task (default: at most 65536); the table does not depend on it")
    w.add_argument("--retries", type=nonneg_int, default=2, help="retries of a failed Dask task (default 2)")
    w.add_argument("--results", default=None,
                   help="partial results file: each finished cell's row is appended to it, and the same sweep run "
                        "again with it runs only the cells it lacks")
    w.add_argument("--out", default="sweep.csv", help="output file, .csv or .parquet (default sweep.csv)")
    w.add_argument("--quiet", action="store_true",
                   help="no progress (default: a bar on a terminal, otherwise one line per stage on stderr)")
    w.set_defaults(func=run)


def _check_parquet() -> None:
    import importlib.util

    if importlib.util.find_spec("pyarrow") is None:
        raise UsageError("--out: writing .parquet needs pyarrow (pip install 'wingrs[parquet]')")


def _connect(args: argparse.Namespace) -> Any:
    """The Dask client, connected before any work (an unreachable scheduler is a usage error)."""
    if args.backend != "dask":
        if args.scheduler is not None:
            raise UsageError("--scheduler needs --backend dask")
        return None
    try:
        from dask.distributed import Client
    except ImportError:
        raise UsageError("--backend dask needs dask.distributed (pip install 'wingrs[dask]')") from None
    if args.scheduler is None:
        return Client()
    try:
        return Client(args.scheduler, timeout="5s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise UsageError(f"--scheduler: cannot reach the dask scheduler at {args.scheduler} ({exc})") from None


class _Log:
    """While a sweep runs, its ``wingrs.sweep`` log lines (INFO) go to stderr, and only there."""

    def __init__(self, on: bool) -> None:
        import logging

        self.logger = logging.getLogger("wingrs.sweep")
        self.saved = (self.logger.level, self.logger.propagate)
        self.handler: logging.Handler | None = None
        if on:
            self.handler = logging.StreamHandler()
            self.handler.setFormatter(logging.Formatter("wingrs: %(message)s"))
            self.logger.addHandler(self.handler)
            self.logger.setLevel(logging.INFO)
            self.logger.propagate = False

    def __enter__(self) -> _Log:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.handler is not None:
            self.logger.removeHandler(self.handler)
            self.logger.setLevel(self.saved[0])
            self.logger.propagate = self.saved[1]


def _velocities(args: argparse.Namespace, model: Any) -> list[float]:
    """``--velocities``, or its default: the thesis's speeds under ``--thesis``, else 5 speeds over the
    model's ``speed_range`` (a model without one needs the flag)."""
    if args.velocities is not None:
        return list(args.velocities)
    if args.thesis:
        from ..thesis.cases import SPEEDS

        return list(SPEEDS)
    if model.speed_range is None:
        raise UsageError("--velocities is required: the model file gives no speed_range")
    lo, hi = model.speed_range
    return [lo + (hi - lo) * i / 4 for i in range(5)]


def run(args: argparse.Namespace) -> int:
    """Check every flag, the output path and the scheduler, then sweep and write the table."""
    from ..errors import WingrsError

    if args.results is not None:
        from ..sweep._results import check_path

        try:
            check_path(args.results)
        except WingrsError as exc:
            raise as_flags(exc) from None
    out = check_output(args.out, "--out", (".csv", ".parquet"))
    assert out is not None
    if out.suffix.lower() == ".parquet":
        _check_parquet()
    for flag, val in (("--t-end", args.t_end), ("--hold", args.hold)):
        steps = val / args.dt
        if abs(steps - round(steps)) > 1e-9 * max(1.0, steps) or round(steps) < 1:
            raise UsageError(f"{flag} must be a whole multiple of --dt ({args.dt:g}); got {val:g}")
    from ..simulate import WhiteNoise
    from ..sweep import sweep

    model = load_model(args)
    velocities = _velocities(args, model)
    client = _connect(args)
    try:
        try:
            designs = build_designs(args, model, list(dict.fromkeys(args.designs)))
            noise = WhiteNoise({f"delta[{i}]": args.std for i in range(model.size)}, hold=args.hold)
            with _Log(not args.quiet):
                df = sweep(designs, velocities, runs=args.runs, t_end=args.t_end, dt=args.dt,
                           disturbance=noise, seed=args.seed, backend=args.backend, client=client,
                           chunk_runs=args.chunk_runs, retries=args.retries, results=args.results,
                           reduced=args.reduced, placement=args.placement, progress=False if args.quiet else None)
        except WingrsError as exc:
            raise as_flags(exc) from None
    finally:
        if client is not None:
            client.close()
    if out.suffix.lower() == ".parquet":
        df.to_parquet(out, index=False)
    else:
        df.to_csv(out, index=False)
    if not args.quiet:
        print(df.to_string(index=False))
    print(f"wrote {len(df)} rows to {out}")
    return EXIT_OK
