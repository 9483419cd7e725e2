"""The interconnection algebra: linear blocks connected by named signals, algebraic loops solved once.

As python-control's ``interconnect``: the blocks are stacked (``x' = A x + B u``,
``y = C x + D u`` over every block's inputs ``u`` and outputs ``y``), every block input is a
sum of block outputs and external inputs, ``u = K y + E w``, and the algebraic loops are
solved, ``(I - D K) y = C x + D E w``. The solve follows the structure of ``D K``: outputs
outside any algebraic loop are computed in dependency order by sums of products, each
algebraic loop (a strongly connected set of outputs) by one linear solve of its own, so an
entry that is structurally zero (no feedthrough path) stays exactly zero. The system's outputs
are sums of block outputs, block inputs and external inputs.

Holds: :class:`Diagram`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..lti import StateSpace

__all__ = ["Diagram"]

#: Condition number above which ``I - D K`` counts as singular (an ill-posed algebraic loop).
ILL_POSED = 1e12


def _solve_loops(G: np.ndarray, R: np.ndarray) -> np.ndarray:
    """``Y`` with ``Y = G Y + R``, solved loop by loop in dependency order."""
    from scipy.sparse.csgraph import connected_components

    n = G.shape[0]
    Y = np.zeros_like(R)
    if n == 0:
        return Y
    _, label = connected_components(G != 0, directed=True, connection="strong")
    # the condensation is acyclic: solve a component once every component it reads is done
    done = np.zeros(n, dtype=bool)
    pending = [np.flatnonzero(label == lab) for lab in np.unique(label)]
    while pending:
        ready = [k for k, comp in enumerate(pending)
                 if np.all(done[np.setdiff1d(np.flatnonzero(np.any(G[comp] != 0, axis=0)), comp)])]
        if not ready:  # pragma: no cover - strongly connected components always condense to a DAG
            raise AssertionError("no component is ready")
        idx = pending.pop(ready[0])
        rest = np.setdiff1d(np.flatnonzero(np.any(G[idx] != 0, axis=0)), idx)
        rhs = R[idx] + G[np.ix_(idx, rest)] @ Y[rest]
        Gs = G[np.ix_(idx, idx)]
        if np.any(Gs != 0):
            M = np.eye(len(idx)) - Gs
            if np.linalg.cond(M) > ILL_POSED:
                raise InputError("the loop is algebraically ill-posed: I - D K is singular (a direct feedthrough "
                                 "path around a loop has gain 1)")
            Y[idx] = np.linalg.solve(M, rhs)
        else:
            Y[idx] = rhs
        done[idx] = True
    return Y


@dataclass
class Diagram:
    """A block diagram of linear blocks; :meth:`system` closes it into one state space.

    Blocks are stacked in the order they are added (their states in that order, named
    ``<state>`` of the block, or ``<block>.<state>`` when ``prefix_states`` is set for it).
    """

    blocks: list[tuple[str, StateSpace, str]] = field(default_factory=list)
    links: list[tuple[str, str, str, str, float]] = field(default_factory=list)
    externals: list[str] = field(default_factory=list)
    feeds: list[tuple[str, str, str, float]] = field(default_factory=list)
    outs: list[tuple[str, list[tuple[str, str, str, float]]]] = field(default_factory=list)

    def add(self, name: str, ss: StateSpace, state_prefix: str = "") -> None:
        """Add a block.

        Parameters
        ----------
        name : str
            The block's name (unique).
        ss : StateSpace
            Its dynamics, with named inputs and outputs.
        state_prefix : str, optional
            Prepended to the block's state names.
        """
        if any(b[0] == name for b in self.blocks):
            raise InputError(f"two blocks are named {name!r}")
        self.blocks.append((name, ss, state_prefix))

    def connect(self, dst: tuple[str, str], src: tuple[str, str], gain: float = 1.0) -> None:
        """Add ``gain *`` output ``src = (block, output)`` to input ``dst = (block, input)``.

        Parameters
        ----------
        dst : (str, str)
            Block and input name.
        src : (str, str)
            Block and output name.
        gain : float, optional
            Connection gain.
        """
        self.links.append((dst[0], dst[1], src[0], src[1], float(gain)))

    def input(self, name: str, dst: Sequence[tuple[str, str]] = (), gain: float = 1.0) -> None:
        """An external input ``name`` (added once, in order) that adds ``gain * name`` to each input in ``dst``.

        Parameters
        ----------
        name : str
            External input name.
        dst : sequence of (str, str)
            Block inputs it adds to.
        gain : float, optional
            Gain into each.
        """
        if name not in self.externals:
            self.externals.append(name)
        for block, port in dst:
            self.feeds.append((block, port, name, float(gain)))

    def output(self, name: str, terms: Sequence[tuple[str, str, str, float]]) -> None:
        """An output of the system: a sum of ``(kind, block, signal, gain)`` terms.

        Parameters
        ----------
        name : str
            Output name.
        terms : sequence of (str, str, str, float)
            ``kind`` is ``"out"`` (a block output), ``"in"`` (a block input, as it receives it) or
            ``"ext"`` (an external input; ``block`` is ignored).
        """
        self.outs.append((name, [(k, b, s, float(g)) for k, b, s, g in terms]))

    def system(self) -> StateSpace:
        """The closed diagram.

        Returns
        -------
        StateSpace
            Inputs the external inputs (in order added), outputs as declared.

        Raises
        ------
        InputError
            If a connection names a block or signal that does not exist, or the algebraic loop
            is ill-posed (``I - D K`` singular).
        """
        in_off, out_off, st_off = {}, {}, {}
        ni = no = ns = 0
        for name, ss, _ in self.blocks:
            in_off[name], out_off[name], st_off[name] = ni, no, ns
            ni, no, ns = ni + ss.ninputs, no + ss.noutputs, ns + ss.nstates
        A, B, C, D = np.zeros((ns, ns)), np.zeros((ns, ni)), np.zeros((no, ns)), np.zeros((no, ni))
        states: list[str] = []
        for name, ss, prefix in self.blocks:
            i, o, s = in_off[name], out_off[name], st_off[name]
            A[s:s + ss.nstates, s:s + ss.nstates] = ss.A
            B[s:s + ss.nstates, i:i + ss.ninputs] = ss.B
            C[o:o + ss.noutputs, s:s + ss.nstates] = ss.C
            D[o:o + ss.noutputs, i:i + ss.ninputs] = ss.D
            states += [prefix + x for x in ss.states]
        lookup = {name: ss for name, ss, _ in self.blocks}

        def port(block: str, sig: str, kind: str) -> int:
            ss = lookup.get(block)
            if ss is None:
                raise InputError(f"no block named {block!r}; blocks are {list(lookup)}")
            names = ss.inputs if kind == "in" else ss.outputs
            if sig not in names:
                raise InputError(f"block {block!r} has no {'input' if kind == 'in' else 'output'} {sig!r}; it has "
                                 f"{names}")
            return (in_off if kind == "in" else out_off)[block] + names.index(sig)

        nw = len(self.externals)
        K, E = np.zeros((ni, no)), np.zeros((ni, nw))
        for db, dp, sb, sp, g in self.links:
            K[port(db, dp, "in"), port(sb, sp, "out")] += g
        for db, dp, ext, g in self.feeds:
            E[port(db, dp, "in"), self.externals.index(ext)] += g
        Y = _solve_loops(D @ K, np.hstack([C, D @ E]))
        U = K @ Y
        U[:, ns:] += E
        Acl = A + B @ U[:, :ns]
        Bcl = B @ U[:, ns:]
        rows = []
        for _, terms in self.outs:
            r = np.zeros(ns + nw)
            for kind, block, sig, g in terms:
                if kind == "out":
                    r += g * Y[port(block, sig, "out")]
                elif kind == "in":
                    r += g * U[port(block, sig, "in")]
                elif kind == "ext":
                    if sig not in self.externals:
                        raise InputError(f"no external input named {sig!r}")
                    r[ns + self.externals.index(sig)] += g
                else:
                    raise InputError(f"an output term's kind is 'out', 'in' or 'ext'; got {kind!r}")
            rows.append(r)
        R = np.array(rows).reshape(len(rows), ns + nw)
        return StateSpace(Acl, Bcl, R[:, :ns], R[:, ns:], inputs=list(self.externals),
                          outputs=[n for n, _ in self.outs], states=states)
