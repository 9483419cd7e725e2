"""What drives the runs of a batch, checked: steps, input arrays (used in place),
initial states and noise, and :func:`engine_spec`, which turns them with the grid
and the system into the one value that crosses into the engine.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np

from .. import _core
from .._validation import as_real_array, numeric_array
from ..errors import InputError, StepSizeError
from ..lti import StateSpace
from ._spec import CHUNK, GRID_RTOL, Grid, Memory, label_index, ndim, positive, real
from .signals import Step, WhiteNoise

StepTuple = tuple[int, float, int, "int | None"]


def steps(sys: StateSpace, items: Any, g: Grid, name: str = "steps") -> list[StepTuple]:
    """Step inputs as (channel, amplitude, first step, None); the start rounds up to the grid."""
    if items is None:
        return []
    if isinstance(items, Step) or not isinstance(items, Iterable):
        raise InputError(f"`{name}` must be a sequence of wingrs.Step; got {type(items).__name__}")
    out: list[StepTuple] = []
    for st in items:
        if not isinstance(st, Step):
            raise InputError(f"`{name}` must contain wingrs.Step objects; got {type(st).__name__}")
        c = label_index(sys.inputs, st.input, name, "input")
        amp = real(st.amplitude, f"{name}: amplitude")
        start = real(st.start, f"{name}: start")
        if start < 0:
            raise InputError(f"`{name}`: the step on {st.input!r} starts at {start} s; starts must be >= 0")
        k0 = 0 if start == 0 else math.ceil(start / g.dt - GRID_RTOL)
        if k0 > g.n_steps:
            raise InputError(f"`{name}`: the step on {st.input!r} starts at {start} s, after the end of the grid "
                             f"({g.t_end} s)")
        out.append((c, amp, int(k0), None))
    return out


# --- arrays -------------------------------------------------------------------------------

def _first_nonfinite(a: np.ndarray) -> tuple[int, ...] | None:
    """Index of the first non-finite entry, scanning in blocks (no full-size temporary)."""
    flat = a.reshape(-1)
    if math.isfinite(float(np.add.reduce(flat))):
        return None
    for start in range(0, flat.size, CHUNK):
        bad = np.flatnonzero(~np.isfinite(flat[start:start + CHUNK]))
        if bad.size:
            return tuple(int(i) for i in np.unravel_index(start + int(bad[0]), a.shape))
    return None  # the sum overflowed; every entry is finite


def float_array(x: Any, name: str, mem: Memory) -> np.ndarray:
    """A finite float64 C-contiguous array, the caller's own when it already is one."""
    arr = numeric_array(x, name)
    if arr.size == 0:
        raise InputError(f"`{name}` is empty; got shape {arr.shape}")
    if arr.dtype != np.float64 or not arr.flags.c_contiguous:
        mem.check(8 * arr.size, f"converting `{name}` ({arr.dtype}, shape {arr.shape}) to a contiguous float64 array",
                  "or pass a C-contiguous float64 array, which is used in place")
        arr = np.ascontiguousarray(arr, dtype=np.float64)
    bad = _first_nonfinite(arr)
    if bad is not None:
        raise InputError(f"`{name}` has a non-finite entry {arr[bad]} at index {bad}")
    return arr


def inputs(sys: StateSpace, u: Any, runs: int, g: Grid, mem: Memory,
           name: str = "inputs") -> tuple[np.ndarray | None, list[StepTuple]]:
    """Input samples in python-control shapes, as the engine reads them.

    A scalar is held on every input (a step at t = 0, no array); ``(T,)`` or
    ``(1, T)`` for one input, ``(ninputs, T)`` for all runs, ``(ninputs, runs, T)``
    (or ``(runs, T)`` for one input) per run, ``T = len(timepts)``.
    """
    if u is None:
        return None, []
    p, t = sys.ninputs, g.n_points
    if ndim(u, name) == 0:
        val = real(u, name)
        if p == 0 and val != 0:
            raise InputError(f"`{name}` = {val}, but the system has no inputs")
        return None, [(c, val, 0, None) for c in range(p) if val != 0]
    if p == 0:
        raise InputError(f"`{name}` was given, but the system has no inputs")
    arr = float_array(u, name, mem)
    want = f"(ninputs, T) = {(p, t)} or (ninputs, runs, T) = {(p, runs, t)}"
    if arr.ndim == 1 and p == 1 and arr.shape == (t,):
        return arr.reshape(1, t), []
    if arr.ndim == 2 and arr.shape == (p, t):
        return arr, []
    if arr.ndim == 2 and p == 1 and runs > 1 and arr.shape == (runs, t):
        return arr.reshape(1, runs, t), []
    if arr.ndim == 3 and arr.shape == (p, runs, t):
        return arr, []
    raise InputError(f"`{name}` must have shape {want}, T = number of time points; got {arr.shape}")


def initial_state(sys: StateSpace, x0: Any, runs: int, mem: Memory, name: str = "initial_state") -> np.ndarray | None:
    """``(n,)`` (or a scalar, or ``(n, 1)``) for every run, or ``(n, runs)`` per run (python-control order)."""
    if x0 is None:
        return None
    n = sys.nstates
    if ndim(x0, name) == 0:
        val = real(x0, name)
        if n == 0 and val != 0:
            raise InputError(f"`{name}` = {val}, but the system has no states")
        return np.full(n, val) if n and val != 0 else None
    if n == 0:
        raise InputError(f"`{name}` was given, but the system has no states")
    arr = float_array(x0, name, mem)
    if arr.shape in ((n,), (n, 1)):
        return arr.reshape(n)
    if arr.shape == (n, runs):
        return arr
    hint = (f"; per-run states are (nstates, runs) = {(n, runs)} in python-control order, transpose yours"
            if arr.shape == (runs, n) else "")
    raise InputError(f"`{name}` must have shape ({n},) or (nstates, runs) = {(n, runs)}; got {arr.shape}{hint}")


def noise(sys: StateSpace, nz: Any, g: Grid, name: str = "noise") -> tuple[np.ndarray | None, int]:
    """Standard deviations per input and the hold in steps (None if there is no noise)."""
    if nz is None:
        return None, 1
    if not isinstance(nz, WhiteNoise):
        raise InputError(f"`{name}` must be a wingrs.WhiteNoise; got {type(nz).__name__}")
    p = sys.ninputs
    std = np.zeros(p)
    if isinstance(nz.std, Mapping):
        for key, val in nz.std.items():
            s = real(val, f"{name}.std[{key!r}]")
            if s < 0:
                raise InputError(f"`{name}.std[{key!r}]` must be >= 0; got {s}")
            std[label_index(sys.inputs, key, f"{name}.std", "input")] = s
    else:
        if p == 0:
            raise InputError(f"`{name}` was given, but the system has no inputs")
        arr = as_real_array(nz.std, f"{name}.std", ndim=1)
        if arr.size != p:
            raise InputError(f"`{name}.std` needs one value per input ({p}); got {arr.size}")
        if np.any(arr < 0):
            raise InputError(f"`{name}.std` must be >= 0; got {arr[arr < 0][0]}")
        std = arr
    hold = 1
    if nz.hold is not None:
        h = positive(nz.hold, f"{name}.hold")
        k = round(h / g.dt)
        if k < 1 or abs(k * g.dt - h) > GRID_RTOL * h:
            raise StepSizeError(f"`{name}.hold` = {h} s is not a whole multiple of dt = {g.dt} s")
        hold = int(k)
    return (std if np.any(std > 0) else None), hold


# --- the spec -----------------------------------------------------------------------------

@dataclass(frozen=True)
class Drive:
    """Everything that drives the runs of a batch, checked."""

    steps: list[StepTuple]
    array: np.ndarray | None = None
    noise_std: np.ndarray | None = None
    hold: int = 1
    x0: np.ndarray | None = None


def engine_spec(ss: StateSpace, g: Grid, runs: int, drive: Drive, *, seed: int, first_run: int, method: str,
                bound: float | None, threads: int | None,
                summary: tuple[list[list[int]], list[int], str, int] | None = None,
                trajectory: tuple[list[int], int] | None = None,
                extra: tuple[np.ndarray, np.ndarray] | None = None) -> _core.EngineSpec:
    """The one value that crosses into the engine. ``extra`` appends output rows ``[C_e, D_e]``.

    ``summary`` is (energy groups, each a list of outputs; stats outputs; rule; trace every steps).
    """
    C, D = ss.C, ss.D
    if extra is not None:
        C, D = np.vstack([C, extra[0]]), np.vstack([D, extra[1]])
    return _core.EngineSpec(
        np.ascontiguousarray(ss.A), np.ascontiguousarray(ss.B), np.ascontiguousarray(C), np.ascontiguousarray(D),
        dt=g.dt, n_steps=g.n_steps, runs=runs, first_run=first_run, seed=seed,
        method=cast(Literal["rk4", "zoh"], method), steps=drive.steps,
        inputs=drive.array, noise_std=drive.noise_std, hold_steps=drive.hold, initial_state=drive.x0,
        divergence_bound=bound, threads=threads,
        summary=None if summary is None else (
            [c for group in summary[0] for c in group], [k for k, group in enumerate(summary[0]) for _ in group],
            len(summary[0]), summary[1], cast(Literal["trapezoid", "rectangle"], summary[2]), summary[3]),
        trajectory=trajectory)
