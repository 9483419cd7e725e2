"""What a simulation returns.

Holds :class:`RunStatus` (why a run stopped), :class:`Mode` and :class:`Stability`
(what the engine knew about the system before the batch), :class:`TimeResponse`
(trajectories, shaped and squeezed like ``control.TimeResponseData``, with
``.plot()`` and ``.to_pandas()``) and :class:`SummaryResult` (per-run summaries).
python-control is imported only when a result is converted or plotted.
"""

from __future__ import annotations

import copy
import enum
import math
import numbers
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..errors import InputError
from ..verdict import Mode

__all__ = ["RunStatus", "Mode", "Stability", "TimeResponse", "SummaryResult"]


class RunStatus(enum.IntEnum):
    """Why a run stopped early (like ``solve_ivp``'s ``status``, DifferentialEquations.jl's ``retcode``)."""

    #: The run reached the end of the grid.
    SUCCESS = 0
    #: An unstable mode grew beyond ``Stability.growth_factor`` times its scale at the start.
    UNSTABLE_GROWTH = 1
    #: The state left the bound derived from the system and the input (or ``divergence_bound``).
    BOUND_EXCEEDED = 2
    #: A state or a kept value became NaN or infinite.
    NON_FINITE = 3

    @property
    def message(self) -> str:
        """What the status means, in words."""
        return _MESSAGES[self]


_MESSAGES = {
    RunStatus.SUCCESS: "reached the end of the grid",
    RunStatus.UNSTABLE_GROWTH: "an unstable mode grew beyond its bound",
    RunStatus.BOUND_EXCEEDED: "the state left its bound",
    RunStatus.NON_FINITE: "a value became NaN or infinite",
}


def _same(a: Any, b: Any) -> bool:
    """Equality that compares arrays element by element (NaN equal to NaN) and containers item by item."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a_arr, b_arr = np.asarray(a), np.asarray(b)
        if a_arr.shape != b_arr.shape or a_arr.dtype.kind != b_arr.dtype.kind:
            return False
        nan_ok = a_arr.dtype.kind in "fc"
        return bool(np.array_equal(a_arr, b_arr, equal_nan=nan_ok))
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


def _same_fields(a: object, b: object) -> bool:
    return type(a) is type(b) and _same(vars(a), vars(b))


@dataclass(frozen=True)
class Stability:
    """What the engine knew about the system before the batch ran.

    Attributes
    ----------
    method : str
        ``"rk4"`` or ``"zoh"``.
    dt : float
        Step in seconds.
    eigenvalues : ndarray
        Eigenvalues of A.
    multipliers : ndarray
        ``|mu|`` per eigenvalue (RK4: ``|R(lambda dt)|``, ZOH: ``|e^{lambda dt}|``).
    spectral_radius : float
        Spectral radius of the one-step map, ``max |mu|``.
    unstable_modes, marginal_modes : tuple of Mode
        Modes with ``Re lambda > tolerance |lambda|`` and ``|Re lambda| <= tolerance |lambda|``
        (one per complex pair); a mode of modulus at most ``tolerance`` times the largest counts
        as at the origin, so marginal: the rule of :mod:`wingrs.verdict`.
    tolerance : float
        :data:`wingrs.stability.AXIS_TOL`, relative to each mode's modulus.
    guard : str
        The divergence test the runs had: ``"derived"`` (bounds from the system and the input),
        ``"fixed"`` (``divergence_bound``) or ``"finite only"`` (marginal systems, no states).
    growth_factor : float
        The factor beyond its natural scale at which a run is flagged.
    """

    def __eq__(self, other: object) -> bool:
        """Equal when every field is (arrays element by element, NaN equal to NaN)."""
        if type(other) is not type(self):
            return NotImplemented
        return _same_fields(self, other)

    __hash__ = None  # type: ignore[assignment]  # holds arrays

    method: str
    dt: float
    eigenvalues: np.ndarray
    multipliers: np.ndarray
    spectral_radius: float
    unstable_modes: tuple[Mode, ...]
    marginal_modes: tuple[Mode, ...]
    tolerance: float
    guard: str
    growth_factor: float

    @classmethod
    def from_core(cls, an: Any, method: str, dt: float) -> Stability:
        """From the engine's analysis (``wingrs._core.Analysis``)."""
        eig = np.asarray(an.eigenvalues)
        mult = np.asarray(an.multipliers)

        def modes(idx: list[int]) -> tuple[Mode, ...]:
            return tuple(Mode(complex(eig[i]), float(mult[i])) for i in idx)

        return cls(method, float(dt), eig, mult, float(an.spectral_radius), modes(an.unstable),
                   modes(an.marginal), float(an.tolerance), str(an.guard), float(an.growth_factor))

    @property
    def stable(self) -> bool:
        """Every mode is clearly left of the imaginary axis (none unstable or marginal)."""
        return not self.unstable_modes and not self.marginal_modes

    @property
    def unstable(self) -> bool:
        """Some mode has ``Re lambda > tolerance |lambda|``."""
        return bool(self.unstable_modes)

    def describe(self) -> str:
        """The record in words."""
        if self.unstable_modes:
            head = f"unstable: {len(self.unstable_modes)} unstable mode(s): " + "; ".join(
                str(m) for m in self.unstable_modes)
        elif self.marginal_modes:
            head = f"marginally stable: {len(self.marginal_modes)} mode(s) on the imaginary axis: " + "; ".join(
                str(m) for m in self.marginal_modes)
        else:
            head = "stable"
        return (f"{head}; spectral radius of the one-step map ({self.method}, dt = {self.dt:g} s) "
                f"{self.spectral_radius:.12g}; divergence test: {self.guard}")


class _Runs:
    """Per-run flags shared by both result types."""

    def __eq__(self, other: object) -> bool:
        """Equal when every field is (arrays element by element, NaN equal to NaN)."""
        if type(other) is not type(self):
            return NotImplemented
        return _same_fields(self, other)

    __hash__ = None  # type: ignore[assignment]  # holds arrays

    status: np.ndarray
    diverged_at: np.ndarray
    stability: Stability | None

    @property
    def diverged(self) -> np.ndarray:
        """Boolean mask of the runs that were flagged and stopped."""
        return np.asarray(self.status) != RunStatus.SUCCESS

    @property
    def success(self) -> bool:
        """True when no run was flagged."""
        return not bool(np.any(self.diverged))

    def run_message(self, run: int) -> str:
        """Why run ``run`` stopped (or that it did not).

        Parameters
        ----------
        run : int
            Run index in this result.
        """
        st = RunStatus(int(self.status[run]))
        if st == RunStatus.SUCCESS:
            return st.message
        return f"{st.message} at t = {float(self.diverged_at[run]):.6g} s"


def _label_index(labels: Sequence[str], key: str | int, what: str) -> int:
    if isinstance(key, numbers.Integral) and not isinstance(key, bool):
        if not 0 <= int(key) < len(labels):
            raise InputError(f"{what} index {key} out of range (0..{len(labels) - 1})")
        return int(key)
    try:
        return list(labels).index(key)  # type: ignore[arg-type]
    except ValueError:
        raise InputError(f"no {what} named {key!r}; available: {list(labels)}") from None


def _squeeze(sig: np.ndarray, issiso: bool, squeeze: bool | None, transpose: bool) -> np.ndarray:
    """python-control's squeeze and transpose rules for a time response signal."""
    if squeeze is None:
        # python-control's setting; a user who changed it has imported python-control, and its default is
        # None (importing python-control just to read that would cost about 2 s)
        control = sys.modules.get("control")
        squeeze = None if control is None else control.config.defaults["control.squeeze_time_response"]
    if squeeze is True:
        sig = np.squeeze(sig)
    elif squeeze is None and issiso:
        sig = sig[0][0] if sig.ndim == 3 else sig[0]
    if transpose:
        sig = np.transpose(sig, np.roll(range(sig.ndim), 1))
    return sig


class TimeResponse(_Runs):
    """Trajectories of a batch, shaped like ``control.TimeResponseData``.

    The raw data are ``t`` (T,), ``y`` (outputs, [traces,] T), ``x`` (states, [traces,]
    T) or None and ``u`` (inputs, [traces,] T) or None; a single run has no trace
    axis (like ``forced_response``), several runs (or the inputs of a step
    response) do. The properties ``time``, ``outputs``, ``states`` and ``inputs``
    apply python-control's squeeze rules and can be indexed by signal name.
    After a run is flagged its samples are NaN (see ``status``, ``diverged_at``).

    Parameters
    ----------
    time, outputs, states, inputs : ndarray
        Raw data (kept, not copied).
    issiso : bool
        One input, one output and at most one trace (squeeze=None then drops both axes).
    output_labels, state_labels, input_labels, trace_labels : list of str, optional
    squeeze : bool, optional
        python-control's rule (None: squeeze a SISO response).
    transpose : bool, optional
        Time first (MATLAB and scipy order).
    return_x : bool, optional
        Include the states when the result is unpacked as a tuple.
    title, sysname : str, optional
    trace_types : list of str, optional
    trace_keys : list of str, optional
        Names that index the trace axis of ``outputs`` and ``states`` (the stepped
        inputs of a step response; None for Monte Carlo runs, indexed by number).
    plot_inputs : bool, optional
        Whether ``plot`` draws the inputs (default: when they were kept).
    status : ndarray of uint8, optional
        :class:`RunStatus` per run.
    diverged_at : ndarray, optional
        Time at which each run was flagged (``inf`` if it was not).
    stability : Stability, optional
        What the engine knew about the system.
    """

    def __init__(self, time: np.ndarray, outputs: np.ndarray, states: np.ndarray | None = None,
                 inputs: np.ndarray | None = None, *, issiso: bool, output_labels: Sequence[str],
                 state_labels: Sequence[str] | None = None, input_labels: Sequence[str] | None = None,
                 trace_labels: Sequence[str] | None = None, squeeze: bool | None = None, transpose: bool = False,
                 return_x: bool = False, title: str | None = None, sysname: str | None = None,
                 trace_types: Sequence[str] | None = None, trace_keys: Sequence[str] | None = None,
                 plot_inputs: bool | None = None, status: np.ndarray | None = None,
                 diverged_at: np.ndarray | None = None, stability: Stability | None = None) -> None:
        if squeeze not in (None, True, False):
            raise InputError(f"`squeeze` must be None, True or False; got {squeeze!r}")
        self.t = time
        self.y = outputs
        self.x = states
        self.u = inputs
        self.ntraces = int(outputs.shape[1]) if outputs.ndim == 3 else 0
        self.noutputs = int(outputs.shape[0])
        self.nstates = 0 if states is None else int(states.shape[0])
        self.ninputs = 0 if inputs is None else int(inputs.shape[0])
        self.issiso = bool(issiso)
        self.output_labels = list(output_labels)
        self.state_labels = list(state_labels or [])
        self.input_labels = list(input_labels or [])
        self.trace_labels = list(trace_labels) if trace_labels is not None else None
        self.trace_types = list(trace_types) if trace_types is not None else None
        self.trace_keys = list(trace_keys) if trace_keys is not None else None
        self.plot_inputs = (inputs is not None) if plot_inputs is None else bool(plot_inputs)
        self.squeeze = squeeze
        self.transpose = transpose
        self.return_x = return_x
        self.title = title
        self.sysname = sysname
        runs = max(self.ntraces, 1)
        self.status = np.zeros(runs, np.uint8) if status is None else status
        self.diverged_at = np.full(runs, np.inf) if diverged_at is None else diverged_at
        self.stability = stability

    @property
    def message(self) -> str | None:
        """None when every run reached the end, else how many were flagged and why."""
        if self.success:
            return None
        bad = np.flatnonzero(self.diverged)
        return f"{bad.size} of {self.diverged.size} runs stopped; first: run {bad[0]}: {self.run_message(bad[0])}"

    def __call__(self, **kwargs: Any) -> TimeResponse:
        """A copy with other ``squeeze``, ``transpose`` or ``return_x`` settings.

        Parameters
        ----------
        **kwargs
            ``squeeze``, ``transpose``, ``return_x``; anything else raises ``TypeError``.
        """
        out = copy.copy(self)
        for key in ("squeeze", "transpose", "return_x"):
            if key in kwargs:
                setattr(out, key, kwargs.pop(key))
        if kwargs:
            raise TypeError(f"unrecognized keyword(s): {', '.join(sorted(kwargs))}")
        return out

    def _named(self, sig: np.ndarray, labels: list[str]) -> Any:
        from control.iosys import NamedSignal  # type: ignore[import-untyped]

        return NamedSignal(sig, labels, self.trace_keys)

    def channel(self, output: str | int, trace: str | int | None = None) -> np.ndarray:
        """The samples (T,) of one output in one trace, by name or index: a plain array, whatever the
        squeeze and transpose settings (``outputs[output, trace]`` without the named-signal wrapper).

        Parameters
        ----------
        output : str or int
            An output label or index.
        trace : str or int, optional
            A trace key (the stepped input of a step response) or index; may be omitted when there is
            no trace axis or a single trace.
        """
        i = _label_index(self.output_labels, output, "output")
        if self.y.ndim == 2:
            if trace not in (None, 0):
                raise InputError(f"this response has no trace axis; got trace {trace!r}")
            return self.y[i]
        if trace is None:
            if self.ntraces != 1:
                raise InputError(f"name a trace of the {self.ntraces}: `trace` is required")
            return self.y[i, 0]
        keys = self.trace_keys if self.trace_keys is not None else [str(k) for k in range(self.ntraces)]
        return self.y[i, _label_index(keys, trace, "trace")]

    @property
    def time(self) -> np.ndarray:
        """Sample times (T,)."""
        return self.t

    @property
    def outputs(self) -> Any:
        """Output samples after the squeeze rules, indexable by output (and trace) name."""
        return self._named(_squeeze(self.y, self.issiso, self.squeeze, self.transpose), self.output_labels)

    @property
    def states(self) -> Any:
        """State samples (None unless kept), indexable by state name."""
        if self.x is None:
            return None
        x = _squeeze(self.x, False, self.squeeze, self.transpose)
        if self.issiso and self.ntraces == 1 and x.ndim == 3 and self.squeeze is not False:
            x = x[:, 0, :]
        return self._named(x, self.state_labels)

    @property
    def inputs(self) -> Any:
        """Input samples (None unless kept), indexable by input name."""
        if self.u is None:
            return None
        return self._named(_squeeze(self.u, self.issiso, self.squeeze, self.transpose), self.input_labels)

    def __iter__(self) -> Any:
        return iter((self.time, self.outputs, self.states) if self.return_x else (self.time, self.outputs))

    def __getitem__(self, index: int) -> Any:
        return (self.time, self.outputs, self.states)[index]

    def __len__(self) -> int:
        return 3 if self.return_x else 2

    def to_control(self) -> Any:
        """The same data as a ``control.TimeResponseData`` (copies the arrays)."""
        import control

        return control.TimeResponseData(
            self.t, self.y, self.x, self.u, issiso=self.issiso, output_labels=self.output_labels,
            state_labels=self.state_labels or None, input_labels=self.input_labels or None,
            trace_labels=self.trace_labels, trace_types=self.trace_types, title=self.title,
            sysname=self.sysname, transpose=self.transpose, return_x=self.return_x, squeeze=self.squeeze,
            multi_trace=self.ntraces > 0, plot_inputs=self.plot_inputs, success=self.success,
            message=self.message)

    def to_pandas(self) -> Any:
        """A pandas DataFrame: columns ``time`` (and ``trace``), then inputs, outputs and states."""
        return self.to_control().to_pandas()

    def plot(self, *args: Any, **kwargs: Any) -> Any:
        """Plot with python-control's ``time_response_plot``.

        Parameters
        ----------
        *args, **kwargs
            Passed to ``control.time_response_plot``.

        Returns
        -------
        control.ControlPlot
        """
        return self.to_control().plot(*args, **kwargs)


@dataclass(frozen=True)
class SummaryResult(_Runs):
    """Per-run summaries of a batch (memory proportional to the number of runs).

    Attributes
    ----------
    energy : ndarray, shape (runs,)
        ``integral of sum_c z_c(t)^2 dt`` over the energy outputs.
    rms, peak : ndarray, shape (runs, stats)
        RMS and largest absolute value of each statistics output over the samples.
    final_state : ndarray, shape (runs, n)
        State at the end (for a flagged run: its last state before the stop).
    diverged_at : ndarray, shape (runs,)
        Time at which each run was flagged (``inf`` if it was not).
    status : ndarray of uint8, shape (runs,)
        :class:`RunStatus` per run.
    energy_labels, stat_labels : list of str
        Names of the outputs used.
    t_end : float
        Horizon in seconds.
    rule : str
        Energy quadrature rule.
    energy_time : ndarray, shape (K,)
        Times of the energy trace in seconds (empty without ``energy_interval``).
    energy_trace : ndarray, shape (runs, K)
        Cumulative energy ``E(t)`` at ``energy_time``.
    stability : Stability
        What the engine knew about the system before the batch.
    energy_groups : dict
        The further energies asked for with ``energy_groups=``: name -> (energy (runs,), energy trace
        (runs, K), output labels); :meth:`group` gives one as a result of its own.
    """

    def __eq__(self, other: object) -> bool:
        """Equal when every field is (arrays element by element, NaN equal to NaN)."""
        if type(other) is not type(self):
            return NotImplemented
        return _same_fields(self, other)

    __hash__ = None  # holds arrays

    energy: np.ndarray
    rms: np.ndarray
    peak: np.ndarray
    final_state: np.ndarray
    diverged_at: np.ndarray
    status: np.ndarray
    energy_labels: list[str]
    stat_labels: list[str]
    t_end: float
    rule: str
    energy_time: np.ndarray = field(default_factory=lambda: np.zeros(0))
    energy_trace: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    stability: Stability | None = None
    energy_groups: dict[str, tuple[np.ndarray, np.ndarray, list[str]]] = field(default_factory=dict)

    def group(self, name: str) -> SummaryResult:
        """The result with the energy of group ``name`` as its energy (the same runs, RMS and peaks).

        Parameters
        ----------
        name : str
            A name given in ``energy_groups``.

        Returns
        -------
        SummaryResult
            Equal to the result of the same batch with ``energy`` set to the group's outputs.
        """
        if name not in self.energy_groups:
            raise InputError(f"no energy group named {name!r}; available: {sorted(self.energy_groups)}")
        energy, trace, labels = self.energy_groups[name]
        return replace(self, energy=energy, energy_trace=trace, energy_labels=list(labels), energy_groups={})

    def energy_band(self, level: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean cumulative energy over the runs that were not flagged, with a confidence band.

        Parameters
        ----------
        level : float, optional
            Confidence level of the band (normal approximation of the mean).

        Returns
        -------
        mean, low, high : ndarray, shape (K,)
        """
        from scipy.special import ndtri  # the normal quantile (scipy.stats.norm.ppf, without importing stats)

        if self.energy_trace.size == 0:
            raise InputError("no energy trace: simulate with energy_interval=<seconds>")
        if not 0 < level < 1:
            raise InputError(f"`level` must be in (0, 1); got {level}")
        tr = self.energy_trace[~self.diverged]
        if tr.shape[0] == 0:
            raise InputError("every run diverged; there is no energy to average")
        mean = tr.mean(axis=0)
        if tr.shape[0] == 1:
            return mean, np.full_like(mean, -np.inf), np.full_like(mean, np.inf)
        half = ndtri(0.5 + level / 2) * tr.std(axis=0, ddof=1) / np.sqrt(tr.shape[0])
        return mean, mean - half, mean + half

    @property
    def runs(self) -> int:
        """Number of runs."""
        return int(self.energy.shape[0])

    def mean_energy(self, level: float = 0.95) -> tuple[float, float]:
        """Mean energy over the runs that were not flagged, and the half-width of its
        normal-approximation confidence interval at ``level``.

        Parameters
        ----------
        level : float, optional
            Confidence level in (0, 1).

        Returns
        -------
        mean, half_width : float
        """
        from scipy.special import ndtri  # the normal quantile (scipy.stats.norm.ppf, without importing stats)

        if not 0 < level < 1:
            raise InputError(f"`level` must be in (0, 1); got {level}")
        ok = ~self.diverged
        if not np.any(ok):
            raise InputError("every run diverged; there is no energy to average")
        e = self.energy[ok]
        se = e.std(ddof=1) / math.sqrt(e.size) if e.size > 1 else math.inf
        return float(e.mean()), float(ndtri(0.5 + level / 2) * se)

    def stat(self, name: str | int, kind: str = "rms") -> np.ndarray:
        """RMS or peak of one statistics output, shape (runs,).

        Parameters
        ----------
        name : str or int
            Statistics output.
        kind : {"rms", "peak"}, optional
            Which statistic.
        """
        arr = {"rms": self.rms, "peak": self.peak}.get(kind)
        if arr is None:
            raise InputError(f"`kind` must be 'rms' or 'peak'; got {kind!r}")
        return arr[:, _label_index(self.stat_labels, name, "statistics output")]
