"""Gust loads on the typical section: the vertical gust ``w_g`` as the angle of attack
``w_g / U`` entering lift and moment, with its unsteady build-up through Kussner's function.

The lift of a gust is ``L_g = 2 pi rho U b Psi(p) w_g`` at the quarter chord (``p = s b / U``),
so the plunge force (positive down) is ``-L_g`` and the moment about P is ``b (1/2 + a) L_g``
(Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, section 5-7; Hodges & Pierce's sign
conventions of :mod:`wingrs.models.section`). ``Psi`` is the Laplace form of the classical
approximation of Kussner's sharp-edged-gust function, ``psi(tau) ~ 1 - 0.5 e^(-0.13 tau) -
0.5 e^(-tau)`` (:data:`wingrs.aero.KUSSNER`), referred to the gust front reaching the leading
edge: ``Psi(p) = 0.5 * 0.13 / (p + 0.13) + 0.5 / (p + 1)``; or ``Psi = 1`` (quasi-steady,
``kussner=False``). The noncirculatory gust terms are left out (as in Kussner's function).

Holds: :func:`section_gust`, :func:`section_gust_si`, :func:`section_gust_force`, :func:`section_gust_force_si`.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_positive, as_real
from ..aero.gust import gust_loads
from ..lti import StateSpace

__all__ = ["section_gust", "section_gust_si", "section_gust_force", "section_gust_force_si"]


def section_gust_force(*, a: float, mu: float) -> np.ndarray:
    """The ``force`` of the nondimensional section's gust input: ``-[2, -(1 + 2a)] / mu``.

    The loads of :func:`section_gust` are ``f = V force Psi(s / V) w_g`` (the general form of
    :func:`wingrs.aero.gust_loads`, reference length 1): the lift ``2 pi rho U b w_g`` per unit
    gust velocity, plunge force positive down, moment about P ``b (1/2 + a)`` times the lift.

    Parameters
    ----------
    a : float
        Reference point aft of mid-chord, in semichords.
    mu : float
        Mass ratio (> 0).
    """
    av, muv = as_real(a, "a"), as_positive(mu, "mu")
    return -(np.array([2.0, -(1.0 + 2.0 * av)]) / muv)


def section_gust_force_si(*, b: float, rho: float, a: float) -> np.ndarray:
    """The ``force`` of the SI section's gust input: ``-2 pi rho b [1, -(1/2 + a) b]`` (N/m and
    N m/m per m/s of gust per m/s of air speed; reference length ``b``).

    Parameters
    ----------
    b : float
        Semichord (m).
    rho : float
        Air density (kg/m^3).
    a : float
        Reference point aft of mid-chord, in semichords.
    """
    bv, rv, av = as_positive(b, "b"), as_positive(rho, "rho"), as_real(a, "a")
    return -(2.0 * np.pi * rv * bv * np.array([1.0, -(0.5 + av) * bv]))


def section_gust(*, a: float, mu: float, V: float, kussner: bool = True) -> StateSpace:
    """Gust loads on the nondimensional typical section (:func:`wingrs.models.typical_section`).

    ``f = -V w_g Psi(s / V) [2, -(1 + 2a)] / mu`` in the section's force rows, with ``w_g`` in
    the model's speed unit ``b omega_theta`` (so ``w_g / V`` is the gust angle of attack).

    Parameters
    ----------
    a : float
        Reference point aft of mid-chord, in semichords.
    mu : float
        Mass ratio (> 0).
    V : float
        Air speed ``U / (b omega_theta)`` (> 0).
    kussner : bool, optional
        Build the lift up through Kussner's function (True) or at once (quasi-steady).

    Returns
    -------
    StateSpace
        Input ``"w_g"``; outputs the section's force inputs ``F_h/(m b omega_theta^2)``,
        ``M_P/(m b^2 omega_theta^2)`` (feed them into a plant or a closed loop's force
        disturbances with :func:`wingrs.aero.with_gust`).
    """
    av, muv, v = as_real(a, "a"), as_positive(mu, "mu"), as_positive(V, "V")
    return gust_loads(section_gust_force(a=av, mu=muv), v, 1.0, kussner=kussner,
                      outputs=["F_h/(m b omega_theta^2)", "M_P/(m b^2 omega_theta^2)"])


def section_gust_si(*, b: float, rho: float, a: float, U: float, kussner: bool = True) -> StateSpace:
    """Gust loads per unit span on the SI typical section (:func:`wingrs.models.typical_section_si`).

    ``F_h = -2 pi rho b U Psi(s b / U) w_g`` (N/m, positive down), ``M_P = b (1/2 + a)`` times
    the lift (N m/m), ``w_g`` in m/s.

    Parameters
    ----------
    b : float
        Semichord (m).
    rho : float
        Air density (kg/m^3).
    a : float
        Reference point aft of mid-chord, in semichords.
    U : float
        Air speed (m/s, > 0).
    kussner : bool, optional
        Kussner's build-up (True) or quasi-steady.

    Returns
    -------
    StateSpace
        Input ``"w_g"``; outputs ``"F_h (N/m)"``, ``"M_P (N m/m)"``.
    """
    bv, rv, av, u = as_positive(b, "b"), as_positive(rho, "rho"), as_real(a, "a"), as_positive(U, "U")
    return gust_loads(section_gust_force_si(b=bv, rho=rv, a=av), u, bv, kussner=kussner,
                      outputs=["F_h (N/m)", "M_P (N m/m)"])
