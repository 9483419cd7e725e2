"""The thesis's designs as functions: every choice the thesis makes, written once.

Holds: the section 4.2, 5.1 and chapter-6 design choices (zero, gains, steady
state, outer-loop gain, notch poles, Nyquist-array loop gains) and the functions
that build those designs from a model with the library's own design code (never
from printed gains).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..design import (
    LeastEffortDesign,
    NotchDesign,
    NyquistArrayDesign,
    design_wing,
    notch_compensator,
    nyquist_design,
)
from ..design.lqg import LqgDesign
from ..model import WingModel
from .data import FRAZER_MATRICES

__all__ = [
    "wing",
    "chapter4_design",
    "chapter5_notch",
    "chapter5_design",
    "nyquist_array_design",
    "lqg_baseline",
    "ThesisCases",
    "thesis_cases",
    "SPEEDS",
    "ENERGY_RATIOS",
    "CH4_X",
    "CH4_B0",
    "CH5_X",
    "CH5_B0",
    "CH5_SS",
    "CH5_F",
    "CH5_N_PRINTED",
    "NOTCH_POLES",
    "NA_GAINS",
    "FILTER_COMPONENTS",
    "METHOD_CHOICES",
]

#: Section 4.2 choices: zero at -0.1, root-locus gain 1.0969e4 / 0.057587 (relative to Delta_0).
CH4_X = 0.1
CH4_B0 = 1.0969e4 / 0.057587
#: Section 5.1 choices: zero at -6, b0 = 1 (monic compensated Delta), Ss, f = 0.55, printed n.
CH5_X = 6.0
CH5_B0 = 1.0
CH5_SS = np.array([[1.0, 0.1], [0.1, 1.0]])
CH5_F = 0.55
CH5_N_PRINTED = 0.3521
#: Equation 5.1: the notch's poles.
NOTCH_POLES = (-12.5, -13.0)
#: Equation 6.3: the Nyquist-array loop gains k1, k2.
NA_GAINS = (0.1, 0.1)
#: Table 1: the free component values of the figure 5.1 circuit (farads, ohms).
FILTER_COMPONENTS = {"C1": 20e-6, "C2": 20e-6, "R2": 5e3, "R5": 10e3, "R7": 9.842e3, "R9": 100e3}
#: Air speeds of chapters 7-9.
SPEEDS = (0.0, 5.0, 10.0, 15.0, 20.0)
#: Gain ratios compared in figure 8.2 (besides the optimum).
ENERGY_RATIOS = (0.3, CH5_N_PRINTED, 0.4)
#: The thesis's choices for the design methods of :mod:`wingrs.design.registry` (method name -> the builder's
#: keywords): ``wingrs design --thesis`` and ``wingrs sweep --thesis`` use them for every flag not given.
METHOD_CHOICES = {
    "least-effort": {"x": CH5_X, "b0": CH5_B0, "Ss": CH5_SS, "F": CH5_F, "notch_poles": NOTCH_POLES},
    "nyquist-array": {"gains": NA_GAINS, "reduced": True},
}


def wing() -> WingModel:
    """The thesis wing (Frazer, Duncan & Collar data), equations 3.4 and 3.5.

    Returns
    -------
    WingModel

    Examples
    --------
    >>> from wingrs import thesis
    >>> thesis.wing().determinant(0.0).round(2)
    array([1.7370000e+01, 2.3886000e+02, 2.3721720e+04, 5.4603000e+04,
           3.3454107e+06])
    """
    M = FRAZER_MATRICES
    return WingModel(M["A0"], M["A1"], M["A2"], M["B"], M["C"], name="Frazer-Duncan-Collar wing",
                     units={"speed": "m/s", "length": "% of 0.254 mm", "time": "s"})


def _model(model: WingModel | None) -> WingModel:
    return wing() if model is None else model


def chapter4_design(f: float = 0.0, *, model: WingModel | None = None, v: float = 0.0) -> LeastEffortDesign:
    """Section 4.2: zero at -0.1, ``b0 = 1.0969e4 / 0.057587``, optimal n, ``Ss = 0.1 I``, ``F = f I``.

    Parameters
    ----------
    f : float, optional
        Outer-loop feedback gain (the thesis: 0, equation 4.17, and 0.5, equation 4.18).
    model : WingModel, optional
        The wing (default: :func:`wing`).
    v : float, optional
        Design speed.

    Returns
    -------
    LeastEffortDesign
    """
    return design_wing(_model(model), v, x=CH4_X, b0=CH4_B0, Ss=0.1 * np.eye(2), F=f)


def chapter5_notch(*, model: WingModel | None = None, v: float = 0.0) -> NotchDesign:
    """Equation 5.1: zeros on the slow pole pair at ``v``, poles -12.5 and -13.

    Parameters
    ----------
    model : WingModel, optional
        The wing (default: :func:`wing`).
    v : float, optional
        Speed whose slow pole pair the zeros cancel.

    Returns
    -------
    NotchDesign
    """
    return notch_compensator(_model(model), v, poles=NOTCH_POLES)


def chapter5_design(n: float | None = None, *, model: WingModel | None = None, v: float = 0.0,
                    notch: NotchDesign | None = None, Ss: object = None, F: float = CH5_F) -> LeastEffortDesign:
    """Section 5.1: the notch-compensated least-effort design (zero at -6, ``b0 = 1``, ``f = 0.55``).

    Parameters
    ----------
    n : float, optional
        Gain ratio (default: the optimum of J(n)).
    model : WingModel, optional
        The wing (default: :func:`wing`).
    v : float, optional
        Design speed (the notch follows the slow pole pair at this speed unless ``notch`` is given).
    notch : NotchDesign, optional
        The series compensator (default: :func:`chapter5_notch` at ``v``).
    Ss : array_like, optional
        Steady state (default: ``[[1, 0.1], [0.1, 1]]``).
    F : float, optional
        Outer-loop feedback gain.

    Returns
    -------
    LeastEffortDesign
    """
    mdl = _model(model)
    nt = chapter5_notch(model=mdl, v=v) if notch is None else notch
    return design_wing(mdl, v, x=CH5_X, b0=CH5_B0, notch=nt, Ss=CH5_SS if Ss is None else Ss, F=F, n=n)


def nyquist_array_design(*, model: WingModel | None = None, v: float = 0.0) -> NyquistArrayDesign:
    """Chapter 6 on the reduced plant: precompensator ``G(0)^-1``, ``k1 = k2 = 0.1``, prefilter for a unit steady state.

    Parameters
    ----------
    model : WingModel, optional
        The wing (default: :func:`wing`).
    v : float, optional
        Design speed.

    Returns
    -------
    NyquistArrayDesign
    """
    return nyquist_design(model=_model(model), v=v, gains=NA_GAINS, reduced=True)


def lqg_baseline(design: LeastEffortDesign | None = None, *, model: WingModel | None = None) -> LqgDesign:
    """An LQG baseline on the reduced plant, tuned to the mean steady-state disturbance suppression of ``design``.

    Parameters
    ----------
    design : LeastEffortDesign, optional
        The design to match (default: :func:`chapter5_design`).
    model : WingModel, optional
        The wing (default: :func:`wing`).

    Returns
    -------
    LqgDesign
    """
    from ..design.lqg import dc_suppression, lqg_for_suppression

    mdl = _model(model)
    le = chapter5_design(model=mdl) if design is None else design
    v = 0.0 if le.v is None else float(le.v)
    target = float(np.mean(dc_suppression(le.closed_loop(v, reduced=True))))
    return lqg_for_suppression(target, mdl, v, Ss=le.Ss, reduced=True)


@dataclass
class ThesisCases:
    """The thesis's designs, recomputed.

    Attributes
    ----------
    model : WingModel
    ch4, ch4_f05 : LeastEffortDesign
        Section 4.2 (x = 0.1, 0.0575875 b0 = 1.0969e4, optimal n, Ss = 0.1 I) with f = 0 and f = 0.5.
    notch : NotchDesign
        Equation 5.1 (zeros on the slow pole pair at v = 0, poles -12.5 and -13).
    ch5 : LeastEffortDesign
        Section 5.1 at the optimal n (x = 6, b0 = 1, Ss = [[1, 0.1], [0.1, 1]], f = 0.55).
    ch5_by_n : dict
        The same design at the gain ratios of figure 8.2.
    na : NyquistArrayDesign
        Chapter 6 (G0(0)^-1, k1 = k2 = 0.1, prefilter 11).
    """

    model: WingModel
    ch4: LeastEffortDesign
    ch4_f05: LeastEffortDesign
    notch: NotchDesign
    ch5: LeastEffortDesign
    ch5_by_n: dict[float, LeastEffortDesign] = field(default_factory=dict)
    na: NyquistArrayDesign | None = None


def thesis_cases(model: WingModel | None = None) -> ThesisCases:
    """Design everything the thesis designs, on ``model`` (default: :func:`wing`).

    Parameters
    ----------
    model : WingModel, optional
        The wing.

    Returns
    -------
    ThesisCases
    """
    mdl = _model(model)
    notch = chapter5_notch(model=mdl)
    by_n = {float(n): chapter5_design(n, model=mdl, notch=notch) for n in ENERGY_RATIOS}
    return ThesisCases(mdl, chapter4_design(0.0, model=mdl), chapter4_design(0.5, model=mdl), notch,
                       chapter5_design(model=mdl, notch=notch), by_n, nyquist_array_design(model=mdl))
