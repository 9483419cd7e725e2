"""Unsteady aerodynamics and atmospheric turbulence for wing models.

* :mod:`wingrs.aero.functions` -- Theodorsen's function, Jones' and Kussner's
  approximations, a least-squares lag fit of Theodorsen's function;
* :mod:`wingrs.aero.rfa` -- :func:`fit_rfa`, Roger and minimum-state fits of tabulated
  generalised aerodynamic forces, ready for :class:`wingrs.WingModel`;
* :mod:`wingrs.aero.frequency` -- :class:`FrequencyModel`, a structure with forces known at
  harmonic motion (exact Theodorsen loads, or a wing model's own terms);
* :mod:`wingrs.aero.pk` -- the p-k and k (V-g) methods and the state-space flutter diagram;
* :mod:`wingrs.aero.atmosphere` -- the 1976 standard atmosphere, true and equivalent airspeed, Mach;
* :mod:`wingrs.aero.flutter` -- :func:`pk_analysis`, p-k over density, Mach and velocity sets with
  structural damping and the matched point, on any :class:`FlutterSystem`, giving a
  :class:`FlutterSummary` (:mod:`wingrs.aero.summary`, the SOL 145 flutter summary) and the
  CS/FAR 25.629 flutter-margin verdict :func:`flutter_margin` (:mod:`wingrs.aero.margin`);
* :mod:`wingrs.aero.gust` -- Dryden and von Karman vertical-gust shaping filters, the gust loads
  of a model's gust input (:func:`gust_loads`) and their coupling to a plant or a closed loop.
"""

from __future__ import annotations

from .atmosphere import Atmosphere, equivalent_airspeed, isa, mach_number, true_airspeed
from .flutter import FlutterSystem, matched_point, pk_analysis
from .frequency import FrequencyModel, WingModelForces
from .functions import JONES, KUSSNER, LagApproximation, TheodorsenFit, fit_theodorsen, theodorsen
from .gust import GUST_FORMS, GUST_SPECTRA, dryden, gust_loads, gust_psd, von_karman, white_noise_std, with_gust
from .margin import MARGIN_FACTOR, FlutterMargin, flutter_margin
from .pk import FlutterDiagram, k_method, pk_flutter, state_space_diagram
from .rfa import FIT_METHODS, RationalAero, fit_rfa
from .summary import FlutterCondition, FlutterCrossing, FlutterSummary

__all__ = [
    "theodorsen",
    "LagApproximation",
    "TheodorsenFit",
    "JONES",
    "KUSSNER",
    "fit_theodorsen",
    "fit_rfa",
    "RationalAero",
    "FIT_METHODS",
    "FrequencyModel",
    "WingModelForces",
    "FlutterDiagram",
    "pk_flutter",
    "k_method",
    "state_space_diagram",
    "dryden",
    "von_karman",
    "gust_psd",
    "gust_loads",
    "with_gust",
    "white_noise_std",
    "GUST_SPECTRA",
    "GUST_FORMS",
    "Atmosphere",
    "isa",
    "equivalent_airspeed",
    "true_airspeed",
    "mach_number",
    "FlutterSystem",
    "pk_analysis",
    "matched_point",
    "FlutterSummary",
    "FlutterCondition",
    "FlutterCrossing",
    "FlutterMargin",
    "flutter_margin",
    "MARGIN_FACTOR",
]
