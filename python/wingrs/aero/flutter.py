"""p-k flutter analysis as flutter engineers run it (NASTRAN SOL 145, ``METHOD = PK``): density,
Mach and velocity sets, true or equivalent airspeed, structural damping ``g`` per mode, and the
matched point (Mach consistent with speed and altitude).

The system is a :class:`FlutterSystem`: a structure ``M p^2 + C p + K`` and generalised
aerodynamic forces per unit dynamic pressure ``Q(ik, Mach)`` (``k = omega b / V``). At a density
``rho``, Mach ``M`` and true airspeed ``V`` the p-k equation of each mode is

``[M p^2 + (C + C_g) p + K_g - (rho V^2 / 2) Q(Im(p) b / V, M)] u = 0``

solved by the iteration of :func:`wingrs.aero.pk_flutter` (``k`` updated from ``Im p`` until
consistent). Structural damping ``g_i`` per generalised coordinate enters as NASTRAN does it:
``damping="viscous"`` (``KDAMP = 1``, the default) adds ``C_g = diag(g_i omega_i M_ii)`` with
``omega_i = sqrt(K_ii / M_ii)``, ``damping="structural"`` (``KDAMP = -1``) uses
``K_g = K + i diag(g_i K_ii)``. The reported damping is NASTRAN's ``g = 2 Re p / Im p``.

Conditions: every pair of a density (``densities``, or the standard atmosphere's at
``altitudes``) and a Mach number (``machs``), or, with ``matched=True`` at ``altitudes``, the
Mach number of each speed, ``M = V / a(altitude)`` (the matched point: no iteration between the
Mach of the aerodynamics and the flutter speed is left to do). Velocities are true airspeeds or,
with ``airspeed="equivalent"``, equivalent airspeeds ``V sqrt(rho / rho0)``.

Holds: :class:`FlutterSystem` (the contract a system meets), :func:`pk_analysis` and
:func:`matched_point` (the classical iteration ``M_(n+1) = V_f(M_n) / a``).
"""

from __future__ import annotations

import warnings
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from .._validation import as_int, as_positive, as_real_array, as_speeds, check_kwargs
from ..errors import ConvergenceError, InputError
from ..stability import AXIS_TOL, axis_tolerance
from . import atmosphere
from .pk import _PK, _crossing, _refine, _structural_roots
from .summary import FlutterCondition, FlutterCrossing, FlutterSummary

__all__ = ["FlutterSystem", "pk_analysis", "matched_point", "DAMPING_KINDS", "AIRSPEEDS"]

#: How structural damping ``g`` enters (NASTRAN's ``KDAMP = 1`` and ``KDAMP = -1``).
DAMPING_KINDS = ("viscous", "structural")
#: How velocities are read.
AIRSPEEDS = ("true", "equivalent")


class FlutterSystem(ABC):
    """The contract of a system for :func:`pk_analysis`: a structure and forces per unit dynamic pressure.

    Subclasses (:class:`wingrs.modal.ModalModel`, :class:`wingrs.models.BeamWing`) implement
    :meth:`structure`, :meth:`forces`, :attr:`size` and :attr:`reference_length`; the others
    have defaults.
    """

    @property
    @abstractmethod
    def size(self) -> int:
        """Degrees of freedom m."""

    @property
    @abstractmethod
    def reference_length(self) -> float:
        """The ``b`` of ``k = omega b / V`` (half the reference chord)."""

    @abstractmethod
    def structure(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Generalised mass, damping and stiffness ``(M, C, K)``, each m x m, real."""

    @abstractmethod
    def forces(self, k: Any, mach: float | None = None) -> np.ndarray:
        """``Q(ik, Mach)`` per unit dynamic pressure, shape (len(k), m, m), complex.

        Parameters
        ----------
        k : array_like
            Reduced frequencies (>= 0).
        mach : float, optional
            Mach number (ignored by a Mach-independent system).
        """

    @property
    def name(self) -> str:
        """A label."""
        return type(self).__name__

    @property
    def dofs(self) -> list[str]:
        """Names of the generalised coordinates."""
        return [f"q[{i}]" for i in range(self.size)]

    def mach_range(self) -> tuple[float, float] | None:
        """The Mach numbers the forces hold for (None: independent of Mach)."""
        return None

    def k_range(self) -> tuple[float, float] | None:
        """The reduced frequencies the forces are known at, beyond which they are extrapolated (None: all)."""
        return None


class _Structure:
    """What the p-k iteration reads of a structure (``A0``, ``A1``, ``A2``, ``size``, ``reference_length``)."""

    def __init__(self, M: np.ndarray, C: np.ndarray, K: np.ndarray, b: float) -> None:
        self.A0, self.A1, self.A2, self.reference_length = M, C, K, b
        self.size = M.shape[0]


class _Point(_PK):
    """The p-k iteration of one condition: density, Mach (fixed or matched) and the system's forces."""

    def __init__(self, st: _Structure, system: FlutterSystem, cond: FlutterCondition, tol: float,
                 max_iter: int) -> None:
        super().__init__(st, tol, max_iter)  # type: ignore[arg-type]
        self.st, self.system, self.cond = st, system, cond

    def mach(self, v: float) -> float | None:
        return self.cond.mach_at(v)

    def roots(self, v: float, k: float) -> np.ndarray:
        q = 0.5 * self.cond.density * v * v
        E = self.st.A2 - q * self.system.forces(np.array([k]), self.mach(v))[0]
        return np.linalg.eigvals(np.vstack([self.top, np.hstack([-self.a0i @ E, self.damp])]))


def _system(system: Any) -> FlutterSystem:
    if not isinstance(system, FlutterSystem):
        raise InputError(f"`system` must be a wingrs.aero.FlutterSystem (a wingrs.modal.ModalModel or a "
                         f"wingrs.models.BeamWing); got {type(system).__name__}")
    return system


def _damping(system: FlutterSystem, g: Any, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(M, C + C_g, K_g, g)`` for structural damping ``g`` per coordinate."""
    M, C, K = (np.asarray(x) for x in system.structure())
    m = system.size
    gg = np.full(m, float(g)) if np.ndim(g) == 0 and not isinstance(g, (list, tuple)) else None
    if gg is None:
        gg = as_real_array(g, "g", ndim=1)
        if gg.size != m:
            raise InputError(f"`g` must be one value or {m} values (one per generalised coordinate); got {gg.size}")
    else:
        gg = as_real_array(gg, "g")
    if np.any(gg < 0):
        raise InputError(f"`g` (structural damping) must be >= 0; got {gg[gg < 0][0]}")
    if kind not in DAMPING_KINDS:
        raise InputError(f"`damping` must be one of {list(DAMPING_KINDS)}; got {kind!r}")
    diag_m, diag_k = np.diag(M), np.diag(K)
    if np.any(gg > 0) and (np.any(diag_m <= 0) or np.any(diag_k < 0)):
        raise InputError("structural damping g needs positive diagonal mass and non-negative diagonal stiffness")
    if kind == "viscous":
        C = C + np.diag(gg * np.sqrt(np.maximum(diag_k, 0.0) / diag_m) * diag_m)
    else:
        K = K + 1j * np.diag(gg * diag_k)
    return M, C, K, gg


def _conditions(system: FlutterSystem, densities: Any, altitudes: Any, machs: Any,
                matched: bool) -> list[FlutterCondition]:
    if (densities is None) == (altitudes is None):
        raise InputError("give exactly one of `densities` (kg/m^3) and `altitudes` (m, standard atmosphere)")
    rng = system.mach_range()
    if matched:
        if altitudes is None:
            raise InputError("`matched=True` needs `altitudes` (the Mach number follows from speed and altitude)")
        if machs is not None:
            raise InputError("give `machs` or `matched=True`, not both (matched: Mach = V / a(altitude))")
        hs = as_real_array(np.atleast_1d(altitudes), "altitudes", ndim=1)
        air = atmosphere.isa(hs)
        return [FlutterCondition(float(r), None, float(h), float(a)) for r, h, a in
                zip(air.density, hs, air.speed_of_sound, strict=True)]
    if machs is None:
        if rng is not None:
            raise InputError("this system's forces depend on Mach: give `machs` (or `altitudes` with matched=True)")
        mach_list = [0.0]
    else:
        mach_list = [float(x) for x in as_real_array(np.atleast_1d(machs), "machs", ndim=1)]
        for mm in mach_list:
            if mm < 0:
                raise InputError(f"`machs` must be >= 0; got {mm}")
            if rng is not None and not rng[0] - 1e-12 <= mm <= rng[1] + 1e-12:
                raise InputError(f"`machs` = {mm:g} lies outside the tabulated Mach numbers [{rng[0]:g}, {rng[1]:g}]")
    if densities is not None:
        rhos = as_real_array(np.atleast_1d(densities), "densities", ndim=1)
        if np.any(rhos <= 0):
            raise InputError(f"`densities` must be > 0 (kg/m^3); got {rhos[rhos <= 0][0]}")
        pairs: list[tuple[float, float | None, float | None]] = [(float(r), None, None) for r in rhos]
    else:
        hs = as_real_array(np.atleast_1d(altitudes), "altitudes", ndim=1)
        air = atmosphere.isa(hs)
        pairs = [(float(r), float(h), float(a)) for r, h, a in zip(air.density, hs, air.speed_of_sound, strict=True)]
    return [FlutterCondition(r, mm, h, a) for r, h, a in pairs for mm in mach_list]


def _tas(velocities: np.ndarray, cond: FlutterCondition, airspeed: str) -> np.ndarray:
    return velocities if airspeed == "true" else velocities * np.sqrt(atmosphere.RHO0 / cond.density)


def _check_matched(system: FlutterSystem, cond: FlutterCondition, vs: np.ndarray) -> None:
    rng = system.mach_range()
    if cond.mach is not None or rng is None:
        return
    mach = vs / cond.speed_of_sound
    bad = (mach < rng[0] - 1e-12) | (mach > rng[1] + 1e-12)
    if np.any(bad):
        raise InputError(f"at altitude {cond.altitude:g} m the true airspeed {vs[bad][0]:g} gives Mach "
                         f"{mach[bad][0]:.4g}, outside the tabulated Mach numbers [{rng[0]:g}, {rng[1]:g}]; "
                         "narrow `velocities` or tabulate more Mach numbers")


def _velocities(velocities: Any) -> np.ndarray:
    vs = as_speeds(velocities)
    if vs.size < 2 or np.any(vs <= 0) or np.any(np.diff(vs) <= 0):
        raise InputError("`velocities` must be at least 2 increasing speeds > 0 (the p-k method divides by V)")
    return vs


def pk_analysis(system: Any, velocities: Any, *, densities: Any = None, altitudes: Any = None,
                machs: Any = None, matched: bool = False, airspeed: str = "true", g: Any = 0.0,
                damping: str = "viscous", tol: float = 1e-10, axis_tol: float = AXIS_TOL,
                max_iter: int = 200, **kwargs: Any) -> FlutterSummary:
    """p-k flutter analysis over density, Mach and velocity sets (see the module).

    Each mode is followed from its structural root through the velocities in order; where its
    damping changes sign the crossing is refined (Brent's method on ``Re p``) and recorded with
    its true and equivalent airspeed, frequency, Mach and reduced frequency. Points whose
    converged ``k`` lies outside the system's tabulated reduced frequencies are flagged (a
    warning names them; a crossing among them is marked extrapolated).

    Parameters
    ----------
    system : FlutterSystem
        A modal model (:class:`wingrs.modal.ModalModel`) or a beam wing (:class:`wingrs.models.BeamWing`).
    velocities : array_like
        Increasing speeds > 0 (the model's speed unit, m/s for SI systems): true airspeeds, or
        equivalent airspeeds with ``airspeed="equivalent"``.
    densities : array_like, optional
        Air densities (kg/m^3). Give this or ``altitudes``.
    altitudes : array_like, optional
        Geopotential altitudes (m); the standard atmosphere gives density and speed of sound.
    machs : array_like, optional
        Mach numbers of the aerodynamics (each paired with every density); default 0 for a
        Mach-independent system, required otherwise unless ``matched``.
    matched : bool, optional
        At ``altitudes``, use the Mach number of each speed, ``V / a(altitude)``.
    airspeed : {"true", "equivalent"}, optional
        How ``velocities`` are read.
    g : float or array_like, optional
        Structural damping per generalised coordinate (>= 0; one value for all).
    damping : {"viscous", "structural"}, optional
        How ``g`` enters (see the module).
    tol : float, optional
        Convergence of the reduced frequency, ``|k_new - k| <= tol (1 + k)``.
    axis_tol : float, optional
        A root is unstable when ``Re p > axis_tol |p|``.
    max_iter : int, optional
        Iterations per speed and mode.
    **kwargs
        None accepted (unknown keywords raise ``TypeError``).

    Returns
    -------
    FlutterSummary
        The V-g/V-f table of every condition and mode, the crossings and the lowest flutter point.
    """
    check_kwargs("pk_analysis", kwargs)
    sysm = _system(system)
    vs = _velocities(velocities)
    if airspeed not in AIRSPEEDS:
        raise InputError(f"`airspeed` must be one of {list(AIRSPEEDS)}; got {airspeed!r}")
    M, C, K, gg = _damping(sysm, g, damping)
    conds = _conditions(sysm, densities, altitudes, machs, bool(matched))
    tl, atol = as_positive(tol, "tol"), axis_tolerance(axis_tol)
    it = as_int(max_iter, "max_iter", minimum=1, maximum=100_000)
    st = _Structure(M, C, K, float(sysm.reference_length))
    starts = _structural_roots(st)  # type: ignore[arg-type]
    nc, nv, nm = len(conds), vs.size, starts.size
    P = np.full((nc, nv, nm), np.nan + 0j)
    tas = np.empty((nc, nv))
    crossings: list[FlutterCrossing] = []
    for ci, cond in enumerate(conds):
        tas[ci] = _tas(vs, cond, airspeed)
        _check_matched(sysm, cond, tas[ci])
        pk = _Point(st, sysm, cond, tl, it)
        for j, p0 in enumerate(starts):
            guess = p0
            for i, v in enumerate(tas[ci]):
                p, ok = pk.solve(float(v), guess)
                P[ci, i, j] = p if ok else np.nan
                prev = P[ci, i - 1, j] if i else np.nan
                guess = p if not np.isfinite(prev) else p + (p - prev)
            crossings += _crossings(pk, ci, j, tas[ci], P[ci, :, j], atol, sysm)
    summary = FlutterSummary.build(conds, tas, P, st.reference_length, crossings, gg, damping, airspeed,
                                   sysm.dofs, starts, sysm.k_range())
    if summary.extrapolated.any():
        warnings.warn(summary.extrapolation_note(), stacklevel=2)
    return summary


def _crossings(pk: _Point, ci: int, j: int, vs: np.ndarray, col: np.ndarray, tol: float,
               system: FlutterSystem) -> list[FlutterCrossing]:
    """Every speed where mode ``j`` of condition ``ci`` goes unstable (and whether it starts unstable)."""
    out = []
    real = np.nan_to_num(col.real, nan=-np.inf)
    if np.isfinite(col[0]) and col[0].real > tol * abs(col[0]):
        out.append(FlutterCrossing.at(pk.cond, ci, j, float(vs[0]), complex(col[0]), pk.st.reference_length,
                                      system.k_range(), unstable_at_start=True))
    start = 0
    while True:
        i = _crossing(real[start:], np.nan_to_num(col.imag[start:]), tol)
        if i is None:
            return out
        i += start
        if np.isfinite(col[i]) and np.isfinite(col[i - 1]):
            try:
                vf, pf = _refine(pk, float(vs[i - 1]), float(vs[i]), col[i - 1], col[i], tol)
                refined = True
            except ConvergenceError:  # not refined: the upper end of the bracket, marked as such
                vf, pf, refined = float(vs[i]), complex(col[i]), False
            out.append(FlutterCrossing.at(pk.cond, ci, j, vf, complex(0.0, pf.imag), pk.st.reference_length,
                                          system.k_range(), refined=refined))
        start = i


def matched_point(system: Any, altitude: float, velocities: Any, *, mach: float | None = None,
                  g: Any = 0.0, damping: str = "viscous", rtol: float = 1e-8, max_iter: int = 30,
                  **kwargs: Any) -> tuple[FlutterCrossing, list[tuple[float, float]]]:
    """The classical matched-point iteration at one altitude: ``M_(n+1) = V_f(M_n) / a(altitude)``.

    Each step runs :func:`pk_analysis` at the fixed Mach ``M_n`` and takes the lowest flutter
    crossing; it stops when the Mach number changes by less than ``rtol``. (With ``matched=True``
    :func:`pk_analysis` reaches the same point directly.)

    Parameters
    ----------
    system : FlutterSystem
        A Mach-dependent system (a modal model with several Mach numbers).
    altitude : float
        Geopotential altitude (m).
    velocities : array_like
        True airspeeds bracketing the flutter speed (increasing, > 0).
    mach : float, optional
        The starting Mach number; default the lowest tabulated.
    g : float or array_like, optional
        Structural damping per coordinate.
    damping : {"viscous", "structural"}, optional
        How ``g`` enters.
    rtol : float, optional
        Convergence of the Mach number.
    max_iter : int, optional
        Most iterations.
    **kwargs
        None accepted.

    Returns
    -------
    crossing : FlutterCrossing
        The matched flutter point.
    history : list of (float, float)
        ``(Mach used, flutter speed)`` per iteration.
    """
    check_kwargs("matched_point", kwargs)
    sysm = _system(system)
    rng = sysm.mach_range()
    if rng is None:
        raise InputError("the system's forces do not depend on Mach: there is no matched point to iterate")
    a = float(atmosphere.speed_of_sound(altitude)[0])
    mm = rng[0] if mach is None else float(mach)
    history: list[tuple[float, float]] = []
    for _ in range(as_int(max_iter, "max_iter", minimum=1, maximum=1000)):
        s = pk_analysis(sysm, velocities, altitudes=[altitude], machs=[mm], g=g, damping=damping)
        f = s.flutter
        if f is None:
            raise ConvergenceError(f"no flutter crossing within the velocities at Mach {mm:g}; widen `velocities`")
        history.append((mm, f.speed))
        new = f.speed / a
        if not rng[0] - 1e-12 <= new <= rng[1] + 1e-12:
            raise InputError(f"the flutter speed {f.speed:g} at Mach {mm:g} gives Mach {new:.4g}, outside the "
                             f"tabulated Mach numbers [{rng[0]:g}, {rng[1]:g}]")
        if abs(new - mm) <= rtol * max(1.0, abs(new)):
            return f, history
        mm = new
    raise ConvergenceError(f"the matched-point iteration did not converge in {max_iter} steps (last Mach {mm:g})")
