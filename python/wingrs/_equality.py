"""Value equality for objects that hold numpy arrays.

Holds: :func:`values_equal`, a structural comparison (arrays element by element with
NaN equal to NaN, dataclasses field by field, mappings, sequences, plain objects by
their attributes), and :class:`ValueEquality`, a base class whose ``__eq__`` uses it.
Dataclasses with array fields derive from it and pass ``eq=False`` to ``@dataclass`` (the
generated ``__eq__`` compares tuples of arrays, which raises). Such objects are not
hashable (their fields are mutable arrays).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["values_equal", "ValueEquality"]


def _arrays_equal(a: np.ndarray, b: np.ndarray) -> bool:
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype == object:
        return all(values_equal(x, y) for x, y in zip(a.ravel(), b.ravel(), strict=True))
    if a.dtype.kind in "fc":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def _numbers_equal(a: Any, b: Any) -> bool:
    if isinstance(a, complex) or isinstance(b, complex):
        return complex(a) == complex(b) or (_has_nan(a) and _has_nan(b))
    return bool(a == b) or (math.isnan(a) and math.isnan(b))


def _has_nan(x: Any) -> bool:
    """Whether a real or complex number has a NaN part."""
    z = complex(x)
    return math.isnan(z.real) or math.isnan(z.imag)


def values_equal(a: Any, b: Any) -> bool:
    """Structural equality: arrays by value (NaN equal to NaN), containers and dataclasses recursively.

    Parameters
    ----------
    a, b : object
        Values to compare; they must be of the same type to be equal.

    Returns
    -------
    bool
    """
    if a is b:
        return True
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and _arrays_equal(a, b)
    if type(a) is not type(b):
        return False
    if isinstance(a, (float, complex, np.floating, np.complexfloating)):
        return _numbers_equal(a, b)
    if dataclasses.is_dataclass(a):
        return all(values_equal(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, Mapping):
        return a.keys() == b.keys() and all(values_equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(values_equal(x, y) for x, y in zip(a, b, strict=True))
    eq: Any = type(a).__eq__
    if eq is not object.__eq__:
        return bool(a == b)
    if hasattr(a, "__dict__"):
        return values_equal(vars(a), vars(b))
    return False


class ValueEquality:
    """Base class: ``==`` compares every dataclass field (or attribute) by value, arrays included."""

    __slots__ = ()

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        if dataclasses.is_dataclass(self):
            return all(values_equal(getattr(self, f.name), getattr(other, f.name))
                       for f in dataclasses.fields(self))
        return values_equal(vars(self), vars(other))

    __hash__ = None  # type: ignore[assignment]
