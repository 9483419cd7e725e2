"""The Nyquist-array design: precompensator ``G(0)^-1`` and proportional loops (equations 6.2, 6.3).

Holds: :class:`NyquistArrayDesign` and :func:`nyquist_design`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._equality import ValueEquality
from ..._validation import as_real, as_vector, check_kwargs
from ...closedloop import ClosedLoop, StaticController, close_loop, multi_loop
from ...errors import DesignError, InputError, NumericOverflowError
from ...lti import StateSpace, TransferMatrix
from ...model import WingModel
from .._plant import design_speed
from ..contract import Design
from ..stability import DesignStability, assess_stability
from .array import NyquistArray, evaluate, nyquist_array
from .theorems import RosenbrockStability, rosenbrock_stability

__all__ = ["NyquistArrayDesign", "nyquist_design"]


@dataclass(frozen=True, eq=False)
class NyquistArrayDesign(Design, ValueEquality):
    """Precompensator and proportional loops of the Nyquist-array design (equations 6.2, 6.3).

    Attributes
    ----------
    Kp : ndarray
        Precompensator (``G(0)^-1``).
    gains : ndarray
        Loop gains ``k_i``.
    prefilter : ndarray
        Reference gains ``(1 + k_i) / k_i`` giving unit steady state.
    array : NyquistArray
        Array of ``G K_p``.
    rosenbrock : RosenbrockStability
        Rosenbrock's verdict on the design plant.
    plant : TransferMatrix, StateSpace or python-control system
        The design plant.
    model, v : WingModel, float or None
        Plant provenance.
    reduced : bool or None
        Whether the design plant is the model's reduced plant (None for a plant given directly).
    stability : DesignStability or None
        The loop's stability on the design plant and on the full model at ``v``.
    """

    Kp: np.ndarray
    gains: np.ndarray
    prefilter: np.ndarray
    array: NyquistArray
    rosenbrock: RosenbrockStability
    plant: Any
    model: WingModel | None = None
    v: float | None = None
    reduced: bool | None = None
    stability: DesignStability | None = None

    def controller(self) -> StaticController:
        """``u = K_p diag(k) (kr r - y)``."""
        return multi_loop(self.Kp, self.gains, self.prefilter)

    def gain_table(self) -> dict[str, np.ndarray]:
        """Precompensator ``K_p``, loop gains and reference gains."""
        return {"Kp": self.Kp, "gains": self.gains, "prefilter": self.prefilter}

    def summary(self) -> dict[str, Any]:
        """The design as plain data."""
        ros = self.rosenbrock
        return {"Kp": self.Kp.tolist(), "gains": self.gains.tolist(), "prefilter": self.prefilter.tolist(),
                "reduced": self.reduced, "row_dominance": self.array.dominance("row").max_ratio,
                "rosenbrock": {"applicable": ros.applicable, "stable": ros.stable, "reason": ros.reason},
                "stability": None if self.stability is None else self.stability.to_dict()}

    def describe(self) -> str:
        """Precompensator, loop gains and Rosenbrock's verdict in one line."""
        plant = {True: "the reduced plant", False: "the full plant", None: "the given plant"}[self.reduced]
        ros = self.rosenbrock
        verdict = (f"Rosenbrock's theorem does not apply ({ros.reason})" if not ros.applicable else
                   f"Rosenbrock's theorem: {'stable' if ros.stable else 'unstable'} on the design plant")
        return (f"precompensator G(0)^-1 on {plant}, loop gains {np.round(self.gains, 6).tolist()}, reference gains "
                f"{np.round(self.prefilter, 6).tolist()}; {verdict}")


def _state_space(plant: Any) -> StateSpace:
    """A wingrs StateSpace of a design plant (for its closed-loop verdict)."""
    if isinstance(plant, StateSpace):
        return plant
    if isinstance(plant, TransferMatrix):
        return plant.to_state_space()
    if isinstance(plant, ClosedLoop):
        return plant.system
    import control

    ss = control.ss(plant)
    return StateSpace(np.asarray(ss.A), np.asarray(ss.B), np.asarray(ss.C), np.asarray(ss.D))


def _gains(gains: Any, m: int) -> np.ndarray:
    if gains is None:
        k = np.ones(m)
    elif np.ndim(gains) == 0:
        k = np.full(m, as_real(gains, "gains"))
    else:
        k = as_vector(gains, "gains", m)
    if np.any(k <= 0):
        raise DesignError(f"loop `gains` must be > 0 for a unit steady state; got {k}")
    return k


def nyquist_design(plant: Any = None, gains: Any = None, *, model: WingModel | None = None, v: float | None = None,
                   reduced: bool | None = None, omega: Any = None, **kwargs: Any) -> NyquistArrayDesign:
    """Nyquist-array design: ``K_p = G(0)^-1``, proportional loops ``k_i``, prefilter for unit DC gain.

    Parameters
    ----------
    plant : TransferMatrix, StateSpace or python-control system, optional
        Square design plant (default: ``model`` at ``v``; give at least one of the two).
    gains : float or array_like (m,), optional
        Loop gains ``k_i > 0`` (a scalar is used for every loop). Default 1 on every loop:
        with ``K_p = G(0)^-1`` the precompensated plant has ``Q(0) = I``, so ``k_i = 1`` is a unit
        DC loop gain (the thesis's 0.1, 0.1 is ``wingrs.thesis.cases.NA_GAINS``).
    model : WingModel, optional
        The wing: the design plant when ``plant`` is not given, and the plant of
        :meth:`NyquistArrayDesign.closed_loop` and of the full-plant stability check.
    v : float, optional
        Design speed (default: the model's ``design_speed`` if it has one, else 0).
    reduced : bool, optional
        Design on the model's reduced plant instead of the full one (only without ``plant``;
        default False).
    omega : array_like, optional
        Frequencies for the array.
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    NyquistArrayDesign

    Raises
    ------
    DesignError
        If ``G(0)`` is singular.

    Warns
    -----
    DesignWarning
        If the loop's stability on the design plant and on the full model disagree.
    """
    check_kwargs("nyquist_design", kwargs)
    if plant is None and model is None:
        raise InputError("give the plant: `plant=` (a transfer matrix) or `model=` (a WingModel)")
    if model is not None and not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    if plant is not None and reduced is not None:
        raise InputError("`reduced` chooses the model's plant; it cannot apply to a `plant` given directly")
    if reduced is not None and not isinstance(reduced, bool):
        raise InputError(f"`reduced` must be True or False; got {reduced!r}")
    vv = design_speed(model, v) if model is not None else (None if v is None else design_speed(None, v))
    red = bool(reduced) if plant is None else None
    if plant is not None:
        G = plant
    else:
        assert model is not None and vv is not None
        G = model.transfer_matrix(vv, reduced=bool(red))
    G0 = np.real(evaluate(G, np.array([0.0]))[0])
    if np.linalg.cond(G0) > 1e12:
        raise DesignError("G(0) is singular; the precompensator G(0)^-1 does not exist")
    Kp = np.linalg.inv(G0)
    k = _gains(gains, Kp.shape[0])
    if not np.all(np.isfinite(Kp @ np.diag(k * (1 + k) / k))) or not np.all(np.isfinite(Kp @ np.diag(k))):
        raise NumericOverflowError(f"`gains` = {k.tolist()}: G(0)^-1 diag(gains) overflows the float64 range; use "
                                   "smaller gains")
    arr = nyquist_array(G, omega, precompensator=Kp, label="G K_p")
    ros = rosenbrock_stability(G, k, precompensator=Kp, omega=arr.omega)
    d = NyquistArrayDesign(Kp, k, (1 + k) / k, arr, ros, G, model, vv, red)
    if plant is None:
        # the model's own realisation of the design plant: a realisation of the transfer matrix
        # (2 m^2 states) would carry hidden copies of the open-loop poles into the verdict
        design_loop = d.closed_loop(vv, reduced=bool(red))
    else:
        design_loop = close_loop(_state_space(G), d.controller())
    full_loop = d.closed_loop(vv) if (model is not None and red is not False) else None
    name = "full" if red is False else ("reduced" if red else "design")
    st = assess_stability(design_loop, full_loop, design_plant=name, v=vv, structure="Nyquist-array",
                          name="Nyquist-array design")
    from dataclasses import replace

    return replace(d, stability=st)
