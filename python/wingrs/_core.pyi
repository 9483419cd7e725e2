"""Typed surface of the private Rust extension ``wingrs._core``."""

from collections.abc import Callable
from typing import Any, TypeAlias, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "CoreWingModel",
    "NoiseStream",
    "__version__",
    "_debug_panic",
    "_debug_panic_in_pool",
    "engine_info",
    "eval_rational_matrix",
    "generate_noise",
    "poly_adjugate",
    "poly_derivative",
    "poly_det",
    "poly_matmul",
    "simulate_summary",
    "simulate_trajectories",
    "step_map",
]

__version__: str

_F64: TypeAlias = npt.NDArray[np.float64]
_C128: TypeAlias = npt.NDArray[np.complex128]

@final
class CoreWingModel:
    def __new__(cls, a0: _F64, a1: _F64, a2: _F64, b: _F64, c: _F64) -> CoreWingModel: ...
    @property
    def size(self) -> int: ...
    def impedance(self, v: float) -> _F64: ...
    def determinant(self, v: float) -> _F64: ...
    def numerator(self, v: float, degree: int | None = None) -> _F64: ...
    def state_matrix(self, v: float) -> _F64: ...
    def state_space_full(self, v: float) -> tuple[_F64, _F64, _F64, _F64]: ...
    def state_space_truncated(self, v: float, degree: int) -> tuple[_F64, _F64, _F64, _F64]: ...
    def poles(self, v: float) -> _C128: ...
    def pole_sweep(self, velocities: _F64) -> _C128: ...
    def eval_full(self, v: float, s: _C128) -> _C128: ...
    def flutter_speed(
        self, v_max: float, scan: int, rtol: float
    ) -> tuple[bool, float, float, str]: ...
    def divergence_speed(self, v_max: float) -> tuple[bool, float, float, str]: ...

def eval_rational_matrix(num: _F64, den: _F64, s: _C128) -> _C128: ...
def poly_det(p: _F64) -> _F64: ...
def poly_adjugate(p: _F64) -> _F64: ...
def poly_matmul(p: _F64, q: _F64) -> _F64: ...
def poly_derivative(p: _F64) -> _F64: ...
def _debug_panic(message: str) -> None: ...
def _debug_panic_in_pool(message: str) -> int: ...

@final
class NoiseStream:
    def __new__(cls, runs: int, std: _F64, hold: int, seed: int, first_run: int) -> NoiseStream: ...
    def take(self, count: int, max_bytes: int = ...) -> _F64: ...
    @property
    def position(self) -> int: ...

def simulate_summary(
    a: _F64,
    b: _F64,
    c: _F64,
    d: _F64,
    args: dict[str, Any],
    *,
    energy: list[int],
    stats: list[int],
    rule: str,
    energy_every: int,
    progress: Callable[[int, int], object] | None,
) -> dict[str, _F64]: ...
def simulate_trajectories(
    a: _F64,
    b: _F64,
    c: _F64,
    d: _F64,
    args: dict[str, Any],
    *,
    channels: list[int],
    decimate: int,
    progress: Callable[[int, int], object] | None,
) -> tuple[_F64, _F64]: ...
def step_map(a: _F64, b: _F64, dt: float, method: str) -> tuple[_F64, _F64]: ...
def generate_noise(
    runs: int, n_points: int, std: _F64, hold: int, seed: int, first_run: int, max_bytes: int
) -> _F64: ...
def engine_info() -> dict[str, Any]: ...
