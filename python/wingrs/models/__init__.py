"""Standard wing models, each citing its source: a library takes models, cases provide them.

* :func:`typical_section`, :func:`typical_section_si`: Hodges & Pierce's pitch-plunge
  section (chapter 5 of *Introduction to Structural Dynamics and Aeroelasticity*), with
  steady, quasi-steady or unsteady (Theodorsen through Jones' or a fitted lag
  approximation) aerodynamics;
* :func:`theodorsen_section`, :func:`theodorsen_section_si`: the same section with
  Theodorsen's exact function, for the p-k and k methods of :mod:`wingrs.aero`;
* :func:`section_gust`, :func:`section_gust_si`: gust loads on the section (Kussner), and the
  ``force`` of its gust input (:func:`section_gust_force`, :func:`section_gust_force_si`);
* :func:`nlevp_wing`: the 3 x 3 ``wing`` problem of the NLEVP collection (Frazer, Duncan
  & Collar);
* :class:`BeamWing`, :func:`beam_wing`: a cantilevered beam wing from spanwise properties (assumed
  modes, strip theory, optional trailing-edge flaps);
* :func:`goland_wing`, :func:`goland_beam`: the Goland wing (Goland 1945), the standard flutter case.

The thesis wing is :func:`wingrs.thesis.wing`.
"""

from __future__ import annotations

from .beam import BEAM_AERO, BeamWing, beam_wing
from .goland import GOLAND, GOLAND_DENSITY, GOLAND_FLUTTER, goland_beam, goland_wing
from .gust import section_gust, section_gust_force, section_gust_force_si, section_gust_si
from .nlevp import NLEVP_WING_EIGENVALUES, nlevp_wing
from .section import (
    AERO_MODELS,
    HODGES_PIERCE_EXAMPLE,
    LEE_JIANG_WONG_EXAMPLE,
    TheodorsenForces,
    section_loads,
    theodorsen_section,
    theodorsen_section_si,
    typical_section,
    typical_section_si,
)

__all__ = ["typical_section", "typical_section_si", "theodorsen_section", "theodorsen_section_si",
           "section_gust", "section_gust_si", "section_gust_force", "section_gust_force_si",
           "section_loads", "TheodorsenForces", "HODGES_PIERCE_EXAMPLE",
           "LEE_JIANG_WONG_EXAMPLE", "AERO_MODELS", "nlevp_wing", "NLEVP_WING_EIGENVALUES",
           "BeamWing", "beam_wing", "BEAM_AERO", "goland_beam", "goland_wing", "GOLAND", "GOLAND_DENSITY",
           "GOLAND_FLUTTER"]
