"""Flag types, the model flags and the design flags shared by ``wingrs design`` and ``wingrs sweep``.

Holds: argparse types that refuse a bad value with a message naming it (argparse adds the
flag), :func:`add_model_arguments` / :func:`load_model` (``--model FILE`` or ``--thesis``;
loading is this one call), :func:`add_design_arguments` / :func:`build_design` (the
least-effort and Nyquist-array choices), and :func:`check_output` (an output path checked
before any long work).
May import: the standard library at import time; ``wingrs`` lazily inside functions.
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

__all__ = ["positive_int", "nonneg_int", "finite_float", "positive_float", "nonneg_float", "unit_interval",
           "open_unit", "lhp_pole", "add_model_arguments", "load_model", "add_design_arguments", "build_design",
           "check_output", "UsageError", "as_flags", "FLAGS"]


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


def add_design_arguments(p: argparse.ArgumentParser) -> None:
    """The flags of the least-effort and Nyquist-array designs."""
    p.add_argument("--v", type=nonneg_float, default=None,
                   help="design speed (default: the model's design speed, else 0)")
    p.add_argument("--reduced", action="store_true",
                   help="close every loop around the reduced model (default: the full model); the Nyquist "
                        "array is then also designed on it")
    le = p.add_argument_group("least effort")
    le.add_argument("--x", type=finite_float, help="controller zero at s = -x (required for least effort)")
    b = le.add_mutually_exclusive_group()
    b.add_argument("--b0", type=positive_float, help="root-locus gain of b(s) = b0 (s + x)")
    b.add_argument("--zeta", type=open_unit, help="choose b0 so that a root-locus branch reaches this damping")
    le.add_argument("--branch", type=nonneg_int, default=None,
                    help="root-locus branch for --zeta (0, the default: the least damped open-loop pair)")
    le.add_argument("--n", type=finite_float, nargs="+", help="gain ratios (m - 1 values; default: least effort)")
    le.add_argument("--ss", type=finite_float, nargs="+", metavar="S",
                    help="steady state r -> y, m*m values row by row (default: the identity)")
    le.add_argument("--f", type=unit_interval, nargs="+", metavar="F",
                    help="outer feedback gain(s), one or m values in [0, 1) (default 0)")
    le.add_argument("--notch-poles", type=lhp_pole, nargs=2, metavar="P",
                    help="add a notch on the least damped pair with these two poles (e.g. -12.5 -13)")
    le.add_argument("--starts", type=positive_int, default=25, help="descents of the m >= 3 search (default 25)")
    le.add_argument("--search-seed", type=nonneg_int, default=0,
                    help="seed of the sampled directions of the m >= 4 search (default 0)")
    na = p.add_argument_group("Nyquist array")
    na.add_argument("--gains", type=positive_float, nargs="+", help="loop gains, one or m values (default 1)")


#: Library argument names and the flags that set them (to name the flag in an error).
FLAGS = {"x": "--x", "b0": "--b0", "zeta": "--zeta", "branch": "--branch", "n": "--n", "Ss": "--ss", "F": "--f",
         "poles": "--notch-poles", "starts": "--starts", "seed": "--search-seed", "v": "--v", "gains": "--gains",
         "v_max": "--v-max", "runs": "--runs", "t_end": "--t-end", "dt": "--dt", "hold": "--hold",
         "velocities": "--velocities", "q": "--lqg-q", "results": "--results", "chunk_runs": "--chunk-runs",
         "retries": "--retries"}


def as_flags(exc: Exception) -> UsageError:
    """A library error whose message names arguments (```name```) restated with the flags that set them."""
    msg = str(exc)
    for name, flag in FLAGS.items():
        msg = msg.replace(f"`{name}`", flag)
    return UsageError(msg)


def _thesis_defaults(args: argparse.Namespace, method: str) -> dict[str, Any]:
    from ..thesis import cases

    if method == "least-effort":
        return {"x": cases.CH5_X, "b0": cases.CH5_B0, "Ss": cases.CH5_SS, "F": cases.CH5_F,
                "notch_poles": cases.NOTCH_POLES}
    return {"gains": cases.NA_GAINS, "reduced": True}


def _matrix(values: list[float] | None, m: int, flag: str) -> Any:
    import numpy as np

    if values is None:
        return None
    if len(values) != m * m:
        raise UsageError(f"{flag}: needs {m * m} values ({m} x {m}, row by row); got {len(values)}")
    return np.array(values).reshape(m, m)


def _vector(values: list[float] | None, m: int, flag: str) -> Any:
    if values is None or len(values) == 1:
        return None if values is None else values[0]
    if len(values) != m:
        raise UsageError(f"{flag}: needs 1 or {m} values for this {m}-DOF model; got {len(values)}")
    return list(values)


def design_choices(args: argparse.Namespace, method: str, m: int) -> dict[str, Any]:
    """The design's keyword arguments from the flags (thesis values under ``--thesis`` where a flag is absent)."""
    base = _thesis_defaults(args, method) if args.thesis else {}
    if method == "least-effort":
        c = {"x": args.x, "b0": args.b0, "zeta": args.zeta, "Ss": _matrix(args.ss, m, "--ss"),
             "F": _vector(args.f, m, "--f"), "notch_poles": args.notch_poles}
        if args.zeta is not None:
            base.pop("b0", None)
        out = {k: (v if v is not None else base.get(k)) for k, v in c.items()}
        if out["x"] is None:
            raise UsageError("--x is required for the least-effort design (the controller zero at s = -x)")
        if out["b0"] is None and out["zeta"] is None:
            raise UsageError("give --b0 or --zeta for the least-effort design")
        if args.n is not None and len(args.n) != m - 1:
            raise UsageError(f"--n: needs {m - 1} gain ratio(s) for this {m}-DOF model; got {len(args.n)}")
        out.update(branch=args.branch, n=None if args.n is None else (args.n[0] if m == 2 else args.n),
                   starts=args.starts, seed=args.search_seed)
        return out
    gains = _vector(args.gains, m, "--gains")
    return {"gains": gains if gains is not None else base.get("gains"),
            "reduced": bool(args.reduced or base.get("reduced", False))}


def build_design(model: Any, method: str, choices: dict[str, Any], v: float | None) -> Any:
    """The design the choices describe, on ``model`` at speed ``v``."""
    from ..design import design_wing, notch_compensator, nyquist_design

    if method == "nyquist-array":
        return nyquist_design(model=model, v=v, gains=choices["gains"], reduced=choices["reduced"])
    c = dict(choices)
    poles = c.pop("notch_poles")
    notch = None if poles is None else notch_compensator(model, v, poles=poles)
    F = 0.0 if c.get("F") is None else c.pop("F")
    c.pop("F", None)
    return design_wing(model, v, notch=notch, F=F, **c)
