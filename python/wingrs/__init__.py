"""wingrs: design and simulate flutter-suppression controllers for multivariable wing models.

The numerics run in a Rust core (``wingrs._core``); this package is the public API.
"""

from __future__ import annotations

from . import loader as _loader  # noqa: E402,F401  (registers the [beam] and [modal] model-file kinds)
from ._core import __version__
from .analysis import closed_loop_flutter
from .closedloop import (
    ClosedLoop,
    Compensator,
    DynamicController,
    StaticController,
    close_loop,
    conventional,
    dual_loop,
    inner_loop,
    multi_loop,
    open_loop,
)
from .errors import (
    ConvergenceError,
    DesignError,
    DesignWarning,
    InputError,
    InternalError,
    MemoryLimitError,
    NumericOverflowError,
    SimulationError,
    SimulationWarning,
    SingularMatrixError,
    StepSizeError,
    UnstableSystemError,
    WingrsError,
)
from .gustinput import GustInput
from .lti import StateSpace, TransferMatrix, damping
from .model import OpenLoopAnalysis, PoleSweep, StabilityBoundary, WingModel
from .poly import PolyMatrix
from .simulate import (
    NoiseStream,
    RunStatus,
    Stability,
    Step,
    SummaryResult,
    TimeResponse,
    WhiteNoise,
    engine_info,
    generate_noise,
    simulate,
    simulate_summary,
    step_map,
    step_response,
    time_grid,
)
from .surfaces import ControlSurfaces
from .sweep import sweep

__all__ = [
    "__version__",
    "WingModel",
    "GustInput",
    "ControlSurfaces",
    "StabilityBoundary",
    "PoleSweep",
    "OpenLoopAnalysis",
    "TransferMatrix",
    "StateSpace",
    "PolyMatrix",
    "damping",
    "Compensator",
    "StaticController",
    "DynamicController",
    "ClosedLoop",
    "close_loop",
    "open_loop",
    "inner_loop",
    "dual_loop",
    "conventional",
    "multi_loop",
    "Step",
    "WhiteNoise",
    "TimeResponse",
    "SummaryResult",
    "Stability",
    "RunStatus",
    "NoiseStream",
    "simulate",
    "simulate_summary",
    "step_response",
    "generate_noise",
    "step_map",
    "time_grid",
    "engine_info",
    "WingrsError",
    "InputError",
    "SingularMatrixError",
    "DesignError",
    "SimulationError",
    "StepSizeError",
    "MemoryLimitError",
    "NumericOverflowError",
    "ConvergenceError",
    "InternalError",
    "SimulationWarning",
    "UnstableSystemError",
    "sweep",
    "DesignWarning",
    "closed_loop_flutter",
]

_SUBMODULES = ("thesis", "design", "analysis", "report", "aero", "models", "modal", "loader")


def __getattr__(name: str) -> object:
    """Import the heavier subpackages (``wingrs.thesis``, ``wingrs.design``, ...) on first use."""
    if name in _SUBMODULES:
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'wingrs' has no attribute {name!r}")
