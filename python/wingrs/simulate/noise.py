"""The engine's random disturbances, for peers and for checks.

Holds :func:`generate_noise` (a whole record) and :class:`NoiseStream` (block by
block in time), both in python-control order (channel, run, time), so a record
can be passed back as ``inputs=``: ``simulate(sys, inputs=generate_noise(...))``
equals ``simulate(sys, noise=WhiteNoise(...))`` for the same seed, runs, grid and hold.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _core
from .._validation import as_real_array
from ..errors import InputError, StepSizeError
from . import _spec

__all__ = ["generate_noise", "NoiseStream"]


def _std(std: Any) -> np.ndarray:
    s = as_real_array(std, "std", ndim=1)
    if np.any(s < 0):
        raise InputError(f"`std` must be >= 0; got {s[s < 0][0]}")
    return s


def _hold_steps(hold: Any, dt: float) -> int:
    if hold is None:
        return 1
    h = _spec.positive(hold, "hold")
    k = round(h / dt)
    if k < 1 or abs(k * dt - h) > _spec.GRID_RTOL * h:
        raise StepSizeError(f"`hold` = {h} s is not a whole multiple of dt = {dt} s")
    return int(k)


def generate_noise(std: Any, timepts: Any = None, *, t_end: float | None = None, dt: float | None = None,
                   runs: int = 1, hold: float | None = None, seed: int = 0, first_run: int = 0,
                   max_memory: int | None = None) -> np.ndarray:
    """The engine's random disturbances as an array, shape (len(std), runs, T).

    Gives peers (scipy, python-control, numpy) exactly the noise the engine
    draws for the same ``seed``, ``first_run``, grid and hold.

    Parameters
    ----------
    std : array_like
        Standard deviation per input channel (>= 0).
    timepts : array_like, optional
        The grid (uniform from 0), or give ``t_end`` and ``dt``.
    t_end : float, optional
        Horizon in seconds, a whole multiple of ``dt``.
    dt : float, optional
        Step in seconds.
    runs : int, optional
        Number of runs.
    hold : float, optional
        Hold time in seconds, a whole multiple of ``dt`` (default: ``dt``).
    seed, first_run : int, optional
        As in :func:`wingrs.simulate`.
    max_memory : int, optional
        Refuse (before allocating) arrays larger than this many bytes (default: ``WINGRS_MAX_MEMORY``, else half
        the available memory, at most 8 GiB); use :class:`NoiseStream` for long records.

    Returns
    -------
    ndarray
        ``w[c, r, k]``: channel c of run r at ``t_k``.
    """
    s = _std(std)
    g = _spec.grid(timepts, t_end, dt)
    runs = _spec.count(runs, "runs", 1)
    k = _hold_steps(hold, g.dt)
    sd, first = _spec.seed(seed), _spec.first_run(first_run, runs)
    _spec.memory(max_memory).check(8 * s.size * runs * g.n_points,
                                   f"{s.size} channels x {runs} runs x {g.n_points} samples of noise",
                                   "or take it in blocks with NoiseStream")
    return _core.generate_noise(runs, g.n_points, s, k, sd, first)


class NoiseStream:
    """The engine's noise for many runs, produced block by block in time.

    Parameters
    ----------
    std : array_like
        Standard deviation per input channel (>= 0).
    dt : float
        Step in seconds.
    runs : int, optional
        Number of runs.
    hold : float, optional
        Hold time in seconds, a whole multiple of ``dt`` (default: ``dt``).
    seed, first_run : int, optional
        As in :func:`wingrs.simulate`.
    max_memory : int, optional
        Refuse (before allocating) blocks larger than this many bytes (default: ``WINGRS_MAX_MEMORY``, else half
        the available memory, at most 8 GiB).
    """

    def __init__(self, std: Any, dt: float, *, runs: int = 1, hold: float | None = None, seed: int = 0,
                 first_run: int = 0, max_memory: int | None = None) -> None:
        s = _std(std)
        h = _spec.positive(dt, "dt", StepSizeError)
        self._runs = _spec.count(runs, "runs", 1)
        self._p = s.size
        self._mem = _spec.memory(max_memory)
        self._s = _core.NoiseStream(self._runs, s, _hold_steps(hold, h), _spec.seed(seed),
                                    _spec.first_run(first_run, self._runs))

    def take(self, count: int) -> np.ndarray:
        """The next ``count`` samples of every run: shape (channels, runs, count).

        Parameters
        ----------
        count : int
            Samples to produce (>= 0).
        """
        c = _spec.count(count, "count", 0)
        self._mem.check(8 * self._p * self._runs * c, f"{self._p} channels x {self._runs} runs x {c} samples of noise",
                        "or take smaller blocks")
        return self._s.take(c)

    @property
    def position(self) -> int:
        """Samples produced so far."""
        return int(self._s.position)
