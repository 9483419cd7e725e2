"""Argument checking shared by the public functions.

Every check raises :class:`wingrs.errors.InputError` (a ``ValueError``) that
names the argument and says what would be valid; :func:`nested_matrix` and
:func:`nested_array` check values as read from a file before any array is built,
and :func:`show` shortens a value for a message.
"""

from __future__ import annotations

import numbers
import os
from collections.abc import Iterable
from typing import Any

import numpy as np

from .errors import InputError, MemoryLimitError

__all__ = [
    "numeric_array",
    "as_real_array",
    "as_matrix",
    "as_square",
    "as_vector",
    "as_speed",
    "as_speeds",
    "as_positive",
    "as_int",
    "as_real",
    "check_kwargs",
    "as_square_or_zero",
    "as_names",
    "MAX_DOF",
    "memory_limit",
    "check_memory",
    "nested_matrix",
    "nested_array",
    "show",
    "checked_file",
]

#: Largest number of degrees of freedom m of a wing model. The determinant and adjugate of
#: ``M(s, v)`` are expanded exactly over the 2^m column subsets (``rust/src/poly.rs``).
MAX_DOF = 16


def numeric_array(x: Any, name: str, real_complex: bool = False) -> np.ndarray:
    """``x`` as a numpy array of integers or floats (not copied when it already is one).

    Ragged, object, string and complex data are refused naming ``name``; with ``real_complex``
    a complex array whose imaginary parts are all zero is accepted as its real part.
    """
    try:
        arr = np.asarray(x)
    except Exception as exc:  # ragged lists and the like
        raise InputError(f"`{name}` cannot be read as an array: {exc}") from None
    if arr.dtype == object:
        raise InputError(f"`{name}` must be numeric; got an object array (ragged or mixed entries?)")
    if arr.dtype.kind == "c":
        if not real_complex:
            raise InputError(f"`{name}` must be real; got dtype {arr.dtype}")
        if np.any(np.imag(arr) != 0):
            raise InputError(f"`{name}` must be real; got complex entries")
        arr = np.real(arr)
    if arr.dtype.kind not in "fiu":
        raise InputError(f"`{name}` must be numeric; got dtype {arr.dtype}")
    return arr


def as_real_array(x: Any, name: str, ndim: int | None = None, allow_empty: bool = False) -> np.ndarray:
    """Convert to a C-contiguous float64 array; refuse complex, non-numeric and non-finite data."""
    arr = numeric_array(x, name, real_complex=True)
    if arr.dtype != np.float64 or not arr.flags.c_contiguous:  # a copy is made: check its size first
        check_memory(8.0 * arr.size, f"`{name}` ({arr.size} entries)")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    if ndim is not None and arr.ndim != ndim:
        raise InputError(f"`{name}` must be {ndim}-dimensional; got shape {arr.shape}")
    if arr.size == 0 and not allow_empty:
        raise InputError(f"`{name}` is empty; it needs at least one entry")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise InputError(
            f"`{name}` has a non-finite entry {arr[tuple(bad)]} at index {tuple(int(i) for i in bad)}"
        )
    return arr


def as_matrix(x: Any, name: str, shape: tuple[int, int] | None = None) -> np.ndarray:
    """A finite 2-D float array, optionally of a given shape."""
    arr = as_real_array(x, name, ndim=2)
    if shape is not None and arr.shape != tuple(shape):
        raise InputError(f"`{name}` must have shape {tuple(shape)}; got {arr.shape}")
    return arr


def as_square(x: Any, name: str, size: int | None = None) -> np.ndarray:
    """A finite square float matrix, optionally of a given size."""
    arr = as_real_array(x, name, ndim=2)
    if arr.shape[0] != arr.shape[1]:
        raise InputError(f"`{name}` must be square; got shape {arr.shape}")
    if size is not None and arr.shape[0] != size:
        raise InputError(f"`{name}` must be {size} x {size}; got {arr.shape[0]} x {arr.shape[1]}")
    return arr


def as_vector(x: Any, name: str, length: int | None = None) -> np.ndarray:
    """A finite 1-D float array (scalars become length-1 arrays)."""
    arr = as_real_array(np.atleast_1d(x) if np.ndim(x) == 0 else x, name, ndim=1)
    if length is not None and arr.shape[0] != length:
        raise InputError(f"`{name}` must have length {length}; got {arr.shape[0]}")
    return arr


def as_speed(v: Any, name: str = "v") -> float:
    """A finite, non-negative air speed."""
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        try:
            arr = np.asarray(v)
        except Exception:
            arr = None
        if arr is None or arr.ndim != 0 or arr.dtype.kind not in "fiu":
            raise InputError(f"`{name}` must be a real number; got {v!r}")
        v = arr.item()
    v = float(v)
    if not np.isfinite(v):
        raise InputError(f"`{name}` must be finite; got {v}")
    if v < 0:
        raise InputError(f"`{name}` must be >= 0 (air speed); got {v}")
    return v


def as_speeds(vs: Any, name: str = "velocities") -> np.ndarray:
    """A non-empty 1-D array of finite, non-negative speeds."""
    if isinstance(vs, numbers.Real):
        vs = [vs]
    if isinstance(vs, Iterable) and not isinstance(vs, np.ndarray):
        vs = list(vs)
    arr = as_real_array(vs, name, ndim=1)
    if np.any(arr < 0):
        raise InputError(f"`{name}` must all be >= 0; got {arr[arr < 0][0]}")
    return arr


def as_positive(x: Any, name: str, allow_zero: bool = False) -> float:
    """A finite real number > 0 (or >= 0); bools and strings refused, not coerced."""
    if isinstance(x, (bool, np.bool_, str, bytes)):
        raise InputError(f"`{name}` must be a number; got {x!r}")
    try:
        val = float(x)
    except (TypeError, ValueError):
        raise InputError(f"`{name}` must be a number; got {x!r}") from None
    if not np.isfinite(val):
        raise InputError(f"`{name}` must be finite; got {val}")
    if val < 0 or (val == 0 and not allow_zero):
        raise InputError(f"`{name}` must be {'>= 0' if allow_zero else '> 0'}; got {val}")
    return val


def as_int(x: Any, name: str, minimum: int | None = None, maximum: int | None = None) -> int:
    """An integer within bounds (bools and non-integral floats refused)."""
    if isinstance(x, bool):
        raise InputError(f"`{name}` must be an integer; got {x!r}")
    if isinstance(x, numbers.Integral):
        val = int(x)
    elif isinstance(x, numbers.Real) and float(x).is_integer():
        val = int(float(x))
    else:
        raise InputError(f"`{name}` must be an integer; got {x!r}")
    if minimum is not None and val < minimum:
        raise InputError(f"`{name}` must be >= {minimum}; got {val}")
    if maximum is not None and val > maximum:
        raise InputError(f"`{name}` must be <= {maximum}; got {val}")
    return val


def as_real(x: Any, name: str) -> float:
    """A finite real number (bools, strings, arrays and complex values refused)."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (numbers.Real, np.ndarray)):
        raise InputError(f"`{name}` must be a real number; got {x!r}")
    if isinstance(x, np.ndarray):
        if x.ndim != 0 or x.dtype.kind not in "fiu":
            raise InputError(f"`{name}` must be a real number; got an array of shape {x.shape}")
        x = x.item()
    val = float(x)
    if not np.isfinite(val):
        raise InputError(f"`{name}` must be finite; got {val}")
    return val


def check_kwargs(func_name: str, kwargs: dict[str, Any]) -> None:
    """Refuse unknown keyword arguments, as python-control does."""
    if kwargs:
        raise TypeError(f"{func_name}() got unexpected keyword argument(s): {', '.join(sorted(kwargs))}")


def as_square_or_zero(x: Any, name: str, size: int) -> np.ndarray:
    """A finite ``size x size`` matrix; ``None`` or the scalar ``0`` mean "no such term" (zeros)."""
    if x is None:
        return np.zeros((size, size))
    scalar = isinstance(x, numbers.Number) or (isinstance(x, np.ndarray) and x.ndim == 0)
    if isinstance(x, bool):
        raise InputError(f"`{name}` must be a {size} x {size} matrix or 0 (no such term); got {x!r}")
    if scalar:
        val = float(as_real_array(np.atleast_1d(x), name)[0])
        if val != 0:
            raise InputError(f"`{name}` must be a {size} x {size} matrix; a scalar is accepted only as 0 "
                             f"(no such term), got {val!r}")
        return np.zeros((size, size))
    return as_square(x, name, size=size)


def as_names(x: Any, name: str, count: int, default: str) -> list[str]:
    """``count`` distinct, non-empty names (``None``: ``default[i]`` for ``i < count``)."""
    if x is None:
        return [f"{default}[{i}]" for i in range(count)]
    if isinstance(x, (str, bytes)) or not isinstance(x, Iterable):
        raise InputError(f"`{name}` must be a list of {count} names (strings); got {x!r}")
    names = list(x)
    if len(names) != count:
        raise InputError(f"`{name}` must have {count} names (one per degree of freedom); got {len(names)}")
    for k, item in enumerate(names):
        if not isinstance(item, str) or not item.strip():
            raise InputError(f"`{name}[{k}]` must be a non-empty string; got {item!r}")
    if len(set(names)) != count:
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError(f"`{name}` must be distinct; {dup!r} appears more than once")
    return names


def memory_limit() -> int:
    """Bytes one wingrs call may allocate for its result.

    ``WINGRS_MAX_MEMORY`` (bytes) sets it; the default is half the available memory,
    at most 8 GiB.
    """
    env = os.environ.get("WINGRS_MAX_MEMORY")
    if env:
        try:
            val = int(env)
        except ValueError:
            raise InputError(f"WINGRS_MAX_MEMORY must be a whole number of bytes; got {env!r}") from None
        if val <= 0:
            raise InputError(f"WINGRS_MAX_MEMORY must be > 0; got {val}")
        return val
    try:
        avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        avail = 8 << 30
    return int(min(8 << 30, 0.5 * avail))


def check_memory(nbytes: float, what: str) -> None:
    """Refuse an allocation of ``nbytes`` for ``what`` above :func:`memory_limit`."""
    limit = memory_limit()
    if nbytes > limit:
        raise MemoryLimitError(
            f"{what} needs {nbytes / 2**20:.1f} MiB, above the limit of {limit / 2**20:.1f} MiB; "
            "ask for fewer points, or raise the limit with the environment variable WINGRS_MAX_MEMORY (bytes)"
        )


def nested_array(value: Any, field: str, limit: int) -> Any:
    """An array written in a file: a matrix (checked by :func:`nested_matrix`) or a list of at most ``limit``
    numbers, checked before any array is built.

    Parameters
    ----------
    value : object
        As read.
    field : str
        Its name in messages.
    limit : int
        The most entries of a list.
    """
    if isinstance(value, (list, tuple)) and value and not any(isinstance(x, (list, tuple)) for x in value):
        if len(value) > limit:
            raise InputError(f"`{field}` has {len(value)} entries; at most {limit} are supported")
        for i, x in enumerate(value):
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise InputError(f"`{field}[{i}]` must be a number; got {show(x)}")
        return value
    return nested_matrix(value, field)


def nested_matrix(value: Any, field: str) -> Any:
    """A matrix written in a file as nested lists (or a number, or an array), its shape checked before any
    array is built.

    Parameters
    ----------
    value : object
        As read.
    field : str
        Its name in messages.
    """
    if isinstance(value, np.ndarray):
        if value.dtype == object:
            raise InputError(f"`{field}` must be numeric; got an object array")
        if value.ndim == 2 and max(value.shape) > MAX_DOF:
            raise InputError(f"`{field}` is {value.shape[0]} x {value.shape[1]}; at most {MAX_DOF} degrees "
                             "of freedom are supported")
        return value
    if not isinstance(value, (list, tuple)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"`{field}` must be an m x m matrix (a list of rows) or 0; got {show(value)}")
        return value
    if len(value) > MAX_DOF:
        raise InputError(f"`{field}` has {len(value)} rows; at most {MAX_DOF} degrees of freedom are supported")
    for i, row in enumerate(value):
        if not isinstance(row, (list, tuple)):
            raise InputError(f"`{field}[{i}]` must be a row (a list of numbers); got {show(row)}")
        if len(row) > MAX_DOF:
            raise InputError(f"`{field}[{i}]` has {len(row)} entries; at most {MAX_DOF} degrees of freedom "
                             "are supported")
        for j, x in enumerate(row):
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise InputError(f"`{field}[{i}][{j}]` must be a number; got {show(x)}")
            if isinstance(x, int) and abs(x) > 2**53:
                raise InputError(f"`{field}[{i}][{j}]` = {x} is too large to be a float exactly")
    widths = {len(row) for row in value}
    if len(widths) > 1:
        raise InputError(f"`{field}` has rows of different lengths {sorted(widths)}")
    return value


def show(x: Any) -> str:
    """A value, shortened for a message.

    Parameters
    ----------
    x : object
        The value.
    """
    text = repr(x)
    return text if len(text) <= 60 else text[:57] + "..."
def checked_file(path: Any, what: str, limit: int) -> int:
    """The size of a readable regular file of at most ``limit`` bytes; else InputError naming it as ``what``."""
    try:
        if os.path.isdir(path):
            raise InputError(f"{path}: is a directory, not {what}")
        size = os.stat(path).st_size
    except FileNotFoundError:
        raise InputError(f"{path}: no such {what}") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if size > limit:
        raise InputError(f"{path}: the file is {size} bytes; at most {limit} are read")
    return int(size)
