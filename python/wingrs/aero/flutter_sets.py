"""The p-k analysis a model file asks for: its ``[flutter]`` table (NASTRAN's FLUTTER card and FLFACT
sets, with the dive speed of the margin check), checked once, run on a :class:`FlutterSystem`.

The table (every field optional but ``velocities``)::

    [flutter]
    velocities = [60.0, 80.0, 100.0]   # or {start = 60.0, stop = 200.0, count = 57}
    airspeed = "equivalent"            # or "true" (default)
    altitudes = [0.0, 3000.0]          # m, standard atmosphere; or densities = [1.225] (kg/m^3)
    machs = [0.0]                      # or matched = true (with altitudes: Mach = V / a)
    g = 0.02                           # structural damping, one value or one per coordinate
    damping = "viscous"                # or "structural"
    dive_speed = 120.0                 # V_D (EAS): the CS/FAR 25.629 verdict at 1.15 V_D

Holds: :class:`FlutterSetup`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_int, as_positive, as_real_array
from ..errors import InputError
from .atmosphere import ALTITUDE_RANGE
from .flutter import AIRSPEEDS, DAMPING_KINDS, FlutterSystem, pk_analysis
from .margin import FlutterMargin, flutter_margin
from .summary import FlutterSummary

__all__ = ["FlutterSetup", "FLUTTER_FIELDS"]

#: The fields of a ``[flutter]`` table.
FLUTTER_FIELDS = ("velocities", "airspeed", "densities", "altitudes", "machs", "matched", "g", "damping",
                  "dive_speed")


def _list(x: Any, field: str, positive: bool = False) -> tuple[float, ...]:
    if isinstance(x, (str, bytes, bool, Mapping)) or np.ndim(x) > 1:
        raise InputError(f"`{field}` must be a list of numbers; got {x!r}")
    arr = as_real_array(np.atleast_1d(x), field, ndim=1)
    if positive and np.any(arr <= 0):
        raise InputError(f"`{field}` must be > 0; got {arr[arr <= 0][0]:g}")
    return tuple(float(v) for v in arr)


def _velocities(x: Any, field: str) -> np.ndarray:
    if isinstance(x, Mapping):
        unknown = set(x) - {"start", "stop", "count"}
        if unknown or not {"start", "stop", "count"} <= set(x):
            raise InputError(f"`{field}` as a table needs exactly start, stop and count; got {sorted(x)}")
        a, b = as_positive(x["start"], f"{field}.start"), as_positive(x["stop"], f"{field}.stop")
        n = as_int(x["count"], f"{field}.count", minimum=2, maximum=100_000)
        if not b > a:
            raise InputError(f"`{field}.stop` must exceed `{field}.start`; got {a:g} and {b:g}")
        return np.linspace(a, b, n)
    vs = np.array(_list(x, field, positive=True))
    if vs.size < 2 or np.any(np.diff(vs) <= 0):
        raise InputError(f"`{field}` must be at least 2 increasing speeds > 0")
    return vs


@dataclass(frozen=True, eq=False)
class FlutterSetup:
    """A checked ``[flutter]`` table (see the module); :meth:`run` performs it.

    Attributes
    ----------
    velocities : ndarray
        The speeds (true or equivalent, :attr:`airspeed`).
    airspeed : str
        ``"true"`` or ``"equivalent"``.
    densities, altitudes, machs : tuple of float or None
        The condition sets (densities or altitudes; Mach numbers unless matched).
    matched : bool
        Mach from speed and altitude.
    g : float or tuple of float
        Structural damping.
    damping : str
        ``"viscous"`` or ``"structural"``.
    dive_speed : float or None
        ``V_D`` (EAS) for the margin verdict.
    """

    velocities: np.ndarray
    airspeed: str = "true"
    densities: tuple[float, ...] | None = None
    altitudes: tuple[float, ...] | None = None
    machs: tuple[float, ...] | None = None
    matched: bool = False
    g: float | tuple[float, ...] = 0.0
    damping: str = "viscous"
    dive_speed: float | None = None

    @classmethod
    def from_table(cls, table: Any, prefix: str = "flutter") -> FlutterSetup:
        """Check a ``[flutter]`` table; errors name ``prefix.field``.

        Parameters
        ----------
        table : mapping
            The table.
        prefix : str, optional
            Its name in messages.

        Returns
        -------
        FlutterSetup
        """
        if not isinstance(table, Mapping):
            raise InputError(f"`{prefix}` must be a table ([{prefix}] in TOML); got {table!r}")
        unknown = set(table) - set(FLUTTER_FIELDS)
        if unknown:
            raise InputError(f"unknown field `{prefix}.{sorted(unknown)[0]}`; known fields are {list(FLUTTER_FIELDS)}")
        if "velocities" not in table:
            raise InputError(f"missing field `{prefix}.velocities` (the speeds of the p-k analysis)")
        vs = _velocities(table["velocities"], f"{prefix}.velocities")
        air = table.get("airspeed", "true")
        if air not in AIRSPEEDS:
            raise InputError(f"`{prefix}.airspeed` must be one of {list(AIRSPEEDS)}; got {air!r}")
        if ("densities" in table) == ("altitudes" in table):
            raise InputError(f"give exactly one of `{prefix}.densities` (kg/m^3) and `{prefix}.altitudes` (m)")
        dens = _list(table["densities"], f"{prefix}.densities", positive=True) if "densities" in table else None
        alts = _list(table["altitudes"], f"{prefix}.altitudes") if "altitudes" in table else None
        if alts is not None:
            lo, hi = ALTITUDE_RANGE
            bad = [h for h in alts if not lo <= h <= hi]
            if bad:
                raise InputError(f"`{prefix}.altitudes` = {bad[0]:g} m lies outside the standard atmosphere "
                                 f"({lo:g} to {hi:g} m)")
        matched = table.get("matched", False)
        if not isinstance(matched, bool):
            raise InputError(f"`{prefix}.matched` must be true or false; got {matched!r}")
        if matched and alts is None:
            raise InputError(f"`{prefix}.matched = true` needs `{prefix}.altitudes`")
        machs = _list(table["machs"], f"{prefix}.machs") if "machs" in table else None
        if machs is not None and (matched or any(x < 0 for x in machs)):
            raise InputError(f"`{prefix}.machs` must be >= 0 and not given with matched = true")
        g = table.get("g", 0.0)
        gv: float | tuple[float, ...] = _list(g, f"{prefix}.g") if isinstance(g, (list, tuple)) else \
            _list(g, f"{prefix}.g")[0]
        if np.any(np.array(gv) < 0):
            raise InputError(f"`{prefix}.g` (structural damping) must be >= 0; got {g!r}")
        kind = table.get("damping", "viscous")
        if kind not in DAMPING_KINDS:
            raise InputError(f"`{prefix}.damping` must be one of {list(DAMPING_KINDS)}; got {kind!r}")
        vd = table.get("dive_speed")
        vd = None if vd is None else as_positive(vd, f"{prefix}.dive_speed")
        return cls(vs, air, dens, alts, machs, matched, gv, kind, vd)

    def run(self, system: FlutterSystem) -> tuple[FlutterSummary, FlutterMargin | None]:
        """The p-k analysis and, when :attr:`dive_speed` is given, the margin verdict.

        Parameters
        ----------
        system : FlutterSystem
            The model.

        Returns
        -------
        summary : FlutterSummary
        margin : FlutterMargin or None
        """
        summary = pk_analysis(system, self.velocities, densities=self.densities, altitudes=self.altitudes,
                              machs=self.machs, matched=self.matched, airspeed=self.airspeed,
                              g=np.array(self.g) if isinstance(self.g, tuple) else self.g, damping=self.damping)
        margin = None if self.dive_speed is None else flutter_margin(summary, self.dive_speed)
        return summary, margin
