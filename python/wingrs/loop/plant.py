"""The plant of a loop: generalised forces and control-surface inputs, and the rows sensors read.

A deflection ``d`` of ``c`` control surfaces enters the wing as ``M(s, v) q = f + E(s, v) d`` with
``E(s, v) = -(E0 s^2 + (E1 + v EB) s + (E2 + v^2 EC))`` (inertial, damping and aerodynamic
columns, with the plant's own v and v^2 dependence). So a surface is three force inputs of the
plant, ``d``, ``d'`` and ``d''``, through the columns ``-(E2 + v^2 EC)``, ``-(E1 + v EB)`` and
``-E0``; its actuator supplies all three consistently. Any realisation of ``G(s, v)`` with force
inputs (full or reduced) takes them through its own input matrix, so ``G(s, v) E(s, v)`` is exact.
Lag columns of the surfaces (unsteady aerodynamic lags driven by ``d``) are not built here yet:
:func:`as_surfaces` refuses them.

The sensors read ``q = C x + D u``, ``q' = C A x + C B u`` (when ``D = 0``) and
``q'' = C A^2 x + C A B u`` (when also ``C B = 0``, as for the second-order form of a wing).

Holds: :class:`Surfaces`, :func:`as_surfaces`, :func:`surface_plant`, :func:`derivative_rows`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_matrix
from ..errors import InputError
from ..lti import StateSpace

__all__ = ["Surfaces", "as_surfaces", "surface_plant", "derivative_rows", "SURFACE_PORTS"]

#: The three plant inputs of surface ``name``: its deflection, rate and acceleration.
SURFACE_PORTS = ("", "_rate", "_acc")

_KEYS = ("E0", "E1", "E2", "EB", "EC")


@dataclass(frozen=True, eq=False)
class Surfaces(ValueEquality):
    """The control-surface columns of a wing: five m x c matrices and the surfaces' names.

    Attributes
    ----------
    E0, E1, E2, EB, EC : ndarray, (m, c)
        Inertial, structural damping, structural stiffness, aerodynamic damping (times v) and
        aerodynamic stiffness (times v^2) columns of ``E(s, v)``.
    names : list of str
        The surfaces (default ``d[j]``).
    """

    E0: np.ndarray
    E1: np.ndarray
    E2: np.ndarray
    EB: np.ndarray
    EC: np.ndarray
    names: list[str]

    @property
    def count(self) -> int:
        """Number of surfaces c."""
        return int(self.E0.shape[1])

    def columns(self, v: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The force columns of ``d``, ``d'`` and ``d''`` at speed ``v``: ``-(E2 + v^2 EC)``, ``-(E1 + v EB)``, ``-E0``.

        Parameters
        ----------
        v : float
            Air speed.

        Returns
        -------
        tuple of ndarray, each (m, c)
        """
        return -(self.E2 + v * v * self.EC), -(self.E1 + v * self.EB), -self.E0.copy()

    def needs_rate(self, j: int) -> bool:
        """Whether surface ``j`` loads the wing through its rate (``E1`` or ``EB`` column non-zero).

        Parameters
        ----------
        j : int
            Surface index.
        """
        return bool(np.any(self.E1[:, j] != 0) or np.any(self.EB[:, j] != 0))

    def needs_acceleration(self, j: int) -> bool:
        """Whether surface ``j`` has inertial coupling (``E0`` column non-zero).

        Parameters
        ----------
        j : int
            Surface index.
        """
        return bool(np.any(self.E0[:, j] != 0))


def as_surfaces(x: Any, m: int, name: str = "surfaces") -> Surfaces | None:
    """Control-surface columns from a :class:`Surfaces` or a mapping with the five matrices (and ``names``).

    Parameters
    ----------
    x : Surfaces, mapping or None
        ``{"E0": ..., "E1": ..., "E2": ..., "EB": ..., "EC": ..., "names": [...]}``; a matrix may be
        the scalar 0 (no such term); ``lags`` are refused (not built yet).
    m : int
        Degrees of freedom of the plant.
    name : str, optional
        The argument's name in messages.

    Returns
    -------
    Surfaces or None
    """
    if x is None or isinstance(x, Surfaces):
        if isinstance(x, Surfaces) and x.E0.shape[0] != m:
            raise InputError(f"`{name}` has {x.E0.shape[0]} rows; the plant has {m} degrees of freedom")
        return x
    if not isinstance(x, Mapping):
        if not all(hasattr(x, k) for k in _KEYS):
            raise InputError(f"`{name}` must be a mapping of the matrices {', '.join(_KEYS)} (and names); got "
                             f"{type(x).__name__}")
        x = {**{k: getattr(x, k) for k in _KEYS}, "names": getattr(x, "names", None), "lags": getattr(x, "lags", None)}
    unknown = set(x) - set(_KEYS) - {"names", "lags"}
    if unknown:
        raise InputError(f"`{name}` has unknown keys {sorted(unknown)}; expected {', '.join(_KEYS)} and names")
    if x.get("lags") is not None and len(x["lags"]):
        raise InputError(f"`{name}`: lag columns of control surfaces are not supported yet; give the quasi-steady "
                         "columns E0, E1, E2, EB, EC only")
    given = {k: x[k] for k in _KEYS if k in x and x[k] is not None and not (np.ndim(x[k]) == 0 and x[k] == 0)}
    if not given:
        raise InputError(f"`{name}` needs at least one non-zero matrix of {', '.join(_KEYS)}")
    first = next(iter(given))
    shape = np.shape(given[first])
    if len(shape) != 2 or shape[1] < 1:
        raise InputError(f"`{name}[{first!r}]` must be an m x c matrix (m = {m} rows, one column per surface); got "
                         f"shape {shape}")
    c = int(shape[1])
    mats = {}
    for k in _KEYS:
        mats[k] = as_matrix(given[k], f"{name}[{k!r}]", (m, c)) if k in given else np.zeros((m, c))
        mats[k].setflags(write=False)
    raw = x.get("names")
    if raw is None:
        names = [f"d[{j}]" for j in range(c)]
    elif isinstance(raw, (str, bytes)) or len(raw) != c or not all(isinstance(n, str) and n.strip() for n in raw):
        raise InputError(f"`{name}['names']` must be {c} non-empty strings (one per surface); got {raw!r}")
    else:
        names = list(raw)
        if len(set(names)) != c:
            raise InputError(f"`{name}['names']` must be distinct; got {names}")
    return Surfaces(mats["E0"], mats["E1"], mats["E2"], mats["EB"], mats["EC"], names)


def surface_plant(plant: StateSpace, surfaces: Surfaces, v: float) -> StateSpace:
    """The plant with each surface's ``d``, ``d'`` and ``d''`` as force inputs through ``E(s, v)``.

    Parameters
    ----------
    plant : StateSpace
        ``G(s, v)`` from the m generalised forces.
    surfaces : Surfaces
        Their columns.
    v : float
        Air speed.

    Returns
    -------
    StateSpace
        Inputs the plant's forces, then ``name``, ``name_rate``, ``name_acc`` per surface.
    """
    cols = surfaces.columns(v)
    Bs, Ds, names = [plant.B], [plant.D], list(plant.inputs)
    for j, sname in enumerate(surfaces.names):
        for k, suffix in enumerate(SURFACE_PORTS):
            e = cols[k][:, j:j + 1]
            Bs.append(plant.B @ e)
            Ds.append(plant.D @ e)
            names.append(sname + suffix)
    return StateSpace(plant.A, np.hstack(Bs), plant.C, np.hstack(Ds), inputs=names, outputs=list(plant.outputs),
                      states=list(plant.states))


def _negligible(M: np.ndarray, scale: float) -> bool:
    return bool(np.max(np.abs(M), initial=0.0) <= 1e-12 * scale)


def derivative_rows(plant: StateSpace) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """The coefficients of ``q``, ``q'`` and ``q''`` on ``[x; u]`` (None where they do not exist).

    Parameters
    ----------
    plant : StateSpace
        The plant.

    Returns
    -------
    Q0, Q1, Q2 : ndarray (p, n + inputs) or None
        ``[C, D]``, ``[C A, C B]`` (when ``D = 0``) and ``[C A^2, C A B]`` (when also ``C B = 0``).
    """
    A, B, C, D = plant.A, plant.B, plant.C, plant.D
    scale = max(float(np.max(np.abs(C), initial=0.0)) * max(float(np.max(np.abs(B), initial=0.0)), 1.0), 1e-300)
    Q0 = np.hstack([C, D])
    if np.any(D != 0):
        return Q0, None, None
    CA, CB = C @ A, C @ B
    Q1 = np.hstack([CA, CB])
    if not _negligible(CB, scale):
        return Q0, Q1, None
    return Q0, np.hstack([CA, np.zeros_like(CB)]), np.hstack([CA @ A, CA @ B])
