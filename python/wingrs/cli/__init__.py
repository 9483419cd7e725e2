"""The ``wingrs`` command line: one module per subcommand, assembled here.

Holds: the parser, the dispatch and the last line of defence that turns any
wingrs error into one line on stderr and exit status 2, and Ctrl-C into status
130.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import NoReturn

from . import analyze, bench, design, init, report, reproduce, sweep
from ._args import UsageError
from ._common import EXIT_INTERRUPTED, EXIT_USAGE

__all__ = ["main", "build_parser"]

_SUBCOMMANDS = (init, analyze, design, reproduce, report, sweep, bench)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit status 2 (no usage block)."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``wingrs`` command."""
    from .._core import __version__

    # no abbreviations at the top: argparse matches them against every argument, so a subcommand's
    # ``--v`` would be "ambiguous: --version, --verbose" (the subcommands keep their own rules)
    parser = _Parser(prog="wingrs", description="Design and simulate flutter-suppression controllers for "
                     "multivariable wing models (see wingrs COMMAND --help).", allow_abbrev=False)
    parser.add_argument("--version", action="version", version=f"wingrs {__version__}")
    _add_log_flags(parser, False)
    sub = parser.add_subparsers(dest="command", required=True)
    for mod in _SUBCOMMANDS:
        mod.add_parser(sub)
    for sp in sub.choices.values():  # after the subcommand too: ``wingrs reproduce --quiet``
        _add_log_flags(sp, argparse.SUPPRESS)
    return parser


def _add_log_flags(parser: argparse.ArgumentParser, default: object) -> None:
    """``--quiet`` and ``--verbose`` (a subcommand that has its own ``--quiet`` keeps it: same meaning)."""
    own = parser._option_string_actions.get("--quiet")
    if own is not None and default is argparse.SUPPRESS:
        own.default = argparse.SUPPRESS  # ``wingrs --quiet sweep`` is not undone by the subcommand's default
    if own is None:
        parser.add_argument("--quiet", action="store_true", default=default,
                            help="no progress bar and no stage lines: warnings and errors only")
    if "--verbose" not in parser._option_string_actions:
        parser.add_argument("--verbose", action="store_true", default=default,
                            help="also log the time of every stage and the details (DEBUG)")


class _Log:
    """While a command runs, the ``wingrs`` log goes to stderr at the level its flags ask for."""

    def __init__(self, args: argparse.Namespace) -> None:
        import logging

        quiet, verbose = bool(getattr(args, "quiet", False)), bool(getattr(args, "verbose", False))
        if quiet and verbose:
            raise UsageError("--quiet and --verbose cannot be used together")
        self.logger = logging.getLogger("wingrs")
        self.saved = (self.logger.level, self.logger.propagate)
        self.handler = logging.StreamHandler(sys.stderr)
        self.handler.setFormatter(logging.Formatter("wingrs: %(message)s"))
        self.level = logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO

    def __enter__(self) -> _Log:
        self.logger.addHandler(self.handler)
        self.logger.setLevel(self.level)
        self.logger.propagate = False
        return self

    def __exit__(self, *exc: object) -> None:
        self.logger.removeHandler(self.handler)
        self.logger.setLevel(self.saved[0])
        self.logger.propagate = self.saved[1]


def _one_line_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                      line: str | None = None) -> str:
    return f"wingrs: warning: {message}\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wingrs`` command."""
    import warnings

    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a bad flag (already reported in one line)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else EXIT_USAGE)
    shown = warnings.formatwarning
    warnings.formatwarning = _one_line_warning  # warnings (unstable loops, ...) as one line each
    try:
        return _run(args)
    finally:
        warnings.formatwarning = shown


def _in_flags(message: str, args: argparse.Namespace) -> str:
    """A library message naming arguments (```v_max```) restated with this command's flags (``--v-max``)."""
    for dest in vars(args):
        if dest not in ("func", "command"):
            message = message.replace(f"`{dest}`", "--" + dest.replace("_", "-"))
    return message


def _run(args: argparse.Namespace) -> int:
    from ..errors import WingrsError

    try:
        with _Log(args):
            return int(args.func(args))
    except (WingrsError, UsageError) as exc:
        print(f"wingrs: error: {_in_flags(str(exc), args)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("wingrs: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader of stdout went away (``wingrs ... | head``): not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
