"""The standard atmosphere: temperature, pressure, density and speed of sound by altitude, and the
conversions between true airspeed, equivalent airspeed and Mach number that flutter work needs.

Source: *U.S. Standard Atmosphere, 1976* (NOAA, NASA, USAF), identical to the ICAO standard
atmosphere below 32 km: seven layers of constant lapse rate in geopotential altitude from -5 km to
84.852 km (86 km geometric), ``T0 = 288.15 K``, ``p0 = 101325 Pa``, ``R = 287.05287 J/(kg K)``
(``R* / M0`` with ``R* = 8.31432 J/(mol K)``, ``M0 = 28.9644 g/mol``), ``g0 = 9.80665 m/s^2``,
``gamma = 1.4``; so ``rho0 = 1.225 kg/m^3`` and ``a0 = 340.294 m/s``.

Airspeeds: the equivalent airspeed is ``EAS = TAS sqrt(rho / rho0)`` (the speed at sea level with
the same dynamic pressure), the Mach number ``TAS / a``. Altitudes are geopotential metres unless
``geometric=True`` (then ``H = r0 h / (r0 + h)``, ``r0 = 6356766 m``); for feet multiply by
:data:`FOOT` first.

Holds: :class:`Atmosphere`, :func:`isa`, :func:`density`, :func:`speed_of_sound`,
:func:`equivalent_airspeed`, :func:`true_airspeed`, :func:`mach_number`, :func:`density_altitude`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_positive, as_real_array
from ..errors import InputError

__all__ = ["Atmosphere", "isa", "density", "speed_of_sound", "equivalent_airspeed", "true_airspeed",
           "mach_number", "density_altitude", "RHO0", "A0", "FOOT", "KNOT", "ALTITUDE_RANGE"]

#: Sea-level standard density (kg/m^3), temperature (K) and pressure (Pa).
RHO0 = 101325.0 / (287.05287 * 288.15)
_T0, _P0 = 288.15, 101325.0
_R, _G0, _GAMMA, _R0 = 287.05287, 9.80665, 1.4, 6356766.0
#: Sea-level speed of sound (m/s).
A0 = float(np.sqrt(_GAMMA * _R * _T0))
#: One foot and one knot in SI units (m, m/s).
FOOT, KNOT = 0.3048, 1852.0 / 3600.0
#: Layer bases (geopotential m) and lapse rates (K/m) of the 1976 standard.
_BASES = np.array([-5000.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0])
_LAPSE = np.array([-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002])
#: Geopotential altitudes the model covers (m).
ALTITUDE_RANGE = (float(_BASES[0]), float(_BASES[-1]))


def _layer_tables() -> tuple[np.ndarray, np.ndarray]:
    """Temperature and pressure at every layer base, integrated upward from sea level."""
    temps = [_T0 - _LAPSE[0] * (0.0 - _BASES[0])]
    for i in range(1, len(_LAPSE)):
        temps.append(temps[-1] + _LAPSE[i - 1] * (_BASES[i] - _BASES[i - 1]))
    temps_a = np.array(temps)
    # pressure at the first base from sea level, then layer by layer
    p = [_pressure_in_layer(0, _BASES[0], _T0, _P0, 0.0)]
    for i in range(1, len(_LAPSE)):
        p.append(_pressure_in_layer(i - 1, _BASES[i], temps_a[i - 1], p[-1], _BASES[i - 1]))
    return temps_a, np.array(p)


def _pressure_in_layer(i: int, h: Any, t_ref: float, p_ref: float, h_ref: float) -> Any:
    lapse = _LAPSE[i]
    if lapse == 0.0:
        return p_ref * np.exp(-_G0 * (h - h_ref) / (_R * t_ref))
    t = t_ref + lapse * (h - h_ref)
    return p_ref * (t / t_ref) ** (-_G0 / (lapse * _R))


_T_BASE, _P_BASE = _layer_tables()


@dataclass(frozen=True, eq=False)
class Atmosphere(ValueEquality):
    """The standard atmosphere at one or more altitudes (arrays of the altitudes' shape).

    Attributes
    ----------
    altitude : ndarray
        Geopotential altitude (m).
    temperature : ndarray
        Temperature (K).
    pressure : ndarray
        Pressure (Pa).
    density : ndarray
        Density (kg/m^3).
    speed_of_sound : ndarray
        Speed of sound (m/s).
    """

    altitude: np.ndarray
    temperature: np.ndarray
    pressure: np.ndarray
    density: np.ndarray
    speed_of_sound: np.ndarray

    @property
    def density_ratio(self) -> np.ndarray:
        """``sigma = rho / rho0``."""
        return self.density / RHO0


def _altitudes(altitude: Any, geometric: bool, name: str = "altitude") -> np.ndarray:
    h = as_real_array(np.atleast_1d(altitude) if np.ndim(altitude) == 0 else altitude, name)
    if geometric:
        if np.any(h <= -_R0):
            raise InputError(f"`{name}` must be above the centre of the Earth; got {h.min()}")
        h = _R0 * h / (_R0 + h)
    lo, hi = ALTITUDE_RANGE
    bad = (h < lo) | (h > hi)
    if np.any(bad):
        raise InputError(f"`{name}` = {h[bad][0]:g} m (geopotential) lies outside the standard atmosphere, "
                         f"{lo:g} m to {hi:g} m")
    return h


def isa(altitude: Any, *, geometric: bool = False) -> Atmosphere:
    """The 1976 standard atmosphere at ``altitude``.

    Parameters
    ----------
    altitude : float or array_like
        Altitude in metres (geopotential; geometric with ``geometric=True``), -5 km to 84.852 km.
    geometric : bool, optional
        Read ``altitude`` as geometric height above sea level.

    Returns
    -------
    Atmosphere
        Arrays of the shape of ``altitude`` (1-D for a scalar).

    Examples
    --------
    >>> from wingrs.aero.atmosphere import isa
    >>> air = isa(11000.0)
    >>> round(float(air.temperature[0]), 2), round(float(air.pressure[0]))
    (216.65, 22632)
    """
    h = _altitudes(altitude, bool(geometric))
    idx = np.clip(np.searchsorted(_BASES, h, side="right") - 1, 0, len(_LAPSE) - 1)
    t = _T_BASE[idx] + _LAPSE[idx] * (h - _BASES[idx])
    p = np.empty_like(h)
    for i in np.unique(idx):
        sel = idx == i
        p[sel] = _pressure_in_layer(int(i), h[sel], _T_BASE[i], _P_BASE[i], _BASES[i])
    rho = p / (_R * t)
    return Atmosphere(h, t, p, rho, np.sqrt(_GAMMA * _R * t))


def density(altitude: Any, *, geometric: bool = False) -> np.ndarray:
    """Standard density (kg/m^3) at ``altitude`` (see :func:`isa`).

    Parameters
    ----------
    altitude : float or array_like
        Altitude (m).
    geometric : bool, optional
        Geometric instead of geopotential altitude.
    """
    return isa(altitude, geometric=geometric).density


def speed_of_sound(altitude: Any, *, geometric: bool = False) -> np.ndarray:
    """Standard speed of sound (m/s) at ``altitude`` (see :func:`isa`).

    Parameters
    ----------
    altitude : float or array_like
        Altitude (m).
    geometric : bool, optional
        Geometric instead of geopotential altitude.
    """
    return isa(altitude, geometric=geometric).speed_of_sound


def _rho(altitude: Any, rho: Any) -> np.ndarray:
    if (altitude is None) == (rho is None):
        raise InputError("give exactly one of `altitude` (m) and `density` (kg/m^3)")
    if rho is not None:
        r = as_real_array(np.atleast_1d(rho) if np.ndim(rho) == 0 else rho, "density")
        if np.any(r <= 0):
            raise InputError(f"`density` must be > 0 (kg/m^3); got {r[r <= 0][0]}")
        return r
    return density(altitude)


def equivalent_airspeed(tas: Any, altitude: Any = None, *, density: Any = None) -> np.ndarray:
    """``EAS = TAS sqrt(rho / rho0)``.

    Parameters
    ----------
    tas : float or array_like
        True airspeed (m/s, >= 0).
    altitude : float or array_like, optional
        Geopotential altitude (m), broadcast against ``tas``.
    density : float or array_like, optional
        The density instead (kg/m^3).

    Returns
    -------
    ndarray
    """
    v = as_real_array(np.atleast_1d(tas) if np.ndim(tas) == 0 else tas, "tas")
    return v * np.sqrt(_rho(altitude, density) / RHO0)


def true_airspeed(eas: Any, altitude: Any = None, *, density: Any = None) -> np.ndarray:
    """``TAS = EAS sqrt(rho0 / rho)``.

    Parameters
    ----------
    eas : float or array_like
        Equivalent airspeed (m/s, >= 0).
    altitude : float or array_like, optional
        Geopotential altitude (m).
    density : float or array_like, optional
        The density instead (kg/m^3).

    Returns
    -------
    ndarray
    """
    v = as_real_array(np.atleast_1d(eas) if np.ndim(eas) == 0 else eas, "eas")
    return v * np.sqrt(RHO0 / _rho(altitude, density))


def mach_number(tas: Any, altitude: Any) -> np.ndarray:
    """``M = TAS / a(altitude)``.

    Parameters
    ----------
    tas : float or array_like
        True airspeed (m/s).
    altitude : float or array_like
        Geopotential altitude (m).

    Returns
    -------
    ndarray
    """
    v = as_real_array(np.atleast_1d(tas) if np.ndim(tas) == 0 else tas, "tas")
    return v / speed_of_sound(altitude)


def density_altitude(rho: float) -> float:
    """The geopotential altitude (m) at which the standard density is ``rho``.

    Parameters
    ----------
    rho : float
        Density (kg/m^3), between the densities at 84.852 km and -5 km.

    Returns
    -------
    float
    """
    from scipy.optimize import brentq

    r = as_positive(rho, "rho")
    lo, hi = ALTITUDE_RANGE
    top, bottom = float(density(hi)[0]), float(density(lo)[0])
    if not top <= r <= bottom:
        raise InputError(f"`rho` = {r:g} kg/m^3 is outside the standard atmosphere ({top:.4g} to {bottom:.4g})")
    return float(brentq(lambda h: float(np.log(density(h)[0] / r)), lo, hi, xtol=1e-9, rtol=1e-14))
