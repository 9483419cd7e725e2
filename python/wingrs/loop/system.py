"""The loop value: the fused continuous system F, its per-step program and what they were built from.

Holds: :class:`LoopSystem` and :func:`assemble`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import check_kwargs
from ..errors import InputError
from ..lti import StateSpace
from .elements import Backlash, DeadZone, Element, Quantizer, Saturation, limit_value
from .fused import Link, build
from .parts import Parts, resolve
from .program import Program, check_rows

__all__ = ["LoopSystem", "assemble"]


@dataclass(frozen=True, eq=False)
class LoopSystem(ValueEquality):
    """A loop as the engine runs it: F (``x' = A x + B_w w + B_h h``, ``o = C x + D_w w + D_h h``) and a program.

    Attributes
    ----------
    system : StateSpace
        F. Inputs: the references, ``delta[i]``, the sensor-noise channels ``n_<sensor>`` (``w``),
        then the held inputs ``h[j]``. Outputs: ``y[i]`` (the plant outputs; the measurements with
        the output disturbance when no sensors are given, as :func:`wingrs.close_loop`), ``u[i]``
        (the controller's outputs, before elements on the commands), the plant inputs the
        channels drive (``f[i]`` or a surface's deflection, its ``_rate`` and ``_acc``: what the
        plant receives), extra outputs, the sensors' measurements (before elements on them), then
        the rows the program reads.
    program : Program or None
        The per-step program (None: a linear loop, which the engine runs today).
    dt : float or None
        The engine step the program was built for.
    n_w : int
        Number of ``w`` inputs (the first inputs of F).
    noise_std : dict
        Standard deviation of each sensor-noise channel ``n_<sensor>``.
    parts : Parts
        What the loop was built from.
    links : tuple of Link
        The links between its blocks, with their elements.
    """

    system: StateSpace
    program: Program | None
    dt: float | None
    n_w: int
    noise_std: dict[str, float]
    parts: Parts
    links: tuple[Link, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        if self.program is not None:
            if self.system.ninputs != self.n_w + self.program.n_hold:
                raise InputError(f"F has {self.system.ninputs} inputs; expected {self.n_w} w and "
                                 f"{self.program.n_hold} held inputs")
            check_rows(self.program, self.system.noutputs, self.system.D[:, self.n_w:], self.system.outputs)

    @property
    def inputs(self) -> list[str]:
        """The ``w`` inputs (what the engine drives)."""
        return list(self.system.inputs[:self.n_w])

    @property
    def outputs(self) -> list[str]:
        """The outputs of F."""
        return list(self.system.outputs)

    @property
    def records(self) -> tuple[str, ...]:
        """The names of the program's records."""
        return () if self.program is None else self.program.records

    @property
    def elements(self) -> dict[str, Element]:
        """Every element of the loop by name (``<signal>:<kind>``), actuator limits included."""
        return {name: e for lk in self.links for e, name in lk.chain}

    def element_input(self, name: str) -> str:
        """The output of F that carries the input of the link an element sits on (for its peaks).

        Parameters
        ----------
        name : str
            An element name (see :attr:`elements`).

        Returns
        -------
        str
            An output name of :attr:`system`; it is the element's own input when the element comes
            first on its link (every element before it in the chain is then inactive too when a
            linear run shows it inactive).
        """
        lk = self._link(name)
        if lk.read is None:
            raise InputError(f"the element {name!r} is inside the sampled controller's node; its input is a "
                             "register, not an output of F")
        return lk.read

    def _link(self, name: str) -> Link:
        for lk in self.links:
            if any(n == name for _, n in lk.chain):
                return lk
        raise InputError(f"no element named {name!r}; the loop's elements are {sorted(self.elements)}")

    def linear(self) -> LoopSystem:
        """The same loop with every element (and delay) removed and the controller run continuously.

        Returns
        -------
        LoopSystem
            Without program; its :attr:`system` equals :func:`wingrs.close_loop` of the same
            plant, controller and compensator (when the loop has neither actuators nor sensors).
        """
        F, _, links, n_w = build(self.parts, None, linear=True)
        return LoopSystem(F, None, None, n_w, dict(self.noise_std), self.parts, tuple(links))

    def loop_transfer(self, name: str) -> StateSpace:
        """The loop transfer ``L(s)`` an element sees, the other elements at their linear behaviour.

        With the element's input ``e`` and output ``n``, the loop closes as ``e = -L(s) n`` (negative
        feedback): the describing-function condition of a limit cycle is ``1 + N(A, w) L(jw) = 0``.

        Parameters
        ----------
        name : str
            An element alone on its link (see :attr:`elements`).

        Returns
        -------
        StateSpace
            SISO ``L(s)``.
        """
        lk = self._link(name)
        if len(lk.chain) != 1:
            raise InputError(f"the element {name!r} shares its link with {[n for _, n in lk.chain if n != name]}; a "
                             "loop transfer is defined for an element alone on its link")
        others = [lnk for lnk in self.links if lnk is not lk and lnk.form == "direct"]
        if others or lk.read is None or lk.hold is None:
            raise InputError("a loop transfer needs a continuous loop: the sampled controller and transport delays are "
                             "not linear time-invariant blocks")
        F = self.system
        r, j = F.outputs.index(lk.read), self.n_w + lk.hold
        A, b, c, d = F.A, F.B[:, j:j + 1], F.C[r:r + 1], float(F.D[r, j])
        if lk.form == "direct":
            return StateSpace(A, -b, c, np.array([[-d]]), inputs=[name], outputs=[lk.read])
        if abs(1 + d) < 1e-12:
            raise InputError(f"the loop through {name!r} is algebraically ill-posed (1 + D = 0)")
        g = 1.0 / (1.0 + d)
        return StateSpace(A - g * b @ c, g * b, -g * c, np.array([[-d * g]]), inputs=[name], outputs=[lk.read])

    def limit_scale(self) -> float:
        """The state norm at which an element can first act: ``max over elements of threshold / max|C_row|``.

        The threshold is a saturation's smallest limit, a dead zone's larger edge, a backlash's width or a
        quantiser's step; ``C_row`` is the row of F the element's link reads. This is ``S_lim`` of the
        engine's divergence bound for loops with elements (0 when no element has a magnitude).

        Returns
        -------
        float
        """
        best = 0.0
        for lk in self.links:
            if lk.read is None:
                continue
            row = np.max(np.abs(self.system.C[self.system.outputs.index(lk.read)]), initial=0.0)
            for e, _ in lk.chain:
                thr = _magnitude(e)
                if thr is not None and row > 0:
                    best = max(best, thr / row)
        return best

    def to_control(self) -> Any:
        """F as a python-control ``StateSpace`` (held inputs included)."""
        return self.system.to_control()


def _magnitude(e: Element) -> float | None:
    if isinstance(e, Saturation):
        return e.threshold
    if isinstance(e, DeadZone):
        return max(abs(e.lower), abs(e.upper))
    if isinstance(e, Backlash):
        return e.width
    if isinstance(e, Quantizer):
        return e.step
    return None


def assemble(plant: Any, v: float | None = None, *, controller: Any, dt: float | None = None, channels: Any = None,
             actuators: Any = None, sensors: Any = None, elements: Any = None, compensator: Any = None,
             disturbance: str = "output", surfaces: Any = None, reduced: bool = False, extra_outputs: Any = None,
             **kwargs: Any) -> LoopSystem:
    """Build a loop: plant, actuators, sensors, controller (continuous or sampled), compensator and elements.

    Parameters
    ----------
    plant : WingModel or StateSpace
        The plant: a wing model at speed ``v`` (full, or reduced with ``reduced=True``), or a state
        space from generalised forces to generalised coordinates.
    v : float, optional
        Plant speed (required for a wing model, and with ``surfaces``).
    controller : StaticController, DynamicController, design object, state space or SampledController
        The control law from the references and the measurements to the commands (see
        :mod:`wingrs.loop.digital`); a design brings its compensator.
    dt : float, optional
        The engine step the program is built for (required when the loop has elements, delays or a
        sampled controller: rate limits act per step, delays and sample periods are whole steps).
    channels : sequence of str, optional
        The plant inputs the commands drive, one per command (default: the control surfaces, else
        the forces).
    actuators : Actuator, mapping or sequence, optional
        One actuator for every channel, a mapping channel -> Actuator, or a list per channel.
    sensors : sequence of Sensor, optional
        The measurements (default: the plant outputs, as :func:`wingrs.close_loop`).
    elements : mapping, optional
        Signal name -> element or list of elements (applied in order): ``u[i]`` or ``"commands"``,
        a force channel or ``"forces"``, a measurement name or ``"measurements"``. Elements are
        Saturation, RateLimit, DeadZone, Backlash, Quantizer and TransportDelay.
    compensator : Compensator, optional
        A series compensator on every command (as :func:`wingrs.close_loop`).
    disturbance : {"output", "force"}, optional
        ``delta[j]`` added to each measurement, or ``delta[i]`` added to each generalised force.
    surfaces : Surfaces or mapping, optional
        Control-surface columns ``E0, E1, E2, EB, EC`` (m x c) and ``names``; by default the wing
        model's own ``control_surfaces`` when it has them.
    reduced : bool, optional
        Close the loop around the wing model's reduced plant.
    extra_outputs : mapping, optional
        Extra outputs ``name -> row`` on ``y`` (as :func:`wingrs.close_loop`).
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    LoopSystem

    Examples
    --------
    >>> import wingrs
    >>> from wingrs.loop import Saturation, assemble
    >>> from wingrs.thesis import cases
    >>> na = cases.nyquist_array_design()
    >>> loop = assemble(cases.wing(), 20.0, controller=na, reduced=True, dt=1e-3,
    ...                 elements={"forces": Saturation(100.0)})
    >>> loop.records
    ('f[0]:saturation', 'f[1]:saturation')
    """
    check_kwargs("assemble", kwargs)
    h = None if dt is None else limit_value(dt, "dt", positive=True)
    parts = resolve(plant, v, controller=controller, channels=channels, actuators=actuators, sensors=sensors,
                    elements=elements, compensator=compensator, disturbance=disturbance, surfaces=surfaces,
                    reduced=reduced, extra_outputs=extra_outputs)
    F, program, links, n_w = build(parts, h)
    noise = {f"n_{name}": float(s.noise) for s, name in zip(parts.sensors or [], parts.measurements, strict=False)
             if s.noise is not None}
    return LoopSystem(F, program, h if program is not None else None, n_w, noise, parts, tuple(links))

