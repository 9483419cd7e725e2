"""A transport delay of a whole number of engine steps (DIRECT form: F has no path through it).

Holds: :class:`TransportDelay` and :func:`whole_steps` (a time as a whole number of engine
steps, refused naming both otherwise).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..errors import StepSizeError
from . import program as prog
from .builder import Builder
from .elements import Element, limit_value

__all__ = ["TransportDelay", "whole_steps"]

#: Relative tolerance of "a whole number of steps" (the engine's grid rule).
STEP_RTOL = 1e-9


def whole_steps(seconds: float, dt: float, what: str) -> int:
    """``seconds / dt`` as an integer >= 1; refuse a time that is not a whole number of steps.

    Parameters
    ----------
    seconds : float
        The time (> 0).
    dt : float
        The engine step (> 0).
    what : str
        How to name the time in the message.

    Returns
    -------
    int
    """
    k = round(seconds / dt)
    if k < 1 or abs(k * dt - seconds) > STEP_RTOL * seconds:
        raise StepSizeError(f"{what} = {seconds:g} s is not a whole number of engine steps dt = {dt:g} s "
                            f"(ratio {seconds / dt:.12g}); choose a multiple of dt")
    return int(k)


@dataclass(frozen=True, eq=False, init=False)
class TransportDelay(Element):
    """A pure delay ``e(t - T)`` of ``T`` seconds, a whole number of engine steps (refused otherwise).

    The output at step ``k`` is the input at step ``k - T / dt`` (0 before the first input).

    Parameters
    ----------
    seconds : float
        The delay ``T`` (> 0).
    """

    seconds: float
    label: ClassVar[str] = "delay"
    form: ClassVar[str] = "direct"

    def __init__(self, seconds: float) -> None:
        object.__setattr__(self, "seconds", limit_value(seconds, "seconds", positive=True))

    def emit(self, b: Builder, reg: int, name: str) -> None:
        if b.dt is None:  # pragma: no cover - the assembler always passes dt with elements
            raise StepSizeError("a transport delay needs the engine step `dt`")
        n = whole_steps(self.seconds, b.dt, f"the transport delay {name!r}")
        b.emit(prog.Delay(reg, b.mem(n + 1), n))
