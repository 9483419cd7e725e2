"""The spanwise properties of a beam wing, its flaps and its mode counts, checked once.

Holds: :class:`BeamProperties` (constant or tabulated ``EI``, ``GJ``, mass, inertia, chord, elastic
axis and mass centre; linear between stations), :class:`Flap`, :func:`as_flaps`, :func:`as_modes`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_int, as_positive, as_real, as_real_array
from ..errors import InputError

__all__ = ["BeamProperties", "Flap", "as_flaps", "as_modes", "PROPERTY_NAMES", "MAX_MODES"]

#: The spanwise properties, in the order of :class:`wingrs.models.BeamWing`.
PROPERTY_NAMES = ("EI", "GJ", "mass", "inertia", "chord", "elastic_axis", "mass_centre")
_POSITIVE = ("EI", "GJ", "mass", "inertia", "chord")
#: Most bending (and most torsion) modes of a beam wing.
MAX_MODES = 40


@dataclass(frozen=True)
class BeamProperties:
    """Checked spanwise properties: each an array over :attr:`stations` (one entry when constant).

    Attributes
    ----------
    span : float
        Semi-span (m).
    stations : ndarray or None
        Spanwise stations (m), from 0 to ``span``; None when every property is constant.
    values : dict of ndarray
        The properties by name (:data:`PROPERTY_NAMES`).
    """

    span: float
    stations: np.ndarray | None
    values: dict[str, np.ndarray]

    @classmethod
    def build(cls, *, span: Any, stations: Any = None, **props: Any) -> BeamProperties:
        """Check the properties (see :class:`wingrs.models.BeamWing` for their meaning).

        Parameters
        ----------
        span : float
            Semi-span (m, > 0).
        stations : array_like, optional
            Increasing stations from 0 to ``span`` (m), for tabulated properties.
        **props
            ``EI``, ``GJ``, ``mass``, ``inertia``, ``chord``, ``elastic_axis``, ``mass_centre``.
        """
        L = as_positive(span, "span")
        st = None
        if stations is not None:
            st = as_real_array(stations, "stations", ndim=1)
            if st.size < 2 or np.any(np.diff(st) <= 0):
                raise InputError("`stations` must be at least 2 increasing spanwise positions (m)")
            if abs(st[0]) > 1e-12 * L or abs(st[-1] - L) > 1e-9 * L:
                raise InputError(f"`stations` must run from 0 (the root) to span = {L:g} (the tip); got "
                                 f"{st[0]:g} to {st[-1]:g}")
            st = st.copy()
            st[0], st[-1] = 0.0, L
        vals: dict[str, np.ndarray] = {}
        for name in PROPERTY_NAMES:
            if name not in props:
                raise InputError(f"missing beam property `{name}`")
            x = props[name]
            if np.ndim(x) == 0:
                arr = np.array([as_real(x, name)])
            else:
                arr = as_real_array(x, name, ndim=1)
                if st is None:
                    raise InputError(f"`{name}` is tabulated ({arr.size} values): give `stations` too")
                if arr.size != st.size:
                    raise InputError(f"`{name}` has {arr.size} values; `stations` has {st.size}")
            if name in _POSITIVE and np.any(arr <= 0):
                raise InputError(f"`{name}` must be > 0; got {arr[arr <= 0][0]:g}")
            if name in ("elastic_axis", "mass_centre") and np.any((arr < 0) | (arr > 1)):
                raise InputError(f"`{name}` is a fraction of the chord aft of the leading edge (0 .. 1); got "
                                 f"{arr[(arr < 0) | (arr > 1)][0]:g}")
            vals[name] = arr
        out = cls(L, st, vals)
        at = out.at(out.breaks())
        d = (at["mass_centre"] - at["elastic_axis"]) * at["chord"]
        if np.any(at["inertia"] <= at["mass"] * d * d):
            raise InputError("`inertia` (about the elastic axis) must exceed mass * d^2, d the mass centre's offset "
                             "from the elastic axis (the section's mass matrix must be positive definite)")
        return out

    def breaks(self) -> np.ndarray:
        """The interval ends of the spanwise quadrature: the stations, or ``[0, span]``."""
        return np.array([0.0, self.span]) if self.stations is None else self.stations

    def at(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Every property at stations ``y`` (linear between the tabulated stations).

        Parameters
        ----------
        y : ndarray
            Spanwise positions (m).
        """
        out = {}
        for name, v in self.values.items():
            out[name] = np.full(np.shape(y), v[0]) if v.size == 1 else np.interp(y, self.stations, v)  # type: ignore[arg-type]
        return out


@dataclass(frozen=True)
class Flap:
    """A trailing-edge flap from ``start`` to ``end`` (m of span), hinged at ``hinge`` of the chord."""

    name: str
    start: float
    end: float
    hinge: float


def as_flaps(flaps: Any, span: float) -> tuple[Flap, ...]:
    """Checked flaps: mappings (or :class:`Flap`) with ``name``, ``start``, ``end``, ``hinge``.

    Parameters
    ----------
    flaps : sequence or None
        The flaps.
    span : float
        The semi-span (m).
    """
    if flaps is None:
        return ()
    if isinstance(flaps, (str, bytes, Mapping)) or not isinstance(flaps, Sequence):
        raise InputError(f"`flaps` must be a list of tables with name, start, end, hinge; got {flaps!r}")
    out = []
    for j, f in enumerate(flaps):
        if isinstance(f, Flap):
            item = f.__dict__
        elif isinstance(f, Mapping):
            item = dict(f)
        else:
            raise InputError(f"`flaps[{j}]` must be a table with name, start, end, hinge; got {f!r}")
        unknown = set(item) - {"name", "start", "end", "hinge"}
        if unknown:
            raise InputError(f"unknown field `flaps[{j}].{sorted(unknown)[0]}`; a flap has name, start, end, hinge")
        for key in ("name", "start", "end", "hinge"):
            if key not in item:
                raise InputError(f"missing field `flaps[{j}].{key}`")
        if not isinstance(item["name"], str) or not item["name"].strip():
            raise InputError(f"`flaps[{j}].name` must be a non-empty string; got {item['name']!r}")
        y0, y1 = as_real(item["start"], f"flaps[{j}].start"), as_real(item["end"], f"flaps[{j}].end")
        h = as_real(item["hinge"], f"flaps[{j}].hinge")
        if not 0.0 <= y0 < y1 <= span * (1 + 1e-12):
            raise InputError(f"`flaps[{j}]` must have 0 <= start < end <= span = {span:g}; got {y0:g} to {y1:g}")
        if not 0.0 < h < 1.0:
            raise InputError(f"`flaps[{j}].hinge` is a fraction of the chord aft of the leading edge (0 < h < 1); "
                             f"got {h:g}")
        out.append(Flap(item["name"], y0, min(y1, span), h))
    names = [f.name for f in out]
    if len(set(names)) != len(names):
        raise InputError(f"`flaps` names must be distinct; got {names}")
    return tuple(out)


def as_modes(modes: Any) -> tuple[int, int]:
    """``(bending, torsion)`` mode counts from one number or a pair (1 .. :data:`MAX_MODES` each).

    Parameters
    ----------
    modes : int or (int, int)
        The counts.
    """
    if isinstance(modes, (list, tuple)) and len(modes) == 2:
        return (as_int(modes[0], "modes[0]", minimum=1, maximum=MAX_MODES),
                as_int(modes[1], "modes[1]", minimum=1, maximum=MAX_MODES))
    if isinstance(modes, (list, tuple, str, bytes, Mapping)):
        raise InputError(f"`modes` must be a number of modes or (bending, torsion); got {modes!r}")
    n = as_int(modes, "modes", minimum=1, maximum=MAX_MODES)
    return (n, n)
