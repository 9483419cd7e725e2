"""A toy design method, written the way docs/extending.md says a new method is written: one module (this one)
defining its Design and builder, and one registry entry (METHOD, registered by tests/test_toy_method.py).

The method: a uniform output feedback ``u = k (r - y)`` on every channel.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from wingrs._equality import ValueEquality
from wingrs.closedloop import StaticController
from wingrs.design import Design, DesignStability
from wingrs.design.registry import DesignMethod, MethodOption
from wingrs.design.stability import assess_stability
from wingrs.model import WingModel


@dataclass(frozen=True, eq=False)
class UniformGain(Design, ValueEquality):
    """``u = k (r - y)``."""

    k: float
    model: WingModel | None = None
    v: float | None = None
    stability: DesignStability | None = None

    def controller(self) -> StaticController:
        m = self.model.size
        return StaticController(self.k * np.eye(m), self.k * np.eye(m), [f"r[{i}]" for i in range(m)],
                                "uniform gain", {"k": self.k})

    def gain_table(self) -> dict[str, np.ndarray]:
        return {"k": np.array([self.k])}

    def summary(self) -> dict[str, Any]:
        return {"k": self.k, "stability": self.stability.to_dict()}

    def describe(self) -> str:
        return f"u = k (r - y) with k = {self.k:g}"


def uniform_gain(model: WingModel, v: float | None = None, *, k: float) -> UniformGain:
    vv = 0.0 if v is None else float(v)
    d = UniformGain(float(k), model, vv)
    st = assess_stability(d.closed_loop(vv), None, design_plant="full", v=vv, structure="uniform gain",
                          name="uniform gain")
    return replace(d, stability=st)


def _build(model: WingModel, v: float | None, choices: Any, built: Any) -> UniformGain:
    return uniform_gain(model, v, k=choices["k"])


METHOD = DesignMethod("uniform-gain", "uniform gain", "u = k (r - y) on every channel", _build,
                      (MethodOption("--uniform-k", "k", "positive", "the gain k", default=0.01),),
                      report=lambda model, v: uniform_gain(model, v, k=0.01), report_choice="k = 0.01",
                      default=False)
