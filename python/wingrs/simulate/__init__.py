"""Batched fixed-step simulation of linear systems on the Rust engine.

The engine integrates ``x' = A x + B w``, ``z = C x + D w`` with the classic
fourth-order Runge-Kutta method (or, on request, the exact zero-order-hold
map), the input ``w`` held constant over each step. Many runs are integrated
at once on all cores with the interpreter released; random disturbances are
generated inside the engine, run ``i`` drawing from its own stream of the
seed, so the results do not depend on the thread count or on how a batch is
split into calls. Before a batch the engine computes the eigenvalues of A and
the spectral radius of the one-step map; an unstable system is warned about
(or refused, or allowed) and every result records it; runs whose state grows
beyond a bound derived from the system and the input are flagged and stopped.

Sample grid: ``t_k = k dt`` for ``k = 0 .. N``, given as ``timepts`` (uniform from
0) or as ``t_end`` and ``dt`` (a whole multiple); the input sample ``w_k`` acts on
``[t_k, t_{k+1})`` and the output sample is ``z_k = C x_k + D w_k`` (as
``scipy.signal.lsim(..., interp=False)``). Results follow python-control:
indexed (signal, trace, time), with its squeeze rules.

Modules (each may import only those before it): ``signals`` (Step, WhiteNoise),
``_spec`` (argument checking, the grid rule), ``_drive`` (steps, inputs, initial
states, noise, the engine spec), ``results``,
``engine`` (simulate, simulate_summary, step_map), ``noise`` (generate_noise,
NoiseStream), ``timeresp`` (step_response).
"""

from __future__ import annotations

from ._spec import time_grid
from .engine import engine_info, simulate, simulate_summary, step_map
from .noise import NoiseStream, generate_noise
from .results import Mode, RunStatus, Stability, SummaryResult, TimeResponse
from .signals import Step, WhiteNoise
from .timeresp import step_response

__all__ = [
    "Step",
    "WhiteNoise",
    "TimeResponse",
    "SummaryResult",
    "Stability",
    "Mode",
    "RunStatus",
    "simulate",
    "simulate_summary",
    "step_response",
    "generate_noise",
    "NoiseStream",
    "time_grid",
    "step_map",
    "engine_info",
]
