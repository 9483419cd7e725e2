"""What drives a simulation besides input arrays: step inputs and white noise.

Holds :class:`Step` and :class:`WhiteNoise` (plain descriptions; they are checked
against a system in :mod:`wingrs.simulate._spec`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

__all__ = ["Step", "WhiteNoise"]


@dataclass(frozen=True)
class Step:
    """A step input: ``amplitude`` on ``input`` from time ``start`` on.

    Parameters
    ----------
    input : int or str
        Input index or name.
    amplitude : float, optional
        Step height.
    start : float, optional
        Switch-on time in seconds (>= 0), rounded up to the sample grid.
    """

    input: int | str
    amplitude: float = 1.0
    start: float = 0.0


@dataclass(frozen=True)
class WhiteNoise:
    """Gaussian white noise, each value held for ``hold`` seconds.

    Parameters
    ----------
    std : mapping or sequence
        Standard deviation per input: a mapping ``{input: std}`` (index or
        name), or one value per input.
    hold : float, optional
        Hold time in seconds, a whole multiple of the step ``dt`` (default: ``dt``).

    Notes
    -----
    Values are zero-mean Gaussian (the Box-Muller transform of a ChaCha8
    stream per run, the same bits on every instruction set), independent
    between channels and hold intervals.
    """

    std: Mapping[int | str, float] | Sequence[float]
    hold: float | None = None
