"""The vertical-gust input of a wing model: how a gust loads the structure, and the turbulence to study.

A gust input is the force of the gust velocity ``w_g`` on the model's m force inputs,

``f(s) = v * force * Psi(s b / v) * w_g(s)``

(``force``: an m-vector, the force per unit gust velocity per unit speed, i.e. per unit gust
angle of attack ``w_g / v`` per ``v^2``, signed as the model's forces are; ``b`` the model's
``reference_length``), with ``Psi = 1`` (quasi-steady, ``kussner=False``) or the Laplace form of
Kussner's sharp-edged-gust function approximation, ``Psi(p) = 0.5 * 0.13 / (p + 0.13) + 0.5 / (p + 1)``
(``kussner=True``, the default: the lift of a gust builds up as the gust front crosses the chord;
:data:`wingrs.aero.KUSSNER`), and the turbulence it is studied in: intensity ``sigma_w`` (the RMS of
``w_g``, in the model's speed unit), scale length ``L_w`` (the model's length unit), the
scale-length convention ``form`` of :func:`wingrs.aero.dryden` and optional speeds. The state space
of the loads is :func:`wingrs.aero.gust_loads`; this module only holds and checks the data (it is
below ``aero``, beside :class:`wingrs.WingModel`, which carries it).

Holds: :class:`GustInput`, :func:`as_gust` (the one validation site of a model's ``gust``),
:func:`gust_to_dict` (the model-file form), :data:`GUST_FORMS`, :data:`GUST_FIELDS`.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validation import MAX_DOF, as_positive, as_real_array, show
from .errors import InputError

__all__ = ["GustInput", "as_gust", "gust_to_dict", "GUST_FORMS", "GUST_FIELDS", "MAX_GUST_SPEEDS"]

#: Scale-length conventions: the ``L`` of the spectrum is ``factor * L_w``.
GUST_FORMS = {"MIL-HDBK-1797": 2.0, "MIL-F-8785C": 1.0}
#: The fields of a gust input (of a ``[gust]`` table), required first.
GUST_FIELDS = ("force", "sigma_w", "L_w", "kussner", "form", "speeds")
_REQUIRED = ("force", "sigma_w", "L_w")
#: Most speeds a gust input may list.
MAX_GUST_SPEEDS = 64


def _list_of_numbers(x: Any, name: str, limit: int) -> np.ndarray:
    """A finite 1-D float array from a list (entries checked one by one: no bool, no text) or an array."""
    if isinstance(x, (list, tuple)):
        if len(x) > limit:
            raise InputError(f"`{name}` has {len(x)} entries; at most {limit} are allowed")
        for i, item in enumerate(x):
            if isinstance(item, bool) or not isinstance(item, numbers.Real):
                raise InputError(f"`{name}[{i}]` must be a number; got {show(item)}")
    elif not isinstance(x, np.ndarray) or x.dtype.kind == "b":
        raise InputError(f"`{name}` must be a list of numbers; got {show(x)}")
    elif x.size > limit:
        raise InputError(f"`{name}` has {x.size} entries; at most {limit} are allowed")
    arr = as_real_array(x, name, ndim=1)
    arr.setflags(write=False)
    return arr


def _number(x: Any, name: str, allow_zero: bool) -> float:
    if isinstance(x, np.ndarray) and x.ndim == 0 and x.dtype.kind in "fiu":
        x = x.item()
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise InputError(f"`{name}` must be a number {'>= 0' if allow_zero else '> 0'}; got {show(x)}")
    return as_positive(float(x), name, allow_zero=allow_zero)


@dataclass(frozen=True, eq=False)
class GustInput:
    """A vertical-gust input: loads ``f = v force Psi(s b / v) w_g`` and the turbulence to study.

    Parameters
    ----------
    force : array_like, shape (m,)
        Force on each of the model's inputs per unit gust velocity per unit speed (finite).
    sigma_w : float
        Gust intensity, the RMS of ``w_g`` (>= 0), in the model's speed unit.
    L_w : float
        Scale length (> 0), in the model's length unit.
    kussner : bool, optional
        Build the loads up through Kussner's function (True, default; needs the model's
        ``reference_length``) or apply them at once (quasi-steady).
    form : {"MIL-HDBK-1797", "MIL-F-8785C"}, optional
        Scale-length convention of :func:`wingrs.aero.dryden` (``L = 2 L_w`` or ``L = L_w``).
    speeds : sequence of float, optional
        Speeds (> 0) at which to compare the response (default: those of the study).

    Examples
    --------
    >>> from wingrs.gustinput import GustInput
    >>> g = GustInput([-0.1, 0.03], sigma_w=0.02, L_w=500.0)
    >>> g.force.tolist(), g.kussner, g.form
    ([-0.1, 0.03], True, 'MIL-HDBK-1797')
    """

    force: np.ndarray
    sigma_w: float
    L_w: float
    kussner: bool = True
    form: str = "MIL-HDBK-1797"
    speeds: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        for key, val in _checked(self.__dict__, "").items():
            object.__setattr__(self, key, val)

    @property
    def size(self) -> int:
        """The number m of force inputs the gust loads."""
        return int(self.force.shape[0])

    def _key(self) -> tuple[Any, ...]:
        return (self.force.tobytes(), self.sigma_w, self.L_w, self.kussner, self.form, self.speeds)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, GustInput):
            return NotImplemented
        return np.array_equal(self.force, other.force) and self._key()[1:] == other._key()[1:]

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        speeds = "" if self.speeds is None else f", speeds={list(self.speeds)}"
        return (f"GustInput(force={self.force.tolist()}, sigma_w={self.sigma_w!r}, L_w={self.L_w!r}, "
                f"kussner={self.kussner}, form={self.form!r}{speeds})")


def _checked(fields: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    """The checked values of the given gust fields (messages name ``prefix`` + the field)."""
    out: dict[str, Any] = {}
    if "force" in fields:
        out["force"] = _list_of_numbers(fields["force"], f"{prefix}force", MAX_DOF)
    if "sigma_w" in fields:
        out["sigma_w"] = _number(fields["sigma_w"], f"{prefix}sigma_w", allow_zero=True)
    if "L_w" in fields:
        out["L_w"] = _number(fields["L_w"], f"{prefix}L_w", allow_zero=False)
    if "kussner" in fields:
        k = fields["kussner"]
        if not isinstance(k, (bool, np.bool_)):
            raise InputError(f"`{prefix}kussner` must be true or false (Kussner's build-up or quasi-steady); "
                             f"got {show(k)}")
        out["kussner"] = bool(k)
    if "form" in fields:
        f = fields["form"]
        if not isinstance(f, str) or f not in GUST_FORMS:
            raise InputError(f"`{prefix}form` must be one of {list(GUST_FORMS)}; got {show(f)}")
        out["form"] = f
    if fields.get("speeds") is not None:
        vs = _list_of_numbers(fields["speeds"], f"{prefix}speeds", MAX_GUST_SPEEDS)
        if np.any(vs <= 0):
            raise InputError(f"`{prefix}speeds` must be speeds > 0 (the turbulence filters need v > 0); "
                             f"got {float(vs[vs <= 0][0])}")
        out["speeds"] = tuple(float(v) for v in vs)
    return out


def as_gust(gust: Any, m: int, reference_length: float | None) -> GustInput | None:
    """The checked gust input of an m-DOF model (None stays None).

    Parameters
    ----------
    gust : GustInput, mapping or None
        A :class:`GustInput`, or a table of its fields (``force``, ``sigma_w``, ``L_w`` and
        optionally ``kussner``, ``form``, ``speeds``).
    m : int
        Degrees of freedom (the length of ``force``).
    reference_length : float or None
        The model's ``b``; required when ``kussner`` is true.

    Returns
    -------
    GustInput or None
    """
    if gust is None:
        return None
    if isinstance(gust, Mapping):
        for key in gust:
            if key not in GUST_FIELDS:
                raise InputError(f"unknown field `gust.{key}`; a gust input has {list(GUST_FIELDS)}")
        for key in _REQUIRED:
            if key not in gust:
                raise InputError(f"missing field `gust.{key}` (a gust input needs {list(_REQUIRED)})")
        gust = GustInput(**_checked(gust, "gust."))
    elif not isinstance(gust, GustInput):
        raise InputError(f"`gust` must be a wingrs.GustInput or a table of its fields; got {show(gust)}")
    if gust.size != m:
        raise InputError(f"`gust.force` must have m = {m} entries (one per force input); got {gust.size}")
    if gust.kussner and reference_length is None:
        raise InputError("`gust.kussner` = true needs `reference_length` (the b of Kussner's Psi(s b / v)); "
                         "give it, or set kussner = false for quasi-steady gust loads")
    return gust


def gust_to_dict(gust: GustInput, plain: bool = False) -> dict[str, Any]:
    """The model-file form of a gust input (``speeds`` only when given).

    Parameters
    ----------
    gust : GustInput
        The gust input.
    plain : bool, optional
        ``force`` as a list instead of an array (a copy).
    """
    out: dict[str, Any] = {"force": gust.force.tolist() if plain else gust.force.copy(), "sigma_w": gust.sigma_w,
                           "L_w": gust.L_w, "kussner": gust.kussner, "form": gust.form}
    if gust.speeds is not None:
        out["speeds"] = list(gust.speeds)
    return out
