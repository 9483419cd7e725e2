"""wingrs: design and simulate flutter-suppression controllers for multivariable wing models.

The numerics run in a Rust core (``wingrs._core``); this package is the public API.
"""

from __future__ import annotations

from ._core import __version__
from .errors import (
    ConvergenceError,
    DesignError,
    InputError,
    InternalError,
    MemoryLimitError,
    SimulationError,
    SimulationWarning,
    SingularMatrixError,
    StepSizeError,
    WingrsError,
)
from .lti import StateSpace, TransferMatrix, damping
from .model import OpenLoopAnalysis, PoleSweep, StabilityBoundary, WingModel
from .poly import PolyMatrix

__all__ = [
    "__version__",
    "WingModel",
    "StabilityBoundary",
    "PoleSweep",
    "OpenLoopAnalysis",
    "TransferMatrix",
    "StateSpace",
    "PolyMatrix",
    "damping",
    "WingrsError",
    "InputError",
    "SingularMatrixError",
    "DesignError",
    "SimulationError",
    "StepSizeError",
    "MemoryLimitError",
    "ConvergenceError",
    "InternalError",
    "SimulationWarning",
]
