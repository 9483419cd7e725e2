"""Sensors: an output row ``y = Sq q + Sv q' + Sa q''`` with optional noise and anti-alias filter.

``q`` are the plant's outputs (the generalised coordinates of a wing model); ``q''`` includes
the plant's feedthrough from its inputs (forces, control-surface deflections and their
derivatives), so an accelerometer responds at once to a force or a surface acceleration.
Sensor noise is an input channel ``n_<name>`` of the loop's fused system (its standard deviation
is the sensor's ``noise``), added before the filter, so it comes from each run's own stream. The
anti-alias filter is a Butterworth low-pass of unit DC gain, realised as a cascade of first- and
second-order sections in F.

Holds: :class:`Sensor`, :func:`butterworth`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_vector
from ..errors import InputError
from ..lti import StateSpace
from .elements import limit_value

__all__ = ["Sensor", "butterworth"]

#: Highest Butterworth order accepted for an anti-alias filter.
MAX_FILTER_ORDER = 12


def butterworth(order: int, cutoff_hz: float) -> StateSpace:
    """An analogue Butterworth low-pass of unit DC gain as a cascade of sections.

    Parameters
    ----------
    order : int
        Filter order (1 .. 12).
    cutoff_hz : float
        -3 dB frequency in Hz (> 0).

    Returns
    -------
    StateSpace
        Input ``in``, output ``out``; each second-order section ``wc^2 / (s^2 + 2 sin(theta_k) wc s + wc^2)``
        in the states (x, x' / wc), a first-order ``wc / (s + wc)`` for an odd order.
    """
    if isinstance(order, bool) or not isinstance(order, numbers.Integral) or not 1 <= int(order) <= MAX_FILTER_ORDER:
        raise InputError(f"the filter order must be an integer in 1..{MAX_FILTER_ORDER}; got {order!r}")
    n = int(order)
    wc = 2 * math.pi * limit_value(cutoff_hz, "cutoff_hz", positive=True)
    A = np.zeros((n, n))
    B = np.zeros((n, 1))
    C = np.zeros((1, n))
    # section k feeds section k + 1; the input enters the first, the output is the last's
    k = 0
    prev: int | None = None
    for sec in range(n // 2):
        zeta = math.sin(math.pi * (2 * sec + 1) / (2 * n))  # the pole pair at angle theta from the imaginary axis
        i, j = k, k + 1  # x and x' / wc
        A[i, j] = wc
        A[j, i], A[j, j] = -wc, -2 * zeta * wc
        if prev is None:
            B[j, 0] = wc
        else:
            A[j, prev] = wc
        prev, k = i, k + 2
    if n % 2:
        A[k, k] = -wc
        if prev is None:
            B[k, 0] = wc
        else:
            A[k, prev] = wc
        prev = k
    assert prev is not None
    C[0, prev] = 1.0
    return StateSpace(A, B, C, np.zeros((1, 1)), inputs=["in"], outputs=["out"],
                      states=[f"x{i}" for i in range(n)])


def _weights(x: Any, name: str) -> np.ndarray | None:
    if x is None:
        return None
    return as_vector(x, name)


@dataclass(frozen=True, eq=False, init=False)
class Sensor(ValueEquality):
    """One measurement ``y = Sq q + Sv q' + Sa q''`` (+ noise), optionally anti-alias filtered.

    Parameters
    ----------
    Sq, Sv, Sa : array_like, optional
        Weights on the plant outputs ``q``, their rates and their accelerations (one weight per
        plant output; at least one of the three).
    name : str, optional
        The measurement's name (default ``s[j]`` for the j-th sensor of a loop).
    noise : float, optional
        Standard deviation of the sensor-noise channel ``n_<name>`` (> 0), in the measurement's units.
    filter : (int, float), optional
        Anti-alias Butterworth filter ``(order, cutoff_hz)``.

    Attributes
    ----------
    Sq, Sv, Sa : ndarray or None
        The weights given (read-only).
    name : str or None
        The name given.
    noise : float or None
        Standard deviation of the noise channel.
    filter : (int, float) or None
        The anti-alias filter.

    Examples
    --------
    >>> from wingrs.loop import Sensor
    >>> acc = Sensor.accelerometer([1.0, -0.3], name="tip", noise=0.01, filter=(2, 40.0))
    >>> acc.Sa
    array([ 1. , -0.3])
    """

    Sq: np.ndarray | None
    Sv: np.ndarray | None
    Sa: np.ndarray | None
    name: str | None
    noise: float | None
    filter: tuple[int, float] | None

    def __init__(self, Sq: Any = None, Sv: Any = None, Sa: Any = None, *, name: str | None = None,
                 noise: float | None = None, filter: tuple[int, float] | None = None) -> None:  # noqa: A002
        rows = {"Sq": _weights(Sq, "Sq"), "Sv": _weights(Sv, "Sv"), "Sa": _weights(Sa, "Sa")}
        given = [r for r in rows.values() if r is not None]
        if not given:
            raise InputError("a Sensor needs weights: `Sq` (displacement), `Sv` (rate) or `Sa` (acceleration)")
        if len({r.size for r in given}) != 1:
            raise InputError(f"the weights of a Sensor must have one length (one per plant output); got "
                             f"{ {k: v.size for k, v in rows.items() if v is not None} }")
        if name is not None and (not isinstance(name, str) or not name.strip()):
            raise InputError(f"a Sensor `name` must be a non-empty string; got {name!r}")
        nz = None if noise is None else limit_value(noise, "noise", positive=True)
        filt = None
        if filter is not None:
            if isinstance(filter, (str, bytes)) or not hasattr(filter, "__len__") or len(filter) != 2:
                raise InputError(f"a Sensor `filter` must be (order, cutoff_hz); got {filter!r}")
            butterworth(filter[0], filter[1])  # validates both
            filt = (int(filter[0]), float(filter[1]))
        for key, val in rows.items():
            if val is not None:
                val.setflags(write=False)
            object.__setattr__(self, key, val)
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "noise", nz)
        object.__setattr__(self, "filter", filt)

    @classmethod
    def displacement(cls, weights: Any, **kwargs: Any) -> Sensor:
        """A displacement sensor ``y = w @ q``.

        Parameters
        ----------
        weights : array_like
            One weight per plant output.
        **kwargs
            ``name``, ``noise``, ``filter`` as for :class:`Sensor`.

        Returns
        -------
        Sensor
        """
        return cls(Sq=weights, **kwargs)

    @classmethod
    def rate(cls, weights: Any, **kwargs: Any) -> Sensor:
        """A rate gyro (or velocity sensor) ``y = w @ q'``.

        Parameters
        ----------
        weights : array_like
            One weight per plant output.
        **kwargs
            ``name``, ``noise``, ``filter`` as for :class:`Sensor`.

        Returns
        -------
        Sensor
        """
        return cls(Sv=weights, **kwargs)

    @classmethod
    def accelerometer(cls, weights: Any, **kwargs: Any) -> Sensor:
        """An accelerometer ``y = w @ q''`` (with the plant's feedthrough).

        Parameters
        ----------
        weights : array_like
            One weight per plant output (e.g. the mode shapes at the sensor's point).
        **kwargs
            ``name``, ``noise``, ``filter`` as for :class:`Sensor`.

        Returns
        -------
        Sensor
        """
        return cls(Sa=weights, **kwargs)

    @property
    def size(self) -> int:
        """Number of plant outputs the weights expect."""
        return int(next(r for r in (self.Sq, self.Sv, self.Sa) if r is not None).size)

    def row(self, C: np.ndarray, C1: np.ndarray | None, C2: np.ndarray | None) -> np.ndarray:
        """The measurement's coefficients on a stacked vector, from the plant's q, q', q'' rows.

        Parameters
        ----------
        C : ndarray
            Rows giving q.
        C1, C2 : ndarray or None
            Rows giving q' and q'' (None where the plant has none).

        Returns
        -------
        ndarray
            ``Sq C + Sv C1 + Sa C2``.
        """
        out = np.zeros(C.shape[1])
        for w, rows in ((self.Sq, C), (self.Sv, C1), (self.Sa, C2)):
            if w is not None:
                assert rows is not None
                out = out + w @ rows
        return out
