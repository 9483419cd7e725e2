"""An LQG baseline: optimal state feedback with a Kalman estimator (``control.lqr`` and ``control.lqe``'s
solution, from scipy's Riccati solver).

Design model: the plant plus a first-order model of the output disturbance,
``d' = -w_d d + w_2``, ``y = C x + d`` (states ``[x; d]``), so that the controller can
act against slowly varying output disturbances. The regulator ``u = -K xhat + N r``
minimises ``int (q y'y + u'u) dt`` (``Q = q C_a'C_a``, ``R = I``); the estimator is the
Kalman filter for unit-intensity process noise on the forces and on ``d`` and
measurement noise of intensity ``rho I``; ``N`` gives the steady state ``Ss`` from ``r``
to ``y``. The weight ``q`` can be chosen so the steady-state output-disturbance
suppression equals a target (:func:`lqg_for_suppression`), which makes the comparison
with least effort fair.

Holds: :class:`LqgDesign`, :func:`lqg_design`, :func:`lqg_for_suppression` and
:func:`dc_suppression`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_matrix, as_positive
from ..closedloop import ClosedLoop, DynamicController, close_loop
from ..errors import DesignError, InputError
from ..lti import StateSpace
from ..model import WingModel
from ._plant import design_speed
from .contract import Design
from .stability import DesignStability, assess_stability

__all__ = ["LqgDesign", "lqg_design", "lqg_for_suppression", "dc_suppression"]


@dataclass(frozen=True, eq=False)
class LqgDesign(Design, ValueEquality):
    """An LQG controller designed on a plant model.

    Attributes
    ----------
    K, L, N : ndarray
        Regulator gain, estimator gain, reference prefilter.
    q, rho : float
        Output weight and measurement-noise intensity.
    plant : StateSpace
        Design model: the plant augmented with the disturbance states (``A_a``, ``B_a``, ``C_a``).
    model, v, reduced : provenance
        The wing, the design speed and whether the design plant was its reduced model (None: unknown).
    stability : DesignStability or None
        The loop's stability on the design plant and on the full model at ``v``.
    """

    K: np.ndarray
    L: np.ndarray
    N: np.ndarray
    q: float
    rho: float
    plant: StateSpace
    model: WingModel | None = None
    v: float | None = None
    reduced: bool | None = None
    stability: DesignStability | None = None

    def controller(self) -> DynamicController:
        """``xhat' = (A - B K - L C) xhat + B N r + L y``, ``u = -K xhat + N r``."""
        A, B, C = self.plant.A, self.plant.B, self.plant.C
        Ak = A - B @ self.K - self.L @ C
        m = B.shape[1]
        return DynamicController(Ak, B @ self.N, self.L, -self.K, self.N, np.zeros((m, m)),
                                 [f"r[{i}]" for i in range(m)], "LQG", {"q": self.q, "rho": self.rho})

    def gain_table(self) -> dict[str, np.ndarray]:
        """Regulator and estimator gains."""
        return {"K": self.K, "L": self.L}

    def summary(self) -> dict[str, Any]:
        """The design as plain data."""
        return {"q": self.q, "rho": self.rho, "K": self.K.tolist(), "L": self.L.tolist(), "N": self.N.tolist(),
                "reduced": self.reduced, "states": int(self.plant.A.shape[0]),
                "stability": None if self.stability is None else self.stability.to_dict()}

    def describe(self) -> str:
        """The weights and the estimator in one line."""
        plant = {True: "the reduced plant", False: "the full plant", None: "the given plant"}[self.reduced]
        return (f"LQR weight q = {self.q:.6g} on the outputs, measurement-noise intensity rho = {self.rho:.6g}, "
                f"Kalman estimator of {self.plant.A.shape[0]} states on {plant}")


def lqg_design(plant: StateSpace, q: float, *, rho: float = 1e-4, disturbance_bandwidth: float = 0.1,
               Ss: Any = None, model: WingModel | None = None, v: float | None = None,
               reduced: bool | None = None) -> LqgDesign:
    """LQR (``Q = q C_a'C_a``, ``R = I``) with a Kalman estimator on the disturbance-augmented plant.

    Parameters
    ----------
    plant : StateSpace
        Plant (square, strictly proper).
    q : float
        Output weight (> 0).
    rho : float, optional
        Measurement-noise intensity (> 0): smaller gives a faster estimator.
    disturbance_bandwidth : float, optional
        ``w_d`` of the output-disturbance model (rad/s, > 0).
    Ss : array_like, optional
        Steady state from ``r`` to ``y`` (default ``I``).
    model, v, reduced : optional
        Provenance: the wing, the design speed and whether ``plant`` is its reduced model,
        used by :meth:`LqgDesign.closed_loop` and for the full-plant stability check.

    Returns
    -------
    LqgDesign

    Warns
    -----
    DesignWarning
        If the loop's stability on ``plant`` and on the full model disagree.
    """
    if not isinstance(plant, StateSpace):
        raise InputError(f"`plant` must be a wingrs.StateSpace; got {type(plant).__name__}")
    if model is not None and not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    if reduced is not None and not isinstance(reduced, bool):
        raise InputError(f"`reduced` must be True, False or None; got {reduced!r}")

    qv = as_positive(q, "q")
    rv = as_positive(rho, "rho")
    wd = as_positive(disturbance_bandwidth, "disturbance_bandwidth")
    A, B, C, D = plant.A, plant.B, plant.C, plant.D
    m = B.shape[1]
    if C.shape[0] != m:
        raise InputError("the LQG baseline needs a square plant")
    if np.any(D != 0):
        raise DesignError("the LQG baseline assumes a strictly proper plant (D = 0)")
    n = A.shape[0]
    Aa = np.block([[A, np.zeros((n, m))], [np.zeros((m, n)), -wd * np.eye(m)]])
    Ba = np.vstack([B, np.zeros((m, m))])
    Ca = np.hstack([C, np.eye(m)])
    Ga = np.block([[B, np.zeros((n, m))], [np.zeros((m, m)), np.eye(m)]])
    aug = StateSpace(Aa, Ba, Ca, np.zeros((m, m)))
    Q = qv * Ca.T @ Ca
    try:
        K = _lqr(Aa, Ba, 0.5 * (Q + Q.T), np.eye(m))
        L = _lqr(Aa.T, Ca.T, Ga @ Ga.T, rv * np.eye(m)).T  # the Kalman gain: the dual regulator problem
    except (ValueError, np.linalg.LinAlgError) as exc:  # scipy's Riccati solvers on an ill-conditioned problem
        raise DesignError(f"the LQG Riccati equations have no reliable solution for `q` = {qv:g}, `rho` = {rv:g} "
                          f"on this plant ({exc}); try another weight, or the reduced plant") from None
    K, L = np.asarray(K), np.asarray(L)
    S = np.eye(m) if Ss is None else as_matrix(Ss, "Ss", (m, m))
    # DC gain r -> y of the loop around the real plant with N = I, then scale: T0(N) = T0(I) N
    tmp = LqgDesign(K, L, np.eye(m), qv, rv, aug, model, v, reduced)
    T0 = close_loop(plant, tmp.controller()).dcgain()  # y from r
    if np.linalg.cond(T0) > 1e12:
        raise DesignError("the LQG loop has a singular DC gain from r to y; no prefilter gives Ss")
    N = np.linalg.solve(T0, S)
    vv = design_speed(model, v) if (model is not None or v is not None) else None
    d = LqgDesign(K, L, N, qv, rv, aug, model, vv, reduced)
    name = {True: "reduced", False: "full", None: "design"}[reduced]
    full = d.closed_loop(vv, reduced=False) if (model is not None and reduced is not False) else None
    st = assess_stability(close_loop(plant, d.controller()), full, design_plant=name, v=vv, structure="LQG",
                          name="LQG design")
    return replace(d, stability=st)


def dc_suppression(cl: ClosedLoop) -> np.ndarray:
    """Steady-state suppression of each output disturbance, in percent (:meth:`ClosedLoop.suppression`).

    Parameters
    ----------
    cl : ClosedLoop
        A stable closed loop.

    Raises
    ------
    DesignError
        If the loop is not stable (:func:`wingrs.verdict.stability_verdict`): it has no steady state.
    """
    if not isinstance(cl, ClosedLoop):
        raise InputError(f"`cl` must be a ClosedLoop; got {type(cl).__name__}")
    try:
        return cl.suppression()
    except DesignError as exc:
        raise DesignError(f"`cl`: {exc}") from None


def lqg_for_suppression(target: float, model: WingModel, v: float | None = None, *, reduced: bool = False,
                        rho: float = 1e-4, Ss: Any = None, q_range: tuple[float, float] = (1e-3, 1e16)) -> LqgDesign:
    """The LQG controller whose mean steady-state disturbance suppression equals ``target`` percent.

    The suppression is measured on the plant the controller is designed on.

    Parameters
    ----------
    target : float
        Target mean suppression in percent (0 < target < 100).
    model : WingModel
        The wing.
    v : float, optional
        Design speed (default: the model's ``design_speed`` if it has one, else 0).
    reduced : bool, optional
        Design on the reduced model instead of the full one.
    rho : float, optional
        Measurement-noise intensity of the estimator.
    Ss : array_like, optional
        Steady state from ``r`` to ``y``.
    q_range : (float, float), optional
        Bracket of the output weight.

    Returns
    -------
    LqgDesign

    Raises
    ------
    DesignError
        If no weight in ``q_range`` reaches the target.
    """
    from scipy.optimize import brentq

    t = as_positive(target, "target")
    if t >= 100:
        raise InputError("`target` must be below 100 %")
    if not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    if not isinstance(reduced, bool):
        raise InputError(f"`reduced` must be True or False; got {reduced!r}")
    mdl = model
    vv = design_speed(mdl, v)
    plant = mdl.state_space(vv, reduced=reduced)

    def gap(logq: float) -> float:
        d = _quiet_lqg(plant, 10.0**logq, rho, Ss, mdl, vv, reduced)
        return float(np.mean(dc_suppression(d.closed_loop(reduced=reduced))) - t)

    if np.ndim(q_range) != 1 or len(q_range) != 2:
        raise InputError(f"`q_range` must be a pair (low, high); got {q_range!r}")
    qlo, qhi = as_positive(q_range[0], "q_range[0]"), as_positive(q_range[1], "q_range[1]")
    if not qlo < qhi:
        raise InputError(f"`q_range` must be increasing; got {q_range!r}")
    lo, hi = np.log10(qlo), np.log10(qhi)
    try:
        glo, ghi = gap(lo), gap(hi)
    except DesignError as exc:
        raise DesignError(f"`q_range` = {tuple(q_range)} reaches a weight with no LQG design: {exc}") from None
    if glo * ghi > 0:
        raise DesignError(f"no output weight in {q_range} gives {t} % suppression (range {glo + t:.2f} to "
                          f"{ghi + t:.2f} %)")
    logq = brentq(gap, lo, hi, xtol=1e-10)
    return lqg_design(plant, 10.0**logq, rho=rho, Ss=Ss, model=mdl, v=vv, reduced=reduced)


def _lqr(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The regulator gain ``R^-1 B' X`` of ``A' X + X A - X B R^-1 B' X + Q = 0``.

    What ``control.lqr`` (and, on the dual problem, ``control.lqe``) computes without slycot:
    the same scipy solver and the same solve, so the same bits, without importing python-control.
    """
    from scipy.linalg import solve_continuous_are

    X = solve_continuous_are(A, B, Q, R)
    return np.linalg.solve(R, B.T @ X)


def _quiet_lqg(plant: StateSpace, q: float, rho: float, Ss: Any, model: WingModel, v: float,
               reduced: bool) -> LqgDesign:
    """An LQG design tried during the search for a weight (its stability warnings are not the result's)."""
    import warnings

    from ..errors import DesignWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DesignWarning)
        return lqg_design(plant, q, rho=rho, Ss=Ss, model=model, v=v, reduced=reduced)
