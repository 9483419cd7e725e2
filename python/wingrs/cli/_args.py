"""Flag types, the model flags and the design flags shared by ``wingrs design`` and ``wingrs sweep``.

Holds: argparse types that refuse a bad value with a message naming it (argparse adds the
flag), :func:`add_model_arguments` / :func:`load_model` (``--model FILE`` or ``--thesis``;
loading is this one call), :func:`add_design_arguments` / :func:`build_designs` (the flags of
every method of :mod:`wingrs.design.registry`, read from its entries, and the designs they
ask for), and :func:`check_output` (an output path checked before any long work).
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

__all__ = ["positive_int", "nonneg_int", "finite_float", "positive_float", "nonneg_float", "unit_interval",
           "open_unit", "lhp_pole", "add_model_arguments", "load_model", "add_design_arguments", "build_designs",
           "design_choices", "check_method_flags", "check_output", "UsageError", "as_flags", "flags", "FLAGS",
           "KIND_TYPES"]


class UsageError(Exception):
    """A user error found by the command line itself (exit status 2, one line)."""


def _number(text: str, kind: type) -> Any:
    try:
        val = kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be {'an integer' if kind is int else 'a number'}; got {text!r}") from None
    if kind is float and not math.isfinite(val):
        raise argparse.ArgumentTypeError(f"must be finite; got {text!r}")
    return val


def positive_int(text: str) -> int:
    """An integer >= 1."""
    val = _number(text, int)
    if val < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1; got {text!r}")
    return int(val)


def nonneg_int(text: str) -> int:
    """An integer >= 0."""
    val = _number(text, int)
    if val < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0; got {text!r}")
    return int(val)


def finite_float(text: str) -> float:
    """A finite number."""
    return float(_number(text, float))


def positive_float(text: str) -> float:
    """A finite number > 0."""
    val = _number(text, float)
    if not val > 0:
        raise argparse.ArgumentTypeError(f"must be > 0; got {text!r}")
    return float(val)


def nonneg_float(text: str) -> float:
    """A finite number >= 0."""
    val = _number(text, float)
    if val < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0; got {text!r}")
    return float(val)


def unit_interval(text: str) -> float:
    """A number in [0, 1)."""
    val = _number(text, float)
    if not 0 <= val < 1:
        raise argparse.ArgumentTypeError(f"must satisfy 0 <= f < 1; got {text!r}")
    return float(val)


def open_unit(text: str) -> float:
    """A number in (0, 1)."""
    val = _number(text, float)
    if not 0 < val < 1:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1 (exclusive); got {text!r}")
    return float(val)


def lhp_pole(text: str) -> complex:
    """A complex number with a negative real part (``-12.5`` or ``-3+4j``)."""
    try:
        val = complex(text.replace(" ", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number such as -12.5 or -3+4j; got {text!r}") from None
    if not (math.isfinite(val.real) and math.isfinite(val.imag)) or val.real >= 0:
        raise argparse.ArgumentTypeError(f"must be finite with a negative real part; got {text!r}")
    return val


def add_model_arguments(p: argparse.ArgumentParser) -> None:
    """``--model FILE`` or ``--thesis`` (exactly one)."""
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--model", metavar="FILE", help="the wing model file (.toml, .npz)")
    g.add_argument("--thesis", action="store_true",
                   help="the thesis wing, with the thesis's choices (chapter 5 for least effort, chapter 6 for "
                        "the Nyquist array) for every design flag not given")


def load_model(args: argparse.Namespace) -> Any:
    """The wing the flags name: ``wingrs.thesis.wing()`` or ``WingModel.from_file(--model)``."""
    if args.thesis:
        from ..thesis import wing

        return wing()
    path = Path(args.model)
    if not path.exists():
        raise UsageError(f"--model: no such file: {args.model}")
    if not path.is_file():
        raise UsageError(f"--model: not a file: {args.model}")
    if not os.access(path, os.R_OK):
        raise UsageError(f"--model: cannot read {args.model}")
    from ..loader import load_model as load_any

    loaded = load_any(path)  # matrices, [beam] or [modal]
    if loaded.wing is None:
        raise UsageError(f"--model: {args.model} is a modal model without a wing model (give `density` in its meta "
                         "for the RFA fit)")
    return loaded.wing


def check_output(text: str | None, flag: str, suffixes: tuple[str, ...]) -> Path | None:
    """The output path, refused (UsageError) if its extension is unknown, it is a directory, or it cannot be written."""
    if text is None:
        return None
    path = Path(text)
    if path.is_dir():
        raise UsageError(f"{flag}: {text} is a directory; give a file name")
    if path.suffix.lower() not in suffixes:
        raise UsageError(f"{flag}: unknown extension {path.suffix or '(none)'!r} in {text}; use "
                         f"{' or '.join(suffixes)}")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        raise UsageError(f"{flag}: the directory {parent} does not exist")
    if not parent.is_dir():
        raise UsageError(f"{flag}: {parent} is a file, not a directory")
    if path.exists() and not os.access(path, os.W_OK):
        raise UsageError(f"{flag}: {text} is not writable")
    if not path.exists() and not os.access(parent, os.W_OK):
        raise UsageError(f"{flag}: cannot write in {parent}")
    return path


#: The type of each kind of method option (:data:`wingrs.design.registry.OPTION_KINDS`).
KIND_TYPES = {"number": finite_float, "positive": positive_float, "nonnegative": nonneg_float,
              "fraction": unit_interval, "open-fraction": open_unit, "count": positive_int, "index": nonneg_int,
              "pole": lhp_pole}


def add_design_arguments(p: argparse.ArgumentParser) -> None:
    """``--v``, ``--reduced`` and the flags of every registered design method, one group per method."""
    from ..design.registry import METHODS

    p.add_argument("--v", type=nonneg_float, default=None,
                   help="design speed (default: the model's design speed, else 0)")
    p.add_argument("--reduced", action="store_true",
                   help="close every loop around the reduced model (default: the full model); the Nyquist "
                        "array and LQG are then also designed on it")
    users: dict[str, list[str]] = {}
    for method in METHODS.values():
        for opt in method.options:
            users.setdefault(opt.flag, []).append(method.label)
    added: set[str] = set()
    for method in METHODS.values():
        group = p.add_argument_group(method.label, method.summary)
        exclusive: dict[str, Any] = {}
        for opt in method.options:
            if opt.flag in added:
                continue
            added.add(opt.flag)
            where = group
            if opt.group:
                if opt.group not in exclusive:
                    exclusive[opt.group] = group.add_mutually_exclusive_group()
                where = exclusive[opt.group]
            nargs = None if opt.values is None else (opt.values if isinstance(opt.values, int) else "+")
            text = opt.help + (" (required)" if opt.required else "")
            if len(users[opt.flag]) > 1:
                text += f" (for {', '.join(users[opt.flag])})"
            where.add_argument(opt.flag, dest=_dest(opt.flag), type=KIND_TYPES[opt.kind], nargs=nargs, default=None,
                               metavar=opt.metavar or opt.flag[2:].upper().replace("-", "_"), help=text)


def _dest(flag: str) -> str:
    """The namespace attribute of a method option (kept apart from the subcommand's own flags)."""
    return "method_" + flag[2:].replace("-", "_")


#: Library argument names and the flags that set them (to name the flag in an error), besides the design
#: methods' options (:func:`flags`).
FLAGS = {"v": "--v", "v_max": "--v-max", "runs": "--runs", "t_end": "--t-end", "dt": "--dt", "hold": "--hold",
         "velocities": "--velocities", "results": "--results", "chunk_runs": "--chunk-runs", "retries": "--retries"}


def flags() -> dict[str, str]:
    """Library argument name -> flag, the design methods' options included."""
    from ..design.registry import METHODS

    out = {name: opt.flag for m in METHODS.values() for opt in m.options for name in (opt.keyword, *opt.also)}
    return {**out, **FLAGS}


def as_flags(exc: Exception) -> UsageError:
    """A library error whose message names arguments (```name```) restated with the flags that set them."""
    msg = str(exc)
    for name, flag in flags().items():
        msg = msg.replace(f"`{name}`", flag)
    return UsageError(msg)


def _counted(values: list[Any], opt: Any, m: int) -> Any:
    """A flag's values shaped as the option says (one value, that many, one or m, m - 1, an m x m matrix)."""
    import numpy as np

    n = len(values) if isinstance(values, list) else 1
    if opt.values is None or isinstance(opt.values, int):
        return tuple(values) if isinstance(values, list) else values
    if opt.values == "m":
        if n not in (1, m):
            raise UsageError(f"{opt.flag}: needs 1 or {m} values for this {m}-DOF model; got {n}")
        return values[0] if n == 1 else list(values)
    if opt.values == "m-1":
        if n != m - 1:
            raise UsageError(f"{opt.flag}: needs {m - 1} value(s) for this {m}-DOF model; got {n}")
        return list(values)
    if n != m * m:
        raise UsageError(f"{opt.flag}: needs {m * m} values ({m} x {m}, row by row); got {n}")
    return np.array(values, dtype=float).reshape(m, m)


def check_method_flags(args: argparse.Namespace, methods: list[Any]) -> None:
    """Refuse a method flag that none of the chosen methods takes (it would be silently ignored)."""
    from ..design.registry import METHODS

    used = {opt.flag for m in methods for opt in m.options}
    for m in METHODS.values():
        for opt in m.options:
            if opt.flag not in used and getattr(args, _dest(opt.flag)) is not None:
                names = ", ".join(x.name for x in methods)
                raise UsageError(f"{opt.flag} is a flag of the {m.name} design; it does not apply to {names}")


def design_choices(args: argparse.Namespace, method: Any, m: int) -> dict[str, Any]:
    """The builder's choices from the flags: given flags, else (under ``--thesis``) the thesis's choice, else the
    option's default; an option left out of an exclusive group given elsewhere keeps no default."""
    base = _thesis_choices(method.name) if args.thesis else {}
    given = {opt.keyword: _counted(getattr(args, _dest(opt.flag)), opt, m) for opt in method.options
             if getattr(args, _dest(opt.flag)) is not None}
    taken = {opt.group for opt in method.options if opt.group and opt.keyword in given}
    out: dict[str, Any] = {}
    for opt in method.options:
        if opt.keyword in given:
            out[opt.keyword] = given[opt.keyword]
        elif opt.group and opt.group in taken:
            out[opt.keyword] = None
        else:
            out[opt.keyword] = base.get(opt.keyword, opt.default)
        if opt.required and out[opt.keyword] is None:
            raise UsageError(f"{opt.flag} is required for the {method.name} design ({opt.help})")
    out["reduced"] = bool(args.reduced or base.get("reduced", False))
    return out


def _thesis_choices(name: str) -> dict[str, Any]:
    from ..thesis.cases import METHOD_CHOICES

    return dict(METHOD_CHOICES.get(name, {}))


def build_designs(args: argparse.Namespace, model: Any, names: list[str]) -> dict[str, Any]:
    """The designs the flags ask for, by name: built in the registry's order (a method may use one built
    before it, as LQG matches least effort), returned in the order asked."""
    from ..design.registry import METHODS, design_method
    from ..errors import WingrsError

    methods = [design_method(n) for n in names]
    check_method_flags(args, methods)
    choices = {m.name: design_choices(args, m, model.size) for m in methods}
    built: dict[str, Any] = {}
    for name, method in METHODS.items():
        if name in choices:
            try:
                built[name] = method.build(model, args.v, choices[name], dict(built))
            except WingrsError as exc:
                raise as_flags(exc) from None
    return {n: built[n] for n in names}
