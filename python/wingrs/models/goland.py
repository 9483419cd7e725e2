"""The Goland wing: the uniform cantilever that is the standard validation case of wing flutter.

Source: M. Goland, "The flutter of a uniform cantilever wing", *Journal of Applied Mechanics*
12(4), 1945, A197-A208 (the exact solution of the beam with Theodorsen's strip aerodynamics); the SI
properties as tabulated by M. J. Patil, D. H. Hodges and C. E. S. Cesnik, "Nonlinear aeroelastic
analysis of complete aircraft in subsonic flow", *Journal of Aircraft* 37(5), 2000 (and used as the
validation case of open tools such as Aeroelasticity.jl with GXBeam and SHARPy): semi-span
6.096 m, chord 1.8288 m, elastic axis at 33 % and mass centre at 43 % of the chord, 35.71 kg/m,
8.64 kg m about the elastic axis, EI = 9.77e6 N m^2, GJ = 0.987e6 N m^2, sea-level density
1.225 kg/m^3. Published flutter: 137.2 m/s at 70.7 rad/s (:data:`GOLAND_FLUTTER`).

Holds: :data:`GOLAND`, :data:`GOLAND_DENSITY`, :data:`GOLAND_FLUTTER`, :func:`goland_beam`,
:func:`goland_wing`.
"""

from __future__ import annotations

from typing import Any

from ..model import WingModel
from .beam import BeamWing

__all__ = ["GOLAND", "GOLAND_DENSITY", "GOLAND_FLUTTER", "goland_beam", "goland_wing"]

#: The Goland wing's spanwise properties (SI; constant along the span).
GOLAND: dict[str, float] = {"span": 6.096, "chord": 1.8288, "elastic_axis": 0.33, "mass_centre": 0.43,
                            "mass": 35.71, "inertia": 8.64, "EI": 9.77e6, "GJ": 0.987e6}
#: Sea-level density of the published flutter point (kg/m^3).
GOLAND_DENSITY = 1.225
#: Goland's (1945) flutter speed (m/s) and frequency (rad/s).
GOLAND_FLUTTER: dict[str, float] = {"speed": 137.2, "frequency": 70.7}

_NOTES = ("Goland wing (M. Goland, J. Appl. Mech. 12, 1945; SI properties as in Patil, Hodges & Cesnik, "
          "J. Aircraft 37(5), 2000); published flutter 137.2 m/s at 70.7 rad/s")


def goland_beam(modes: Any = 6, *, flaps: Any = None) -> BeamWing:
    """The Goland wing as a :class:`wingrs.models.BeamWing` (assumed modes, strip theory).

    Its exact-Theodorsen forces (:meth:`BeamWing.forces`) give the p-k flutter speed; with 6 + 6
    modes 136.95 m/s at 70.02 rad/s (published 137.2 m/s at 70.7 rad/s).

    Parameters
    ----------
    modes : int or (int, int), optional
        Bending and torsion modes (default 6 of each).
    flaps : list of mapping, optional
        Trailing-edge flaps (see :class:`BeamWing`); the original wing has none.

    Returns
    -------
    BeamWing

    Examples
    --------
    >>> import numpy as np
    >>> from wingrs.aero import pk_flutter
    >>> from wingrs.models import goland_beam
    >>> d = pk_flutter(goland_beam(3).frequency_model(1.225), np.linspace(100.0, 160.0, 13))
    >>> round(d.flutter.speed, 1), round(d.flutter.frequency, 1)
    (137.0, 70.0)
    """
    return BeamWing(**GOLAND, modes=modes, flaps=flaps, name="Goland wing", notes=_NOTES)


def goland_wing(modes: Any = 6, *, aero: str = "theodorsen-jones", lags: Any = None,
                density: float = GOLAND_DENSITY, flaps: Any = None) -> WingModel:
    """The Goland wing as a :class:`wingrs.WingModel` (state space) at one density.

    Parameters
    ----------
    modes : int or (int, int), optional
        Bending and torsion modes (default 6 of each).
    aero : {"steady", "quasi-steady", "theodorsen-jones", "theodorsen-rfa"}, optional
        The aerodynamic model (:class:`BeamWing`); Jones' lags by default.
    lags : int, optional
        Lag terms of ``"theodorsen-rfa"``.
    density : float, optional
        Air density (kg/m^3); sea level by default.
    flaps : list of mapping, optional
        Trailing-edge flaps, which become the model's control surfaces.

    Returns
    -------
    WingModel
        Speeds in m/s, ``speed_range = (0, 250)``.
    """
    return goland_beam(modes, flaps=flaps).wing_model(density=density, aero=aero, lags=lags,
                                                      speed_range=(0.0, 250.0))
