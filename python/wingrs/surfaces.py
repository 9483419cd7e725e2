"""Control-surface inputs of a wing model: deflections ``d`` of ``c`` surfaces and the forces they make.

A model with control surfaces is

``M(s, v) q = f + E(s, v) d``,

``E(s, v) = -(E0 s^2 + (E1 + v EB) s + (E2 + v^2 EC) + sum_j v^2 ED_j s / (s + beta_j v / b))``

with ``M(s, v)`` the model's own matrix (:class:`wingrs.WingModel`), its lag terms' ``beta_j`` and
reference length ``b``, and for every term an ``m x c`` matrix whose column ``i`` belongs to
surface ``i``. ``E(s, v) d`` is a generalised force in the units of ``f`` (so ``-E`` has the
units of ``M`` per unit deflection); a deflection's unit is stated per surface (``"rad"`` for a
flap, trailing edge down positive for the strip-theory flaps of :mod:`wingrs.models.beam`).
In the time domain the force is

``-(E0 d'' + (E1 + v EB) d' + (E2 + v^2 EC) d + v^2 sum_j ED_j x_j)``,   ``x_j' = d' - (beta_j v / b) x_j``,

so an actuator model feeding ``d``, ``d'`` and ``d''`` drives the plant: ``E0`` multiplies the
deflection's acceleration (apparent and structural inertia of the surface), ``E1 + v EB`` its rate,
``E2 + v^2 EC`` the deflection itself (``E2`` a structural coupling such as a hinge spring, ``EC``
the aerodynamic stiffness), and ``ED_j`` the lag states driven by its rate, with the same speed
dependence as the plant's own terms. A realisation needs ``c`` extra states per lag (or none when
``ED_j = E_j G_j`` shares the plant's factored lag states ``E_j``; :attr:`ControlSurfaces.lag_columns`
are stored in full).

Holds: :class:`ControlSurfaces`, :func:`as_control_surfaces` (the one validation site of a model's
``control_surfaces``) and :func:`surfaces_to_dicts` (the model-file form, ``[[control_surfaces]]``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validation import as_real_array
from .errors import InputError
from .lags import AeroLag
from .modeltoml import toml_float, toml_str

__all__ = ["ControlSurfaces", "as_control_surfaces", "surfaces_to_dicts", "surface_plain", "surface_toml",
           "SURFACE_TERMS"]

#: The terms of ``E(s, v)``, each ``m x c``.
SURFACE_TERMS = ("E0", "E1", "EB", "E2", "EC")
_MEANING = {"E0": "times d''", "E1": "times d'", "EB": "times v d'", "E2": "times d", "EC": "times v^2 d"}


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class ControlSurfaces:
    """The control-surface terms of a wing model (see the module for ``E(s, v)``).

    Attributes
    ----------
    names : tuple of str
        One per surface (the columns).
    units : tuple of str
        The deflection unit of each surface (free text, e.g. ``"rad"``).
    E0, E1, EB, E2, EC : ndarray, shape (m, c)
        The terms of ``E(s, v)`` (read-only).
    lag_columns : tuple of ndarray (m, c)
        ``ED_j`` for every lag term of the model, in the model's order (zeros where none).
    betas : tuple of float
        The model's ``beta_j`` (copied for evaluation).
    reference_length : float or None
        The model's ``b``.
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    E0: np.ndarray
    E1: np.ndarray
    EB: np.ndarray
    E2: np.ndarray
    EC: np.ndarray
    lag_columns: tuple[np.ndarray, ...]
    betas: tuple[float, ...]
    reference_length: float | None

    @property
    def count(self) -> int:
        """Number of surfaces c."""
        return len(self.names)

    @property
    def size(self) -> int:
        """Degrees of freedom m of the model."""
        return int(self.E0.shape[0])

    def term(self, name: str) -> np.ndarray:
        """One of :data:`SURFACE_TERMS` by name.

        Parameters
        ----------
        name : str
            ``"E0"``, ``"E1"``, ``"EB"``, ``"E2"`` or ``"EC"``.
        """
        if name not in SURFACE_TERMS:
            raise InputError(f"unknown control-surface term {name!r}; the terms are {list(SURFACE_TERMS)}")
        return getattr(self, name)

    def evaluate(self, s: Any, v: float) -> np.ndarray:
        """``E(s, v)`` at complex points ``s``, shape (len(s), m, c).

        Parameters
        ----------
        s : complex or array_like of complex
            Points (1-D).
        v : float
            Air speed (>= 0).
        """
        pts = np.atleast_1d(np.asarray(s, dtype=complex)).ravel()[:, None, None]
        v = float(v)
        out = self.E0 * pts**2 + (self.E1 + v * self.EB) * pts + (self.E2 + v * v * self.EC)
        b = self.reference_length or 1.0
        for ed, beta in zip(self.lag_columns, self.betas, strict=True):
            out = out + v * v * ed * (pts / (pts + beta * v / b))
        return np.asarray(-out)

    def _key(self) -> tuple[Any, ...]:
        mats = tuple(self.term(t).tobytes() for t in SURFACE_TERMS) + tuple(x.tobytes() for x in self.lag_columns)
        return (self.names, self.units, self.E0.shape, mats, self.betas, self.reference_length)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ControlSurfaces):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        return f"ControlSurfaces({list(self.names)}, m={self.size})"


def _column(value: Any, field: str, m: int) -> np.ndarray:
    """One surface's column of a term: m numbers, or 0 for none."""
    if value is None or (np.ndim(value) == 0 and not isinstance(value, (bool, str)) and value == 0):
        return np.zeros(m)
    if isinstance(value, (bool, str, bytes, Mapping)):
        raise InputError(f"`{field}` must be a list of {m} numbers (one per degree of freedom) or 0; got {value!r}")
    col = as_real_array(value, field)
    if col.ndim == 2 and col.shape[1] == 1:
        col = col[:, 0]
    if col.shape != (m,):
        raise InputError(f"`{field}` must have {m} entries (one per degree of freedom); got shape {col.shape}")
    return col


def _one(item: Any, j: int, m: int, nlags: int) -> tuple[str, str, dict[str, np.ndarray], list[np.ndarray]]:
    name = f"control_surfaces[{j}]"
    if not isinstance(item, Mapping):
        raise InputError(f"`{name}` must be a table with name and the columns E0, E1, EB, E2, EC (and lags); "
                         f"got {item!r}")
    unknown = set(item) - {"name", "unit", "lags", *SURFACE_TERMS}
    if unknown:
        raise InputError(f"unknown field `{name}.{sorted(unknown)[0]}`; a control surface has name, unit, "
                         f"{', '.join(SURFACE_TERMS)} and lags")
    if "name" not in item:
        raise InputError(f"missing field `{name}.name` (each control surface is named)")
    label, unit = item["name"], item.get("unit", "rad")
    if not isinstance(label, str) or not label.strip():
        raise InputError(f"`{name}.name` must be a non-empty string; got {label!r}")
    if not isinstance(unit, str):
        raise InputError(f"`{name}.unit` must be a string such as 'rad'; got {unit!r}")
    cols = {t: _column(item.get(t), f"{name}.{t}", m) for t in SURFACE_TERMS}
    lags = item.get("lags")
    if lags is None:
        lag_cols = [np.zeros(m) for _ in range(nlags)]
    else:
        if isinstance(lags, (str, bytes, Mapping)) or not isinstance(lags, (Sequence, np.ndarray)):
            raise InputError(f"`{name}.lags` must be a list of {nlags} columns (one per lag term of the model)")
        if len(lags) != nlags:
            raise InputError(f"`{name}.lags` has {len(lags)} columns; the model has {nlags} lag terms")
        lag_cols = [_column(x, f"{name}.lags[{i}]", m) for i, x in enumerate(lags)]
    return label, unit, cols, lag_cols


def as_control_surfaces(value: Any, m: int, lags: tuple[AeroLag, ...],
                        reference_length: float | None) -> ControlSurfaces | None:
    """The checked control surfaces of an m-DOF model with the given lag terms (None stays None).

    Parameters
    ----------
    value : ControlSurfaces, sequence of mappings, or None
        Per surface a mapping with ``name``, optional ``unit`` and the columns ``E0``, ``E1``,
        ``EB``, ``E2``, ``EC`` (m numbers each, or 0) and ``lags`` (one column per lag term).
    m : int
        Degrees of freedom.
    lags : tuple of AeroLag
        The model's lag terms (their ``beta`` are copied).
    reference_length : float or None
        The model's ``b``.

    Returns
    -------
    ControlSurfaces or None
    """
    betas = tuple(lag.beta for lag in lags)
    if value is None:
        return None
    if isinstance(value, ControlSurfaces):
        if value.size != m or value.betas != betas or (lags and value.reference_length != reference_length):
            raise InputError(f"`control_surfaces` were built for another model (m = {value.size}, lag betas "
                             f"{list(value.betas)}); this model has m = {m} and lag betas {list(betas)}")
        return value
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Sequence) or len(value) == 0:
        raise InputError("`control_surfaces` must be a non-empty list of tables ([[control_surfaces]] in TOML), "
                         f"one per surface; got {value!r}")
    parts = [_one(item, j, m, len(lags)) for j, item in enumerate(value)]
    names = tuple(p[0] for p in parts)
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError(f"`control_surfaces` names must be distinct; {dup!r} appears more than once")
    mats = {t: _frozen(np.stack([p[2][t] for p in parts], axis=1)) for t in SURFACE_TERMS}
    lag_cols = tuple(_frozen(np.stack([p[3][i] for p in parts], axis=1)) for i in range(len(lags)))
    return ControlSurfaces(names, tuple(p[1] for p in parts), mats["E0"], mats["E1"], mats["EB"], mats["E2"],
                           mats["EC"], lag_cols, betas, reference_length)


def surfaces_to_dicts(cs: ControlSurfaces, plain: bool = False) -> list[dict[str, Any]]:
    """The model-file form: one table per surface (columns as lists or arrays).

    Parameters
    ----------
    cs : ControlSurfaces
        The surfaces.
    plain : bool, optional
        Columns as lists (JSON-ready) instead of arrays (copies).
    """
    conv = (lambda a: a.tolist()) if plain else (lambda a: a.copy())
    out = []
    for i, name in enumerate(cs.names):
        item: dict[str, Any] = {"name": name, "unit": cs.units[i]}
        item.update({t: conv(cs.term(t)[:, i]) for t in SURFACE_TERMS})
        if cs.lag_columns:
            item["lags"] = [conv(ed[:, i]) for ed in cs.lag_columns]
        out.append(item)
    return out


def describe_terms() -> str:
    """The meaning of each term, for file comments."""
    return ", ".join(f"{t} ({_MEANING[t]})" for t in SURFACE_TERMS)


def surface_plain(item: Mapping[str, Any]) -> dict[str, Any]:
    """A control-surface table (the model-file form) with its columns as lists of floats (for JSON).

    Parameters
    ----------
    item : mapping
        One surface's table.
    """
    return {k: (v if k in ("name", "unit") else
                [np.asarray(x, dtype=float).tolist() for x in v] if k == "lags"
                else np.asarray(v, dtype=float).tolist())
            for k, v in item.items()}


def surface_toml(item: Mapping[str, Any]) -> list[str]:
    """The TOML lines of one surface's ``[[control_surfaces]]`` table (columns of m entries, written exactly).

    Parameters
    ----------
    item : mapping
        One surface's table.
    """
    def vec(v: Any) -> str:
        return "[" + ", ".join(toml_float(x) for x in np.asarray(v, dtype=float).ravel()) + "]"
    lines = ["", "# control surface: force E(s, v) d = -(E0 s^2 + (E1 + v EB) s + (E2 + v^2 EC)"
             " + sum_j v^2 lags[j] s / (s + beta_j v / b)) d", "[[control_surfaces]]",
             f"name = {toml_str(str(item['name']))}", f"unit = {toml_str(str(item.get('unit', 'rad')))}"]
    lines += [f"{k} = {vec(item[k])}" for k in ("E0", "E1", "EB", "E2", "EC") if k in item]
    if item.get("lags"):
        lines.append("lags = [" + ", ".join(vec(x) for x in item["lags"]) + "]")
    return lines
