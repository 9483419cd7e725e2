"""TOML text of model-file values: strings, floats and matrices written for an exact round trip.

Holds: :func:`toml_str` (a basic string with every control character escaped), :func:`toml_float`
(``repr``: the shortest text that reads back to the same float; non-finite values refused) and
:func:`toml_matrix` (a list of rows, or ``0`` for an all-zero matrix) and :func:`toml_value` (any of
them, or a list of numbers), used by :func:`wingrs.modelfile.to_toml`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .errors import InputError

__all__ = ["toml_str", "toml_float", "toml_matrix", "toml_value"]


def toml_str(s: str) -> str:
    """``s`` as a TOML basic string."""
    out = ['"']
    for ch in s:
        code = ord(ch)
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif code < 0x20 or code == 0x7F:
            out.append(f"\\u{code:04X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def toml_float(x: float) -> str:
    """``x`` as TOML text that reads back exactly (``repr``)."""
    x = float(x)
    if not math.isfinite(x):
        raise InputError(f"cannot write the non-finite value {x} to a model file")
    return repr(x)


def toml_matrix(a: np.ndarray, zero: bool = True) -> str:
    """A matrix as a TOML array of rows (``0`` when all zero and ``zero``)."""
    a = np.asarray(a, dtype=float)
    if zero and not np.any(a) and not np.any(np.signbit(a)):
        return "0"
    rows = ["[" + ", ".join(toml_float(x) for x in row) + "]" for row in a]
    if len(rows) == 1:
        return "[" + rows[0] + "]"
    return "[\n    " + ",\n    ".join(rows) + ",\n]"


def toml_value(v: Any) -> str:
    """A value as TOML: a string, a number, a list of numbers or a matrix (not abbreviated to 0).

    Parameters
    ----------
    v : str, float or array_like
        The value.
    """
    if isinstance(v, str):
        return toml_str(v)
    if np.ndim(v) == 0:
        return toml_float(v)
    if np.ndim(v) == 1:
        return "[" + ", ".join(toml_float(x) for x in np.asarray(v, dtype=float)) + "]"
    return toml_matrix(v, zero=False)
