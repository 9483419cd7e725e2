"""Argument checking for the engine, in one place.

Every argument of a simulation is checked here once, with a message that names
it as the user passed it, and the checked values become one typed object,
``wingrs._core.EngineSpec``, that the Rust engine trusts (it does not check
them again).

Holds: strict scalar checks (counts, seeds, times, choices), memory limits,
the time-grid rule (:class:`Grid`, :func:`grid`, :func:`time_grid`), systems and
signal selection, progress callbacks. What drives the runs (steps, input
arrays, initial states, noise) and the spec itself are in
:mod:`wingrs.simulate._drive`.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_real_array, memory_limit
from ..errors import InputError, MemoryLimitError, StepSizeError
from ..lti import StateSpace

MAX_SEED = 2**64 - 1
#: Longest grid accepted (steps); beyond it ``k dt`` is no longer exact in float64.
MAX_STEPS = 2**53
#: Relative tolerance of the grid rules (whole multiples, uniform spacing).
GRID_RTOL = 1e-9
#: Block size of scans over long arrays (no full-size temporaries).
CHUNK = 1 << 20


# --- scalars ------------------------------------------------------------------------------

def count(x: Any, name: str, minimum: int = 0, maximum: int | None = None) -> int:
    """An integer (bools, floats and strings refused) within bounds."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Integral):
        raise InputError(f"`{name}` must be an integer; got {x!r} ({type(x).__name__})")
    val = int(x)
    if val < minimum:
        raise InputError(f"`{name}` must be >= {minimum}; got {val}")
    if maximum is not None and val > maximum:
        raise InputError(f"`{name}` must be <= {maximum}; got {val}")
    return val


def real(x: Any, name: str) -> float:
    """A finite real number (bools, complex numbers and strings refused)."""
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x[()]
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
        raise InputError(f"`{name}` must be a real number; got {x!r} ({type(x).__name__})")
    val = float(x)
    if not math.isfinite(val):
        raise InputError(f"`{name}` must be finite; got {val}")
    return val


def ndim(x: Any, name: str) -> int:
    """Dimensions of an array-like argument (a ragged list is refused, naming it)."""
    try:
        return int(np.ndim(x))
    except Exception as exc:
        raise InputError(f"`{name}` cannot be read as an array: {exc}") from None


def positive(x: Any, name: str, error: type[Exception] = InputError) -> float:
    """A finite real number > 0; ``error`` is raised for a non-positive one."""
    val = real(x, name)
    if val <= 0:
        raise error(f"`{name}` must be > 0; got {val}")
    return val


def choice(x: Any, name: str, options: Sequence[str]) -> str:
    """One of ``options``."""
    if not isinstance(x, str) or x not in options:
        raise InputError(f"`{name}` must be one of {', '.join(repr(o) for o in options)}; got {x!r}")
    return x


def seed(x: Any, name: str = "seed") -> int:
    """A seed in [0, 2**64 - 1]."""
    return count(x, name, 0, MAX_SEED)


def first_run(x: Any, runs: int, name: str = "first_run") -> int:
    """Global index of the first run; ``first_run + runs`` must fit 64 bits."""
    first = count(x, name, 0, MAX_SEED)
    if first + runs - 1 > MAX_SEED:
        raise InputError(f"`{name}` + `runs` exceeds 2**64 (first_run = {first}, runs = {runs})")
    return first


def threads(x: Any) -> int | None:
    """Worker threads: None (all cores) or 1 .. 4096."""
    return None if x is None else count(x, "threads", 1, 4096)


def divergence_bound(x: Any) -> float | None:
    """None (bounds derived from the system) or a positive bound on the state's 1-norm."""
    return None if x is None else positive(x, "divergence_bound")


# --- memory -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Memory:
    """The memory limit of a call and where it came from."""

    limit: int
    given: bool

    def check(self, need: int, what: str, hint: str = "") -> None:
        """Refuse (before allocating) ``need`` bytes for ``what`` above the limit."""
        if need <= self.limit:
            return
        source = ("max_memory" if self.given
                  else "WINGRS_MAX_MEMORY, else half the available memory, at most 8 GiB")
        raise MemoryLimitError(
            f"{what} needs {_size(need)} ({need} bytes), above the memory limit of {_size(self.limit)} "
            f"({source}); pass max_memory=<bytes> (or set WINGRS_MAX_MEMORY) to raise it"
            f"{'; ' + hint if hint else ''}")


def _size(b: int) -> str:
    for unit, scale in (("TiB", 1 << 40), ("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if b >= scale:
            return f"{b / scale:.3g} {unit}"
    return f"{b} B"


def memory(max_memory: Any) -> Memory:
    """The limit of a call: ``max_memory`` bytes, or the library's (:func:`wingrs._validation.memory_limit`)."""
    if max_memory is None:
        return Memory(memory_limit(), False)
    return Memory(count(max_memory, "max_memory", 1), True)


# --- the time grid ------------------------------------------------------------------------

@dataclass(frozen=True)
class Grid:
    """A uniform grid ``t_k = k dt``, ``k = 0 .. n_steps``.

    Attributes
    ----------
    dt : float
    n_steps : int
    given : ndarray or None
        The user's ``timepts`` (checked to lie on the grid), if given.
    """

    dt: float
    n_steps: int
    given: np.ndarray | None = None

    @property
    def n_points(self) -> int:
        """``n_steps + 1``."""
        return self.n_steps + 1

    @property
    def t_end(self) -> float:
        """The last time."""
        return float(self.given[-1]) if self.given is not None else self.n_steps * self.dt

    def times(self, every: int = 1) -> np.ndarray:
        """Every ``every``-th time of the grid (the user's values where given)."""
        if self.given is not None:
            return np.array(self.given[::every], dtype=float)
        return np.arange(0, self.n_points, every) * self.dt


def _steps_of(t_end: float, dt: float, t_name: str, dt_name: str) -> int:
    if t_end < dt * (1 - GRID_RTOL):
        raise StepSizeError(f"`{t_name}` = {t_end} is shorter than one step `{dt_name}` = {dt}")
    ratio = t_end / dt
    if ratio > MAX_STEPS:
        raise InputError(f"`{t_name}` / `{dt_name}` = {ratio:.6g} steps is more than 2**53")
    n = round(ratio)
    if abs(n * dt - t_end) > GRID_RTOL * t_end:
        raise StepSizeError(f"`{t_name}` = {t_end} is not a whole multiple of `{dt_name}` = {dt} "
                            f"(ratio {ratio:.12g})")
    return int(n)


def _timepts(timepts: Any, name: str) -> Grid:
    if ndim(timepts, name) == 0:
        raise InputError(f"`{name}` must be a 1-D array of times (uniform from 0); got the scalar {timepts!r}; "
                         "for a horizon pass t_end= and dt=")
    t = as_real_array(timepts, name, ndim=1)
    if t.size < 2:
        raise InputError(f"`{name}` needs at least 2 points; got {t.size}")
    t_end = float(t[-1])
    if t_end <= 0 or abs(float(t[0])) > GRID_RTOL * t_end:
        raise InputError(f"`{name}` must start at 0 and increase (the engine integrates from t = 0); "
                         f"got {name}[0] = {t[0]}, {name}[-1] = {t_end}")
    n = t.size - 1
    dt = t_end / n
    worst, at = 0.0, 0
    for start in range(0, t.size, CHUNK):
        k = np.arange(start, min(t.size, start + CHUNK))
        dev = np.abs(t[k] - k * dt)
        j = int(np.argmax(dev))
        if dev[j] > worst:
            worst, at = float(dev[j]), int(k[j])
    if worst > GRID_RTOL * t_end:
        raise InputError(f"`{name}` must be uniformly spaced (one fixed step dt): {name}[{at}] = {t[at]} differs "
                         f"from {at} dt = {at * dt} (dt = {dt})")
    if n > MAX_STEPS:
        raise InputError(f"`{name}` has more than 2**53 steps")
    return Grid(dt, n, t)


def grid(timepts: Any, t_end: Any, dt: Any, names: tuple[str, str, str] = ("timepts", "t_end", "dt")) -> Grid:
    """The time grid of a call: ``timepts`` OR ``t_end`` and ``dt``, exactly one form.

    ``timepts`` must start at 0 and be uniformly spaced (to ``1e-9 timepts[-1]``);
    ``t_end`` must be a whole multiple of ``dt`` (to ``1e-9`` relative). The
    grid is ``t_k = k dt``.
    """
    t_name, end_name, dt_name = names
    if timepts is not None:
        if t_end is not None or dt is not None:
            raise InputError(f"give either `{t_name}` or `{end_name}` and `{dt_name}`, not both")
        return _timepts(timepts, t_name)
    if t_end is None or dt is None:
        raise InputError(f"give the time grid: `{t_name}` (uniform from 0) or `{end_name}`= and `{dt_name}`= "
                         f"(got {end_name}={t_end!r}, {dt_name}={dt!r})")
    h = positive(dt, dt_name, StepSizeError)
    end = positive(t_end, end_name)
    return Grid(h, _steps_of(end, h, end_name, dt_name))


def time_grid(t_end: float, dt: float, *, max_memory: int | None = None) -> tuple[int, np.ndarray]:
    """Number of steps and sample times for a horizon and step.

    Parameters
    ----------
    t_end : float
        Horizon in seconds (> 0), a whole multiple of ``dt`` (to 1e-9 relative).
    dt : float
        Step in seconds (> 0).
    max_memory : int, optional
        Refuse (before allocating) a grid larger than this many bytes (default: ``WINGRS_MAX_MEMORY``, else half
        the available memory, at most 8 GiB).

    Returns
    -------
    n_steps : int
    timepts : ndarray, shape (n_steps + 1,)
        ``k dt`` for ``k = 0 .. n_steps``.
    """
    g = grid(None, t_end, dt)
    memory(max_memory).check(8 * g.n_points, f"a time grid of {g.n_points} points")
    return g.n_steps, g.times()


# --- systems and signals ------------------------------------------------------------------

def system(sys: Any, name: str = "sys") -> StateSpace:
    """A wingrs StateSpace from a StateSpace, a ClosedLoop, a linear LoopSystem, or a python-control / scipy system."""
    if isinstance(sys, StateSpace):
        return sys
    if getattr(sys, "program", None) is not None:  # a wingrs.loop.LoopSystem with elements
        raise InputError(f"`{name}` is a loop with elements, delays or a sampled controller: its per-step program "
                         "does not run in the engine yet; simulate its linear loop (`loop.linear()`)")
    ss = getattr(sys, "system", None)  # ClosedLoop, LoopSystem and similar wrappers
    if isinstance(ss, StateSpace):
        return ss
    if type(sys).__module__.startswith("control") and not hasattr(sys, "A"):
        import control  # a python-control transfer function

        try:
            sys = control.ss(sys)
        except Exception as exc:
            raise InputError(f"`{name}` cannot be converted to state space: {exc}") from None
    try:
        A, B, C, D = (np.asarray(getattr(sys, k)) for k in "ABCD")
    except AttributeError:
        raise InputError(f"`{name}` must be a state-space system (wingrs StateSpace or ClosedLoop, python-control "
                         f"or scipy); got {type(sys).__name__}") from None
    if B.ndim == 2 and D.ndim == 2 and B.shape[1] == 0:
        raise InputError(f"`{name}` has no inputs; wingrs simulates systems with at least one input (for the free "
                         "response from `initial_state`, give B and D one column of zeros)")
    if C.ndim == 2 and D.ndim == 2 and C.shape[0] == 0:
        raise InputError(f"`{name}` has no outputs: there is nothing to simulate (add outputs, e.g. C = I to observe "
                         "the states)")
    return StateSpace(A, B, C, D, inputs=list(getattr(sys, "input_labels", []) or []),
                      outputs=list(getattr(sys, "output_labels", []) or []))


def label_index(labels: Sequence[str], key: Any, name: str, kind: str) -> int:
    """Index of a signal given by index or name."""
    if isinstance(key, numbers.Integral) and not isinstance(key, (bool, np.bool_)):
        if not 0 <= int(key) < len(labels):
            raise InputError(f"`{name}`: {kind} index {key} out of range (the system has {len(labels)} {kind}s)")
        return int(key)
    if isinstance(key, str):
        try:
            return list(labels).index(key)
        except ValueError:
            raise InputError(f"`{name}`: no {kind} named {key!r}; the {kind}s are {list(labels)}") from None
    article = "an" if kind[:1] in "aeiou" else "a"
    raise InputError(f"`{name}`: {article} {kind} is an index or a name; got {key!r}")


def select(labels: Sequence[str], which: Any, name: str, kind: str) -> list[int]:
    """Signals chosen by index, name or a sequence of them (None: all)."""
    if which is None:
        return list(range(len(labels)))
    if isinstance(which, (str, numbers.Integral)) and not isinstance(which, (bool, np.bool_)):
        which = [which]
    if not isinstance(which, Iterable):
        raise InputError(f"`{name}` must be an index, a name or a sequence of them; got {which!r}")
    return [label_index(labels, w, name, kind) for w in which]


def check_progress(progress: Any) -> None:
    """``progress`` must be None, a bool or a ``callable(done, total)``."""
    if not (progress is None or isinstance(progress, bool) or callable(progress)):
        raise InputError(f"`progress` must be None, True/False or a callable(done, total); got {progress!r}")


def progress_callback(progress: Any, desc: str) -> tuple[Callable[[int, int], None] | None, Any]:
    """A ``callable(done, total)`` for ``progress`` (None, bool or callable) and its tqdm bar."""
    if progress is None or progress is False:
        return None, None
    if callable(progress):
        return progress, None
    if progress is True:
        from tqdm.auto import tqdm

        bar = tqdm(total=1, desc=desc, unit="run-step", unit_scale=True, leave=False)

        def cb(done: int, total: int) -> None:
            if bar.total != total:
                bar.total = total
            bar.n = done
            bar.refresh()

        return cb, bar
    raise InputError(f"`progress` must be None, True/False or a callable(done, total); got {progress!r}")
