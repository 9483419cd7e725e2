"""The per-step program of a loop: the op list as one validated value, and its plain-data form.

A loop is one fused continuous linear system F (inputs ``w`` driven by the engine and ``h``
held inputs) plus this program, which the engine runs at every sample ``k = 0 .. N`` between
the fused product and the state update:

1. ``o_k = C x_k + D_w w_k`` (the read rows and the observed rows);
2. the ops, in order, on the registers ``r`` (f64, persist across steps, start at 0) and the
   memory ``m`` (persists, starts at :attr:`Program.memory_init`);
3. the observed outputs ``z_k = o_k + D_h h_k``, ``h_k = r[hold_regs]`` after step 2;
4. if ``k < N``: ``x_{k+1} = Phi x_k + Gamma_w w_k + Gamma_h h_k``.

The ops (exact semantics; every implementation must agree to rounding):

``Read(dst, i)``
    ``r[dst] = o_k[reads[i].row] + sum_(j, c in reads[i].dh) c * r[hold_regs[j]]``, with the
    hold registers as they are at this point of step k ("sample before update").
``Copy(dst, src)``, ``Sub(dst, a, b)``, ``Gain(dst, src, g)``
    ``r[dst] = r[src]``, ``r[a] - r[b]``, ``g * r[src]``.
``Saturate(reg, lo, hi, rec)``
    clamp to ``[lo, hi]``; active when clamped (strictly outside).
``RateLimit(reg, mem, down, up, rec)``
    ``prev = m[mem]``; ``r = clamp(r, prev + down, prev + up)`` (``down < 0 < up``, already
    times dt); ``m[mem] = r``; active when clamped.
``DeadZone(reg, lo, hi, rec)``
    ``r = r - clamp(r, lo, hi)``; active when ``lo <= r <= hi`` (the output is zero).
``Backlash(reg, mem, half, rec)``
    ``out = m[mem]``; if ``r > out + half``: ``out = r - half``; elif ``r < out - half``:
    ``out = r + half``; ``r = out``; ``m[mem] = out``; active when ``out`` did not change.
``Quantize(reg, q)``
    ``r = q * floor(r / q + 0.5)``.
``Delay(reg, mem, len)``
    a ring of ``len`` slots ``m[mem .. mem + len - 1]``, its index at ``m[mem + len]``:
    ``out = ring[idx]``; ``ring[idx] = r``; ``idx = (idx + 1) % len``; ``r = out``.
``Discrete(block)``
    only when ``k % period == 0``: ``u = r[ins]``; ``y = Cd xd + Dd u``; ``xd = Ad xd + Bd u``
    (``xd`` at ``m[state_mem ..]``); then, when ``delay > 0``, ``y`` passes through a ring of
    ``delay`` vectors at ``m[queue_mem + slot * ny + i]`` with its index at
    ``m[queue_mem + delay * ny]`` (``out = ring[idx]; ring[idx] = y; idx = (idx + 1) % delay``);
    ``r[outs] = out`` (or ``y`` without delay). On other steps nothing happens: ``r[outs]`` hold.

Records: per run and record, the first time it was active (``+inf`` if never) and the number
of samples in which it was active.

Holds: the op classes, :class:`ReadRow`, :class:`DiscreteBlock`, :class:`Program` and
:data:`OP_CODES`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from .._equality import ValueEquality
from ..errors import InputError

__all__ = ["Read", "Copy", "Sub", "Gain", "Saturate", "RateLimit", "DeadZone", "Backlash", "Quantize", "Delay",
           "Discrete", "ReadRow", "DiscreteBlock", "Program", "OP_CODES"]


@dataclass(frozen=True)
class Read:
    """``r[dst] = o_k[reads[i].row] + sum c * r[hold_regs[j]]``."""

    dst: int
    i: int
    code: ClassVar[int] = 0


@dataclass(frozen=True)
class Copy:
    """``r[dst] = r[src]``."""

    dst: int
    src: int
    code: ClassVar[int] = 1


@dataclass(frozen=True)
class Sub:
    """``r[dst] = r[a] - r[b]``."""

    dst: int
    a: int
    b: int
    code: ClassVar[int] = 2


@dataclass(frozen=True)
class Saturate:
    """Clamp ``r[reg]`` to ``[lo, hi]``; record ``rec`` is active when it clamps."""

    reg: int
    lo: float
    hi: float
    rec: int
    code: ClassVar[int] = 3


@dataclass(frozen=True)
class RateLimit:
    """Clamp the change of ``r[reg]`` from ``m[mem]`` to ``[down, up]`` (per step)."""

    reg: int
    mem: int
    down: float
    up: float
    rec: int
    code: ClassVar[int] = 4


@dataclass(frozen=True)
class DeadZone:
    """``r = r - clamp(r, lo, hi)``; active inside ``[lo, hi]``."""

    reg: int
    lo: float
    hi: float
    rec: int
    code: ClassVar[int] = 5


@dataclass(frozen=True)
class Backlash:
    """Play of ``2 half`` with memory ``m[mem]``; active while the output does not move."""

    reg: int
    mem: int
    half: float
    rec: int
    code: ClassVar[int] = 6


@dataclass(frozen=True)
class Quantize:
    """``r = q floor(r / q + 0.5)``."""

    reg: int
    q: float
    code: ClassVar[int] = 7


@dataclass(frozen=True)
class Delay:
    """A delay of ``len`` steps through a ring at ``m[mem ..]`` (index at ``m[mem + len]``)."""

    reg: int
    mem: int
    len: int
    code: ClassVar[int] = 8


@dataclass(frozen=True)
class Gain:
    """``r[dst] = g r[src]``."""

    dst: int
    src: int
    g: float
    code: ClassVar[int] = 10


@dataclass(frozen=True)
class Discrete:
    """Run discrete block ``block`` (only on its sample steps)."""

    block: int
    code: ClassVar[int] = 9


Op = Read | Copy | Sub | Gain | Saturate | RateLimit | DeadZone | Backlash | Quantize | Delay | Discrete

#: Op class -> integer code of the plain-data form.
OP_CODES: dict[type, int] = {c: c.code for c in (Read, Copy, Sub, Saturate, RateLimit, DeadZone, Backlash, Quantize,
                                                 Delay, Discrete, Gain)}

# plain-data layout: integer fields (op_int[:, 0..3]) and real fields (op_real[:, 0..1]) of each op
_INT_FIELDS = {Read: ("dst", "i"), Copy: ("dst", "src"), Sub: ("dst", "a", "b"), Saturate: ("reg", "rec"),
               RateLimit: ("reg", "mem", "rec"), DeadZone: ("reg", "rec"), Backlash: ("reg", "mem", "rec"),
               Quantize: ("reg",), Delay: ("reg", "mem", "len"), Discrete: ("block",), Gain: ("dst", "src")}
_REAL_FIELDS = {Saturate: ("lo", "hi"), RateLimit: ("down", "up"), DeadZone: ("lo", "hi"), Backlash: ("half",),
                Quantize: ("q",), Gain: ("g",)}


@dataclass(frozen=True, eq=False)
class ReadRow(ValueEquality):
    """A row of F the program reads: ``o_k[row]`` plus its feedthrough ``dh`` from the hold inputs.

    Attributes
    ----------
    row : int
        Output row of F.
    dh : tuple of (int, float)
        ``(j, D_h[row, j])`` for every non-zero feedthrough entry from hold input ``j``.
    name : str
        The signal read.
    """

    row: int
    dh: tuple[tuple[int, float], ...]
    name: str = ""


@dataclass(frozen=True, eq=False)
class DiscreteBlock(ValueEquality):
    """A discrete linear block run every ``period`` engine steps, with ``delay`` samples of output delay.

    Attributes
    ----------
    Ad, Bd, Cd, Dd : ndarray
        ``xd+ = Ad xd + Bd u``, ``y = Cd xd + Dd u``.
    period : int
        Engine steps per sample (>= 1).
    delay : int
        Samples of computational delay (>= 0).
    state_mem : int
        First memory slot of ``xd`` (``nd`` slots).
    queue_mem : int
        First memory slot of the delay ring (``delay * ny + 1`` slots; -1 without delay).
    ins, outs : tuple of int
        Input and output registers.
    """

    Ad: np.ndarray
    Bd: np.ndarray
    Cd: np.ndarray
    Dd: np.ndarray
    period: int
    delay: int
    state_mem: int
    queue_mem: int
    ins: tuple[int, ...]
    outs: tuple[int, ...]

    @property
    def memory(self) -> list[tuple[int, int]]:
        """The memory ranges (start, length) the block owns."""
        nd, ny = self.Ad.shape[0], self.Cd.shape[0]
        out = [(self.state_mem, nd)] if nd else []
        if self.delay:
            out.append((self.queue_mem, self.delay * ny + 1))
        return out


@dataclass(frozen=True, eq=False)
class Program(ValueEquality):
    """The validated per-step program of a loop (see the module docstring for the semantics).

    Attributes
    ----------
    ops : tuple of ops
        Run in order at every sample.
    n_regs, n_mem : int
        Registers and memory slots per run.
    hold_regs : tuple of int
        ``hold_regs[j]`` is the register whose value is the held input ``h_j`` of F.
    reads : tuple of ReadRow
        The rows of F the ``Read`` ops read.
    blocks : tuple of DiscreteBlock
        The discrete blocks of the ``Discrete`` ops.
    records : tuple of str
        Names of the records (one per limiting op).
    memory_init : ndarray
        Initial memory (rate limiters' initial outputs; zeros elsewhere).
    """

    ops: tuple[Op, ...]
    n_regs: int
    n_mem: int
    hold_regs: tuple[int, ...]
    reads: tuple[ReadRow, ...]
    blocks: tuple[DiscreteBlock, ...] = ()
    records: tuple[str, ...] = ()
    memory_init: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        init = np.ascontiguousarray(np.asarray(self.memory_init, dtype=float).reshape(-1))
        if init.size == 0 and self.n_mem:
            init = np.zeros(self.n_mem)
        init.setflags(write=False)
        object.__setattr__(self, "memory_init", init)
        _validate(self)

    @property
    def n_rec(self) -> int:
        """Number of records."""
        return len(self.records)

    @property
    def n_hold(self) -> int:
        """Number of held inputs ``h``."""
        return len(self.hold_regs)

    def to_arrays(self) -> dict[str, Any]:
        """The program as plain arrays (what the binding converts into the engine's value).

        Returns
        -------
        dict
            ``n_regs``, ``n_mem``, ``n_rec`` (int); ``op_code`` (int64, (n_ops,), :data:`OP_CODES`);
            ``op_int`` (int64, (n_ops, 4): the integer fields of each op in declaration order,
            -1 where unused: Read (dst, i), Copy (dst, src), Sub (dst, a, b), Saturate (reg, rec),
            RateLimit (reg, mem, rec), DeadZone (reg, rec), Backlash (reg, mem, rec), Quantize
            (reg), Delay (reg, mem, len), Discrete (block), Gain (dst, src)); ``op_real`` (float64,
            (n_ops, 2): (lo, hi), (down, up), (half,), (q,), (g,), NaN where unused);
            ``hold_regs`` (int64); ``read_row`` (int64, (n_reads,)); ``read_dh_start`` (int64,
            (n_reads + 1,)), ``read_dh_index`` (int64) and ``read_dh_value`` (float64): the
            feedthrough of read ``i`` is ``read_dh_*[start[i]:start[i + 1]]``; ``memory_init``
            (float64, (n_mem,)); ``records`` (list of str); ``blocks``: a list of dicts with
            ``Ad, Bd, Cd, Dd`` (float64, C order), ``period, delay, state_mem, queue_mem`` (int)
            and ``ins, outs`` (int64 arrays).
        """
        n = len(self.ops)
        code = np.empty(n, dtype=np.int64)
        ints = np.full((n, 4), -1, dtype=np.int64)
        reals = np.full((n, 2), np.nan)
        for k, op in enumerate(self.ops):
            code[k] = OP_CODES[type(op)]
            for c, name in enumerate(_INT_FIELDS[type(op)]):
                ints[k, c] = getattr(op, name)
            for c, name in enumerate(_REAL_FIELDS.get(type(op), ())):
                reals[k, c] = getattr(op, name)
        start = np.cumsum([0] + [len(r.dh) for r in self.reads]).astype(np.int64)
        return {
            "n_regs": self.n_regs, "n_mem": self.n_mem, "n_rec": self.n_rec,
            "op_code": code, "op_int": ints, "op_real": reals,
            "hold_regs": np.asarray(self.hold_regs, dtype=np.int64),
            "read_row": np.asarray([r.row for r in self.reads], dtype=np.int64),
            "read_dh_start": start,
            "read_dh_index": np.asarray([j for r in self.reads for j, _ in r.dh], dtype=np.int64),
            "read_dh_value": np.asarray([c for r in self.reads for _, c in r.dh], dtype=float),
            "memory_init": np.array(self.memory_init),
            "records": list(self.records),
            "blocks": [{"Ad": np.ascontiguousarray(b.Ad), "Bd": np.ascontiguousarray(b.Bd),
                        "Cd": np.ascontiguousarray(b.Cd), "Dd": np.ascontiguousarray(b.Dd), "period": b.period,
                        "delay": b.delay, "state_mem": b.state_mem, "queue_mem": b.queue_mem,
                        "ins": np.asarray(b.ins, dtype=np.int64), "outs": np.asarray(b.outs, dtype=np.int64)}
                       for b in self.blocks],
        }

    def describe(self) -> str:
        """The ops one per line, readable."""
        lines = []
        for op in self.ops:
            args = ", ".join(f"{f.name}={getattr(op, f.name)!r}" for f in fields(op))
            lines.append(f"{type(op).__name__}({args})")
        return "\n".join(lines)


# --- validation ---------------------------------------------------------------------------

def _bad(msg: str) -> InputError:
    return InputError(f"invalid loop program: {msg}")


def _index(val: Any, limit: int, what: str) -> None:
    if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or not 0 <= int(val) < limit:
        raise _bad(f"{what} = {val!r} is not an index in 0..{limit - 1}")


def _finite(val: Any, what: str) -> float:
    if isinstance(val, bool) or not isinstance(val, (int, float, np.integer, np.floating)) or not math.isfinite(val):
        raise _bad(f"{what} = {val!r} must be a finite number")
    return float(val)


def _claim(owned: list[tuple[int, int, str]], start: int, length: int, who: str, n_mem: int) -> None:
    if length < 1 or start < 0 or start + length > n_mem:
        raise _bad(f"{who} needs memory slots {start}..{start + length - 1}, outside 0..{n_mem - 1}")
    for s, n, other in owned:
        if start < s + n and s < start + length:
            raise _bad(f"{who} and {other} share memory slots")
    owned.append((start, length, who))


def _validate_op(op: Any, k: int, p: Program, owned: list[tuple[int, int, str]], used_rec: set[int]) -> None:
    who = f"op {k} ({type(op).__name__})"
    for name in _INT_FIELDS[type(op)]:
        val = getattr(op, name)
        limit = {"dst": p.n_regs, "src": p.n_regs, "a": p.n_regs, "b": p.n_regs, "reg": p.n_regs,
                 "i": len(p.reads), "rec": p.n_rec, "block": len(p.blocks), "mem": p.n_mem, "len": 2**31}[name]
        _index(val, limit, f"{who}.{name}")
    for name in _REAL_FIELDS.get(type(op), ()):
        _finite(getattr(op, name), f"{who}.{name}")
    if isinstance(op, (Saturate, DeadZone)) and not op.lo < op.hi:
        raise _bad(f"{who}: lo = {op.lo} must be below hi = {op.hi}")
    if isinstance(op, RateLimit) and not op.down < 0 < op.up:
        raise _bad(f"{who}: needs down < 0 < up; got down = {op.down}, up = {op.up}")
    if isinstance(op, Backlash) and not op.half > 0:
        raise _bad(f"{who}: half = {op.half} must be > 0")
    if isinstance(op, Quantize) and not op.q > 0:
        raise _bad(f"{who}: q = {op.q} must be > 0")
    if isinstance(op, RateLimit | Backlash):
        _claim(owned, op.mem, 1, who, p.n_mem)
    if isinstance(op, Delay):
        if op.len < 1:
            raise _bad(f"{who}: len = {op.len} must be >= 1")
        _claim(owned, op.mem, op.len + 1, who, p.n_mem)
    if isinstance(op, Discrete):
        for start, length in p.blocks[op.block].memory:
            _claim(owned, start, length, f"{who} (block {op.block})", p.n_mem)
    rec = getattr(op, "rec", None)
    if rec is not None:
        if rec in used_rec:
            raise _bad(f"record {rec} ({p.records[rec]!r}) is written by more than one op")
        used_rec.add(rec)


def _validate_block(b: DiscreteBlock, i: int, n_regs: int) -> None:
    who = f"block {i}"
    mats = {}
    for name in ("Ad", "Bd", "Cd", "Dd"):
        arr = np.asarray(getattr(b, name), dtype=float)
        if arr.ndim != 2 or not np.all(np.isfinite(arr)):
            raise _bad(f"{who}.{name} must be a finite matrix; got shape {arr.shape}")
        mats[name] = arr
    nd, ni, ny = mats["Ad"].shape[0], len(b.ins), len(b.outs)
    for name, shape in (("Ad", (nd, nd)), ("Bd", (nd, ni)), ("Cd", (ny, nd)), ("Dd", (ny, ni))):
        if mats[name].shape != shape:
            raise _bad(f"{who}.{name} must have shape {shape}; got {mats[name].shape}")
    for r in (*b.ins, *b.outs):
        _index(r, n_regs, f"{who} register")
    if len(set(b.outs)) != len(b.outs):
        raise _bad(f"{who} writes a register twice")
    _index(b.period, 2**62, f"{who}.period")
    if b.period < 1 or b.delay < 0:
        raise _bad(f"{who}: period = {b.period} must be >= 1 and delay = {b.delay} >= 0")
    if b.delay and b.queue_mem < 0:
        raise _bad(f"{who}: a delay needs queue memory")


def _validate(p: Program) -> None:
    for name in ("n_regs", "n_mem"):
        val = getattr(p, name)
        if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 0:
            raise _bad(f"{name} = {val!r} must be a whole number >= 0")
    if p.memory_init.shape != (p.n_mem,) or not np.all(np.isfinite(p.memory_init)):
        raise _bad(f"memory_init must be {p.n_mem} finite values; got shape {p.memory_init.shape}")
    for j, reg in enumerate(p.hold_regs):
        _index(reg, p.n_regs, f"hold_regs[{j}]")
    if len(set(p.hold_regs)) != len(p.hold_regs):
        raise _bad("two held inputs share a register")
    for i, rd in enumerate(p.reads):
        if not isinstance(rd, ReadRow):
            raise _bad(f"reads[{i}] must be a ReadRow")
        _index(rd.row, 2**62, f"reads[{i}].row")
        for j, c in rd.dh:
            _index(j, len(p.hold_regs), f"reads[{i}].dh hold index")
            if _finite(c, f"reads[{i}].dh value") == 0.0:
                raise _bad(f"reads[{i}].dh lists a zero entry")
    for i, b in enumerate(p.blocks):
        _validate_block(b, i, p.n_regs)
    owned: list[tuple[int, int, str]] = []
    used_rec: set[int] = set()
    for k, op in enumerate(p.ops):
        if type(op) not in OP_CODES:
            raise _bad(f"op {k} is not a program op; got {type(op).__name__}")
        _validate_op(op, k, p, owned, used_rec)
    if len(used_rec) != p.n_rec:
        unused = sorted(set(range(p.n_rec)) - used_rec)
        raise _bad(f"records {[p.records[r] for r in unused]} are written by no op")
    blocks_used = [op.block for op in p.ops if isinstance(op, Discrete)]
    if sorted(blocks_used) != list(range(len(p.blocks))):
        raise _bad("every discrete block must be run by exactly one Discrete op")


def check_rows(p: Program, n_outputs: int, Dh: np.ndarray, names: Sequence[str]) -> None:
    """Check that the reads of ``p`` are rows of F and list exactly F's non-zero ``D_h`` entries."""
    for i, rd in enumerate(p.reads):
        if not 0 <= rd.row < n_outputs:
            raise _bad(f"reads[{i}].row = {rd.row} is not an output of F ({n_outputs} outputs)")
        nz = tuple((int(j), float(Dh[rd.row, j])) for j in np.flatnonzero(Dh[rd.row]))
        if nz != tuple((int(j), float(c)) for j, c in rd.dh):
            raise _bad(f"reads[{i}] ({names[rd.row]!r}) does not list F's feedthrough D_h of that row")

