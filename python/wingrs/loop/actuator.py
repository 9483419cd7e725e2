"""Actuators: first-, second- or third-order linear dynamics with position and rate limits on the command.

The linear part is a continuous block of the loop's fused system with physical states
``[d]``, ``[d, d']`` or ``[d, d', d'']``:

* order 1: ``a / (s + a)`` (``a`` = ``bandwidth``);
* order 2: ``w^2 / (s^2 + 2 z w s + w^2)`` (``w`` = ``bandwidth``, ``z`` = ``damping``);
* order 3: the second order times ``p / (s + p)`` (``p`` = ``pole``).

The limits act on the actuator COMMAND, as a rate limiter then a saturation ahead of the linear
dynamics (Simulink's Rate Limiter and Saturation blocks ahead of the actuator's transfer
function), so the deflection, rate and acceleration that load the wing stay consistent.

Holds: :class:`Actuator`.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from .._equality import ValueEquality
from ..errors import InputError
from ..lti import StateSpace
from .elements import Element, RateLimit, Saturation, limit_value

__all__ = ["Actuator"]

#: The outputs of an actuator block: deflection (or force), its rate and its acceleration.
OUTPUTS = ("d", "rate", "acc")


@dataclass(frozen=True, eq=False, init=False)
class Actuator(ValueEquality):
    """A linear actuator with optional position and rate limits on its command.

    Parameters
    ----------
    order : {1, 2, 3}
        Order of the linear dynamics.
    bandwidth : float
        ``a`` (order 1) or the natural frequency ``w`` (orders 2 and 3), rad/s (> 0).
    damping : float, optional
        Damping ratio ``z`` of orders 2 and 3 (> 0; required there, refused for order 1).
    pole : float, optional
        The real pole ``p`` of order 3, rad/s (> 0; required there, refused otherwise).
    position_limit : float, optional
        Limit ``L`` of the command, ``[-L, L]`` (> 0), in the channel's units (rad, or force).
    rate_limit : float, optional
        Limit of the command's rate, per second (> 0).

    Examples
    --------
    >>> from wingrs.loop import Actuator
    >>> Actuator(2, bandwidth=60.0, damping=0.7, position_limit=0.26, rate_limit=1.0).order
    2
    """

    order: int
    bandwidth: float
    damping: float | None
    pole: float | None
    position_limit: float | None
    rate_limit: float | None

    def __init__(self, order: int, *, bandwidth: float, damping: float | None = None, pole: float | None = None,
                 position_limit: float | None = None, rate_limit: float | None = None) -> None:
        if isinstance(order, bool) or not isinstance(order, numbers.Integral) or int(order) not in (1, 2, 3):
            raise InputError(f"`order` of an Actuator must be 1, 2 or 3; got {order!r}")
        k = int(order)
        zeta = None if damping is None else limit_value(damping, "damping", positive=True)
        p = None if pole is None else limit_value(pole, "pole", positive=True)
        if k == 1 and zeta is not None:
            raise InputError("`damping` applies to actuators of order 2 and 3; a first-order actuator a / (s + a) "
                             "has none")
        if k >= 2 and zeta is None:
            raise InputError(f"an actuator of order {k} needs `damping` (the damping ratio of w^2 / (s^2 + 2 z w s + "
                             "w^2))")
        if k == 3 and p is None:
            raise InputError("an actuator of order 3 needs `pole` (p of the factor p / (s + p), rad/s)")
        if k != 3 and p is not None:
            raise InputError(f"`pole` applies to actuators of order 3; got it with order {k}")
        vals = {"order": k, "bandwidth": limit_value(bandwidth, "bandwidth", positive=True), "damping": zeta,
                "pole": p,
                "position_limit": None if position_limit is None else limit_value(position_limit, "position_limit",
                                                                                 positive=True),
                "rate_limit": None if rate_limit is None else limit_value(rate_limit, "rate_limit", positive=True)}
        for key, val in vals.items():
            object.__setattr__(self, key, val)

    @property
    def outputs(self) -> tuple[str, ...]:
        """The outputs the block gives: ``d``, ``rate``, and ``acc`` for orders 2 and 3."""
        return OUTPUTS if self.order >= 2 else OUTPUTS[:2]

    def limits(self) -> list[tuple[str, Element]]:
        """The limits on the command, in the order they act: the rate limit, then the position limit.

        Returns
        -------
        list of (str, Element)
            ``("actuator rate", RateLimit)`` and ``("actuator position", Saturation)`` where given.
        """
        out: list[tuple[str, Element]] = []
        if self.rate_limit is not None:
            out.append(("actuator rate", RateLimit(self.rate_limit)))
        if self.position_limit is not None:
            out.append(("actuator position", Saturation(self.position_limit)))
        return out

    def state_space(self) -> StateSpace:
        """The linear dynamics from the command to ``d``, ``rate`` (and ``acc``), physical states.

        Returns
        -------
        StateSpace
            Input ``command``; outputs :attr:`outputs`; states ``d``, ``rate``, ``acc`` (as many as the order).
        """
        w = self.bandwidth
        if self.order == 1:
            A, B = np.array([[-w]]), np.array([[w]])
        elif self.order == 2:
            z = float(self.damping)  # type: ignore[arg-type]
            A = np.array([[0.0, 1.0], [-w * w, -2 * z * w]])
            B = np.array([[0.0], [w * w]])
        else:
            z, p = float(self.damping), float(self.pole)  # type: ignore[arg-type]
            A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-w * w * p, -(w * w + 2 * z * w * p), -(2 * z * w + p)]])
            B = np.array([[0.0], [0.0], [w * w * p]])
        n = self.order
        # d and its derivatives: the states, and for the last one its equation (A x + B u)
        rows_c = [np.eye(n)[i] for i in range(n)]
        rows_d = [0.0] * n
        if n < len(self.outputs):
            rows_c.append(A[n - 1])
            rows_d.append(float(B[n - 1, 0]))
        return StateSpace(A, B, np.array(rows_c), np.array(rows_d).reshape(-1, 1), inputs=["command"],
                          outputs=list(self.outputs), states=list(OUTPUTS[:n]))
