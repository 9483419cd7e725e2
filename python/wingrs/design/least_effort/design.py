"""The least-effort dual-loop design object and the functions that make it (chapters 4 and 5).

Holds: :class:`LeastEffortDesign` (gains, the effort index, the root locus, its closed loops
and its stability on the design and the full plant), :func:`least_effort` (a design on a
given plant) and :func:`design_wing` (a design on a wing model's reduced plant, optionally
notch-compensated).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..._equality import ValueEquality
from ..._validation import as_int, as_matrix, as_positive, as_real, as_real_array, check_kwargs
from ..._warnings import warn_user
from ...closedloop import (
    ClosedLoop,
    Compensator,
    StaticController,
    close_loop,
    conventional,
    dual_loop,
    inner_loop,
    stability_verdict,
)
from ...errors import DesignError, DesignWarning, InputError
from ...lti import TransferMatrix, damping
from ...model import WingModel
from .._plant import design_plant, design_speed
from ..contract import Design
from ..notch import NotchDesign, compensated_plant
from ..stability import DesignStability, assess_stability
from .effort import EffortIndex, effort_index, first_degree_numerator, index_of, inner_gains, q_matrix
from .gains import DistributedGains, conventional_gains, diag_f, distribute_gains, outer_gain
from .minimise import EffortMinimum, minimise_effort
from .root_locus import RootLocus, char_poly, gain_for_damping, root_locus

__all__ = ["LeastEffortDesign", "least_effort", "design_wing"]

_STRUCTURES = ("inner", "dual", "conventional")


@dataclass(frozen=True, eq=False)
class LeastEffortDesign(Design, ValueEquality):
    """A least-effort dual-loop design and everything it was built from.

    Attributes
    ----------
    plant : TransferMatrix
        The design plant (reduced, compensated if a notch was given).
    x, b0, n : float
        Controller zero, gain of ``b(s)`` and gain ratio (``k = [1, n]``; for m >= 3
        ``n`` is NaN and ``k`` holds all ratios).
    k, h : ndarray
        Inner-loop gains.
    Q : ndarray
        ``Q(n)`` at the chosen gain ratio.
    J : EffortIndex or EffortMinimum
        The effort index (exact for m = 2).
    G0 : ndarray
        Plant DC gain ``G(0)``.
    Ss, F, P, K, H : ndarray
        Outer loop and conventional gains.
    root_locus : RootLocus
        ``Delta + b0 (s + x)`` over gains, with ``b0`` marked.
    inner_poles : ndarray
        Roots of ``Delta + b0 (s + x)`` at the chosen gain.
    model, v, notch : WingModel, float, NotchDesign or None
        Where the plant came from (``None`` for a user plant).
    extras : dict
        Free-form notes.
    stability : DesignStability or None
        The dual loop's stability on the design plant and on the full model at ``v``.
    """

    plant: TransferMatrix
    x: float
    b0: float
    n: float
    k: np.ndarray
    h: np.ndarray
    Q: np.ndarray
    J: EffortIndex | EffortMinimum
    G0: np.ndarray
    Ss: np.ndarray
    F: np.ndarray
    P: np.ndarray
    K: np.ndarray
    H: np.ndarray
    root_locus: RootLocus
    inner_poles: np.ndarray
    model: WingModel | None = None
    v: float | None = None
    notch: NotchDesign | None = None
    extras: dict[str, Any] = field(default_factory=dict)
    stability: DesignStability | None = None

    @property
    def inner_damping(self) -> tuple[np.ndarray, np.ndarray]:
        """Natural frequencies and damping ratios of :attr:`inner_poles`."""
        return damping(self.inner_poles)

    def inner_controller(self) -> StaticController:
        """``u = k (rbar - h y)``."""
        return inner_loop(self.k, self.h)

    def dual_controller(self, rbar: bool = False) -> StaticController:
        """``u = k (rbar - h y) + P (r - F y)``.

        Parameters
        ----------
        rbar : bool, optional
            Also expose the inner-loop reference ``rbar`` as an input.
        """
        return dual_loop(self.k, self.h, self.P, self.F, rbar=rbar)

    def conventional_controller(self) -> StaticController:
        """``u = K (r - H y)``."""
        return conventional(self.K, self.H)

    def distributed(self, alpha: float, structure: str = "dual") -> DistributedGains:
        """The gains distributed by ``alpha`` (figure 5.5 for ``"dual"``, 5.7 for ``"conventional"``).

        Parameters
        ----------
        alpha : float
            The factor (> 0; the thesis uses 100).
        structure : {"dual", "conventional"}, optional
            Which gains to distribute.
        """
        if structure == "dual":
            return distribute_gains(self.P, self.F, alpha, self.k, self.h)
        if structure == "conventional":
            return distribute_gains(self.K, self.H, alpha)
        raise InputError(f"`structure` must be 'dual' or 'conventional'; got {structure!r}")

    def variant(self, n: Any = None, F: Any = None) -> LeastEffortDesign:
        """The same design problem at another gain ratio and outer feedback gain: :func:`least_effort` on this
        design's plant with its zero, ``b0``, ``Ss``, notch and model.

        Parameters
        ----------
        n : float or sequence, optional
            Gain ratio(s) (default: the least-effort optimum).
        F : float or array_like, optional
            Outer feedback gain(s) (default: this design's).

        Returns
        -------
        LeastEffortDesign

        Warns
        -----
        DesignWarning
            As :func:`least_effort`.
        """
        return least_effort(self.plant, self.x, self.b0, n=n, Ss=self.Ss, F=self.F if F is None else F,
                            model=self.model, v=self.v, notch=self.notch)

    def controller(self, structure: str = "dual") -> StaticController:
        """The control law of a structure: ``"inner"``, ``"dual"`` or ``"conventional"``.

        Parameters
        ----------
        structure : {"inner", "dual", "conventional"}, optional
            Which control law.
        """
        table = {"inner": self.inner_controller, "dual": self.dual_controller,
                 "conventional": self.conventional_controller}
        if structure not in table:
            raise InputError(f"`structure` must be one of {sorted(table)}; got {structure!r}")
        return table[structure]()

    def closed_loop(self, v: float | None = None, *, reduced: bool = False, structure: str = "dual",
                    disturbance: str = "output", model: WingModel | None = None,
                    extra_outputs: Any = None, **kwargs: Any) -> ClosedLoop:
        """The design closed around the wing at speed ``v`` (default: the design speed).

        The compensator (if any) is kept fixed; the plant is the full model (default) or
        the reduced one at speed ``v``.

        Parameters
        ----------
        v : float, optional
            Plant speed.
        reduced : bool, optional
            Close the loop around the reduced (first-degree numerator) model instead of the full one.
        structure : {"dual", "inner", "conventional"}, optional
            Control law.
        disturbance : {"output", "force"}, optional
            Where disturbances enter.
        model : WingModel, optional
            Plant model (default: the design's model).
        extra_outputs : mapping, optional
            Extra outputs, see :func:`wingrs.close_loop`.
        **kwargs
            Unknown keywords raise ``TypeError``.

        Returns
        -------
        ClosedLoop
        """
        check_kwargs("closed_loop", kwargs)
        plant = design_plant(self.model, self.v, model, v, reduced)
        return self._close(plant, structure, disturbance, extra_outputs, with_notch=True)

    def compensator(self) -> Compensator | None:
        """The notch compensator (None without a notch)."""
        return None if self.notch is None else self.notch.compensator

    def _close(self, plant: Any, structure: str, disturbance: str, extra_outputs: Any,
               with_notch: bool) -> ClosedLoop:
        comp = self.compensator() if with_notch else None
        extras = dict(extra_outputs or {})
        m = len(self.h)
        norm_k = float(np.sqrt(self.k @ self.k))
        for j in range(m):
            extras.setdefault(f"inner_index[{j}]", norm_k * self.h[j] * np.eye(m)[j])
        return close_loop(plant, self.controller(structure), compensator=comp, disturbance=disturbance,
                          extra_outputs=extras)

    def gain_table(self) -> dict[str, np.ndarray]:
        """Inner-loop, outer-loop and conventional gains, and the notch's coefficients (b1, b2, a1, a2)."""
        out = {n: np.atleast_1d(np.asarray(getattr(self, n), dtype=float)) for n in ("k", "h", "P", "F", "K", "H")}
        if self.notch is not None:
            nt = self.notch
            out["notch (b1, b2, a1, a2)"] = np.array([nt.b1, nt.b2, nt.a1, nt.a2])
        return out

    def describe(self) -> str:
        """The zero, the root-locus gain, the gain ratio and the effort index in one line."""
        notch = "" if self.notch is None else ", behind a notch compensator"
        n = f"gain ratio n = {self.n:.6g}" if np.isfinite(self.n) else f"input direction k = {np.round(self.k, 6)}"
        return f"x = {self.x:g}, b0 = {self.b0:.6g}, {n}, minimum effort index J = {self.J.J_opt:.6g}{notch}"

    def summary(self) -> dict[str, Any]:
        """The design as plain data."""
        wn, zeta = self.inner_damping
        return {
            "x": self.x, "b0": self.b0, "n": self.n, "k": self.k.tolist(), "h": self.h.tolist(),
            "Q": self.Q.tolist(), "G0": self.G0.tolist(), "Ss": self.Ss.tolist(), "F": self.F.tolist(),
            "P": self.P.tolist(), "K": self.K.tolist(), "H": self.H.tolist(), "J_opt": self.J.J_opt,
            "inner_poles": [[float(p.real), float(p.imag)] for p in self.inner_poles],
            "inner_damping": zeta.tolist(),
            "notch": None if self.notch is None else self.notch.coefficients()._asdict(),
            "stability": None if self.stability is None else self.stability.to_dict(),
        }


def _choose_b0(plant: TransferMatrix, x: float, b0: Any, zeta: Any, branch: Any) -> float:
    if (b0 is None) == (zeta is None):
        raise InputError("give exactly one of `b0` and `zeta`")
    if zeta is None:
        return as_positive(b0, "b0")
    b0v = gain_for_damping(plant.den, x, zeta, branch)
    if b0v <= 0:
        raise DesignError(f"the open-loop pole of the chosen branch already has damping >= {zeta}; give `b0` "
                          "instead")
    return b0v


def _choose_k(plant: TransferMatrix, m: int, x: float, b0: float, n: Any, starts: int,
              seed: int) -> tuple[np.ndarray, float, EffortIndex | EffortMinimum]:
    """The input direction ``k``, the scalar ``n`` (NaN for m >= 3) and the effort index."""
    J: EffortIndex | EffortMinimum
    if m == 2:
        J = effort_index(plant, x, b0) if n is None else index_of(plant, x, b0, strict=False)
        if n is None:
            return np.array([1.0, J.n_opt]), J.n_opt, J
        nv = as_real_array(n, "n")
        if nv.size != 1:
            raise InputError(f"`n` needs 1 gain ratio for a 2 x 2 plant; got {nv.size}")
        return np.array([1.0, float(nv.ravel()[0])]), float(nv.ravel()[0]), J
    J = minimise_effort(plant, x, b0, starts=starts, seed=seed)
    if n is None:
        return J.k.copy(), float("nan"), J
    nv = as_real_array(n, "n", ndim=1) if np.ndim(n) else as_real_array(np.atleast_1d(n), "n", ndim=1)
    if nv.size != m - 1:
        raise InputError(f"`n` needs {m - 1} gain ratios for an {m} x {m} plant; got {nv.size}")
    return np.concatenate([[1.0], nv]), float("nan"), J


def least_effort(plant: TransferMatrix, x: float, b0: float | None = None, *, zeta: float | None = None,
                 branch: int | complex | None = None, n: float | Sequence[float] | None = None, Ss: Any = None,
                 F: Any = 0.0, model: WingModel | None = None, v: float | None = None,
                 notch: NotchDesign | None = None, starts: int = 25, seed: int = 0,
                 **kwargs: Any) -> LeastEffortDesign:
    """Design the least-effort dual loop for a plant with a first-degree numerator.

    Parameters
    ----------
    plant : TransferMatrix
        m x m plant ``(N_1 s + N_0) / Delta(s)``; ``b0`` refers to this ``Delta``
        as written (monic or not).
    x : float
        Controller-generated zero at ``s = -x``.
    b0 : float, optional
        Gain of ``b(s) = b0 (s + x)``. Give either ``b0`` or ``zeta``.
    zeta : float, optional
        Choose ``b0`` so that a root-locus branch reaches this damping ratio.
    branch : int or complex, optional
        Which branch ``zeta`` applies to: a number from
        :func:`~wingrs.design.locus_branches` (0, the default, starts at the least damped
        open-loop pole pair) or the open-loop pole it starts from.
    n : float or sequence, optional
        Gain ratio(s) ``k = [1, n, ...]`` (m - 1 of them); default: the least-effort optimum.
    Ss : array_like, optional
        Required closed-loop DC gain ``r -> y`` (default ``I``: no steady-state interaction).
    F : float or array_like, optional
        Outer feedback gain(s) in ``[0, 1)`` (default 0: no outer feedback).
    model, v, notch : optional
        Provenance of the plant: the wing model, the design speed and the compensator
        (used by :meth:`LeastEffortDesign.closed_loop` and for the full-plant stability check).
    starts : int, optional
        Gradient descents of the effort search for m >= 3 (see :func:`minimise_effort`).
    seed : int, optional
        Seed of the effort search's sampled directions for m >= 4.
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    LeastEffortDesign

    Warns
    -----
    DesignWarning
        If the inner loop is unstable or marginal (:func:`wingrs.verdict.stability_verdict`),
        or the dual loop's verdicts on the design plant and on the full model (when ``model``
        is given) disagree, or the dual loop is not stable.
    """
    check_kwargs("least_effort", kwargs)
    N0, _ = first_degree_numerator(plant)
    m = N0.shape[0]
    if m < 2:
        raise DesignError("least-effort design needs at least two inputs (`plant` is 1 x 1)")
    if model is not None and not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    if notch is not None and not isinstance(notch, NotchDesign):
        raise InputError(f"`notch` must be a NotchDesign; got {type(notch).__name__}")
    xv = as_real(x, "x")
    as_int(starts, "starts", minimum=1, maximum=100_000)
    as_int(seed, "seed", minimum=0)
    b0v = _choose_b0(plant, xv, b0, zeta, branch)
    k, nv, J = _choose_k(plant, m, xv, b0v, n, starts, seed)
    h = inner_gains(plant, k, xv, b0v)
    S = np.eye(m) if Ss is None else as_matrix(Ss, "Ss", (m, m))
    G0 = plant.dcgain()
    P = outer_gain(G0, k, h, S, F)
    K, H = conventional_gains(P, k, h, F)
    inner = np.roots(char_poly(plant.den, xv, b0v))
    verdict = stability_verdict(inner)
    if verdict != "stable":
        worst = inner[int(np.argmax(inner.real))]
        warn_user(f"least-effort design: the inner loop is {verdict} at b0 = {b0v:.6g} (worst pole {worst:.6g})",
                  DesignWarning)
    vv = design_speed(model, v) if (model is not None or v is not None) else None
    d = LeastEffortDesign(plant, xv, b0v, nv, k, h, q_matrix(plant, k), J, G0, S, diag_f(F, m), P, K, H,
                          root_locus(plant.den, xv, selected=b0v), inner, model, vv, notch)
    return _with_stability(d)


def _with_stability(d: LeastEffortDesign) -> LeastEffortDesign:
    """The design with its dual loop's verdicts on the design plant and the full model."""
    from dataclasses import replace

    if d.model is not None:
        v = 0.0 if d.v is None else d.v
        red = d.closed_loop(v, reduced=True)
        full = d.closed_loop(v, reduced=False)
        st = assess_stability(red, full, design_plant="reduced", v=v, structure="dual",
                              name="least-effort design")
    else:
        loop = d._close(d.plant.to_state_space(), "dual", "output", None, with_notch=False)
        st = assess_stability(loop, None, design_plant="design", v=d.v, structure="dual",
                              name="least-effort design")
    return replace(d, stability=st)


def design_wing(model: WingModel, v: float | None = None, *, x: float, b0: float | None = None,
                zeta: float | None = None, branch: int | complex | None = None, notch: NotchDesign | None = None,
                n: Any = None, Ss: Any = None, F: Any = 0.0, starts: int = 25, seed: int = 0,
                **kwargs: Any) -> LeastEffortDesign:
    """Least-effort design on a wing model's reduced plant at speed ``v`` (gain scheduling: call per speed).

    Parameters
    ----------
    model : WingModel
        The wing (for the thesis wing: ``wingrs.thesis.wing()``).
    v : float, optional
        Design speed (default: the model's ``design_speed`` if it has one, else 0).
    x, b0, zeta, branch, n, Ss, F, starts, seed
        As :func:`least_effort`.
    notch : NotchDesign, optional
        Series compensator; the design plant is then ``C(s) G(s)`` (equation 5.5).
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    LeastEffortDesign
    """
    check_kwargs("design_wing", kwargs)
    if not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    vv = design_speed(model, v)
    G = model.transfer_matrix(vv, reduced=True)
    if notch is not None and not isinstance(notch, NotchDesign):
        raise InputError(f"`notch` must be a NotchDesign; got {type(notch).__name__}")
    plant = compensated_plant(G, notch) if notch is not None else G
    return least_effort(plant, x, b0, zeta=zeta, branch=branch, n=n, Ss=Ss, F=F, model=model, v=vv, notch=notch,
                        starts=starts, seed=seed)
