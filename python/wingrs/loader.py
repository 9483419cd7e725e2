"""Every kind of model file, read through one function: matrices, a beam wing, or a modal model with
tabulated forces, each with the p-k analysis its ``[flutter]`` table asks for.

* matrices (``[matrices]``, :mod:`wingrs.modelfile`): a :class:`wingrs.WingModel`;
* a beam wing (``[beam]``): the spanwise properties of :class:`wingrs.models.BeamWing` and its wing
  model's ``density``, ``aero`` and ``lags``; the frequency-domain system is the beam itself (exact
  Theodorsen function);
* a modal model (``[modal]`` or a modal ``.npz``, :mod:`wingrs.modal.files`): the structure and its
  force table; the wing model is the RFA fit its ``density``, ``lags``, ``fit`` and ``fit_mach`` ask
  for; the frequency-domain system is the table itself.

The beam and modal kinds are registered with :func:`wingrs.modelfile.register_kind` when this
module is imported (the package does it), so :meth:`wingrs.WingModel.from_file` reads them too;
:func:`load_model` also returns the frequency-domain system and the ``[flutter]`` setup, which the
command line (``wingrs analyze``, ``wingrs report``) uses.

The ``[beam]`` table::

    [beam]
    span = 6.096                 # semi-span (m)
    chord = 1.8288               # m; any property may be a list, one value per station
    elastic_axis = 0.33          # fraction of the chord aft of the leading edge
    mass_centre = 0.43
    mass = 35.71                 # kg/m
    inertia = 8.64               # kg m, about the elastic axis, per unit span
    EI = 9.77e6                  # N m^2
    GJ = 0.987e6                 # N m^2
    # stations = [0.0, 3.0, 6.096]    # m, for tabulated properties
    modes = [6, 6]               # bending, torsion
    density = 1.225              # kg/m^3, of the wing model
    aero = "theodorsen-jones"    # steady, quasi-steady, theodorsen-jones, theodorsen-rfa
    # lags = 4                   # theodorsen-rfa

    [[beam.flaps]]               # optional trailing-edge flaps: the model's control surfaces
    name = "aileron"
    start = 4.5                  # m of span
    end = 6.096
    hinge = 0.8                  # fraction of the chord aft of the leading edge

Holds: :class:`LoadedModel`, :func:`load_model`, :data:`BEAM_FIELDS`.
"""

from __future__ import annotations

import os
import sys
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import modelfile
from .aero.flutter import FlutterSystem
from .aero.flutter_sets import FlutterSetup
from .errors import InputError
from .modal.files import modal_from_table, read_modal_parts
from .modal.fit import fit_wing
from .modal.model import ModalModel
from .model import WingModel
from .models.beam import BeamWing

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["LoadedModel", "load_model", "BEAM_FIELDS", "KINDS"]

#: The kinds of model file.
KINDS = ("matrices", "beam", "modal")
_PROPS = ("span", "EI", "GJ", "mass", "inertia", "chord", "elastic_axis", "mass_centre")
#: Fields of a ``[beam]`` table: the beam's, then the wing model's.
BEAM_FIELDS = (*_PROPS, "stations", "modes", "reference_length", "quadrature", "flaps", "density", "aero", "lags")
_BEAM_TOP = {"version", "name", "notes", "speed_range", "design_speed", "beam", "flutter"}
_MODAL_TOP = {"version", "name", "notes", "dofs", "units", "speed_range", "design_speed", "modal", "flutter"}
_MAX_TEXT = 1 << 24


@dataclass(frozen=True)
class LoadedModel:
    """What a model file holds.

    Attributes
    ----------
    wing : WingModel or None
        The state-space model (None for a modal ``.npz`` without a fit density).
    kind : str
        ``"matrices"``, ``"beam"`` or ``"modal"``.
    system : FlutterSystem or None
        The frequency-domain model for :func:`wingrs.aero.pk_analysis` (beam and modal files).
    flutter : FlutterSetup or None
        The file's ``[flutter]`` table.
    source : str
        The file.
    """

    wing: WingModel | None
    kind: str
    system: FlutterSystem | None
    flutter: FlutterSetup | None
    source: str


def _renamed(exc: InputError, fields: Any, prefix: str) -> InputError:
    msg = str(exc)
    for f in sorted(fields, key=len, reverse=True):
        msg = msg.replace(f"`{f}", f"`{prefix}{f}")
    return InputError(msg.replace(f"`{prefix}{prefix}", f"`{prefix}"))


def _check_top(data: Mapping[str, Any], allowed: set[str], table: str) -> None:
    unknown = set(data) - allowed
    if unknown:
        raise InputError(f"unknown field `{sorted(unknown)[0]}` in a [{table}] model file; known fields are "
                         f"{sorted(allowed)}")
    if data.get("version", 1) != 1:
        raise InputError(f"`version` = {data['version']!r}; this wingrs reads version 1")


def _setup(data: Mapping[str, Any]) -> FlutterSetup | None:
    return FlutterSetup.from_table(data["flutter"]) if "flutter" in data else None


def _beam(data: Mapping[str, Any]) -> tuple[BeamWing, WingModel]:
    _check_top(data, _BEAM_TOP, "beam")
    table = data["beam"]
    if not isinstance(table, Mapping):
        raise InputError(f"`beam` must be a table ([beam] in TOML); got {table!r}")
    unknown = set(table) - set(BEAM_FIELDS)
    if unknown:
        raise InputError(f"unknown field `beam.{sorted(unknown)[0]}`; known fields are {list(BEAM_FIELDS)}")
    for key in (*_PROPS, "density"):
        if key not in table:
            raise InputError(f"missing field `beam.{key}`")
    kw = {k: table[k] for k in BEAM_FIELDS[:-3] if k in table}
    try:
        bw = BeamWing(**kw, name=data.get("name", "beam wing"), notes=data.get("notes", ""))
        wing = bw.wing_model(density=table["density"], aero=table.get("aero", "theodorsen-jones"),
                             lags=table.get("lags"), speed_range=data.get("speed_range"),
                             design_speed=data.get("design_speed"))
    except InputError as exc:
        raise _renamed(exc, BEAM_FIELDS, "beam.") from None
    return bw, wing


def _modal_wing(model: ModalModel, fit: Mapping[str, Any], data: Mapping[str, Any], where: str) -> WingModel:
    if "density" not in fit:
        raise InputError(f"missing field `{where}density` (the wing model is an RFA fit of the table at one density)")
    try:
        _, wing = fit_wing(model, fit.get("lags", 4), density=fit["density"], mach=fit.get("fit_mach"),
                           method=fit.get("fit", "roger"))
    except InputError as exc:
        raise _renamed(exc, ("density", "lags", "method", "mach"), where) from None
    if data.get("speed_range") is not None or data.get("design_speed") is not None:
        wd = wing.to_dict()
        wd.update({k: data[k] for k in ("speed_range", "design_speed") if data.get(k) is not None})
        wing = WingModel.from_dict(wd)
    return wing


def _modal(data: Mapping[str, Any], folder: Path | None) -> tuple[ModalModel, WingModel]:
    _check_top(data, _MODAL_TOP, "modal")
    meta = {k: data[k] for k in ("name", "notes", "dofs", "units") if k in data}
    model = modal_from_table(data["modal"], folder, meta)
    return model, _modal_wing(model, data["modal"], data, "modal.")


def _expand_beam(data: Mapping[str, Any], folder: Path | None) -> dict[str, Any]:
    _, wing = _beam(data)
    _setup(data)
    return wing.to_dict()


def _expand_modal(data: Mapping[str, Any], folder: Path | None) -> dict[str, Any]:
    _, wing = _modal(data, folder)
    _setup(data)
    return wing.to_dict()


modelfile.register_kind("beam", _expand_beam)
modelfile.register_kind("modal", _expand_modal)


def _is_modal_npz(p: Path) -> bool:
    try:
        with zipfile.ZipFile(p) as z:
            return any(n in ("gaf.npy", "gaf") for n in z.namelist())
    except (zipfile.BadZipFile, OSError):
        return False


def load_model(path: str | os.PathLike[str]) -> LoadedModel:
    """Read any model file (see the module): its wing model, frequency-domain system and p-k setup.

    Parameters
    ----------
    path : str or path-like
        A ``.toml`` or ``.npz`` model file (matrices, ``[beam]`` or ``[modal]``).

    Returns
    -------
    LoadedModel

    Raises
    ------
    InputError
        Naming the file, the field and what is wrong.
    """
    p = Path(path)
    src = str(p)
    suffix = p.suffix.lower()
    if suffix == ".npz" and p.is_file() and _is_modal_npz(p):
        model, fit = read_modal_parts(p)
        try:
            wing = _modal_wing(model, fit, {}, "meta.") if "density" in fit else None
        except InputError as exc:
            raise InputError(f"{p}: {exc}") from None
        return LoadedModel(wing, "modal", model, None, src)
    if suffix != ".toml" or not p.is_file():
        return LoadedModel(WingModel.from_file(p), "matrices", None, None, src)
    try:
        if p.stat().st_size > _MAX_TEXT:
            raise InputError(f"the file is larger than {_MAX_TEXT} bytes")
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError, OSError, InputError):
        return LoadedModel(WingModel.from_file(p), "matrices", None, None, src)  # its own message
    try:
        if "beam" in data:
            bw, wing = _beam(data)
            return LoadedModel(wing, "beam", bw, _setup(data), src)
        if "modal" in data:
            model, wing = _modal(data, p.parent)
            return LoadedModel(wing, "modal", model, _setup(data), src)
    except InputError as exc:
        msg = str(exc)
        raise InputError(msg if msg.startswith(f"{p}:") else f"{p}: {msg}") from None
    return LoadedModel(WingModel.from_file(p), "matrices", None, None, src)
