"""A cantilevered beam wing built from spanwise properties, with strip-theory aerodynamics.

The wing is a straight beam clamped at the root (``y = 0``) with bending stiffness ``EI(y)``,
torsional stiffness ``GJ(y)``, mass ``m(y)`` and pitch inertia about the elastic axis ``I(y)`` per
unit span, chord ``c(y)``, elastic axis and mass centre at fractions of the chord aft of the leading
edge; the properties are constant or tabulated at spanwise stations (linear between them). Its
deflection is plunge ``h(y, t)`` (positive down) and twist ``theta(y, t)`` (nose up) about the
elastic axis.

Structure: assumed modes (Rayleigh-Ritz). ``h = sum phi_i(y / L) q_i`` over ``n_b`` clamped-free
bending eigenfunctions and ``theta = sum theta_j(y / L) q_(n_b + j)`` over ``n_t`` clamped-free
torsion modes (:mod:`wingrs.models._beam_modes`); ``M = int Phi^T [[m, S], [S, I]] Phi dy`` with
the static imbalance ``S = m (x_cg - x_ea)``, ``K = int EI phi_i'' phi_k'' + GJ theta_j' theta_l' dy``,
integrated by composite Gauss-Legendre quadrature. Why assumed modes and not beam finite elements:
the modes are the exact uncoupled modes of a uniform cantilever, so the Goland wing converges in a
few modes (six digits of the flutter speed by 4 + 4), the ``m = n_b + n_t`` coordinates are the
model's degrees of freedom with no further reduction, the mode shapes are smooth for the strip
integrals, and tabulated properties are handled by quadrature because the modes remain admissible
(they satisfy the clamped root's geometric conditions); a beam with abrupt property changes
converges more slowly in these modes than in finite elements.

Aerodynamics: strip theory, each strip a two-dimensional section with Theodorsen's loads
(:mod:`wingrs.models.strip`), generalised with the same mode shapes; no tip loss or
compressibility (a Mach-independent, incompressible model). ``aero`` chooses

* ``"steady"``: the steady lift at the quarter chord only (``C = int Phi^T K_c Phi``);
* ``"quasi-steady"``: Theodorsen's loads with ``C(k) = 1``, apparent mass included;
* ``"theodorsen-jones"`` / ``"theodorsen-rfa"``: ``C(k)`` by R. T. Jones' two lags or a least-squares
  fit with ``lags`` terms, in Roger's form (lag states; needs a constant chord, whose semichord is
  the lag's reference length);
* the exact ``C(k)`` for the p-k and k methods: :meth:`BeamWing.forces` (a
  :class:`wingrs.aero.FlutterSystem` for :func:`wingrs.aero.pk_analysis`) and
  :meth:`BeamWing.frequency_model` (for :func:`wingrs.aero.pk_flutter`).

Control surfaces: trailing-edge flaps over spanwise intervals, with Theodorsen's flap functions
(quasi-steady ``C = 1``, the same lag approximation as the wing, or the exact ``C(k)`` in
:meth:`BeamWing.flap_forces`); they become the model's :class:`wingrs.ControlSurfaces`.

Holds: :class:`BeamWing`, :func:`beam_wing`, :data:`BEAM_AERO`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import as_int, as_positive, check_kwargs
from ..aero.flutter import FlutterSystem
from ..aero.frequency import FrequencyModel
from ..aero.functions import theodorsen
from ..errors import InputError
from ..model import WingModel
from ._beam_modes import bending_modes, span_quadrature, torsion_modes
from ._beam_props import BeamProperties, Flap, as_flaps, as_modes
from .section import _approximation
from .strip import LOAD_TERMS, flap_loads, strip_loads

__all__ = ["BeamWing", "beam_wing", "BEAM_AERO"]

#: Aerodynamic models of a beam wing's state-space form (the exact ``C(k)`` is :meth:`BeamWing.forces`).
BEAM_AERO = ("steady", "quasi-steady", "theodorsen-jones", "theodorsen-rfa")


class BeamWing(FlutterSystem):
    """A cantilevered beam wing with assumed modes and strip theory (see the module).

    Parameters
    ----------
    span : float
        Semi-span ``L`` (m, > 0): the root at ``y = 0``, the tip at ``y = L``.
    EI, GJ : float or array_like
        Bending and torsional stiffness (N m^2, > 0), constant or one value per station.
    mass : float or array_like
        Mass per unit span (kg/m, > 0).
    inertia : float or array_like
        Pitch moment of inertia about the elastic axis per unit span (kg m, > ``mass d^2`` with
        ``d`` the mass centre's offset).
    chord : float or array_like
        Chord (m, > 0).
    elastic_axis, mass_centre : float or array_like
        Positions aft of the leading edge as fractions of the chord (0 .. 1).
    stations : array_like, optional
        Spanwise stations (m) of tabulated properties, increasing from 0 to ``span``.
    modes : int or (int, int), optional
        Bending and torsion modes (one number: that many of each); default 4.
    flaps : list of mapping, optional
        Trailing-edge flaps: ``{"name", "start", "end", "hinge"}`` (spanwise interval in m, hinge
        as a fraction of the chord aft of the leading edge).
    reference_length : float, optional
        The ``b`` of ``k = omega b / V``; default the root semichord.
    quadrature : int, optional
        About the number of spanwise quadrature nodes; default ``40 + 16 max(n_b, n_t)``.
    name : str, optional
        A label.
    notes : str, optional
        Where the numbers come from.
    """

    def __init__(self, *, span: Any, EI: Any, GJ: Any, mass: Any, inertia: Any, chord: Any,
                 elastic_axis: Any, mass_centre: Any, stations: Any = None, modes: Any = 4, flaps: Any = None,
                 reference_length: Any = None, quadrature: Any = None, name: str = "beam wing",
                 notes: str = "") -> None:
        self.props = BeamProperties.build(span=span, EI=EI, GJ=GJ, mass=mass, inertia=inertia, chord=chord,
                                          elastic_axis=elastic_axis, mass_centre=mass_centre, stations=stations)
        self.modes = as_modes(modes)
        self.flaps: tuple[Flap, ...] = as_flaps(flaps, self.props.span)
        nb, nt = self.modes
        npts = 40 + 16 * max(nb, nt) if quadrature is None else as_int(quadrature, "quadrature", minimum=8,
                                                                        maximum=1_000_000)
        self._name, self._notes = str(name), str(notes)
        y, w = span_quadrature(self.props.breaks(), npts)
        self._nodes, self._weights = y, w
        self._phi = self._shapes(y)
        at = self.props.at(y)
        self._b, self._a = at["chord"] / 2.0, 2.0 * at["elastic_axis"] - 1.0
        self._ref = as_positive(reference_length, "reference_length") if reference_length is not None \
            else float(self.props.at(np.array([0.0]))["chord"][0] / 2.0)
        S = at["mass"] * (at["mass_centre"] - at["elastic_axis"]) * at["chord"]
        strip_mass = np.array([[at["mass"], S], [S, at["inertia"]]]).transpose(2, 0, 1)
        self._M = self._integrate(strip_mass)
        L = self.props.span
        d2 = np.zeros((nb + nt, y.size))
        d2[:nb] = bending_modes(y / L, nb)[1] / L**2
        d1 = np.zeros((nb + nt, y.size))
        d1[nb:] = torsion_modes(y / L, nt)[1] / L
        self._K = np.einsum("iq,jq,q->ij", d2, d2, w * at["EI"]) + np.einsum("iq,jq,q->ij", d1, d1, w * at["GJ"])
        loads = [strip_loads(b, a) for b, a in zip(self._b, self._a, strict=True)]
        self._node_loads = {t: np.einsum("aiq,qab,bjq->qij", self._phi, np.stack([ld[t] for ld in loads]), self._phi)
                            * w[:, None, None] for t in LOAD_TERMS}
        self._loads = {t: v.sum(axis=0) for t, v in self._node_loads.items()}
        self._flap_nodes = [self._flap_terms(f) for f in self.flaps]

    # -- construction helpers -------------------------------------------------------------------

    def _shapes(self, y: np.ndarray) -> np.ndarray:
        """``Phi`` at stations ``y``: (2, m, len(y)), rows plunge and pitch."""
        nb, nt = self.modes
        L = self.props.span
        phi = np.zeros((2, nb + nt, y.size))
        phi[0, :nb] = bending_modes(y / L, nb)[0]
        phi[1, nb:] = torsion_modes(y / L, nt)[0]
        return phi

    def _integrate(self, strip: np.ndarray) -> np.ndarray:
        """``int Phi^T X(y) Phi dy`` for a strip matrix ``X`` (nodes, 2, 2)."""
        return np.einsum("aiq,qab,bjq,q->ij", self._phi, strip, self._phi, self._weights)

    def _flap_terms(self, flap: Flap) -> dict[str, np.ndarray]:
        """Per node of the flap's own quadrature: ``w Phi^T x_flap`` (nodes, m) for every term, and ``b``."""
        y, w = span_quadrature(np.array([flap.start, flap.end]), 8 + 8 * max(self.modes))
        at = self.props.at(y)
        b, a = at["chord"] / 2.0, 2.0 * at["elastic_axis"] - 1.0
        c = 2.0 * flap.hinge - 1.0
        if np.any(c <= a):
            raise InputError(f"flap {flap.name!r}: the hinge (at {flap.hinge:g} of the chord) must lie aft of the "
                             "elastic axis")
        phi = self._shapes(y)
        loads = [flap_loads(bq, aq, c) for bq, aq in zip(b, a, strict=True)]
        out = {t: np.einsum("aiq,qa,q->qi", phi, np.stack([ld[t][:, 0] for ld in loads]), w) for t in LOAD_TERMS}
        out["b"] = b
        return out

    # -- the FlutterSystem contract ---------------------------------------------------------------

    @property
    def size(self) -> int:
        """Degrees of freedom ``m = n_b + n_t``."""
        return int(sum(self.modes))

    @property
    def name(self) -> str:
        """A label."""
        return self._name

    @property
    def notes(self) -> str:
        """Where the numbers come from."""
        return self._notes

    @property
    def dofs(self) -> list[str]:
        """Names of the coordinates: ``bend1``, ``bend2`` and on, then ``tors1``, ``tors2`` and on."""
        nb, nt = self.modes
        return [f"bend{i + 1}" for i in range(nb)] + [f"tors{j + 1}" for j in range(nt)]

    @property
    def reference_length(self) -> float:
        """The ``b`` of ``k = omega b / V`` (m)."""
        return self._ref

    @property
    def constant_chord(self) -> bool:
        """True when the chord is the same at every station."""
        return bool(np.ptp(self._b) <= 1e-12 * self._b.max())

    def structure(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Generalised mass, damping (zero) and stiffness, each m x m (SI)."""
        return self._M.copy(), np.zeros_like(self._M), self._K.copy()

    def natural_frequencies(self) -> np.ndarray:
        """The structure's natural frequencies (rad/s), ascending."""
        ev = np.linalg.eigvals(np.linalg.solve(self._M, self._K))
        return np.sort(np.sqrt(np.abs(ev.real)))

    def _circulatory(self, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``int Phi^T C(k b(y) / b_ref) K_c Phi`` and likewise ``D_c``, each (K, m, m)."""
        if self.constant_chord:
            C = theodorsen(k * self._b[0] / self._ref)[:, None, None]
            return C * self._loads["Kc"], C * self._loads["Dc"]
        C = theodorsen(np.outer(k, self._b / self._ref).ravel()).reshape(k.size, self._b.size)
        return (np.einsum("kq,qij->kij", C, self._node_loads["Kc"]),
                np.einsum("kq,qij->kij", C, self._node_loads["Dc"]))

    def forces(self, k: Any, mach: float | None = None) -> np.ndarray:
        """Generalised aerodynamic forces per unit dynamic pressure, the exact Theodorsen function.

        ``Q(ik) = -2 [M_nc p^2 + B_nc p + K_nc + C(k) (K_c + D_c p)]`` generalised, ``p = i k`` over
        ``b_ref`` (each strip's ``C`` at its own ``k b(y) / b_ref``). Incompressible: ``mach`` is ignored.

        Parameters
        ----------
        k : array_like
            Reduced frequencies ``omega b_ref / V`` (>= 0).
        mach : float, optional
            Ignored (strip theory has no Mach dependence).

        Returns
        -------
        ndarray, shape (len(k), m, m), complex
        """
        kk = _k(k)
        p = (1j * kk / self._ref)[:, None, None]
        Kc, Dc = self._circulatory(kk)
        ld = self._loads
        return np.asarray(-2.0 * (ld["Mnc"] * p**2 + ld["Bnc"] * p + ld["Knc"] + Kc + Dc * p))

    def flap_forces(self, k: Any) -> np.ndarray:
        """The flaps' generalised forces per unit dynamic pressure and unit deflection, exact ``C(k)``.

        Parameters
        ----------
        k : array_like
            Reduced frequencies (>= 0).

        Returns
        -------
        ndarray, shape (len(k), m, c), complex
            Column ``i`` is flap ``i`` (``Q_hc(ik)``: force = ``q_inf Q_hc d``).
        """
        kk = _k(k)
        p = (1j * kk / self._ref)[:, None]
        cols = []
        for f in self._flap_nodes:
            C = theodorsen(np.outer(kk, f["b"] / self._ref).ravel()).reshape(kk.size, f["b"].size)
            circ = np.einsum("kq,qi->ki", C, f["Kc"]) + p * np.einsum("kq,qi->ki", C, f["Dc"])
            nc = f["Mnc"].sum(0) * p**2 + f["Bnc"].sum(0) * p + f["Knc"].sum(0)
            cols.append(-2.0 * (nc + circ))
        return np.stack(cols, axis=2) if cols else np.zeros((kk.size, self.size, 0), dtype=complex)

    def frequency_model(self, density: float) -> FrequencyModel:
        """The exact-Theodorsen model at one density, for :func:`wingrs.aero.pk_flutter` and ``k_method``.

        Parameters
        ----------
        density : float
            Air density (kg/m^3).

        Returns
        -------
        FrequencyModel
            ``dynamic_pressure = rho / 2``, reference length :attr:`reference_length`.
        """
        rho = as_positive(density, "density")
        return FrequencyModel(self._M, 0, self._K, self.forces, reference_length=self._ref,
                              dynamic_pressure=rho / 2.0, name=f"{self._name} (Theodorsen, rho = {rho:g})",
                              dofs=self.dofs, units={"speed": "m/s", "length": "m", "time": "s"}, notes=self._notes)

    # -- the state-space model -------------------------------------------------------------------

    def wing_model(self, *, density: Any, aero: str = "theodorsen-jones", lags: Any = None,
                   speed_range: Any = None, design_speed: Any = None, **kwargs: Any) -> WingModel:
        """The wing as a :class:`wingrs.WingModel` at one air density.

        Parameters
        ----------
        density : float
            Air density (kg/m^3).
        aero : {"steady", "quasi-steady", "theodorsen-jones", "theodorsen-rfa"}, optional
            The aerodynamic model (see the module).
        lags : int, optional
            Lag terms of ``"theodorsen-rfa"`` (1 .. 8, default 4).
        speed_range : (float, float), optional
            Speeds of interest (m/s).
        design_speed : float, optional
            The default design speed (m/s).
        **kwargs
            None accepted.

        Returns
        -------
        WingModel
            Speed in m/s, time in s; ``dofs`` :attr:`dofs`; the flaps as its ``control_surfaces``.
        """
        check_kwargs("wing_model", kwargs)
        rho = as_positive(density, "density")
        if aero not in BEAM_AERO:
            raise InputError(f"`aero` must be one of {list(BEAM_AERO)}; got {aero!r} (the exact Theodorsen function "
                             "is BeamWing.forces, for the p-k method)")
        approx = _approximation(aero, lags)
        if approx is not None and not self.constant_chord:
            raise InputError(f"aero={aero!r} needs a constant chord (the lag roots -beta V / b are per strip); use a "
                             "GAF table of BeamWing.forces with wingrs.modal for a tapered wing")
        ld = {t: rho * v for t, v in self._loads.items()}
        flaps = [{t: rho * f[t].sum(0) for t in LOAD_TERMS} for f in self._flap_nodes]
        from ._beam_model import assemble

        mats, surfaces = assemble(self._M, self._K, ld, flaps, aero, approx, self._ref)
        notes = self._notes + ("; " if self._notes else "") + \
            f"assumed modes {self.modes[0]} + {self.modes[1]}, strip theory ({aero}), rho = {rho:g} kg/m^3"
        cs = [{"name": f.name, "unit": "rad", **col} for f, col in zip(self.flaps, surfaces, strict=True)]
        return WingModel(**mats, name=f"{self._name} ({aero})", dofs=self.dofs,
                         inputs=[f"Q_{d}" for d in self.dofs], units={"speed": "m/s", "length": "m", "time": "s"},
                         speed_range=speed_range, design_speed=design_speed, notes=notes,
                         control_surfaces=cs or None)

    def __repr__(self) -> str:
        return f"BeamWing(modes={self.modes}, span={self.props.span:g}, flaps={len(self.flaps)}, name={self._name!r})"


def _k(k: Any) -> np.ndarray:
    from .._validation import as_real_array

    kk = as_real_array(np.atleast_1d(k), "k", ndim=1)
    if np.any(kk < 0):
        raise InputError(f"`k` (reduced frequency) must be >= 0; got {kk[kk < 0][0]}")
    return kk


def beam_wing(*, density: Any, aero: str = "theodorsen-jones", lags: Any = None, speed_range: Any = None,
              design_speed: Any = None, **beam: Any) -> WingModel:
    """A :class:`wingrs.WingModel` of a cantilevered beam wing: ``BeamWing(**beam).wing_model(...)``.

    Parameters
    ----------
    density : float
        Air density (kg/m^3).
    aero : {"steady", "quasi-steady", "theodorsen-jones", "theodorsen-rfa"}, optional
        The aerodynamic model.
    lags : int, optional
        Lag terms of ``"theodorsen-rfa"``.
    speed_range : (float, float), optional
        Speeds of interest (m/s).
    design_speed : float, optional
        Default design speed (m/s).
    **beam
        The parameters of :class:`BeamWing` (``span``, ``EI``, ``GJ``, ``mass``, ``inertia``, ``chord``,
        ``elastic_axis``, ``mass_centre``, ``stations``, ``modes``, ``flaps``, ...).

    Returns
    -------
    WingModel
    """
    return BeamWing(**beam).wing_model(density=density, aero=aero, lags=lags, speed_range=speed_range,
                                       design_speed=design_speed)
