"""Aeroservoelastic loops: actuators, sensors, delays, sampled controllers and nonlinear elements.

A loop as practice builds it (digital controller -> command limits -> actuator -> control
surfaces or forces -> wing -> sensors + noise -> anti-alias filter -> controller) is one fused
continuous linear system F plus a small per-step program that evaluates the nonlinear and
sampled parts between the engine's steps (see :mod:`wingrs.loop.program` for its exact
semantics and :mod:`wingrs.loop.fused` for how a loop becomes F and the program).
:func:`assemble` builds the :class:`LoopSystem`; :mod:`wingrs.loop.describing` predicts limit
cycles and the disturbance level at which a linear design first saturates.

Modules (each may import only those before it): ``program``, ``builder``, ``elements``, ``delay``,
``actuator``, ``sensor``, ``digital``, ``connect``, ``plant``, ``parts``, ``fused``, ``system``,
``describing``.
"""

from __future__ import annotations

from .actuator import Actuator
from .delay import TransportDelay
from .digital import SampledController
from .elements import Backlash, DeadZone, Freeplay, Quantizer, RateLimit, Saturation
from .plant import Surfaces
from .program import Program
from .sensor import Sensor
from .system import LoopSystem, assemble

__all__ = [
    "Saturation",
    "RateLimit",
    "DeadZone",
    "Freeplay",
    "Backlash",
    "Quantizer",
    "TransportDelay",
    "Actuator",
    "Sensor",
    "SampledController",
    "Surfaces",
    "Program",
    "LoopSystem",
    "assemble",
]
