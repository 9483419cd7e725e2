"""Static gains as a design: a constant law ``u = Kr r - Ky y`` a user brings, held fixed while the plant varies.

Holds: :class:`StaticGains` and :func:`static_gains`. It is the smallest :class:`~wingrs.design.Design`:
gains from elsewhere (a published controller, a hand tuning, another tool) evaluated with everything
wingrs has for designs (closed-loop flutter, sweeps, reports, ``wingrs design --method static``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_matrix, check_kwargs
from ..closedloop import StaticController
from ..errors import InputError
from ..model import WingModel
from ._plant import design_speed
from .contract import Design
from .stability import DesignStability, assess_stability

__all__ = ["StaticGains", "static_gains"]


@dataclass(frozen=True, eq=False)
class StaticGains(Design, ValueEquality):
    """The constant law ``u = Kr r - Ky y`` on a wing model.

    Attributes
    ----------
    Kr, Ky : ndarray, (m, m)
        Reference and feedback gains.
    model : WingModel
        The wing.
    v : float
        The speed the gains are meant for (their stability is checked there).
    stability : DesignStability or None
        The loop's verdict on the full plant at ``v``.
    """

    Kr: np.ndarray
    Ky: np.ndarray
    model: WingModel | None = None
    v: float | None = None
    stability: DesignStability | None = None

    def controller(self) -> StaticController:
        """``u = Kr r - Ky y``."""
        m = self.Ky.shape[0]
        return StaticController(self.Kr, self.Ky, [f"r[{i}]" for i in range(m)], "static gains",
                                {"Kr": self.Kr, "Ky": self.Ky})

    def gain_table(self) -> dict[str, np.ndarray]:
        """The two gain matrices."""
        return {"Kr": self.Kr, "Ky": self.Ky}

    def summary(self) -> dict[str, Any]:
        """The design as plain data."""
        return {"Kr": self.Kr.tolist(), "Ky": self.Ky.tolist(),
                "stability": None if self.stability is None else self.stability.to_dict()}

    def describe(self) -> str:
        """The gains in one line."""
        return f"u = Kr r - Ky y with Ky = {np.round(self.Ky, 6).tolist()}, Kr = {np.round(self.Kr, 6).tolist()}"


def static_gains(model: WingModel, Ky: Any, Kr: Any = None, *, v: float | None = None,
                 **kwargs: Any) -> StaticGains:
    """Static gains on a wing model, with their verdict on the full plant at ``v``.

    Parameters
    ----------
    model : WingModel
        The wing.
    Ky : array_like, (m, m)
        Feedback gain on the deflections.
    Kr : array_like (m, m), optional
        Reference gain (default ``I``).
    v : float, optional
        The speed the gains are for (default: the model's ``design_speed``, else 0).
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    StaticGains

    Warns
    -----
    DesignWarning
        If the loop is not stable at ``v``.
    """
    check_kwargs("static_gains", kwargs)
    if not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    m = model.size
    ky = as_matrix(Ky, "Ky", (m, m))
    kr = np.eye(m) if Kr is None else as_matrix(Kr, "Kr", (m, m))
    vv = design_speed(model, v)
    d = StaticGains(kr, ky, model, vv)
    st = assess_stability(d.closed_loop(vv), None, design_plant="full", v=vv, structure="static",
                          name="static gains")
    return replace(d, stability=st)
