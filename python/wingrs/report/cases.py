"""The designs of the thesis, built by the library from the model (never from printed gains)."""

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
from ..model import WingModel
from ..reference.checks import CH4_B0, CH4_X, CH5_B0, CH5_F, CH5_N_PRINTED, CH5_SS, CH5_X

__all__ = ["ThesisCases", "thesis_cases", "SPEEDS", "ENERGY_RATIOS"]

#: Air speeds of chapters 7-9.
SPEEDS = (0.0, 5.0, 10.0, 15.0, 20.0)
#: Gain ratios compared in figure 8.2 (besides the optimum).
ENERGY_RATIOS = (0.3, CH5_N_PRINTED, 0.4)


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
    """Design everything the thesis designs, on ``model`` (default: the thesis wing).

    Parameters
    ----------
    model : WingModel, optional
        The wing.

    Returns
    -------
    ThesisCases
    """
    model = model or WingModel.frazer()
    ch4 = design_wing(model, 0.0, x=CH4_X, b0=CH4_B0, Ss=0.1 * np.eye(2), F=0.0)
    ch4_f05 = design_wing(model, 0.0, x=CH4_X, b0=CH4_B0, Ss=0.1 * np.eye(2), F=0.5)
    notch = notch_compensator(model, 0.0, poles=(-12.5, -13.0))
    ch5 = design_wing(model, 0.0, x=CH5_X, b0=CH5_B0, notch=notch, Ss=CH5_SS, F=CH5_F)
    by_n = {float(n): design_wing(model, 0.0, x=CH5_X, b0=CH5_B0, notch=notch, Ss=CH5_SS, F=CH5_F, n=n)
            for n in ENERGY_RATIOS}
    na = nyquist_design(model=model, v=0.0, gains=(0.1, 0.1))
    return ThesisCases(model, ch4, ch4_f05, notch, ch5, by_n, na)
