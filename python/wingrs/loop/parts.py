"""The arguments of :func:`wingrs.loop.assemble`, checked and resolved into the parts of a loop.

Holds: :class:`Parts` (the plant with its surface inputs, the channels the controller drives,
the law, the actuators, sensors, compensator and the elements placed on the loop's signal
points) and :func:`resolve`. Every argument is checked here once, with a message that names it.

Signal points of a loop, per channel ``i`` (a plant input the controller drives) and
measurement ``j``::

    controller --u[i]--> [compensator] --command--> [actuator] --f[i] / d[i]--> plant
    plant --> sensor j (+ noise, + output disturbance) --> [anti-alias filter] --y_j--> controller

``("u", i)`` the controller's output (placement key ``u[i]`` or ``"commands"``), ``("a", i)`` the
actuator command (its own limits only), ``("p", i)`` the plant input (``f[i]`` or ``"forces"``;
refused on control surfaces, whose deflection, rate and acceleration must stay consistent:
limit them through the actuator) and ``("y", j)`` the measurement (its name or
``"measurements"``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_speed, as_vector
from ..closedloop import Compensator
from ..errors import InputError
from ..lti import StateSpace
from ..model import WingModel
from .actuator import Actuator
from .digital import Law, SampledController, as_law
from .elements import Element
from .plant import Surfaces, as_surfaces, surface_plant
from .sensor import Sensor

__all__ = ["Parts", "Point", "resolve", "GROUPS"]

Point = tuple[str, int]
#: Placement keys that name a group of signal points.
GROUPS = ("commands", "forces", "deflections", "measurements")


@dataclass(frozen=True, eq=False)
class Parts(ValueEquality):
    """Everything a loop is built from, checked.

    Attributes
    ----------
    plant : StateSpace
        The plant: force inputs, then three inputs per control surface (see :mod:`wingrs.loop.plant`).
    n_forces : int
        Number of generalised-force inputs.
    surfaces : Surfaces or None
        The control-surface columns.
    channels : list of str
        The plant inputs the commands drive (a force name or a surface name each).
    law : Law
        The control law (continuous; see ``sampled``).
    sampled : SampledController or None
        The sampled-data controller, when the law runs sampled.
    compensator : Compensator or None
        Series compensator on every command.
    actuators : list of Actuator or None
        Per channel.
    sensors : list of Sensor or None
        The measurements (None: the plant outputs are measured, as :func:`wingrs.close_loop` does).
    measurements : list of str
        Measurement names (``y[j]`` without sensors).
    disturbance : str
        ``"output"`` (one ``delta`` per measurement) or ``"force"`` (one per generalised force).
    extras : dict
        Extra outputs ``name -> row`` on ``y``.
    placed : dict
        Signal point -> list of (element, record name).
    v : float or None
        Plant speed.
    """

    plant: StateSpace
    n_forces: int
    surfaces: Surfaces | None
    channels: list[str]
    law: Law
    sampled: SampledController | None
    compensator: Compensator | None
    actuators: list[Actuator | None]
    sensors: list[Sensor] | None
    measurements: list[str]
    disturbance: str
    extras: dict[str, np.ndarray] = field(default_factory=dict)
    placed: dict[Point, list[tuple[Element, str]]] = field(default_factory=dict)
    v: float | None = None

    def surface_index(self, channel: str) -> int | None:
        """The surface a channel drives (None for a force).

        Parameters
        ----------
        channel : str
            A channel name.
        """
        if self.surfaces is None or channel not in self.surfaces.names:
            return None
        return self.surfaces.names.index(channel)

    def point_name(self, point: Point) -> str:
        """The signal a point is placed on, as placements name it.

        Parameters
        ----------
        point : (str, int)
            The point.
        """
        kind, i = point
        if kind == "u":
            return f"u[{i}]"
        if kind == "y":
            return self.measurements[i]
        return self.channels[i]


def _plant(plant: Any, v: Any, reduced: Any, surfaces: Any) -> tuple[StateSpace, int, Surfaces | None, float | None]:
    if not isinstance(reduced, bool):
        raise InputError(f"`reduced` must be True or False; got {reduced!r}")
    vv: float | None
    if isinstance(plant, WingModel):
        if v is None:
            raise InputError("give the plant speed `v` (the wing model's air speed)")
        vv = as_speed(v)
        ss = plant.state_space(vv, reduced=reduced)
        if surfaces is None:
            surfaces = getattr(plant, "control_surfaces", None)
    elif isinstance(plant, StateSpace):
        if reduced:
            raise InputError("`reduced` applies to a WingModel plant, not to a state space")
        vv = None if v is None else as_speed(v)
        ss = plant
        if surfaces is not None and vv is None:
            raise InputError("control-surface columns depend on the speed: give `v` with `surfaces`")
    else:
        raise InputError(f"`plant` must be a WingModel or a wingrs.StateSpace; got {type(plant).__name__}")
    srf = as_surfaces(surfaces, ss.ninputs)
    if srf is not None:
        clash = set(srf.names) & set(ss.inputs)
        if clash:
            raise InputError(f"surface names {sorted(clash)} are also force inputs of the plant")
        ss = surface_plant(ss, srf, 0.0 if vv is None else vv)
    return ss, (ss.ninputs - 3 * srf.count) if srf is not None else ss.ninputs, srf, vv


def _channels(channels: Any, forces: list[str], srf: Surfaces | None) -> list[str]:
    names = forces + (srf.names if srf is not None else [])
    if channels is None:
        return list(srf.names) if srf is not None else list(forces)
    if isinstance(channels, (str, bytes)) or not isinstance(channels, Sequence) or not channels:
        raise InputError(f"`channels` must be a list of plant inputs (forces or surfaces); got {channels!r}")
    out = []
    for c in channels:
        if c not in names:
            raise InputError(f"`channels`: the plant has no input {c!r}; its inputs are {names}")
        if c in out:
            raise InputError(f"`channels` names {c!r} twice")
        out.append(c)
    return out


def _sensors(sensors: Any, p: int, outputs: list[str]) -> tuple[list[Sensor] | None, list[str]]:
    if sensors is None:
        return None, [f"y[{i}]" for i in range(p)]
    if isinstance(sensors, Sensor):
        sensors = [sensors]
    if not isinstance(sensors, Sequence) or not sensors or not all(isinstance(s, Sensor) for s in sensors):
        raise InputError(f"`sensors` must be a list of wingrs.loop.Sensor; got {sensors!r}")
    names = []
    for j, s in enumerate(sensors):
        if s.size != p:
            raise InputError(f"`sensors[{j}]` has {s.size} weights; the plant has {p} outputs ({outputs})")
        names.append(s.name if s.name is not None else f"s[{j}]")
    if len(set(names)) != len(names):
        raise InputError(f"`sensors` must have distinct names; got {names}")
    return list(sensors), names


def _actuators(actuators: Any, channels: list[str]) -> list[Actuator | None]:
    if actuators is None:
        return [None] * len(channels)
    if isinstance(actuators, Actuator):
        return [actuators] * len(channels)
    if isinstance(actuators, Mapping):
        for key, val in actuators.items():
            if key not in channels:
                raise InputError(f"`actuators`: no channel named {key!r}; the channels are {channels}")
            if not isinstance(val, Actuator):
                raise InputError(f"`actuators[{key!r}]` must be a wingrs.loop.Actuator; got {type(val).__name__}")
        return [actuators.get(c) for c in channels]
    if isinstance(actuators, Sequence) and not isinstance(actuators, (str, bytes)):
        if len(actuators) != len(channels):
            raise InputError(f"`actuators` needs one entry per channel ({len(channels)}: {channels}); got "
                             f"{len(actuators)}")
        for k, val in enumerate(actuators):
            if val is not None and not isinstance(val, Actuator):
                raise InputError(f"`actuators[{k}]` must be a wingrs.loop.Actuator or None; got {type(val).__name__}")
        return list(actuators)
    raise InputError(f"`actuators` must be an Actuator, a mapping channel -> Actuator or a list; got "
                     f"{type(actuators).__name__}")


def _check_surface_actuators(srf: Surfaces | None, channels: list[str], acts: list[Actuator | None]) -> None:
    if srf is None:
        return
    for c, act in zip(channels, acts, strict=True):
        if c not in srf.names:
            continue
        j = srf.names.index(c)
        if act is None and (srf.needs_rate(j) or srf.needs_acceleration(j)):
            raise InputError(f"the control surface {c!r} loads the wing through its rate or acceleration (E1, EB or "
                             "E0 column): give it an actuator (`actuators`), which supplies d, d' and d''")
        if act is not None and act.order == 1 and srf.needs_acceleration(j):
            raise InputError(f"a first-order actuator on the control surface {c!r} has no deflection acceleration, "
                             f"but the surface has inertial coupling (non-zero E0 column); give it an actuator of "
                             "order 2 or 3")


def _place(elements: Any, p: Parts) -> dict[Point, list[tuple[Element, str]]]:
    """The user's elements by signal point, with the actuator limits, each with its record name."""
    n_u, n_y = len(p.channels), len(p.measurements)
    forces = [i for i, c in enumerate(p.channels) if p.surface_index(c) is None]
    keys: dict[str, list[Point]] = {"commands": [("u", i) for i in range(n_u)],
                                    "measurements": [("y", j) for j in range(n_y)],
                                    "forces": [("p", i) for i in forces],
                                    "deflections": [("p", i) for i in range(n_u) if i not in forces]}
    for i in range(n_u):
        keys[f"u[{i}]"] = [("u", i)]
        keys[p.channels[i]] = [("p", i)]
    for j, name in enumerate(p.measurements):
        if name in keys:
            raise InputError(f"the measurement name {name!r} is also the name of a command, a channel or a group of "
                             f"signals ({', '.join(GROUPS)}); rename the sensor")
        keys[name] = [("y", j)]
    placed: dict[Point, list[tuple[Element, str]]] = {}
    items = {} if elements is None else elements
    if not isinstance(items, Mapping):
        raise InputError(f"`elements` must be a mapping of signal names to elements; got {type(items).__name__}")
    for key, val in items.items():
        if key not in keys:
            raise InputError(f"`elements`: no signal named {key!r}; elements go on {sorted(keys)}")
        vals = list(val) if isinstance(val, (list, tuple)) else [val]
        for e in vals:
            if not isinstance(e, Element):
                raise InputError(f"`elements[{key!r}]` must be loop elements (Saturation, RateLimit, ...); got "
                                 f"{type(e).__name__}")
        pts = keys[key]
        if key in GROUPS and not pts:
            raise InputError(f"`elements[{key!r}]`: the loop has no {key}")
        for pt in pts:
            if pt[0] == "p" and p.surface_index(p.channels[pt[1]]) is not None:
                raise InputError(f"`elements[{key!r}]`: an element on the deflection of the control surface "
                                 f"{p.channels[pt[1]]!r} would break the consistency of d, d' and d''; limit it "
                                 "through its actuator (position_limit, rate_limit) or on its command u[i]")
            placed.setdefault(pt, []).extend((e, "") for e in vals)
    for i, act in enumerate(p.actuators):
        if act is not None and act.limits():
            placed[("a", i)] = [(e, label) for label, e in act.limits()]
    named: dict[Point, list[tuple[Element, str]]] = {}
    seen: set[str] = set()
    for pt, lst in placed.items():
        out = []
        for e, label in lst:
            base = f"{p.point_name(pt)}:{label or e.label}"
            name, k = base, 2
            while name in seen:
                name, k = f"{base} #{k}", k + 1
            seen.add(name)
            out.append((e, name))
        named[pt] = out
    return named


def resolve(plant: Any, v: Any, *, controller: Any, channels: Any, actuators: Any, sensors: Any, elements: Any,
            compensator: Any, disturbance: Any, surfaces: Any, reduced: Any, extra_outputs: Any) -> Parts:
    """Check every argument of :func:`wingrs.loop.assemble` and resolve them into :class:`Parts`.

    Parameters
    ----------
    plant, v, controller, channels, actuators, sensors, elements, compensator, disturbance, surfaces, reduced, \
extra_outputs
        As :func:`wingrs.loop.assemble`.

    Returns
    -------
    Parts
    """
    ss, n_f, srf, vv = _plant(plant, v, reduced, surfaces)
    chans = _channels(channels, list(ss.inputs[:n_f]), srf)
    sens, meas = _sensors(sensors, ss.noutputs, list(ss.outputs))
    sampled = controller if isinstance(controller, SampledController) else None
    law, comp = as_law(sampled.controller if sampled is not None else controller, meas)
    if law.ncommands != len(chans):
        raise InputError(f"`controller` has {law.ncommands} outputs (commands) but the loop drives {len(chans)} "
                         f"channels {chans}; pass `channels` to choose the plant inputs it drives")
    if compensator is not None:
        if not isinstance(compensator, Compensator):
            raise InputError(f"`compensator` must be a wingrs.Compensator; got {type(compensator).__name__}")
        if comp is not None:
            raise InputError("`controller` is a design with its own compensator (its notch); do not pass "
                             "`compensator` as well")
        comp = compensator
    if disturbance not in ("output", "force"):
        raise InputError(f"`disturbance` must be 'output' or 'force'; got {disturbance!r}")
    acts = _actuators(actuators, chans)
    _check_surface_actuators(srf, chans, acts)
    extras: dict[str, np.ndarray] = {}
    if extra_outputs is not None:
        if not isinstance(extra_outputs, Mapping):
            raise InputError(f"`extra_outputs` must be a mapping of names to rows; got {type(extra_outputs).__name__}")
        for name, row in extra_outputs.items():
            extras[str(name)] = as_vector(row, f"extra_outputs[{name!r}]", length=ss.noutputs)
    parts = Parts(ss, n_f, srf, chans, law, sampled, comp, acts, sens, meas, str(disturbance), extras, {}, vv)
    return replace(parts, placed=_place(elements, parts))
