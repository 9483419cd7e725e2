"""Nonlinear loop elements: saturation, rate limit, dead zone (freeplay), backlash, quantiser.

Each element is an immutable value, validated once, in the model's units (radians, seconds, the
model's force and length units). Placed on a signal of a loop (see :func:`wingrs.loop.assemble`),
it is evaluated once per engine step on the sampled signal and held over the step; it writes
its ops into the loop's program through :meth:`emit` (the one extension point: a new element is
one class here with ``label``, ``form`` and ``emit``).

Holds: :class:`Element` (the contract), :class:`Saturation`, :class:`RateLimit`,
:class:`DeadZone`, :func:`Freeplay`, :class:`Backlash`, :class:`Quantizer`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any, ClassVar

from .._equality import ValueEquality
from ..errors import InputError
from . import program as prog
from .builder import Builder

__all__ = ["Element", "Saturation", "RateLimit", "DeadZone", "Freeplay", "Backlash", "Quantizer", "limit_value"]


def limit_value(x: Any, name: str, *, positive: bool = False) -> float:
    """A finite real number (> 0 with ``positive``), refused naming ``name`` otherwise.

    Parameters
    ----------
    x : float
        The value.
    name : str
        The argument's name in messages.
    positive : bool, optional
        Require ``x > 0``.

    Returns
    -------
    float
    """
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise InputError(f"`{name}` must be a real number; got {x!r}")
    val = float(x)
    if not math.isfinite(val):
        raise InputError(f"`{name}` must be finite; got {val}")
    if positive and val <= 0:
        raise InputError(f"`{name}` must be > 0; got {val}")
    return val


class Element(ValueEquality):
    """What every loop element provides.

    Attributes
    ----------
    label : str
        The element's kind in record names (``"saturation"``, ...).
    form : str
        ``"correction"``: between two continuous blocks the linear link stays closed in F and the
        program writes ``h = N(e) - e``; ``"direct"``: F has no path through the element and the
        program writes its output.
    """

    label: ClassVar[str] = "element"
    form: ClassVar[str] = "correction"

    def emit(self, b: Builder, reg: int, name: str) -> None:  # pragma: no cover - every element defines it
        """Write the element's ops on register ``reg`` (in place).

        Parameters
        ----------
        b : Builder
            The program being built.
        reg : int
            The register holding the element's input; it holds the output afterwards.
        name : str
            The record name.
        """
        raise NotImplementedError


def _pair(lower: Any, upper: Any, names: tuple[str, str], what: str) -> tuple[float, float]:
    """``(lower, upper)`` finite with lower < upper; a single value ``x`` means ``(-x, x)`` with x > 0."""
    if upper is None:
        lim = limit_value(lower, names[0], positive=True)
        return -lim, lim
    lo, hi = limit_value(lower, names[0]), limit_value(upper, names[1])
    if not lo < hi:
        raise InputError(f"{what}: `{names[0]}` = {lo} must be below `{names[1]}` = {hi}")
    return lo, hi


@dataclass(frozen=True, eq=False, init=False)
class Saturation(Element):
    """A saturation: the output is the input clamped to ``[lower, upper]``.

    Parameters
    ----------
    lower : float
        Lower limit, or with ``upper`` omitted the limit ``L > 0`` of ``[-L, L]``.
    upper : float, optional
        Upper limit (> ``lower``).
    """

    lower: float
    upper: float
    label: ClassVar[str] = "saturation"

    def __init__(self, lower: float, upper: float | None = None) -> None:
        lo, hi = _pair(lower, upper, ("lower", "upper") if upper is not None else ("limit", "upper"), "Saturation")
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    @property
    def threshold(self) -> float:
        """The smallest input magnitude at which the element acts: ``min(-lower, upper)``."""
        return min(-self.lower, self.upper)

    def emit(self, b: Builder, reg: int, name: str) -> None:
        b.emit(prog.Saturate(reg, self.lower, self.upper, b.record(name)))


@dataclass(frozen=True, eq=False, init=False)
class RateLimit(Element):
    """A rate limiter: per engine step the output moves at most ``rate dt`` towards the input.

    ``RateLimit(rate)`` limits both directions to ``rate``; ``RateLimit(falling, rising)``
    takes Simulink's slew rates (``falling < 0 < rising``).

    Parameters
    ----------
    rate : float
        The rate limit (> 0), or with ``rising`` the falling slew rate (< 0), per second.
    rising : float, optional
        The rising slew rate (> 0), per second.
    initial : float, optional
        The output before the first sample (default 0: the loop starts at rest).
    """

    falling: float
    rising: float
    initial: float
    label: ClassVar[str] = "rate limit"

    def __init__(self, rate: float, rising: float | None = None, *, initial: float = 0.0) -> None:
        if rising is None:
            r = limit_value(rate, "rate", positive=True)
            lo, hi = -r, r
        else:
            lo, hi = limit_value(rate, "falling"), limit_value(rising, "rising")
            if not lo < 0 < hi:
                raise InputError(f"RateLimit needs `falling` < 0 < `rising` (slew rates per second); got "
                                 f"falling = {lo}, rising = {hi}")
        object.__setattr__(self, "falling", lo)
        object.__setattr__(self, "rising", hi)
        object.__setattr__(self, "initial", limit_value(initial, "initial"))

    @property
    def threshold(self) -> float:
        """The smallest rate magnitude at which the element acts: ``min(-falling, rising)``."""
        return min(-self.falling, self.rising)

    def emit(self, b: Builder, reg: int, name: str) -> None:
        if b.dt is None:  # pragma: no cover - the assembler always passes dt with elements
            raise InputError("a rate limit needs the engine step `dt`")
        b.emit(prog.RateLimit(reg, b.mem(1, self.initial), self.falling * b.dt, self.rising * b.dt, b.record(name)))


@dataclass(frozen=True, eq=False, init=False)
class DeadZone(Element):
    """A dead zone: zero output inside ``[lower, upper]``, ``e - clip(e, lower, upper)`` outside.

    Parameters
    ----------
    lower : float
        Lower edge, or with ``upper`` omitted the half-width ``w > 0`` of ``[-w, w]``.
    upper : float, optional
        Upper edge (> ``lower``).
    """

    lower: float
    upper: float
    label: ClassVar[str] = "dead zone"

    def __init__(self, lower: float, upper: float | None = None) -> None:
        lo, hi = _pair(lower, upper, ("lower", "upper") if upper is not None else ("half_width", "upper"), "DeadZone")
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    def emit(self, b: Builder, reg: int, name: str) -> None:
        b.emit(prog.DeadZone(reg, self.lower, self.upper, b.record(name)))


def Freeplay(gap: float) -> DeadZone:  # noqa: N802 - a value constructor, named like the classes
    """Freeplay of total width ``gap``: ``DeadZone(-gap / 2, gap / 2)``.

    Parameters
    ----------
    gap : float
        Total free play (> 0).

    Returns
    -------
    DeadZone
    """
    g = limit_value(gap, "gap", positive=True)
    return DeadZone(-g / 2, g / 2)


@dataclass(frozen=True, eq=False, init=False)
class Backlash(Element):
    """Backlash (hysteresis with memory) of total width ``width``; the output starts at 0.

    The output follows the input at an offset of ``width / 2`` when pushed, and stays where it
    is while the input moves inside the play.

    Parameters
    ----------
    width : float
        Total play (> 0).
    """

    width: float
    label: ClassVar[str] = "backlash"

    def __init__(self, width: float) -> None:
        object.__setattr__(self, "width", limit_value(width, "width", positive=True))

    def emit(self, b: Builder, reg: int, name: str) -> None:
        b.emit(prog.Backlash(reg, b.mem(1), self.width / 2, b.record(name)))


@dataclass(frozen=True, eq=False, init=False)
class Quantizer(Element):
    """A quantiser: ``step * floor(e / step + 0.5)`` (round half up, this exact formula).

    Parameters
    ----------
    step : float
        Quantisation interval (> 0).
    """

    step: float
    label: ClassVar[str] = "quantizer"

    def __init__(self, step: float) -> None:
        object.__setattr__(self, "step", limit_value(step, "step", positive=True))

    def emit(self, b: Builder, reg: int, name: str) -> None:
        b.emit(prog.Quantize(reg, self.step))
