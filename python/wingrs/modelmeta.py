"""The descriptive fields of a wing model: names, units, speeds and notes, and their checks.

Holds: :func:`describe`, the one place the metadata keyword arguments of
:class:`wingrs.WingModel` (and so the fields of a model file) are validated.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ._validation import as_names, as_speed
from .errors import InputError

__all__ = ["describe", "UNIT_KEYS"]

#: The keys of a model's ``units``.
UNIT_KEYS = ("speed", "length", "time")


def _speed_range(x: Any) -> tuple[float, float] | None:
    if x is None:
        return None
    if isinstance(x, (str, bytes, Mapping)) or np.ndim(x) != 1 or len(x) != 2:
        raise InputError(f"`speed_range` must be [low, high]; got {x!r}")
    lo, hi = (as_speed(x[0], "speed_range[0]"), as_speed(x[1], "speed_range[1]"))
    if not hi > lo:
        raise InputError(f"`speed_range` must have low < high; got [{lo}, {hi}]")
    return (lo, hi)


def _units(x: Any) -> dict[str, str]:
    if x is None:
        return {}
    if not isinstance(x, Mapping):
        raise InputError(f"`units` must be a table/dict with keys {list(UNIT_KEYS)}; got {x!r}")
    out: dict[str, str] = {}
    for key, val in x.items():
        if key not in UNIT_KEYS:
            raise InputError(f"unknown field `units.{key}`; known units are {list(UNIT_KEYS)}")
        if not isinstance(val, str):
            raise InputError(f"`units.{key}` must be a string such as 'm/s'; got {val!r}")
        out[key] = val
    return out


def _text(x: Any, name: str) -> str:
    if not isinstance(x, str):
        raise InputError(f"`{name}` must be a string; got {x!r}")
    return x


def describe(m: int, *, name: Any, notes: Any, dofs: Any, inputs: Any, outputs: Any, units: Any,
             design_speed: Any, speed_range: Any) -> dict[str, Any]:
    """The checked metadata of an m-DOF model (see :class:`wingrs.WingModel` for the fields).

    Parameters
    ----------
    m : int
        Degrees of freedom.
    name, notes : str
        Label and provenance text.
    dofs, inputs, outputs : list of str or None
        m distinct names each (defaults ``q[i]``, ``f[i]`` and the dofs).
    units : mapping or None
        Free-text units with keys ``speed``, ``length``, ``time``.
    design_speed : float or None
        Default design speed (>= 0, inside ``speed_range`` when both are given).
    speed_range : (float, float) or None
        ``[low, high]`` with ``0 <= low < high``.

    Returns
    -------
    dict
    """
    dof_names = as_names(dofs, "dofs", m, "q")
    rng = _speed_range(speed_range)
    vd = None if design_speed is None else as_speed(design_speed, "design_speed")
    if vd is not None and rng is not None and not rng[0] <= vd <= rng[1]:
        raise InputError(f"`design_speed` = {vd} lies outside `speed_range` = [{rng[0]}, {rng[1]}]")
    return {
        "name": _text(name, "name"),
        "notes": _text(notes, "notes"),
        "dofs": dof_names,
        "inputs": as_names(inputs, "inputs", m, "f"),
        "outputs": list(dof_names) if outputs is None else as_names(outputs, "outputs", m, "q"),
        "design_speed": vd,
        "speed_range": rng,
        "units": _units(units),
    }
