"""The pitch-plunge typical section (two degrees of freedom), nondimensional and in SI units.

Source: D. H. Hodges and G. A. Pierce, *Introduction to Structural Dynamics and
Aeroelasticity*, 2nd ed., Cambridge University Press, 2011, chapter 5 (the typical
section, its flutter analysis with steady aerodynamics by the p method, and the
quasi-steady thin-airfoil loads); the unsteady loads are T. Theodorsen's, "General
theory of aerodynamic instability and the mechanism of flutter", NACA Report 496, 1935.

Notation (Hodges & Pierce): plunge ``h`` (positive down) and pitch ``theta`` (nose up)
of the reference point P, a distance ``a b`` aft of mid-chord (``b`` the semichord); the
mass centre lies ``b x_theta`` aft of P with ``x_theta = e - a``; ``mu = m / (rho pi b^2)``,
``r^2 = I_P / (m b^2)``, ``sigma = omega_h / omega_theta`` with ``omega_h^2 = k_h / m`` and
``omega_theta^2 = k_theta / I_P``.

Unsteady aerodynamics. Theodorsen's circulatory loads are ``(V^2 K_c + V s D_c) C(k)``
(``K_c``: the steady lift of the pitch angle, ``D_c``: of the plunge and pitch rates at the
three-quarter chord); with a lag approximation ``C(p) ~ 1 - sum_j A_j p / (p + beta_j)``,
``p = s b / U``, and ``V s p / (p + beta) = V s - beta V^2 p / (p + beta)`` they take Roger's
form: ``B = B_qs - (sum_j A_j) D_c``, ``C = K_c`` and lags ``D_j = A_j (beta_j D_c - K_c)``.
Lift and moment about P lie along one direction ``u = [1, -(1/2 + a)]`` (the moment of
the lift about P), so ``D_j = u w_j`` is rank one: one lag state per term (6 states for
Jones' approximation).

Holds: :func:`typical_section`, :func:`typical_section_si`, :func:`theodorsen_section`,
:func:`theodorsen_section_si`, :data:`HODGES_PIERCE_EXAMPLE`, :data:`LEE_JIANG_WONG_EXAMPLE`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from .._validation import as_int, as_positive, as_real
from ..aero.functions import JONES, LagApproximation, fit_theodorsen, theodorsen
from ..errors import InputError
from ..model import WingModel
from .gust import section_gust_force, section_gust_force_si

__all__ = ["typical_section", "typical_section_si", "theodorsen_section", "theodorsen_section_si",
           "HODGES_PIERCE_EXAMPLE", "LEE_JIANG_WONG_EXAMPLE", "AERO_MODELS", "section_loads", "TheodorsenForces"]

#: The parameters of Hodges & Pierce's chapter-5 flutter example.
HODGES_PIERCE_EXAMPLE: dict[str, Any] = {"a": -0.2, "e": -0.1, "mu": 20.0, "r2": 0.24, "sigma": 0.4}
#: Lee, Jiang & Wong (1999) section: mu = 100, a = -1/2, x_alpha = 1/4 (e = a + x_alpha),
#: r_alpha^2 = 1/4, omega_xi / omega_alpha = 0.2 (linear flutter speed 6.285 with Jones' approximation).
LEE_JIANG_WONG_EXAMPLE: dict[str, Any] = {"a": -0.5, "e": -0.25, "mu": 100.0, "r2": 0.25, "sigma": 0.2}
#: Aerodynamic models of the typical section.
AERO_MODELS = ("steady", "quasi-steady", "theodorsen-jones", "theodorsen-rfa")


def section_loads(a: float, mu: float) -> dict[str, np.ndarray]:
    """Theodorsen's loads on the section in the nondimensional rows of :func:`typical_section`.

    ``M_nc`` (apparent mass, times ``s^2``), ``B_nc`` (non-circulatory, times ``V s``), ``K_c``
    and ``D_c`` (circulatory, ``(V^2 K_c + V s D_c) C(k)``), from
    ``L = pi rho b^2 (h'' + U theta' - b a theta'') + 2 pi rho U b C(k) (h' + U theta + b (1/2 - a) theta')``
    and ``M_1/4 = -pi rho b^3 (h''/2 + U theta' + b (1/8 - a/2) theta'')``, ``M_P = M_1/4 + b (1/2 + a) L``
    (Theodorsen, NACA Report 496; Hodges & Pierce section 5.4), rows divided by ``m b omega_theta^2``
    and ``m b^2 omega_theta^2``.

    Parameters
    ----------
    a : float
        Reference point aft of mid-chord, in semichords.
    mu : float
        Mass ratio.
    """
    Kc = np.array([[0.0, 2.0], [0.0, -(1.0 + 2.0 * a)]]) / mu
    Dc = np.array([[2.0, 1.0 - 2.0 * a], [-(1.0 + 2.0 * a), -(1.0 + 2.0 * a) * (0.5 - a)]]) / mu
    Mnc = np.array([[1.0, -a], [-a, 0.125 + a * a]]) / mu
    Bnc = np.array([[0.0, 1.0], [0.0, 1.0 - (0.5 + a)]]) / mu
    return {"Mnc": Mnc, "Bnc": Bnc, "Kc": Kc, "Dc": Dc}


def _lag_form(a: float, mu: float, approx: LagApproximation) -> tuple[np.ndarray, list[Any]]:
    """``sum A_j D_c`` (taken off ``B``) and the rank-one lags ``(u, w_j, beta_j)``."""
    ld = section_loads(a, mu)
    u = np.array([[1.0], [-(0.5 + a)]])  # the lift direction of the plunge and pitch rows
    lags = []
    for amp, beta in zip(approx.amplitudes, approx.betas, strict=True):
        Dj = amp * (beta * ld["Dc"] - ld["Kc"])
        lags.append((u, Dj[[0], :], beta))  # row 0 of D_j is w_j (u[0] = 1)
    return sum(approx.amplitudes) * ld["Dc"], lags


def _nondimensional(a: float, x_theta: float, mu: float, r2: float, sigma: float,
                    aero: str, approx: LagApproximation | None) -> dict[str, Any]:
    """The matrices (and lags) of ``M(p, V) q = f`` with ``q = [h/b, theta]``, time
    ``omega_theta t`` and speed ``V = U / (b omega_theta)``; rows divided by
    ``m b omega_theta^2`` (plunge force) and ``m b^2 omega_theta^2`` (moment about P)."""
    A0 = np.array([[1.0, x_theta], [x_theta, r2]])
    A2 = np.diag([sigma**2, r2])
    ld = section_loads(a, mu)
    # Lift L = 2 pi rho b U^2 theta (steady) acts at the quarter chord, b (1/2 + a) ahead of P.
    if aero == "steady":
        return {"A0": A0, "A1": np.zeros((2, 2)), "A2": A2, "B": np.zeros((2, 2)), "C": ld["Kc"]}
    # Quasi-steady: Theodorsen's loads with C(k) = 1, the apparent mass included.
    mats: dict[str, Any] = {"A0": A0 + ld["Mnc"], "A1": np.zeros((2, 2)), "A2": A2, "B": ld["Bnc"] + ld["Dc"],
                            "C": ld["Kc"]}
    if approx is not None:
        off, lags = _lag_form(a, mu, approx)
        mats.update(B=mats["B"] - off, lags=lags, reference_length=1.0)
    return mats


def _approximation(aero: str, lags: Any) -> LagApproximation | None:
    if aero not in AERO_MODELS:
        raise InputError(f"`aero` must be one of {list(AERO_MODELS)}; got {aero!r}")
    if lags is not None and aero != "theodorsen-rfa":
        raise InputError(f"`lags` applies to aero='theodorsen-rfa' only; got lags={lags!r} with aero={aero!r}")
    if aero == "theodorsen-jones":
        return JONES
    if aero == "theodorsen-rfa":
        return _fitted(as_int(4 if lags is None else lags, "lags", minimum=1, maximum=8))
    return None


@functools.lru_cache(maxsize=8)
def _fitted(n: int) -> LagApproximation:
    """:func:`wingrs.aero.fit_theodorsen` with ``n`` lags (a pure function of ``n``: cached)."""
    return fit_theodorsen(n).approximation


def _check(a: Any, e: Any, mu: Any, r2: Any, sigma: Any) -> tuple[float, ...]:
    av, ev = as_real(a, "a"), as_real(e, "e")
    muv, r2v, sv = as_positive(mu, "mu"), as_positive(r2, "r2"), as_positive(sigma, "sigma")
    xt = ev - av
    if r2v <= xt**2:
        raise InputError(f"`r2` = {r2v} must exceed (e - a)^2 = {xt**2} (the mass matrix must be positive "
                         "definite: I_P > m (b x_theta)^2)")
    return av, xt, muv, r2v, sv


def _with_gust(mats: dict[str, Any], gust: Any, force: Any, b: float) -> dict[str, Any]:
    """``mats`` with the section's gust input (its ``force`` and reference length ``b``) when asked."""
    if gust is None:
        return mats
    if not isinstance(gust, Mapping):
        raise InputError("`gust` must be a dict of sigma_w, L_w and optionally kussner, form, speeds (the "
                         f"fields of a [gust] table); got {gust!r}")
    if "force" in gust:
        raise InputError("`gust` must not give `force`: the section's gust force follows from a and mu "
                         "(wingrs.models.section_gust_force)")
    return {**mats, "gust": {**gust, "force": force()}, "reference_length": mats.get("reference_length", b)}


def typical_section(*, a: float, e: float, mu: float, r2: float, sigma: float,
                    aero: str = "steady", lags: int | None = None, gust: Mapping[str, Any] | None = None,
                    ) -> WingModel:
    """The typical section in Hodges & Pierce's nondimensional form.

    States ``q = [h/b, theta]``; the model's time is ``omega_theta t`` and its speed is
    ``V = U / (b omega_theta)``, so pole frequencies are ``Omega / omega_theta`` and the
    reduced frequency is ``k = Omega / V`` (reference length 1: lengths in semichords).

    Source: Hodges & Pierce, *Introduction to Structural Dynamics and Aeroelasticity*,
    2nd ed., 2011, chapter 5: steady aerodynamics (lift ``2 pi rho b U^2 theta`` at the
    quarter chord, no moment about it) as in their p-method flutter example; quasi-steady
    aerodynamics as Theodorsen's loads (NACA Report 496) with ``C(k) = 1``, apparent mass
    included; unsteady aerodynamics as Theodorsen's loads with ``C(k)`` replaced by a lag
    approximation, in Roger's form with one lag state per term (see the module).
    With the example parameters (:data:`HODGES_PIERCE_EXAMPLE`) the steady model flutters
    at ``V = 1.843`` with ``Omega / omega_theta = 0.5568`` and diverges at ``V = 2.828``;
    the quasi-steady model flutters at about ``V = 0.94``, Jones' model at ``V = 2.170``
    (Theodorsen's exact function, p-k: ``2.184``, Hodges & Pierce Fig. 5.21: about 2.18).

    Parameters
    ----------
    a : float
        Reference point (elastic axis) aft of mid-chord, in semichords.
    e : float
        Mass centre aft of mid-chord, in semichords (``x_theta = e - a``).
    mu : float
        Mass ratio ``m / (rho pi b^2)`` (> 0).
    r2 : float
        Squared radius of gyration about P, ``I_P / (m b^2)`` (> ``(e - a)^2``).
    sigma : float
        Frequency ratio ``omega_h / omega_theta`` (> 0).
    aero : {"steady", "quasi-steady", "theodorsen-jones", "theodorsen-rfa"}, optional
        Aerodynamic model: ``"theodorsen-jones"`` uses R. T. Jones' approximation
        ``C ~ 1 - 0.165 p / (p + 0.0455) - 0.335 p / (p + 0.3)``; ``"theodorsen-rfa"`` a
        least-squares fit of the exact function with ``lags`` terms
        (:func:`wingrs.aero.fit_theodorsen`).
    lags : int, optional
        Number of lag terms of ``"theodorsen-rfa"`` (1 .. 8, default 4).
    gust : dict, optional
        A gust input for the model (:attr:`wingrs.WingModel.gust`): ``sigma_w`` and ``L_w``, and
        optionally ``kussner``, ``form``, ``speeds`` (the fields of a model file's ``[gust]`` table);
        the ``force`` is the section's, :func:`wingrs.models.section_gust_force`, so the model's gust
        loads are those of :func:`wingrs.models.section_gust` (reference length 1). Default: none.

    Returns
    -------
    WingModel
        Undamped (``A1 = 0``); ``speed_range = (0, 3 r sqrt(mu))``.

    Examples
    --------
    >>> from wingrs.models import typical_section, HODGES_PIERCE_EXAMPLE
    >>> w = typical_section(**HODGES_PIERCE_EXAMPLE)
    >>> round(w.flutter_speed().speed, 3), round(w.divergence_speed().speed, 3)
    (1.843, 2.828)
    >>> round(typical_section(**HODGES_PIERCE_EXAMPLE, aero="theodorsen-jones").flutter_speed().speed, 3)
    2.17
    """
    approx = _approximation(aero, lags)
    av, xt, muv, r2v, sv = _check(a, e, mu, r2, sigma)
    mats = _with_gust(_nondimensional(av, xt, muv, r2v, sv, aero, approx), gust,
                      lambda: section_gust_force(a=av, mu=muv), 1.0)
    return WingModel(
        **mats, name=f"typical section ({aero})", dofs=["h/b", "theta"],
        inputs=["F_h/(m b omega_theta^2)", "M_P/(m b^2 omega_theta^2)"],
        units={"speed": "U/(b omega_theta)", "length": "b (semichord)", "time": "1/omega_theta"},
        speed_range=(0.0, 3.0 * math.sqrt(r2v * muv)),
        notes=(f"Hodges & Pierce typical section, {_aero_note(aero, approx)}: a = {av:g}, e = {e:g}, mu = {muv:g}, "
               f"r^2 = {r2v:g}, sigma = {sv:g} (Introduction to Structural Dynamics and Aeroelasticity, "
               "2nd ed., chapter 5)"),
    )


def _aero_note(aero: str, approx: LagApproximation | None) -> str:
    if approx is None:
        return f"{aero} aerodynamics"
    terms = ", ".join(f"{x:.6g} p/(p + {y:.6g})" for x, y in zip(approx.amplitudes, approx.betas, strict=True))
    return f"{aero} aerodynamics, C(p) = 1 - [{terms}] ({approx.name})"


class _SI:
    """The SI scalings of the section: ``R = diag(m b w^2, m b^2 w^2)``, ``S = diag(1/b, 1)``."""

    def __init__(self, b: Any, mass: Any, inertia: Any, k_h: Any, k_theta: Any, rho: Any) -> None:
        self.b, self.m, self.I = as_positive(b, "b"), as_positive(mass, "mass"), as_positive(inertia, "inertia")
        self.kh, self.kt = as_positive(k_h, "k_h"), as_positive(k_theta, "k_theta")
        self.rho = as_positive(rho, "rho")
        self.mu, self.r2 = self.m / (self.rho * math.pi * self.b**2), self.I / (self.m * self.b**2)
        self.w = math.sqrt(self.kt / self.I)
        self.sigma = math.sqrt(self.kh / self.m) / self.w
        self.R = np.diag([self.m * self.b * self.w**2, self.m * self.b**2 * self.w**2])
        self.S = np.diag([1.0 / self.b, 1.0])

    def convert(self, nd: dict[str, Any]) -> dict[str, Any]:
        R, S, b, w = self.R, self.S, self.b, self.w
        out: dict[str, Any] = {"A0": R @ nd["A0"] @ S / w**2, "A1": np.zeros((2, 2)), "A2": R @ nd["A2"] @ S,
                               "B": R @ nd["B"] @ S / (b * w**2), "C": R @ nd["C"] @ S / (b * w) ** 2}
        if "lags" in nd:  # D_SI = R D S / (b w)^2 with the lag roots beta U / b
            out["lags"] = [(R @ E, F @ S / (b * w) ** 2, beta) for E, F, beta in nd["lags"]]
            out["reference_length"] = b
        return out

    def note(self, a: float, e: float) -> str:
        return (f"b = {self.b:g} m, m = {self.m:g} kg/m, I_P = {self.I:g} kg m, k_h = {self.kh:g} N/m^2, "
                f"k_theta = {self.kt:g} N, a = {a:g}, e = {e:g}, rho = {self.rho:g} kg/m^3 (mu = {self.mu:.6g}, "
                f"r^2 = {self.r2:.6g}, sigma = {self.sigma:.6g})")


def typical_section_si(*, b: float, mass: float, inertia: float, k_h: float, k_theta: float, a: float,
                       e: float, rho: float, aero: str = "steady", lags: int | None = None,
                       gust: Mapping[str, Any] | None = None) -> WingModel:
    """The typical section in SI units, per unit span.

    The same equations as :func:`typical_section` (same source), dimensional:
    ``q = [h (m), theta (rad)]``, speed ``U`` in m/s, time in s, inputs the plunge force
    (N/m, positive down with ``h``) and the moment about P (N m/m, nose up). With
    ``R = diag(m b omega_theta^2, m b^2 omega_theta^2)`` and ``S = diag(1/b, 1)`` the
    matrices are ``R A0 S / omega_theta^2``, ``R B S / (b omega_theta^2)``, ``R A2 S`` and
    ``R C S / (b omega_theta)^2`` of the nondimensional model (the lag terms like ``C``, with
    reference length ``b``: roots ``-beta U / b``), so the flutter speed is
    ``U_F = V_F b omega_theta`` and its frequency ``Omega omega_theta``.

    Parameters
    ----------
    b : float
        Semichord (m).
    mass : float
        Mass per unit span m (kg/m).
    inertia : float
        Moment of inertia about P per unit span I_P (kg m^2/m).
    k_h : float
        Plunge stiffness (N/m per m of span).
    k_theta : float
        Pitch stiffness about P (N m/rad per m of span).
    a : float
        Reference point aft of mid-chord, in semichords.
    e : float
        Mass centre aft of mid-chord, in semichords.
    rho : float
        Air density (kg/m^3), for example 1.225 (ISA sea level).
    aero : {"steady", "quasi-steady", "theodorsen-jones", "theodorsen-rfa"}, optional
        Aerodynamic model (as in :func:`typical_section`).
    lags : int, optional
        Number of lag terms of ``"theodorsen-rfa"``.
    gust : dict, optional
        A gust input (as in :func:`typical_section`; ``sigma_w`` in m/s, ``L_w`` in m) whose loads
        are those of :func:`wingrs.models.section_gust_si` (reference length ``b``).

    Returns
    -------
    WingModel
    """
    approx = _approximation(aero, lags)
    si = _SI(b, mass, inertia, k_h, k_theta, rho)
    av, xt, muv, r2v, sv = _check(a, e, si.mu, si.r2, si.sigma)
    mats = _with_gust(si.convert(_nondimensional(av, xt, muv, r2v, sv, aero, approx)), gust,
                      lambda: section_gust_force_si(b=si.b, rho=si.rho, a=av), si.b)
    return WingModel(
        **mats, name=f"typical section, SI ({aero})", dofs=["h", "theta"],
        inputs=["F_h (N/m)", "M_P (N m/m)"], units={"speed": "m/s", "length": "m", "time": "s"},
        speed_range=(0.0, 3.0 * math.sqrt(r2v * muv) * si.b * si.w),
        notes=f"Hodges & Pierce typical section in SI units, {_aero_note(aero, approx)}: {si.note(av, float(e))}",
    )


class TheodorsenForces:
    """Theodorsen's loads on the section as ``Q(k)`` of a :class:`wingrs.aero.FrequencyModel`:
    ``Q(p) = -(M_nc p^2 + B_nc p + (K_c + D_c p) C(k))`` at ``p = i k`` (nondimensional rows),
    scaled to ``L Q S`` (the SI rows and columns) when ``L`` and ``S`` are given (picklable).

    Parameters
    ----------
    a : float
        Reference point aft of mid-chord, in semichords.
    mu : float
        Mass ratio.
    left, right : ndarray (2, 2), optional
        Scalings of the rows and columns.
    """

    def __init__(self, a: float, mu: float, left: Any = None, right: Any = None) -> None:
        self.loads = section_loads(a, mu)
        self.left = np.eye(2) if left is None else np.asarray(left, dtype=float)
        self.right = np.eye(2) if right is None else np.asarray(right, dtype=float)

    def __call__(self, k: np.ndarray) -> np.ndarray:
        """The forces at reduced frequencies ``k``, shape (K, 2, 2).

        Parameters
        ----------
        k : ndarray
            Reduced frequencies (>= 0).
        """
        ld = self.loads
        p = (1j * np.asarray(k, dtype=float))[:, None, None]
        c = theodorsen(np.asarray(k, dtype=float))[:, None, None]
        q = -(ld["Mnc"] * p**2 + ld["Bnc"] * p + (ld["Kc"] + ld["Dc"] * p) * c)
        return np.asarray(self.left @ q @ self.right)


def theodorsen_section(*, a: float, e: float, mu: float, r2: float, sigma: float) -> Any:
    """The typical section with Theodorsen's exact function, for the p-k and k methods.

    The structure and loads of :func:`typical_section` (same source and units) with
    ``C(k)`` exact (:func:`wingrs.aero.theodorsen`): a :class:`wingrs.aero.FrequencyModel`
    (reference length 1), which has no state space; use :func:`wingrs.aero.pk_flutter` or
    :func:`wingrs.aero.k_method`.

    Parameters
    ----------
    a : float
        Reference point aft of mid-chord, in semichords.
    e : float
        Mass centre aft of mid-chord, in semichords.
    mu : float
        Mass ratio (> 0).
    r2 : float
        Squared radius of gyration about P (> ``(e - a)^2``).
    sigma : float
        Frequency ratio ``omega_h / omega_theta`` (> 0).

    Returns
    -------
    wingrs.aero.FrequencyModel
    """
    from ..aero.frequency import FrequencyModel

    av, xt, muv, r2v, sv = _check(a, e, mu, r2, sigma)
    st = _nondimensional(av, xt, muv, r2v, sv, "steady", None)
    return FrequencyModel(st["A0"], 0, st["A2"], TheodorsenForces(av, muv), reference_length=1.0,
                          name="typical section (Theodorsen)", dofs=["h/b", "theta"],
                          speed_range=(0.0, 3.0 * math.sqrt(r2v * muv)),
                          units={"speed": "U/(b omega_theta)", "length": "b (semichord)", "time": "1/omega_theta"},
                          notes=f"Hodges & Pierce typical section, Theodorsen's exact function: a = {av:g}, "
                                f"e = {e:g}, mu = {muv:g}, r^2 = {r2v:g}, sigma = {sv:g}")


def theodorsen_section_si(*, b: float, mass: float, inertia: float, k_h: float, k_theta: float, a: float,
                          e: float, rho: float) -> Any:
    """:func:`theodorsen_section` in SI units (the parameters and scalings of :func:`typical_section_si`).

    ``Q_SI(k) = R Q(k) S / (b omega_theta)^2`` with ``q_inf`` factor 1 (``rho`` is in ``mu``),
    reference length ``b``.

    Parameters
    ----------
    b : float
        Semichord (m).
    mass : float
        Mass per unit span (kg/m).
    inertia : float
        Moment of inertia about P per unit span (kg m^2/m).
    k_h : float
        Plunge stiffness (N/m per m of span).
    k_theta : float
        Pitch stiffness about P (N m/rad per m of span).
    a : float
        Reference point aft of mid-chord, in semichords.
    e : float
        Mass centre aft of mid-chord, in semichords.
    rho : float
        Air density (kg/m^3).

    Returns
    -------
    wingrs.aero.FrequencyModel
    """
    from ..aero.frequency import FrequencyModel

    si = _SI(b, mass, inertia, k_h, k_theta, rho)
    av, xt, muv, r2v, sv = _check(a, e, si.mu, si.r2, si.sigma)
    st = si.convert(_nondimensional(av, xt, muv, r2v, sv, "steady", None))
    forces = TheodorsenForces(av, muv, si.R / (si.b * si.w) ** 2, si.S)
    return FrequencyModel(st["A0"], 0, st["A2"], forces, reference_length=si.b, name="typical section, SI (Theodorsen)",
                          dofs=["h", "theta"], speed_range=(0.0, 3.0 * math.sqrt(r2v * muv) * si.b * si.w),
                          units={"speed": "m/s", "length": "m", "time": "s"},
                          notes=f"Hodges & Pierce typical section in SI units, Theodorsen's exact function: "
                                f"{si.note(av, float(e))}")
