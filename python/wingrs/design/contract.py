"""The design contract: what every design method returns, and all that the rest of wingrs uses of it.

Holds: :class:`Design`. A design is a control law made for a wing model at a design speed; the
closed-loop analysis (:func:`wingrs.closed_loop_flutter`), the sweeps (:func:`wingrs.sweep`), the command
line and the reports take any :class:`Design` and ask it only what this contract names, so a new design
method is a subclass in one new module plus one entry in :mod:`wingrs.design.registry` (see "How to add a
design method" in the architecture notes). Like scikit-learn's estimators or python-control's
``InputOutputSystem``, the contract is a base class: ``isinstance(obj, Design)`` is the one test a
consumer makes.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from .._validation import check_kwargs
from ..closedloop import ClosedLoop, Compensator, DynamicController, StaticController, close_loop
from ..model import WingModel
from ._plant import design_plant
from .stability import DesignStability

__all__ = ["Design"]


class Design(ABC):
    """A controller designed for a wing model (the base class of every design).

    Subclasses are frozen dataclasses with at least the fields ``model`` (the wing, or None for a plant
    given directly), ``v`` (the design speed, or None) and ``stability`` (the verdicts on the design plant
    and on the full plant, :func:`~wingrs.design.stability.assess_stability`), and define
    :meth:`controller`, :meth:`gain_table`, :meth:`summary` and :meth:`describe`. :meth:`closed_loop` closes
    :meth:`controller` (behind :meth:`compensator`) around the model at any speed; a design whose loop
    has more structure overrides it and keeps its signature.
    """

    model: WingModel | None
    v: float | None
    stability: DesignStability | None

    @abstractmethod
    def controller(self) -> StaticController | DynamicController:
        """The control law on the measured deflections ``y``."""

    def compensator(self) -> Compensator | None:
        """The series compensator on every actuator channel (None: none)."""
        return None

    @abstractmethod
    def gain_table(self) -> dict[str, np.ndarray]:
        """The design's gains by name, as arrays (the tables of the CLI and the reports)."""

    @abstractmethod
    def summary(self) -> dict[str, Any]:
        """The design as plain data (JSON-ready), including ``"stability"``."""

    @abstractmethod
    def describe(self) -> str:
        """The design's choices in one line (the stability is :attr:`stability`'s ``describe()``)."""

    def closed_loop(self, v: float | None = None, *, reduced: bool = False, disturbance: str = "output",
                    model: WingModel | None = None, **kwargs: Any) -> ClosedLoop:
        """The design closed around the wing at speed ``v`` (default: the design speed), the design held fixed.

        Parameters
        ----------
        v : float, optional
            Plant speed.
        reduced : bool, optional
            Close the loop around the reduced model instead of the full one.
        disturbance : {"output", "force"}, optional
            Where disturbances enter.
        model : WingModel, optional
            Plant model (default: the design's).
        **kwargs
            Unknown keywords raise ``TypeError``.

        Returns
        -------
        ClosedLoop
        """
        check_kwargs("closed_loop", kwargs)
        return close_loop(design_plant(self.model, self.v, model, v, reduced), self.controller(),
                          compensator=self.compensator(), disturbance=disturbance)
