"""The polynomial-matrix wing model.

``[A0 s^2 + (A1 + v B) s + (A2 + v^2 C) + sum_j v^2 D_j s / (s + beta_j v / b)] q(s) = f(s) + delta(s)``

with inertia ``A0``, structural damping ``A1``, structural stiffness ``A2``,
aerodynamic damping ``B``, aerodynamic stiffness ``C`` and optional aerodynamic lag terms
(Roger's form, :mod:`wingrs.lags`); ``v`` is the air speed and ``b`` the reference length.
The transfer matrix is ``G(s, v) = M(s, v)^-1``: ``adj M / det M`` without lags, the
leading block of the inverse of the lag pencil with lags (both exact polynomial forms).

Holds: :class:`WingModel` (matrices, the names and units that describe them, its
evaluations and stability scans, pickling and file I/O through ``modelfile``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from . import _core, modelfile
from ._validation import MAX_DOF, as_speed, as_square, as_square_or_zero
from .errors import InputError
from .gustinput import GustInput, as_gust, gust_to_dict
from .lags import AeroLag, as_lags, lag_to_dict
from .lti import _points
from .modelforms import ModelForms
from .modelmeta import describe
from .stability import ModelScans, OpenLoopAnalysis, PoleSweep, StabilityBoundary
from .surfaces import ControlSurfaces, as_control_surfaces, surfaces_to_dicts

__all__ = ["WingModel", "StabilityBoundary", "PoleSweep", "OpenLoopAnalysis"]

class WingModel(ModelForms, ModelScans):
    """An m-degree-of-freedom wing model ``M(s, v) q = f + delta``.

    Its evaluations (:meth:`determinant`, :meth:`numerator`, :meth:`transfer_matrix`,
    :meth:`state_space`, :meth:`poles`, ...) are defined in :mod:`wingrs.modelforms`, its
    stability scans (:meth:`pole_sweep`, :meth:`flutter_speed`, :meth:`divergence_speed`,
    :meth:`analyze`) in :mod:`wingrs.stability`.

    Parameters
    ----------
    A0 : array_like, (m, m)
        Inertia matrix (must be invertible), 1 <= m <= 16.
    A1 : array_like (m, m) or 0
        Structural damping (0: undamped).
    A2 : array_like (m, m) or 0
        Structural stiffness.
    B : array_like (m, m) or 0, optional
        Aerodynamic damping (multiplied by ``v``); default 0.
    C : array_like (m, m) or 0, optional
        Aerodynamic stiffness (multiplied by ``v^2``); default 0.
    name : str, optional
        A label used in reports.
    dofs : list of str, optional
        Names of the degrees of freedom ``q`` (default ``q[i]``).
    inputs : list of str, optional
        Names of the force inputs ``f`` (default ``f[i]``).
    outputs : list of str, optional
        Names of the outputs, the ``q`` (default: ``dofs``).
    units : dict, optional
        Free-text units with keys ``speed``, ``length``, ``time``.
    design_speed : float, optional
        The default design speed (>= 0).
    speed_range : (float, float), optional
        Speeds of interest ``[low, high]``; flutter and divergence searches end at ``high``.
    notes : str, optional
        Where the numbers come from.
    lags : list, optional
        Aerodynamic lag terms ``v^2 D_j s / (s + beta_j v / b)``: items ``(D, beta)``
        (``D`` m x m, ``beta > 0``), ``(E, F, beta)`` with ``D = E F`` (``E`` m x r, ``F``
        r x m: ``r`` lag states instead of ``m``), or dicts with those keys (see :mod:`wingrs.lags`).
    reference_length : float, optional
        The ``b`` of the lag roots ``-beta v / b`` (the semichord of a section; 1 for a
        nondimensional model); required with ``lags``.
    gust : GustInput or mapping, optional
        A vertical-gust input: the loads ``f = v force Psi(s b / v) w_g`` on the force inputs and
        the turbulence (``sigma_w``, ``L_w``) to study them in (see :mod:`wingrs.gustinput`; a
        mapping has the fields of a model file's ``[gust]`` table). Kussner's ``Psi`` needs
        ``reference_length``.
    control_surfaces : ControlSurfaces or list of mapping, optional
        Control-surface inputs ``d``: ``M(s, v) q = f + E(s, v) d`` (see :mod:`wingrs.surfaces`;
        a mapping per surface with ``name``, ``unit`` and the columns ``E0``, ``E1``, ``EB``, ``E2``,
        ``EC`` and ``lags``, the fields of a model file's ``[[control_surfaces]]``).

    Notes
    -----
    With lags the first-order form has ``2m + sum r_j`` states ``[q; q'; x_1; ...]``; at
    ``v = 0`` the lag roots are at ``s = 0`` (the lag states are then uncontrollable and do
    not affect ``q``) and the model is ``A0 s^2 + A1 s + A2``.

    Examples
    --------
    >>> import wingrs
    >>> w = wingrs.WingModel([[1.0]], [[0.1]], [[4.0]], 0, [[-1.0]])
    >>> w.determinant(0.0)
    array([1. , 0.1, 4. ])
    """

    def __init__(self, A0: Any, A1: Any, A2: Any, B: Any = 0, C: Any = 0, *, name: str = "wing",
                 dofs: Any = None, inputs: Any = None, outputs: Any = None, units: Any = None,
                 design_speed: Any = None, speed_range: Any = None, notes: str = "", lags: Any = None,
                 reference_length: Any = None, gust: Any = None, control_surfaces: Any = None) -> None:
        a0 = as_square(A0, "A0")
        m = a0.shape[0]
        if m > MAX_DOF:
            raise InputError(f"`A0` is {m} x {m}; at most {MAX_DOF} degrees of freedom are supported "
                             "(the exact determinant and adjugate expand over 2^m column subsets)")
        mats = {"A0": a0}
        for key, val in (("A1", A1), ("A2", A2), ("B", B), ("C", C)):
            mats[key] = as_square_or_zero(val, key, m)
        for arr in mats.values():
            arr.setflags(write=False)
        self._meta = describe(m, name=name, notes=notes, dofs=dofs, inputs=inputs, outputs=outputs,
                              units=units, design_speed=design_speed, speed_range=speed_range)
        self._mats = mats
        self._lags, self._ref = as_lags(lags, m, reference_length)
        self._gust = as_gust(gust, m, self._ref)
        self._surfaces = as_control_surfaces(control_surfaces, m, self._lags, self._ref)
        core_lags = [(lag.E, lag.F, lag.beta) for lag in self._lags]
        self._core = _core.CoreWingModel(mats["A0"], mats["A1"], mats["A2"], mats["B"], mats["C"], core_lags,
                                         1.0 if self._ref is None else self._ref)

    A0 = property(lambda self: self._mats["A0"], doc="Inertia matrix (read-only).")
    A1 = property(lambda self: self._mats["A1"], doc="Structural damping (read-only).")
    A2 = property(lambda self: self._mats["A2"], doc="Structural stiffness (read-only).")
    B = property(lambda self: self._mats["B"], doc="Aerodynamic damping (read-only).")
    C = property(lambda self: self._mats["C"], doc="Aerodynamic stiffness (read-only).")

    @property
    def name(self) -> str:
        """A label used in reports."""
        return str(self._meta["name"])

    @property
    def notes(self) -> str:
        """Where the numbers come from."""
        return str(self._meta["notes"])

    @property
    def dofs(self) -> list[str]:
        """Names of the degrees of freedom ``q``."""
        return list(self._meta["dofs"])

    @property
    def inputs(self) -> list[str]:
        """Names of the force inputs ``f``."""
        return list(self._meta["inputs"])

    @property
    def outputs(self) -> list[str]:
        """Names of the outputs (the ``q``)."""
        return list(self._meta["outputs"])

    @property
    def units(self) -> dict[str, str]:
        """Free-text units (keys ``speed``, ``length``, ``time``; missing keys are unstated)."""
        return dict(self._meta["units"])

    @property
    def design_speed(self) -> float | None:
        """The default design speed, or None."""
        return self._meta["design_speed"]

    @property
    def speed_range(self) -> tuple[float, float] | None:
        """Speeds of interest ``(low, high)``, or None."""
        return self._meta["speed_range"]

    @property
    def size(self) -> int:
        """Degrees of freedom m."""
        return int(self._core.size)

    @property
    def lags(self) -> tuple[AeroLag, ...]:
        """The aerodynamic lag terms (empty for a quasi-steady model)."""
        return self._lags

    @property
    def reference_length(self) -> float | None:
        """The ``b`` of the lag roots ``-beta v / b`` (None when not given)."""
        return self._ref

    @property
    def gust(self) -> GustInput | None:
        """The vertical-gust input (None when the model has none); loads: :func:`wingrs.aero.gust_loads`."""
        return self._gust

    @property
    def control_surfaces(self) -> ControlSurfaces | None:
        """The control-surface inputs (None when the model has none); see :mod:`wingrs.surfaces`."""
        return self._surfaces

    def surface_matrix(self, s: Any, v: float) -> np.ndarray:
        """``E(s, v)``: the generalised force per unit deflection of each control surface.

        Parameters
        ----------
        s : complex or array_like of complex
            Points (1-D).
        v : float
            Air speed (>= 0).

        Returns
        -------
        ndarray of complex, shape (len(s), m, c)
            Column ``i`` is surface ``i`` (:attr:`control_surfaces` ``.names``).
        """
        cs = self._require_surfaces()
        return cs.evaluate(_points(s), as_speed(v))

    def surface_transfer(self, s: Any, v: float) -> np.ndarray:
        """``G(s, v) E(s, v)``: the deflections ``q`` per unit deflection of each surface.

        Parameters
        ----------
        s : complex or array_like of complex
            Points (1-D).
        v : float
            Air speed (>= 0).

        Returns
        -------
        ndarray of complex, shape (len(s), m, c)
        """
        E = self.surface_matrix(s, v)
        return np.asarray(self.transfer_at(s, v) @ E)

    def _require_surfaces(self) -> ControlSurfaces:
        if self._surfaces is None:
            raise InputError("this model has no control surfaces (give `control_surfaces`, or a "
                             "[[control_surfaces]] table in its model file)")
        return self._surfaces

    @property
    def n_states(self) -> int:
        """States of the first-order form: ``2m`` plus the lag states."""
        return int(self._core.n_states)

    def __repr__(self) -> str:
        lag = f", lags={len(self._lags)}" if self._lags else ""
        gust = ", gust" if self._gust is not None else ""
        cs = f", control_surfaces={len(self._surfaces.names)}" if self._surfaces is not None else ""
        return f"WingModel(m={self.size}{lag}{gust}{cs}, name={self.name!r})"

    # -- equality, hashing, pickling -------------------------------------------------------------

    def _key(self) -> tuple[Any, ...]:
        meta = dict(self._meta)
        meta["units"] = tuple(sorted(meta["units"].items()))
        for k in ("dofs", "inputs", "outputs"):
            meta[k] = tuple(meta[k])
        return (*(meta[k] for k in sorted(meta)), self._ref, self._lags, self._gust, self._surfaces)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, WingModel):
            return NotImplemented
        return self._key() == other._key() and all(
            np.array_equal(self._mats[k], other._mats[k]) for k in modelfile.MATRIX_FIELDS)

    def __hash__(self) -> int:
        return hash((self._key(), *(self._mats[k].tobytes() for k in modelfile.MATRIX_FIELDS)))

    def _check_core_size(self, what: str) -> None:
        """Refuse the exact polynomial core when the lag pencil is larger than it handles."""
        n = self.size + sum(lag.states for lag in self._lags)
        if n > MAX_DOF:
            raise InputError(f"{what} of this model needs the determinant of its {n} x {n} lag pencil (m = "
                             f"{self.size} plus {n - self.size} lag states); the exact polynomial core handles at "
                             f"most {MAX_DOF}. state_space(v), poles and flutter speeds work at any size.")

    def __getstate__(self) -> dict[str, Any]:
        return self.to_dict()

    def __setstate__(self, state: dict[str, Any]) -> None:
        kwargs, _ = modelfile.parse_dict(state)
        WingModel.__init__(self, **kwargs)

    # -- plain data and files ----------------------------------------------------------------------

    def to_dict(self, plain: bool = False) -> dict[str, Any]:
        """The model as a dict in the model-file schema (see :mod:`wingrs.modelfile`).

        Parameters
        ----------
        plain : bool, optional
            Matrices as nested lists (JSON-ready) instead of arrays (copies).

        Returns
        -------
        dict
        """
        meta = {k: self._meta[k] for k in modelfile.META_FIELDS}
        meta.update(dofs=self.dofs, inputs=self.inputs, outputs=self.outputs, units=self.units)
        if meta["speed_range"] is not None:
            meta["speed_range"] = list(meta["speed_range"])
        mats = {k: (v.tolist() if plain else v.copy()) for k, v in self._mats.items()}
        out = {"version": modelfile.FORMAT_VERSION, **meta, "matrices": mats}
        if self._ref is not None:
            out["reference_length"] = self._ref
        if self._lags:
            out["lags"] = [lag_to_dict(lag, plain) for lag in self._lags]
        if self._gust is not None:
            out["gust"] = gust_to_dict(self._gust, plain)
        if self._surfaces is not None:
            out["control_surfaces"] = surfaces_to_dicts(self._surfaces, plain)
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> WingModel:
        """A model from a dict in the model-file schema (matrix aliases accepted).

        Parameters
        ----------
        data : mapping
            ``{"matrices": {"A0": ..., "A1": ..., "A2": ..., "B": ..., "C": ...}, "name": ..., ...}``
            with the fields of :mod:`wingrs.modelfile`; ``mass``, ``damping``, ``stiffness``,
            ``aero_damping`` and ``aero_stiffness`` may name the matrices.

        Returns
        -------
        WingModel
        """
        kwargs, given = modelfile.parse_dict(data)
        try:
            return cls(**kwargs)
        except InputError as exc:
            raise modelfile.located(exc, "model dict", given) from None

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> WingModel:
        """Read a model file (``.toml`` or ``.npz``); see :mod:`wingrs.modelfile` for the format.

        Parameters
        ----------
        path : str or path-like
            The file.

        Returns
        -------
        WingModel

        Raises
        ------
        InputError
            Naming the file, the field as written and what is wrong.
        """
        kwargs, given = modelfile.read(path)
        try:
            return cls(**kwargs)
        except InputError as exc:
            raise modelfile.located(exc, os.fspath(path), given) from None

    def to_file(self, path: str | os.PathLike[str]) -> None:
        """Write the model to ``.toml`` (readable, commented) or ``.npz``; an exact round trip.

        Parameters
        ----------
        path : str or path-like
            The file; its suffix chooses the format. An existing file is replaced.
        """
        modelfile.write(path, self.to_dict(), header=f"wingrs wing model: {self.name}")
