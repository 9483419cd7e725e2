"""Controllers of a loop: the linear law in one normal form, and the sampled-data controller.

A loop's controller maps the references ``r`` and the measurements ``y`` to the commands ``u``:
``xk' = A xk + Br r + By y``, ``u = C xk + Dr r + Dy y`` (:class:`Law`). It is given as a
:class:`wingrs.StaticController` or :class:`wingrs.DynamicController` (measurements by
position), a design object (its ``controller()``, with the series compensator of a design that
has one), or a state space whose inputs are named: the inputs named like the loop's
measurements are measurements, every other input is a reference (python-control's rule of
connecting signals by name), which takes any numbers of measurements and commands.

:class:`SampledController` discretises such a law at its own period with scipy's
``cont2discrete`` (ZOH or Tustin) and adds a computational delay of whole samples; its period
must be a whole number of engine steps. It is a DIRECT-form block: the program samples the
measurements at the start of a sample step (before anything is updated in that step), computes
the commands and holds them until the next sample.

Holds: :class:`Law`, :func:`as_law`, :class:`SampledController`.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from ..closedloop import Compensator, DynamicController, StaticController
from ..errors import InputError
from ..lti import StateSpace
from .elements import limit_value

__all__ = ["Law", "as_law", "SampledController"]

METHODS = ("zoh", "tustin")


@dataclass(frozen=True, eq=False)
class Law(ValueEquality):
    """A linear control law ``xk' = A xk + Br r + By y``, ``u = C xk + Dr r + Dy y``.

    Attributes
    ----------
    A, Br, By, C, Dr, Dy : ndarray
        The matrices (``By`` and ``Dy`` have one column per loop measurement, in order).
    references : list of str
        Names of the reference inputs.
    structure : str
        What built it (for reports).
    """

    A: np.ndarray
    Br: np.ndarray
    By: np.ndarray
    C: np.ndarray
    Dr: np.ndarray
    Dy: np.ndarray
    references: list[str]
    structure: str = "controller"

    @property
    def ncommands(self) -> int:
        """Number of outputs (commands)."""
        return int(self.C.shape[0])

    def state_space(self) -> StateSpace:
        """The law as a state space: inputs the references then the measurements ``y[j]``, outputs ``u[i]``.

        Returns
        -------
        StateSpace
        """
        m = self.By.shape[1]
        return StateSpace(self.A, np.hstack([self.Br, self.By]), self.C, np.hstack([self.Dr, self.Dy]),
                          inputs=list(self.references) + [f"y[{j}]" for j in range(m)],
                          outputs=[f"u[{i}]" for i in range(self.ncommands)],
                          states=[f"k[{j}]" for j in range(self.A.shape[0])])


def _from_dynamic(K: DynamicController, measurements: Sequence[str], name: str) -> Law:
    if K.Dy.shape[1] != len(measurements):
        raise InputError(f"`{name}` takes {K.Dy.shape[1]} measurements but the loop has {len(measurements)} "
                         f"({list(measurements)}); give a controller with one input per measurement (a state space "
                         "with named inputs takes any number)")
    return Law(K.A, K.Br, K.By, K.C, K.Dr, K.Dy, list(K.references), K.structure)


def _from_state_space(ss: Any, measurements: Sequence[str], name: str) -> Law:
    if not isinstance(ss, StateSpace):
        ss = StateSpace(np.asarray(ss.A), np.asarray(ss.B), np.asarray(ss.C), np.asarray(ss.D),
                        inputs=list(ss.input_labels), outputs=list(ss.output_labels))
    meas = [i for i, n in enumerate(ss.inputs) if n in measurements]
    refs = [i for i, n in enumerate(ss.inputs) if n not in measurements]
    if not meas:
        raise InputError(f"`{name}` has no input named like a measurement: its inputs are {ss.inputs}, the loop's "
                         f"measurements {list(measurements)} (inputs are connected by name)")
    m = len(measurements)
    By = np.zeros((ss.nstates, m))
    Dy = np.zeros((ss.noutputs, m))
    for i in meas:
        j = list(measurements).index(ss.inputs[i])
        By[:, j] += ss.B[:, i]
        Dy[:, j] += ss.D[:, i]
    return Law(ss.A, ss.B[:, refs], By, ss.C, ss.D[:, refs], Dy, [ss.inputs[i] for i in refs], "state space")


def as_law(controller: Any, measurements: Sequence[str], name: str = "controller"
           ) -> tuple[Law, Compensator | None]:
    """A controller in the normal form, and the series compensator of a design that has one.

    Parameters
    ----------
    controller : StaticController, DynamicController, design object or state space
        The control law (see the module docstring).
    measurements : sequence of str
        The loop's measurement names, in order.
    name : str, optional
        How to name the argument in messages.

    Returns
    -------
    law : Law
    compensator : Compensator or None
        The design's compensator (``design.notch.compensator``), if any.
    """
    comp = None
    if not isinstance(controller, (StaticController, DynamicController, StateSpace)) and callable(
            getattr(controller, "controller", None)):
        notch = getattr(controller, "notch", None)
        comp = getattr(notch, "compensator", None) if notch is not None else None
        controller = controller.controller()
    if isinstance(controller, StaticController):
        return _from_dynamic(DynamicController.from_static(controller), measurements, name), comp
    if isinstance(controller, DynamicController):
        return _from_dynamic(controller, measurements, name), comp
    if isinstance(controller, StateSpace) or (type(controller).__module__.startswith("control")
                                              and hasattr(controller, "A")):
        return _from_state_space(controller, measurements, name), comp
    raise InputError(f"`{name}` must be a StaticController, DynamicController, a design (with controller()), a "
                     f"SampledController or a state space with named inputs; got {type(controller).__name__}")


@dataclass(frozen=True, eq=False, init=False)
class SampledController(ValueEquality):
    """A controller run at its own sample rate, discretised, with a computational delay of whole samples.

    Parameters
    ----------
    controller : StaticController, DynamicController, design object or state space
        The continuous law (see :func:`as_law`).
    rate_hz : float, optional
        Sample rate in Hz (> 0); or give ``period``.
    period : float, optional
        Sample period in seconds (> 0); a whole number of engine steps.
    method : {"zoh", "tustin"}, optional
        ``scipy.signal.cont2discrete`` method (default ``"zoh"``).
    delay : int, optional
        Computational delay in samples (>= 0): the command computed at sample ``i`` is applied at
        sample ``i + delay``.

    Examples
    --------
    >>> import numpy as np, wingrs
    >>> from wingrs.loop import SampledController
    >>> K = wingrs.StaticController(np.eye(2), np.eye(2), ["r[0]", "r[1]"])
    >>> SampledController(K, rate_hz=200.0, delay=1).period
    0.005
    """

    controller: Any
    period: float
    method: str
    delay: int

    def __init__(self, controller: Any, rate_hz: float | None = None, *, period: float | None = None,
                 method: str = "zoh", delay: int = 0) -> None:
        if isinstance(controller, SampledController):
            raise InputError("`controller` is already a SampledController")
        if (rate_hz is None) == (period is None):
            raise InputError("give the sample rate of a SampledController: `rate_hz` or `period` (one of them)")
        T = 1.0 / limit_value(rate_hz, "rate_hz", positive=True) if period is None else limit_value(
            period, "period", positive=True)
        if not isinstance(method, str) or method not in METHODS:
            raise InputError(f"`method` must be one of {', '.join(map(repr, METHODS))}; got {method!r}")
        if isinstance(delay, bool) or not isinstance(delay, numbers.Integral) or int(delay) < 0:
            raise InputError(f"`delay` is a whole number of samples >= 0; got {delay!r}")
        object.__setattr__(self, "controller", controller)
        object.__setattr__(self, "period", T)
        object.__setattr__(self, "method", method)
        object.__setattr__(self, "delay", int(delay))

    def discretise(self, law: Law) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The law at the period: ``xd+ = Ad xd + Bd [r; y]``, ``u = Cd xd + Dd [r; y]``.

        Parameters
        ----------
        law : Law
            The continuous law.

        Returns
        -------
        Ad, Bd, Cd, Dd : ndarray
        """
        from scipy.signal import cont2discrete

        B = np.hstack([law.Br, law.By])
        D = np.hstack([law.Dr, law.Dy])
        if law.A.shape[0] == 0:
            return law.A.copy(), B.copy(), law.C.copy(), D.copy()
        Ad, Bd, Cd, Dd, _ = cont2discrete((law.A, B, law.C, D), self.period, method="bilinear"
                                          if self.method == "tustin" else "zoh")
        return (np.ascontiguousarray(Ad), np.ascontiguousarray(Bd), np.ascontiguousarray(Cd),
                np.ascontiguousarray(Dd))
