"""Gain scheduling: the closed-loop flutter speed of a design made anew at every speed.

Holds: :func:`scheduled_flutter`. A design fixed at its design speed is :func:`closed_loop_flutter`'s
case; here the design is a function of the speed (``design_at(v)``, redesigned on the plant at ``v``),
which may not exist everywhere (it raises :class:`~wingrs.errors.DesignError` there): the scan then
finds where it stops existing or turns unstable.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .._validation import check_kwargs
from ..closedloop import ClosedLoop
from ..design.contract import Design
from ..errors import InputError
from ..stability import StabilityBoundary
from .flutter import closed_loop_flutter

__all__ = ["scheduled_flutter"]


def scheduled_flutter(design_at: Callable[[float], Design], v_max: float, *, reduced: bool = False,
                      scan: int = 10, rtol: float = 1e-5, **kwargs: Any) -> StabilityBoundary:
    """The lowest speed at which a design redesigned at every speed gives an unstable loop, or none exists.

    Parameters
    ----------
    design_at : callable
        ``v -> Design`` made at speed ``v`` (e.g. ``lambda v: design_wing(model, v, x=6, b0=1)``); it may
        raise :class:`~wingrs.errors.DesignError` where no design exists. Each speed's design is made once.
    v_max : float
        Upper end of the search (> 0).
    reduced : bool, optional
        Close each design around the reduced model instead of the full one.
    scan : int, optional
        Scan intervals before root finding (each is a new design: a coarse scan, refined by Brent's method).
    rtol : float, optional
        Relative tolerance on the speed.
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    StabilityBoundary
        As :func:`closed_loop_flutter` of the loop ``design_at(v).closed_loop(v)``.
    """
    check_kwargs("scheduled_flutter", kwargs)
    if not callable(design_at):
        raise InputError(f"`design_at` must be a callable v -> Design; got {type(design_at).__name__}")
    if not isinstance(reduced, bool):
        raise InputError(f"`reduced` must be True or False; got {reduced!r}")
    cache: dict[float, Design] = {}

    def loop(v: float) -> ClosedLoop:
        if v not in cache:
            d = design_at(v)
            if not isinstance(d, Design):
                raise InputError(f"`design_at({v:g})` must return a wingrs.design.Design; got {type(d).__name__}")
            cache[v] = d
        return cache[v].closed_loop(v, reduced=reduced)

    return closed_loop_flutter(loop, v_max, scan=scan, rtol=rtol)
