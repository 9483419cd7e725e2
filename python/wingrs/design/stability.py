"""Closed-loop stability of a design on its design plant and on the full plant.

Holds: :class:`LoopStability` (one plant's verdict and worst pole), :class:`DesignStability`
(both verdicts, as every design object reports them) and :func:`assess_stability`, which
builds it and warns with :class:`~wingrs.errors.DesignWarning` when the two disagree.

Each verdict is :func:`wingrs.verdict.stability_verdict` (``"stable"``, ``"marginal"`` or
``"unstable"``, with the model layer's axis tolerance): an undamped loop whose poles lie on the
imaginary axis up to rounding is marginal, never unstable. A :class:`DesignWarning` is given
when the two plants' verdicts differ, and when the full plant's verdict (the design plant's
without a full model) is unstable or marginal.

A design is made on a design plant (the reduced model of equation 3.8, possibly compensated,
or a plant the user passes) and is meant for the full model; the two can disagree, and an
unstable loop is not an error (users study flutter) but is never silent.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._warnings import warn_user
from ..closedloop import ClosedLoop, stability_verdict
from ..errors import DesignWarning

__all__ = ["LoopStability", "DesignStability", "assess_stability"]


@dataclass(frozen=True, eq=False)
class LoopStability(ValueEquality):
    """One closed loop's stability verdict.

    Attributes
    ----------
    plant : str
        Which plant the loop was closed around (``"full"``, ``"reduced"`` or ``"design"``).
    verdict : str
        ``"stable"``, ``"marginal"`` or ``"unstable"`` (:func:`wingrs.verdict.stability_verdict`).
    worst_pole : complex
        The closed-loop pole with the largest real part.
    states : int
        Number of closed-loop states.
    """

    plant: str
    verdict: str
    worst_pole: complex
    states: int

    @property
    def stable(self) -> bool:
        """The verdict is ``"stable"`` (a marginal loop is not stable)."""
        return self.verdict == "stable"

    @classmethod
    def of(cls, loop: ClosedLoop, plant: str) -> LoopStability:
        """The verdict of a closed loop.

        Parameters
        ----------
        loop : ClosedLoop
            The loop.
        plant : str
            Which plant it was closed around.
        """
        p = loop.poles()
        worst = complex(p[int(np.argmax(p.real))]) if p.size else complex(-np.inf)
        return cls(plant, stability_verdict(p), worst, int(p.size))

    def describe(self) -> str:
        """One phrase: ``"stable on the full plant (worst pole -0.45+12.7j)"``."""
        return f"{self.verdict} on the {self.plant} plant (worst pole {self.worst_pole:.6g})"


@dataclass(frozen=True, eq=False)
class DesignStability(ValueEquality):
    """A design's closed-loop stability on its design plant and on the full plant, at the design speed.

    Attributes
    ----------
    v : float or None
        Design speed (None for a plant without a wing model).
    structure : str
        The control law the loops were closed with.
    design_plant : LoopStability
        The loop around the plant the design was made on.
    full : LoopStability or None
        The loop around the full model (the same object as ``design_plant`` when the design
        plant is the full model; None when the design has no wing model).
    """

    v: float | None
    structure: str
    design_plant: LoopStability
    full: LoopStability | None

    @property
    def agree(self) -> bool | None:
        """Whether both verdicts are the same (None without a full plant)."""
        return None if self.full is None else self.full.verdict == self.design_plant.verdict

    @property
    def verdict(self) -> str:
        """The full plant's verdict when there is one, else the design plant's."""
        return (self.full or self.design_plant).verdict

    @property
    def stable(self) -> bool:
        """:attr:`verdict` is ``"stable"``."""
        return self.verdict == "stable"

    def describe(self) -> str:
        """The verdicts in one sentence."""
        at = "" if self.v is None else f" at v = {self.v:g}"
        if self.full is None:
            return f"the {self.structure} loop{at} is {self.design_plant.describe()} (no full model given)"
        if self.full is self.design_plant:
            return f"the {self.structure} loop{at} is {self.full.describe()} (the design plant)"
        return f"the {self.structure} loop{at} is {self.design_plant.describe()} and {self.full.describe()}"

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready)."""
        def one(s: LoopStability | None) -> dict[str, Any] | None:
            if s is None:
                return None
            return {"plant": s.plant, "verdict": s.verdict, "stable": s.stable,
                    "worst_pole": [s.worst_pole.real, s.worst_pole.imag], "states": s.states}

        return {"v": self.v, "structure": self.structure, "verdict": self.verdict,
                "design_plant": one(self.design_plant), "full": one(self.full), "agree": self.agree}


def assess_stability(design_loop: ClosedLoop, full_loop: ClosedLoop | None, *, design_plant: str,
                     v: float | None, structure: str, name: str) -> DesignStability:
    """Both verdicts; a :class:`DesignWarning` when they disagree or the loop is not stable.

    Parameters
    ----------
    design_loop : ClosedLoop
        The design closed around its design plant.
    full_loop : ClosedLoop or None
        The design closed around the full model (None: no full model, or the design plant is it).
    design_plant : str
        Name of the design plant (``"reduced"``, ``"full"`` or ``"design"``).
    v : float or None
        Design speed.
    structure : str
        Control law of the loops.
    name : str
        The design's name, for the warning.

    Returns
    -------
    DesignStability

    Warns
    -----
    DesignWarning
        Naming both worst poles when the verdicts differ; naming the worst pole when the
        loop (full plant, else design plant) is unstable or marginal.
    """
    dp = LoopStability.of(design_loop, design_plant)
    full = dp if design_plant == "full" else (None if full_loop is None else LoopStability.of(full_loop, "full"))
    res = DesignStability(v, structure, dp, full)
    if res.agree is False:
        warn_user(f"{name}: {res.describe()}; the design plant does not predict the full model's stability",
                  DesignWarning)
    elif res.verdict != "stable":
        warn_user(f"{name}: {res.describe()}", DesignWarning)
    return res
