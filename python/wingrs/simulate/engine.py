"""Engine calls: batches that keep trajectories or summaries, the one-step map,
and what the engine runs on.

Holds :func:`simulate`, :func:`simulate_summary`, :func:`step_map`,
:func:`engine_info`, and the policy around a batch: before it, the stability
record and the ``unstable`` choice (warn, raise, allow); after it, a warning
for flagged runs. Arguments are checked in :mod:`wingrs.simulate._spec`.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Mapping
from typing import Any, Literal, cast

import numpy as np

from .. import _core
from .._validation import check_kwargs
from ..errors import InputError, SimulationWarning, StepSizeError, UnstableSystemError
from ..lti import StateSpace
from . import _drive, _spec
from .results import RunStatus, Stability, SummaryResult, TimeResponse
from .signals import Step, WhiteNoise

__all__ = ["simulate", "simulate_summary", "step_map", "engine_info"]

UNSTABLE = ("warn", "raise", "allow")
METHODS = ("rk4", "zoh")
RULES = ("trapezoid", "rectangle")


def analyse(spec: _core.EngineSpec, method: str, dt: float, unstable: str, stacklevel: int = 3
            ) -> tuple[_core.Analysis, Stability]:
    """Check the step, compute the stability record and apply the ``unstable`` policy."""
    an = _core.analyse(spec)
    stab = Stability.from_core(an, method, dt)
    if stab.unstable and unstable != "allow":
        modes = "; ".join(str(m) for m in stab.unstable_modes)
        msg = (f"the system is unstable: {len(stab.unstable_modes)} unstable mode(s): {modes}. Runs are flagged "
               f"and stopped when an unstable mode grows {stab.growth_factor:g} times beyond its scale at the start "
               "(see result.status); pass unstable='allow' to silence this warning or 'raise' to refuse")
        if unstable == "raise":
            raise UnstableSystemError(msg)
        warnings.warn(msg, SimulationWarning, stacklevel=stacklevel)
    return an, stab


def warn_flagged(status: np.ndarray, at: np.ndarray, stacklevel: int = 3) -> None:
    """A warning naming how many runs were flagged, when and why."""
    bad = np.flatnonzero(status)
    if bad.size:
        first = bad[np.argmin(at[bad])]
        why = RunStatus(int(status[first])).message
        warnings.warn(f"{bad.size} of {status.size} runs diverged (first at t = {at[first]:.6g} s: {why}); "
                      "their results stop at that time (see result.status and result.diverged_at)",
                      SimulationWarning, stacklevel=stacklevel)


def drive(ss: StateSpace, g: _spec.Grid, runs: int, mem: _spec.Memory, steps: Any, inputs: Any, noise: Any,
          initial_state: Any) -> _drive.Drive:
    """Steps, input arrays, noise and initial states, checked."""
    st = _drive.steps(ss, steps, g)
    arr, constant = _drive.inputs(ss, inputs, runs, g, mem)
    std, hold = _drive.noise(ss, noise, g)
    x0 = _drive.initial_state(ss, initial_state, runs, mem)
    return _drive.Drive(st + constant, arr, std, hold, x0)


def _flag(x: Any, name: str) -> bool:
    if not isinstance(x, (bool, np.bool_)):
        raise InputError(f"`{name}` must be True or False; got {x!r}")
    return bool(x)


def common(sys: Any, timepts: Any, t_end: Any, dt: Any, runs: Any, max_memory: Any, method: Any, unstable: Any
           ) -> tuple[StateSpace, _spec.Grid, int, _spec.Memory, str, str]:
    """The arguments every batch call checks: system, grid, runs, memory limit, method, policy."""
    return (_spec.system(sys), _spec.grid(timepts, t_end, dt), _spec.count(runs, "runs", 1), _spec.memory(max_memory),
            _spec.choice(method, "method", METHODS), _spec.choice(unstable, "unstable", UNSTABLE))


def run_with_progress(fn: Any, spec: _core.EngineSpec, an: _core.Analysis, progress: Any) -> Any:
    """Call an engine batch function with a progress callback (tqdm bar closed after)."""
    cb, bar = _spec.progress_callback(progress, "simulate")
    try:
        return fn(spec, an, cb)
    finally:
        if bar is not None:
            bar.close()


def simulate(sys: Any, timepts: Any = None, inputs: Any = None, initial_state: Any = None, *,
             t_end: float | None = None, dt: float | None = None, runs: int = 1, steps: Iterable[Step] = (),
             noise: WhiteNoise | None = None, seed: int = 0, first_run: int = 0, method: str = "rk4",
             output_indices: Any = None, decimate: int = 1, return_states: bool = False,
             return_inputs: bool = False, squeeze: bool | None = None, unstable: str = "warn",
             divergence_bound: float | None = None, threads: int | None = None, progress: Any = None,
             max_memory: int | None = None, **kwargs: Any) -> TimeResponse:
    """Simulate a batch of runs and keep their trajectories.

    The time grid is ``timepts`` (uniform from 0) or ``t_end`` and ``dt``, exactly
    one of the two forms; inputs are held over each step (``t_k <= t < t_{k+1}``)
    and integrated with RK4 (or the exact zero-order-hold map).

    Parameters
    ----------
    sys : StateSpace, ClosedLoop or python-control/scipy state-space system
        The system ``x' = A x + B w``, ``z = C x + D w``.
    timepts : array_like, optional
        Sample times ``k dt``, ``k = 0 .. N`` (uniform, from 0, to 1e-9 relative).
    inputs : array_like or float, optional
        Input samples as python-control shapes them: a scalar (held on every input),
        ``(T,)`` for one input, ``(ninputs, T)`` for every run, or ``(ninputs, runs, T)``
        per run (``(runs, T)`` for one input); ``T = len(timepts)``. A C-contiguous
        float64 array is used in place, without a copy.
    initial_state : array_like or float, optional
        ``(nstates,)`` (or a scalar) for every run, or ``(nstates, runs)`` per run; zero by default.
    t_end : float, optional
        Horizon in seconds, a whole multiple of ``dt`` (instead of ``timepts``).
    dt : float, optional
        Fixed step in seconds (with ``t_end``).
    runs : int, optional
        Number of runs (traces).
    steps : iterable of Step, optional
        Step inputs, the same in every run.
    noise : WhiteNoise, optional
        Random disturbances generated in the engine (hold in seconds).
    seed : int, optional
        Seed of the random streams, in [0, 2**64 - 1].
    first_run : int, optional
        Global index of the first run: runs ``first_run ..`` draw the same noise
        whether simulated in one call or several.
    method : {"rk4", "zoh"}, optional
        Classic RK4 (default) or the exact zero-order-hold map.
    output_indices : int, str or sequence, optional
        Outputs to keep (default: all).
    decimate : int, optional
        Keep every ``decimate``-th sample (starting at t = 0).
    return_states : bool, optional
        Also keep the states (``result.states``; included when the result is unpacked).
    return_inputs : bool, optional
        Also keep the inputs each run received, noise included (``result.inputs``).
    squeeze : bool, optional
        python-control's rule: None squeezes a single-input, single-output, single-run result.
    unstable : {"warn", "raise", "allow"}, optional
        An unstable system gives a ``SimulationWarning`` naming its unstable modes
        ("warn"), an ``UnstableSystemError`` ("raise"), or nothing ("allow"); the
        result records it in ``stability`` either way.
    divergence_bound : float, optional
        A fixed bound on the 1-norm of the state instead of the bounds derived from
        the system and the input (see Notes).
    threads : int, optional
        Worker threads (default: all cores).
    progress : bool or callable, optional
        ``True`` for a tqdm bar, or ``callable(done, total)`` in run-steps.
    max_memory : int, optional
        Refuse (before allocating) more than this many bytes (default: ``WINGRS_MAX_MEMORY``, else half
        the available memory, at most 8 GiB).
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    TimeResponse
        ``time``, ``outputs`` (outputs, [runs,] T), ``states``, ``inputs``, per-run
        ``status`` and ``diverged_at``, and the ``stability`` record.

    Notes
    -----
    A run is flagged and stopped when a value becomes non-finite, when the state
    of a stable system leaves a bound derived from the discrete Lyapunov
    equation, the initial state and the input, or when an unstable mode grows
    1000 times beyond its scale at the start (see ``wingrs.simulate.results.RunStatus``).

    Examples
    --------
    >>> import wingrs
    >>> ss = wingrs.thesis.wing().state_space(0.0)
    >>> res = wingrs.simulate(ss, t_end=1.0, dt=1e-3, steps=[wingrs.Step("f[0]")])
    >>> res.outputs.shape
    (2, 1001)
    """
    check_kwargs("simulate", kwargs)
    ss, g, runs, mem, method, unstable = common(sys, timepts, t_end, dt, runs, max_memory, method, unstable)
    dec = _spec.count(decimate, "decimate", 1)
    keep_x, keep_u = _flag(return_states, "return_states"), _flag(return_inputs, "return_inputs")
    outs = _spec.select(ss.outputs, output_indices, "output_indices", "output")
    _spec.check_progress(progress)
    if not outs and not keep_x and not keep_u:
        raise InputError("nothing to keep: `output_indices` selects no output")
    n, p, q = ss.nstates, ss.ninputs, ss.noutputs
    channels = outs + ([q + i for i in range(n)] if keep_x else [])
    channels += [q + n * keep_x + j for j in range(p)] if keep_u else []
    n_times = g.n_steps // dec + 1
    mem.check(8 * n_times * (runs * len(channels) + 1),
              f"keeping {runs} runs x {len(channels)} signals x {n_times} samples",
              "or use summary mode (simulate_summary), fewer runs per call (first_run), fewer outputs or decimate")
    dr = drive(ss, g, runs, mem, steps, inputs, noise, initial_state)
    extra_c = [np.eye(n)] if keep_x else []
    extra_d = [np.zeros((n, p))] if keep_x else []
    if keep_u:
        extra_c.append(np.zeros((p, n)))
        extra_d.append(np.eye(p))
    extra = (np.vstack(extra_c), np.vstack(extra_d)) if extra_c else None
    spec = _drive.engine_spec(ss, g, runs, dr, seed=_spec.seed(seed), first_run=_spec.first_run(first_run, runs),
                             method=method, bound=_spec.divergence_bound(divergence_bound),
                             threads=_spec.threads(threads), trajectory=(channels, dec), extra=extra)
    an, stab = analyse(spec, method, g.dt, unstable)
    data, div, status = run_with_progress(_core.run_trajectories, spec, an, progress)
    warn_flagged(status, div)
    arr = np.transpose(data, (1, 0, 2))  # (signals, runs, T): python-control order, a view
    if runs == 1:
        arr = arr[:, 0, :]
    k = len(outs)
    return TimeResponse(
        g.times(dec), arr[:k], arr[k:k + n] if keep_x else None, arr[k + n * keep_x:] if keep_u else None,
        issiso=(p == 1 and k == 1 and runs == 1), output_labels=[ss.outputs[i] for i in outs],
        state_labels=ss.states, input_labels=ss.inputs, squeeze=squeeze, return_x=keep_x,
        title=f"simulation, {runs} run(s)", status=status, diverged_at=div, stability=stab)


def _trace_every(interval: Any, g: _spec.Grid) -> int:
    if interval is None:
        return 0
    iv = _spec.positive(interval, "energy_interval")
    k = round(iv / g.dt)
    if k < 1 or abs(k * g.dt - iv) > _spec.GRID_RTOL * iv:
        raise StepSizeError(f"`energy_interval` = {iv} s is not a whole multiple of dt = {g.dt} s")
    if k > g.n_steps:
        raise InputError(f"`energy_interval` = {iv} s is longer than the horizon ({g.t_end} s)")
    return int(k)


def simulate_summary(sys: Any, timepts: Any = None, inputs: Any = None, initial_state: Any = None, *,
                     t_end: float | None = None, dt: float | None = None, runs: int = 1,
                     steps: Iterable[Step] = (), noise: WhiteNoise | None = None, seed: int = 0,
                     first_run: int = 0, method: str = "rk4", energy: Any = None, stats: Any = None,
                     rule: str = "trapezoid", energy_interval: float | None = None, unstable: str = "warn",
                     divergence_bound: float | None = None, threads: int | None = None, progress: Any = None,
                     max_memory: int | None = None, energy_groups: Mapping[str, Any] | None = None,
                     **kwargs: Any) -> SummaryResult:
    """Simulate a batch of runs keeping only per-run summaries.

    Memory is proportional to the number of runs, not to runs x steps. The time
    grid, inputs and initial states are given as in :func:`simulate`.

    Parameters
    ----------
    sys : StateSpace, ClosedLoop or python-control/scipy state-space system
        The system.
    timepts : array_like, optional
        Sample times ``k dt`` (uniform, from 0), instead of ``t_end`` and ``dt``.
    inputs : array_like or float, optional
        Input samples, as in :func:`simulate`.
    initial_state : array_like or float, optional
        ``(nstates,)`` or ``(nstates, runs)``.
    t_end : float, optional
        Horizon in seconds, a whole multiple of ``dt``.
    dt : float, optional
        Fixed step in seconds.
    runs : int, optional
        Number of runs.
    steps : iterable of Step, optional
        Step inputs, the same in every run.
    noise : WhiteNoise, optional
        Random disturbances generated in the engine.
    seed : int, optional
        Seed of the random streams.
    first_run : int, optional
        Global index of the first run.
    method : {"rk4", "zoh"}, optional
        Integration method.
    energy : int, str or sequence, optional
        Outputs whose squares are integrated (default: all).
    stats : int, str or sequence, optional
        Outputs whose RMS and peak are kept (default: the energy outputs).
    rule : {"trapezoid", "rectangle"}, optional
        Energy quadrature: ``"trapezoid"`` is the step-consistent trapezoid
        ``dt/2 (|C x_k + D w_k|^2 + |C x_{k+1} + D w_k|^2)`` per step (both ends with
        the input held on that step); ``"rectangle"`` is ``dt |C x_k + D w_k|^2``.
    energy_interval : float, optional
        Also keep the cumulative energy every this many seconds (a whole multiple of ``dt``).
    unstable : {"warn", "raise", "allow"}, optional
        What an unstable system gives before the batch (see :func:`simulate`).
    divergence_bound : float, optional
        A fixed bound on the 1-norm of the state instead of the derived bounds.
    threads : int, optional
        Worker threads (default: all cores).
    progress : bool or callable, optional
        ``True`` for a tqdm bar, or ``callable(done, total)``.
    max_memory : int, optional
        Refuse (before allocating) more than this many bytes (default: ``WINGRS_MAX_MEMORY``, else half
        the available memory, at most 8 GiB); split larger batches with ``first_run``.
    energy_groups : mapping of str to outputs, optional
        Further energies of other outputs from the same runs (name -> outputs, as ``energy``): each is
        what a batch with ``energy`` set to its outputs gives, bit for bit, without simulating again
        (``result.group(name)``).
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    SummaryResult
    """
    check_kwargs("simulate_summary", kwargs)
    ss, g, runs, mem, method, unstable = common(sys, timepts, t_end, dt, runs, max_memory, method, unstable)
    rule = _spec.choice(rule, "rule", RULES)
    e = _spec.select(ss.outputs, energy, "energy", "output")
    s = e if stats is None else _spec.select(ss.outputs, stats, "stats", "output")
    groups = _groups(ss, energy_groups)
    every = _trace_every(energy_interval, g)
    n_trace = g.n_steps // every + 1 if every else 0
    ng = 1 + len(groups)
    mem.check(8 * runs * (3 + ng + 2 * len(s) + ss.nstates + ng * n_trace) + 8 * n_trace,
              f"the summaries of {runs} runs ({n_trace} energy-trace points each)",
              "or split the batch into calls with first_run (the results are the same)"
              + (" or take a longer energy_interval" if n_trace else ""))
    _spec.check_progress(progress)
    dr = drive(ss, g, runs, mem, steps, inputs, noise, initial_state)
    spec = _drive.engine_spec(ss, g, runs, dr, seed=_spec.seed(seed), first_run=_spec.first_run(first_run, runs),
                             method=method, bound=_spec.divergence_bound(divergence_bound),
                             threads=_spec.threads(threads), summary=([e, *groups.values()], s, rule, every))
    an, stab = analyse(spec, method, g.dt, unstable)
    energy_, rms, peak, final, div, status, trace = run_with_progress(_core.run_summary, spec, an, progress)
    warn_flagged(status, div)
    t_trace = g.times(every) if every else np.zeros(0)
    named = {name: (np.ascontiguousarray(energy_[:, k]), np.ascontiguousarray(trace[:, k]),
                    [ss.outputs[i] for i in idx]) for k, (name, idx) in enumerate(groups.items(), start=1)}
    return SummaryResult(np.ascontiguousarray(energy_[:, 0]), rms, peak, final, div, status,
                         [ss.outputs[i] for i in e], [ss.outputs[i] for i in s], g.t_end, rule, t_trace,
                         np.ascontiguousarray(trace[:, 0]), stab, named)


def _groups(ss: StateSpace, energy_groups: Mapping[str, Any] | None) -> dict[str, list[int]]:
    """The further energy groups: name -> output indices (each named group has at least one output)."""
    if energy_groups is None:
        return {}
    if not isinstance(energy_groups, Mapping):
        raise InputError(f"`energy_groups` must be a mapping of names to outputs; got {type(energy_groups).__name__}")
    out: dict[str, list[int]] = {}
    for name, outputs in energy_groups.items():
        if not isinstance(name, str) or not name:
            raise InputError(f"`energy_groups` names must be non-empty strings; got {name!r}")
        idx = _spec.select(ss.outputs, outputs, f"energy_groups[{name!r}]", "output")
        if not idx:
            raise InputError(f"`energy_groups[{name!r}]` names no output")
        out[name] = idx
    return out


def step_map(sys: Any, dt: float, method: str = "rk4") -> tuple[np.ndarray, np.ndarray]:
    """The one-step map ``x+ = Phi x + Gamma w`` the engine applies.

    Parameters
    ----------
    sys : StateSpace or compatible
        The system.
    dt : float
        Step in seconds (checked as the engine checks it: RK4 must keep every mode's character).
    method : {"rk4", "zoh"}, optional
        RK4: ``Phi = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24``,
        ``Gamma = h (I + hA/2 + (hA)^2/6 + (hA)^3/24) B`` (the four stages of RK4
        expanded for a held input); ZOH: ``Phi = e^{hA}``.

    Returns
    -------
    Phi, Gamma : ndarray
    """
    ss = _spec.system(sys)
    method = _spec.choice(method, "method", METHODS)
    h = _spec.positive(dt, "dt", StepSizeError)
    return _core.step_map(np.ascontiguousarray(ss.A), np.ascontiguousarray(ss.B), h, cast(Literal["rk4", "zoh"],
                                                                                          method))


def engine_info() -> dict[str, Any]:
    """The engine's instruction set, lanes (runs per SIMD group) and default thread count.

    ``WINGRS_PORTABLE=1`` in the environment (read once, at the first simulation)
    forces the portable kernel and noise generator.
    """
    isa, lanes, threads = _core.engine_info()
    return {"isa": isa, "lanes": lanes, "threads": threads}
