"""Build a loop's fused continuous system F and its per-step program from the resolved parts.

Along each channel the blocks are ``controller -> [compensator] -> [actuator] -> plant`` and each
measurement goes ``plant -> [filter] -> controller``; a LINK joins two consecutive blocks and
carries the elements of the signal points it contains. A link is

* plain: no element; F connects it;
* correction: only correction-form elements between two continuous blocks; F keeps it
  connected and the program adds ``h = N(e) - e`` downstream (``h = 0`` exactly while the
  elements do not act, so the run is the linear fused path bit for bit);
* direct: it holds a transport delay or ends at the sampled controller; F has no path through
  it, the program writes the downstream input ``h`` itself.

The program's nodes (one per non-plain link, one for the sampled controller with its measurement
and command links) run in an order in which every node reads only held inputs written before it in
the step. The sampled controller may read its own commands through a direct feedthrough of the
plant (it samples before it updates: the converter semantics); any other algebraic loop through
an element is refused, naming it.

Holds: :class:`Link`, :func:`build`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..lti import StateSpace
from . import program as prog
from .builder import Builder
from .connect import Diagram
from .delay import whole_steps
from .elements import Element
from .parts import Parts, Point
from .plant import SURFACE_PORTS, derivative_rows
from .sensor import butterworth

__all__ = ["Link", "build"]

Term = tuple[str, str, str, float]


@dataclass
class Link:
    """One link of a loop between two consecutive blocks.

    Attributes
    ----------
    kind : str
        ``"command"`` (along channel ``index``) or ``"measurement"`` (measurement ``index``).
    index : int
        Channel or measurement index.
    points : list of (str, int)
        The signal points it carries.
    up, down : list of (str, str) or None
        Upstream block outputs and downstream block inputs, pairwise (None for the sampled controller).
    chain : list of (Element, str)
        Its elements and their record names, in order.
    form : str
        ``"plain"``, ``"correction"`` or ``"direct"``.
    hold : int or None
        The held input of F it writes.
    read : str or None
        The output of F it reads (the upstream signal).
    """

    kind: str
    index: int
    points: list[Point]
    up: list[tuple[str, str]] | None
    down: list[tuple[str, str]] | None
    chain: list[tuple[Element, str]] = field(default_factory=list)
    form: str = "plain"
    hold: int | None = None
    read: str | None = None


def _identity() -> StateSpace:
    return StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1)), inputs=["in"],
                      outputs=["out"])


def _plant_block(p: Parts) -> StateSpace:
    """The plant with the sensors' raw rows as extra outputs."""
    ss = p.plant
    if p.sensors is None:
        return ss
    Q0, Q1, Q2 = derivative_rows(ss)
    rows = []
    for s, name in zip(p.sensors, p.measurements, strict=True):
        if s.Sv is not None and Q1 is None:
            raise InputError(f"sensor {name!r} measures rates, but the plant has direct feedthrough (D != 0): q' "
                             "would need the derivative of its inputs")
        if s.Sa is not None and Q2 is None:
            raise InputError(f"sensor {name!r} measures accelerations, but the plant's C B is not zero: q'' would "
                             "need the derivative of its inputs")
        rows.append(s.row(Q0, Q1, Q2))
    R = np.array(rows)
    n = ss.nstates
    return StateSpace(ss.A, ss.B, np.vstack([ss.C, R[:, :n]]), np.vstack([ss.D, R[:, n:]]), inputs=list(ss.inputs),
                      outputs=list(ss.outputs) + [f"{m}:raw" for m in p.measurements], states=list(ss.states))


def _command_links(p: Parts, i: int, sampled: bool) -> list[Link]:
    ch = p.channels[i]
    comp, act = p.compensator is not None, p.actuators[i] is not None
    srf = p.surface_index(ch) is not None
    blocks: list[tuple[str | None, list[str], list[str]]] = [(None if sampled else "ctrl", [f"u[{i}]"], [])]
    if comp:
        blocks.append((f"c{i}", ["out"], ["in"]))
    if act:
        outs = list(p.actuators[i].outputs) if srf else ["d"]  # type: ignore[union-attr]
        blocks.append((f"a{i}", outs, ["command"]))
    blocks.append(("plant", [], [ch + s for s in SURFACE_PORTS] if srf else [ch]))
    segments: list[list[Point]] = [[("u", i)]]
    if comp:
        segments.append([])
    segments[-1].append(("a", i))
    if act:
        segments.append([])
    segments[-1].append(("p", i))
    links = []
    for k, pts in enumerate(segments):
        ub, uo, _ = blocks[k]
        db, _, di = blocks[k + 1]
        n = min(len(uo), len(di))
        up = None if ub is None else [(ub, o) for o in uo[:n]]
        down = [(str(db), d) for d in di[:n]] if ub is not None else [(str(db), di[0])]
        chain = [e for pt in pts for e in p.placed.get(pt, [])]
        links.append(Link("command", i, pts, up, down, chain))
    return links


def _read_name(p: Parts, link: Link) -> str:
    assert link.up is not None
    block, out = link.up[0]
    if block == "ctrl":
        return out
    if block.startswith("m"):
        return p.measurements[link.index]
    return f"{p.channels[link.index]}:{'command' if block.startswith('c') else 'actuator'}"


class _Outputs:
    """The outputs of F being declared, each sum of terms once (a read reuses an observed output)."""

    def __init__(self, dg: Diagram) -> None:
        self.dg = dg
        self.names: list[str] = []
        self.keys: dict[tuple[Term, ...], str] = {}

    def add(self, name: str, terms: list[Term], reuse: bool = False) -> str:
        key = tuple(sorted(terms))
        if reuse and key in self.keys:
            return self.keys[key]
        if name in self.names:
            raise InputError(f"two outputs of the loop would be named {name!r}; rename a sensor or an extra output")
        self.dg.output(name, terms)
        self.names.append(name)
        self.keys.setdefault(key, name)
        return name


def build(p: Parts, dt: float | None, linear: bool = False
          ) -> tuple[StateSpace, prog.Program | None, list[Link], int]:
    """F, its program (None when nothing needs one) and the links, from the parts.

    Parameters
    ----------
    p : Parts
        The resolved loop.
    dt : float or None
        The engine step (needed when there is a program).
    linear : bool, optional
        Leave every element out and run the law continuously (the linear loop).

    Returns
    -------
    F : StateSpace
        Inputs ``w`` (references, ``delta[i]``, sensor noise ``n_<name>``) then ``h[j]``.
    program : Program or None
    links : list of Link
    n_w : int
        Number of ``w`` inputs.
    """
    sampled = p.sampled is not None and not linear
    dg = Diagram()
    plant = _plant_block(p)
    dg.add("plant", plant)
    if p.compensator is not None:
        ca, cb, cc, cd = p.compensator.state_space()
        for i in range(len(p.channels)):
            dg.add(f"c{i}", StateSpace(ca, cb, cc, cd, inputs=["in"], outputs=["out"],
                                       states=[f"c{i}[{k}]" for k in range(ca.shape[0])]))
    if not sampled:
        dg.add("ctrl", p.law.state_space())
    for i, act in enumerate(p.actuators):
        if act is not None:
            dg.add(f"a{i}", act.state_space(), state_prefix=f"{p.channels[i]}:")
    for j, name in enumerate(p.measurements):
        s = None if p.sensors is None else p.sensors[j]
        filt = None if s is None or s.filter is None else butterworth(*s.filter)
        dg.add(f"m{j}", filt if filt is not None else _identity(), state_prefix=f"{name}:filter.")
    # external inputs w: references, disturbances, sensor noise
    for r in p.law.references:
        dg.input(r, [] if sampled else [("ctrl", r)])
    if p.disturbance == "output":
        for j in range(len(p.measurements)):
            dg.input(f"delta[{j}]", [(f"m{j}", "in")])
    else:
        for i in range(p.n_forces):
            dg.input(f"delta[{i}]", [("plant", p.plant.inputs[i])])
    for j, name in enumerate(p.measurements):
        src = p.plant.outputs[j] if p.sensors is None else f"{name}:raw"
        dg.connect((f"m{j}", "in"), ("plant", src))
        s = None if p.sensors is None else p.sensors[j]
        if s is not None and s.noise is not None:
            dg.input(f"n_{name}", [(f"m{j}", "in")])
    n_w = len(dg.externals)
    links = [lk for i in range(len(p.channels)) for lk in _command_links(p, i, sampled)]
    links += [Link("measurement", j, [("y", j)], [(f"m{j}", "out")], None if sampled else [("ctrl", f"y[{j}]")],
                   [] if linear else list(p.placed.get(("y", j), [])))
              for j in range(len(p.measurements))]
    n_h = 0
    raw: dict[int, int] = {}
    for lk in links:
        if linear:
            lk.chain = []
        ends_sampled = lk.up is None or lk.down is None
        if not lk.chain and not ends_sampled:
            for port, sig in zip(lk.down or [], lk.up or [], strict=True):
                dg.connect(port, sig)
            continue
        direct = ends_sampled or any(e.form == "direct" for e, _ in lk.chain)
        lk.form = "direct" if direct else "correction"
        if lk.down is None:  # a measurement into the sampled controller: read only
            continue
        if not direct:
            dg.connect(lk.down[0], lk.up[0])  # type: ignore[index]
        lk.hold = n_h
        dg.input(f"h[{n_h}]", [lk.down[0]])
        n_h += 1
        if lk.up is None and lk.chain:  # the raw command, observed as u[i]
            raw[lk.index] = n_h
            dg.input(f"h[{n_h}]", [])
            n_h += 1
        elif lk.up is None:
            raw[lk.index] = lk.hold
    outs = _Outputs(dg)
    y_terms = [[("out", f"m{i}", "out", 1.0)] if p.sensors is None else [("out", "plant", p.plant.outputs[i], 1.0)]
               for i in range(p.plant.noutputs)]
    for i, t in enumerate(y_terms):
        outs.add(f"y[{i}]", t)
    for i in range(len(p.channels)):
        outs.add(f"u[{i}]", [("ext", "", f"h[{raw[i]}]", 1.0)] if sampled else [("out", "ctrl", f"u[{i}]", 1.0)])
    for i, ch in enumerate(p.channels):
        last = [lk for lk in links if lk.kind == "command" and lk.index == i][-1]
        for k, port in enumerate(last.down or []):
            terms: list[Term] = []
            if last.form != "direct" and last.up is not None:
                terms.append(("out", last.up[k][0], last.up[k][1], 1.0))
            if last.hold is not None and k == 0:
                terms.append(("ext", "", f"h[{last.hold}]", 1.0))
            outs.add(ch + SURFACE_PORTS[[port[1] == ch + s for s in SURFACE_PORTS].index(True)], terms)
    for name, row in p.extras.items():
        outs.add(name, [(kind, blk, sig, g * float(w)) for i, w in enumerate(row) if w != 0
                        for kind, blk, sig, g in y_terms[i]])
    if p.sensors is not None:
        for j, name in enumerate(p.measurements):
            outs.add(name, [("out", f"m{j}", "out", 1.0)])
    for lk in links:
        if lk.form != "plain" and lk.up is not None:
            lk.read = outs.add(_read_name(p, lk), [("out", lk.up[0][0], lk.up[0][1], 1.0)], reuse=True)
    ref_reads = [outs.add(f"{r}:in", [("ext", "", r, 1.0)], reuse=True) for r in p.law.references] if sampled else []
    F = dg.system()
    if not n_h and not sampled:
        return F, None, links, n_w
    if dt is None:
        raise InputError("`dt` (the engine step) is needed: the loop's elements, delays or sampled controller are "
                         "evaluated once per step")
    return F, _program(p, F, links, n_w, n_h, raw, ref_reads, dt), links, n_w


def _program(p: Parts, F: StateSpace, links: list[Link], n_w: int, n_h: int, raw: dict[int, int],
             ref_reads: list[str], dt: float) -> prog.Program:
    Dh = F.D[:, n_w:]
    sampled = p.sampled is not None
    ctrl_links = [lk for lk in links if lk.up is None or lk.down is None] if sampled else []
    nodes: list[dict[str, Any]] = []
    if sampled:
        holds = [lk.hold for lk in ctrl_links if lk.hold is not None]
        holds += list(raw.values())
        nodes.append({"links": ctrl_links, "reads": ref_reads + [lk.read for lk in ctrl_links if lk.read],
                      "holds": sorted(set(holds)), "controller": True})
    for lk in links:
        if lk.form != "plain" and lk not in ctrl_links:
            nodes.append({"links": [lk], "reads": [lk.read], "holds": [lk.hold], "controller": False})
    rows = {name: F.outputs.index(name) for nd in nodes for name in nd["reads"]}
    dep = [[bool(np.any(Dh[np.ix_([rows[r] for r in a["reads"]], b["holds"])] != 0)) if a["reads"] and b["holds"]
            else False for b in nodes] for a in nodes]
    order: list[int] = []
    left = set(range(len(nodes)))
    while left:
        ready = [a for a in sorted(left) if not any(dep[a][b] for b in left if b != a)
                 and (nodes[a]["controller"] or not dep[a][a])]
        if not ready:
            stuck = [nodes[a]["links"] for a in sorted(left)]
            what = sorted({name for lks in stuck for lk in lks for _, name in lk.chain} |
                          {f"the link into {lk.down[0][1] if lk.down else 'the controller'}" for lks in stuck
                           for lk in lks if not lk.chain})
            raise InputError(f"an algebraic loop runs through the loop elements {what}: a direct feedthrough path "
                             "leads from an element's output back to its own input (e.g. an accelerometer without "
                             "filter, a static controller and no actuator dynamics); add an anti-alias filter, "
                             "actuator dynamics or a strictly proper controller, or sample the controller")
        order.append(ready[0])
        left.remove(ready[0])
    b = Builder(dt)
    hold_regs = [-1] * n_h

    def read(name: str) -> int:
        r = rows[name]
        return b.read(prog.ReadRow(r, tuple((int(j), float(Dh[r, j])) for j in np.flatnonzero(Dh[r])), name))

    for k in order:
        nd = nodes[k]
        if nd["controller"]:
            _controller_node(p, b, nd["links"], ref_reads, read, hold_regs, raw, dt)
            continue
        lk = nd["links"][0]
        if lk.form == "correction":
            r_e, r_o, r_h = b.reg(), b.reg(), b.reg()
            b.emit(prog.Read(r_e, read(lk.read)))
            b.emit(prog.Copy(r_o, r_e))
            for e, name in lk.chain:
                e.emit(b, r_o, name)
            b.emit(prog.Sub(r_h, r_o, r_e))
            hold_regs[lk.hold] = r_h
        else:
            r_o = b.reg()
            b.emit(prog.Read(r_o, read(lk.read)))
            for e, name in lk.chain:
                e.emit(b, r_o, name)
            hold_regs[lk.hold] = r_o
    return b.program(hold_regs)


def _controller_node(p: Parts, b: Builder, links: list[Link], ref_reads: list[str], read: Any,
                     hold_regs: list[int], raw: dict[int, int], dt: float) -> None:
    """Sample the references and measurements, run the discrete law, write the commands."""
    assert p.sampled is not None
    ins = []
    for name in ref_reads:
        r = b.reg()
        b.emit(prog.Read(r, read(name)))
        ins.append(r)
    meas = sorted((lk for lk in links if lk.kind == "measurement"), key=lambda lk: lk.index)
    for lk in meas:
        r = b.reg()
        b.emit(prog.Read(r, read(lk.read)))
        for e, name in lk.chain:
            e.emit(b, r, name)
        ins.append(r)
    Ad, Bd, Cd, Dd = p.sampled.discretise(p.law)
    outs = [b.reg() for _ in range(Cd.shape[0])]
    period = whole_steps(p.sampled.period, dt, "the controller period `period`")
    nd, ny, delay = Ad.shape[0], Cd.shape[0], p.sampled.delay
    b.block(prog.DiscreteBlock(Ad, Bd, Cd, Dd, period, delay, b.mem(nd) if nd else -1,
                               b.mem(delay * ny + 1) if delay else -1, tuple(ins), tuple(outs)))
    for lk in sorted((lk for lk in links if lk.kind == "command"), key=lambda lk: lk.index):
        assert lk.hold is not None
        if lk.chain:
            r = b.reg()
            b.emit(prog.Copy(r, outs[lk.index]))
            for e, name in lk.chain:
                e.emit(b, r, name)
            hold_regs[lk.hold] = r
            hold_regs[raw[lk.index]] = outs[lk.index]
        else:
            hold_regs[lk.hold] = outs[lk.index]
