"""Time responses with python-control's call: :func:`step_response`.

``wingrs.step_response`` accepts the call of ``control.step_response``
(``timepts`` or a final time, ``initial_state``, ``input_indices``,
``output_indices``, ``timepts_num``, ``transpose``, ``return_states``,
``squeeze``, ``params`` and the aliases ``T``, ``X0``, ``input``, ``output``,
``return_x``, ``T_num``) and returns a result shaped the same way; the engine
integrates it (RK4 by default, ``method="zoh"`` for the exact map).

Holds :func:`step_response` and its automatic time-grid rule.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .. import _core
from ..errors import InputError
from ..lti import StateSpace
from ..verdict import axis_distances
from . import _drive, _spec
from .engine import METHODS, UNSTABLE, analyse, run_with_progress, warn_flagged
from .results import TimeResponse

__all__ = ["step_response", "default_grid"]

#: python-control's aliases of the time-response arguments (alias -> argument).
ALIASES = {"T": "timepts", "X0": "initial_state", "input": "input_indices", "output": "output_indices",
           "return_x": "return_states", "T_num": "timepts_num"}
_LEGACY = {"x0": "initial_state"}
_DEFAULTS: dict[str, Any] = {"timepts": None, "initial_state": 0.0, "input_indices": None, "output_indices": None,
                             "return_states": False, "timepts_num": None}


def default_grid(ss: StateSpace, tfinal: float | None, n_points: int | None, method: str) -> _spec.Grid:
    """The automatic grid of :func:`step_response` when no time vector is given.

    * ``tfinal`` (when not given): the longest of ``ln(1000) / |Re lambda|`` over
      the modes off the imaginary axis (the time a mode takes to decay, or grow,
      1000-fold) and five periods ``2 pi / |Im lambda|`` of the modes on it (the rule
      of :mod:`wingrs.verdict`, as the engine's record);
      5 s when there is none (no states, or only integrators).
    * points: ``n_points`` if given, else ``clip(ceil(tfinal / dt0) + 1, 100, 5000)``
      with ``dt0`` = 1/25 of the shortest period ``2 pi / |lambda|``; for RK4 then
      raised until ``max |lambda| dt <= 0.5`` (so RK4 keeps every mode's character).
    * the grid is ``k tfinal / (points - 1)``, ``k = 0 .. points - 1``.
    """
    eig = ss.poles() if ss.nstates else np.zeros(0, complex)
    if tfinal is None:
        # on the axis: |Re| <= AXIS_TOL |lambda|, or a rounded zero (axis_distances gives -inf for it)
        # (both distances <= 0); a mode at the origin (an integrator) has no time scale
        dist = np.maximum(axis_distances(eig), axis_distances(-eig)) if eig.size else np.zeros(0)
        cands = [math.log(1000) / abs(z.real) for z, d in zip(eig, dist, strict=True) if d > 0]
        cands += [5 * 2 * math.pi / abs(z.imag) for z, d in zip(eig, dist, strict=True)
                  if -np.inf < d <= 0 and z.imag != 0]
        tfinal = max(cands) if cands else 5.0
    wmax = float(np.max(np.abs(eig))) if eig.size else 0.0
    if n_points is None:
        dt0 = 2 * math.pi / (25 * wmax) if wmax > 0 else tfinal
        n_points = int(np.clip(math.ceil(tfinal / dt0) + 1, 100, 5000))
        if method == "rk4" and wmax * tfinal / (n_points - 1) > 0.5:
            n_points = math.ceil(wmax * tfinal / 0.5) + 1
    return _spec.Grid(tfinal / (n_points - 1), n_points - 1)  # times made after the memory check


def _aliases(kwargs: dict[str, Any], given: dict[str, Any]) -> dict[str, str]:
    """Move python-control's aliases into ``given``; the name each argument was passed as."""
    names = {k: k for k in _DEFAULTS}
    for alias, name in {**ALIASES, **_LEGACY}.items():
        if alias in kwargs:
            if alias in _LEGACY:
                warnings.warn(f"alias `{alias}` is legacy name; use `{name}` instead", PendingDeprecationWarning,
                              stacklevel=3)
            if given[name] is not _DEFAULTS[name] and not _same(given[name], _DEFAULTS[name]):
                raise TypeError(f"multiple values for parameter `{name}` (via {alias})")
            given[name] = kwargs.pop(alias)
            names[name] = alias
    return names


def _same(a: Any, b: Any) -> bool:
    return isinstance(a, (int, float)) and not isinstance(a, bool) and isinstance(b, float) and a == b


def _one(sel: Any) -> Any:
    """python-control selects one signal; a one-element list counts as one."""
    if isinstance(sel, (list, tuple)) and len(sel) == 1:
        return sel[0]
    return sel


def _grid_of(ss: StateSpace, timepts: Any, timepts_num: Any, method: str, names: dict[str, str]) -> _spec.Grid:
    n_points = None if timepts_num is None else _spec.count(timepts_num, names["timepts_num"], 2)
    if timepts is None or _spec.ndim(timepts, names["timepts"]) == 0:
        tfinal = None if timepts is None else _spec.positive(timepts, names["timepts"])
        return default_grid(ss, tfinal, n_points, method)
    return _spec.grid(timepts, None, None, (names["timepts"], "t_end", "dt"))


def step_response(sysdata: Any, timepts: Any = None, initial_state: Any = 0.0, input_indices: Any = None,
                  output_indices: Any = None, timepts_num: int | None = None, transpose: bool = False,
                  return_states: bool = False, squeeze: bool | None = None, params: Any = None, *,
                  method: str = "rk4", unstable: str = "warn", threads: int | None = None,
                  max_memory: int | None = None, **kwargs: Any) -> Any:
    """Step responses from each chosen input, with python-control's call.

    Accepts the call of ``control.step_response`` (and its aliases ``T``, ``X0``,
    ``input``, ``output``, ``return_x``, ``T_num``); one engine run per stepped input.

    Parameters
    ----------
    sysdata : StateSpace, ClosedLoop, python-control/scipy system, or a list of them
        The system(s); a list gives a list of responses on one common grid.
    timepts : array_like or float, optional
        Time vector (uniform from 0), or the final time; if a final time or nothing
        is given, the grid follows :func:`wingrs.simulate.timeresp.default_grid`.
    initial_state : array_like or float, optional
        Initial state of every trace (default 0).
    input_indices : int, str or sequence, optional
        Inputs to step (default: each input, one trace each).
    output_indices : int, str or sequence, optional
        Outputs to report (default: all).
    timepts_num : int, optional
        Number of time points when ``timepts`` is a final time or None.
    transpose : bool, optional
        Time first (MATLAB and scipy order).
    return_states : bool, optional
        Include the states when the result is unpacked as a tuple.
    squeeze : bool, optional
        python-control's rule: None squeezes a single-input, single-output response to (T,).
    params : dict, optional
        Parameters of nonlinear systems; must be None or empty (wingrs simulates linear systems).
    method : {"rk4", "zoh"}, optional
        Classic RK4 (default) or the exact zero-order-hold map (exact for a step).
    unstable : {"warn", "raise", "allow"}, optional
        What an unstable system gives before the batch (see :func:`wingrs.simulate`).
    threads : int, optional
        Worker threads (default: all cores).
    max_memory : int, optional
        Refuse (before allocating) more than this many bytes (default: ``WINGRS_MAX_MEMORY``, else half
        the available memory, at most 8 GiB).
    **kwargs
        python-control's aliases; anything else raises ``TypeError``.

    Returns
    -------
    TimeResponse or list of TimeResponse
        ``outputs`` (outputs, inputs, T), ``states`` (states, inputs, T), ``inputs``,
        squeezed like python-control's.
    """
    given = {"timepts": timepts, "initial_state": initial_state, "input_indices": input_indices,
             "output_indices": output_indices, "return_states": return_states, "timepts_num": timepts_num}
    names = _aliases(kwargs, given)
    if kwargs:
        raise TypeError(f"step_response() got unexpected keyword argument(s): {', '.join(sorted(kwargs))}")
    if params:
        raise InputError("`params` sets the parameters of nonlinear systems; wingrs simulates linear ones")
    method = _spec.choice(method, "method", METHODS)
    if isinstance(sysdata, (list, tuple)):
        systems = [_spec.system(s, "sysdata") for s in sysdata]
        grids = [_grid_of(s, given["timepts"], given["timepts_num"], method, names) for s in systems]
        t_end, n = max(g.t_end for g in grids), max(g.n_points for g in grids)
        automatic = given["timepts"] is None or _spec.ndim(given["timepts"], names["timepts"]) == 0
        # one grid for all: the longest final time with the most points (as python-control)
        call = {**given, "timepts": t_end, "timepts_num": n} if automatic else {**given, "timepts_num": None}
        return [step_response(s, **call, transpose=transpose, squeeze=squeeze, method=method,
                              unstable=unstable, threads=threads, max_memory=max_memory) for s in systems]
    ss = _spec.system(sysdata, "sysdata")
    g = _grid_of(ss, given["timepts"], given["timepts_num"], method, names)
    return _step(ss, g, given, names, method=method, unstable=unstable, threads=threads, max_memory=max_memory,
                 transpose=transpose, squeeze=squeeze)


def _step(ss: StateSpace, g: _spec.Grid, given: dict[str, Any], names: dict[str, str], *, method: str,
          unstable: str, threads: Any, max_memory: Any, transpose: Any, squeeze: Any) -> TimeResponse:
    unstable = _spec.choice(unstable, "unstable", UNSTABLE)
    mem = _spec.memory(max_memory)
    in_sel, out_sel = _one(given["input_indices"]), _one(given["output_indices"])
    ins = _spec.select(ss.inputs, in_sel, names["input_indices"], "input")
    outs = _spec.select(ss.outputs, out_sel, names["output_indices"], "output")
    if not ins or not outs:
        raise InputError("select at least one input and one output")
    if not isinstance(transpose, bool) or not isinstance(given["return_states"], bool):
        raise InputError("`transpose` and `return_states` must be True or False")
    n, p, q, k, t = ss.nstates, ss.ninputs, ss.noutputs, len(ins), g.n_points
    single_in = not isinstance(in_sel, (list, tuple)) and in_sel is not None
    u_rows = 1 if single_in else p
    mem.check(8 * t * (k * (len(outs) + n + u_rows) + 1), f"step responses of {k} inputs x {len(outs)} outputs "
              f"x {t} samples (with {n} states)", "or pass fewer time points")
    x0 = _drive.initial_state(ss, given["initial_state"], k, mem, names["initial_state"])
    drive = _drive.Drive([(j, 1.0, 0, r) for r, j in enumerate(ins)], x0=x0)
    channels = outs + [q + i for i in range(n)]
    spec = _drive.engine_spec(ss, g, k, drive, seed=0, first_run=0, method=method, bound=None,
                             threads=_spec.threads(threads), trajectory=(channels, 1),
                             extra=(np.eye(n), np.zeros((n, p))))
    an, stab = analyse(spec, method, g.dt, unstable, stacklevel=4)
    data, div, status = run_with_progress(_core.run_trajectories, spec, an, None)
    warn_flagged(status, div, stacklevel=4)
    arr = np.transpose(data, (1, 0, 2))  # (signals, traces, T)
    u = np.zeros((u_rows, k, t))
    for r, j in enumerate(ins):
        u[0 if single_in else j, r, :] = 1.0
    issiso = (p == 1 and q == 1) or (single_in and out_sel is not None and not isinstance(out_sel, (list, tuple)))
    return TimeResponse(
        g.times(), arr[:len(outs)], arr[len(outs):], u, issiso=issiso, output_labels=[ss.outputs[i] for i in outs],
        state_labels=ss.states, input_labels=[ss.inputs[ins[0]]] if single_in else ss.inputs,
        trace_labels=[f"From {ss.inputs[j]}" for j in ins], trace_types=["step"] * k,
        trace_keys=[ss.inputs[j] for j in ins], plot_inputs=False, squeeze=squeeze, transpose=transpose,
        return_x=given["return_states"], title="Step response", status=status, diverged_at=div, stability=stab)
