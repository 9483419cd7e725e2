"""An independent numpy reference for loops with a per-step program, one run at a time.

Written apart from the library from the semantics in ``wingrs/loop/program.py`` (the contract
with the Rust engine): it reads only the fused system F (its matrices), the engine step and
the program's plain-data form (``Program.to_arrays()``), discretises F itself (the RK4 one-step
matrix and the exact zero-order hold from their formulas, not ``wingrs.step_map``) and runs the
ops with its own code. The engine's per-step program is to be checked against :func:`run`.

Per sample ``k = 0 .. N``: ``o = C x + D_w w_k``; the ops; ``z_k = o + D_h h_k``; then
``x_{k+1} = Phi x_k + Gamma_w w_k + Gamma_h h_k``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

#: The op codes of the plain-data form (the table of ``Program.to_arrays``).
READ, COPY, SUB, SATURATE, RATE_LIMIT, DEAD_ZONE, BACKLASH, QUANTIZE, DELAY, DISCRETE, GAIN = range(11)


def rk4_map(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Classic RK4 on ``x' = A x + B w`` with ``w`` held: ``Phi = sum (hA)^j / j!`` (j <= 4), ``Gamma``."""
    n = A.shape[0]
    hA = dt * A
    eye = np.eye(n)
    hA2 = hA @ hA
    hA3 = hA2 @ hA
    Phi = eye + hA + hA2 / 2 + hA3 / 6 + hA3 @ hA / 24
    Gamma = dt * (eye + hA / 2 + hA2 / 6 + hA3 / 24) @ B
    return Phi, Gamma


def zoh_map(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The exact zero-order hold: ``expm([[A, B], [0, 0]] dt)``."""
    n, p = B.shape
    M = np.zeros((n + p, n + p))
    M[:n, :n], M[:n, n:] = A, B
    E = sla.expm(M * dt)
    return E[:n, :n], E[:n, n:]


@dataclass
class Run:
    """One reference run.

    Attributes
    ----------
    z : ndarray (outputs, N + 1)
        Observed outputs ``z_k``.
    x : ndarray (states, N + 1)
        States.
    h : ndarray (held inputs, N + 1)
        The held inputs written at each sample.
    first : ndarray (records,)
        First time each record was active (inf: never).
    count : ndarray (records,)
        Samples in which each record was active.
    diverged_at : float
        When the state's 1-norm left ``bound`` (inf: never).
    """

    z: np.ndarray
    x: np.ndarray
    h: np.ndarray
    first: np.ndarray
    count: np.ndarray
    diverged_at: float = math.inf

    def fraction(self) -> np.ndarray:
        """Fraction of the samples in which each record was active."""
        return self.count / self.z.shape[1]


class Interpreter:
    """The registers, memory and records of one run, and the ops of the plain-data program."""

    def __init__(self, arrays: dict, n_hold: int) -> None:
        self.a = arrays
        self.r = np.zeros(arrays["n_regs"])
        self.m = np.array(arrays["memory_init"], dtype=float)
        self.first = np.full(arrays["n_rec"], np.inf)
        self.count = np.zeros(arrays["n_rec"], dtype=np.int64)
        self.hold = np.asarray(arrays["hold_regs"], dtype=int)
        start = arrays["read_dh_start"]
        self.dh = [(arrays["read_dh_index"][start[i]:start[i + 1]], arrays["read_dh_value"][start[i]:start[i + 1]])
                   for i in range(len(arrays["read_row"]))]
        assert self.hold.size == n_hold

    def _active(self, rec: int, t: float) -> None:
        self.count[rec] += 1
        if self.first[rec] == np.inf:
            self.first[rec] = t

    def step(self, k: int, t: float, o: np.ndarray) -> None:
        """Run every op at sample ``k`` (time ``t``) on the base outputs ``o``."""
        r, m = self.r, self.m
        for code, iv, fv in zip(self.a["op_code"], self.a["op_int"], self.a["op_real"], strict=True):
            if code == READ:
                idx, val = self.dh[iv[1]]
                r[iv[0]] = o[self.a["read_row"][iv[1]]] + sum(c * r[self.hold[j]] for j, c in zip(idx, val,
                                                                                                   strict=True))
            elif code == COPY:
                r[iv[0]] = r[iv[1]]
            elif code == SUB:
                r[iv[0]] = r[iv[1]] - r[iv[2]]
            elif code == GAIN:
                r[iv[0]] = fv[0] * r[iv[1]]
            elif code == SATURATE:
                e = r[iv[0]]
                if e < fv[0] or e > fv[1]:
                    r[iv[0]] = fv[0] if e < fv[0] else fv[1]
                    self._active(iv[1], t)
            elif code == RATE_LIMIT:
                prev, e = m[iv[1]], r[iv[0]]
                lo, hi = prev + fv[0], prev + fv[1]
                if e < lo or e > hi:
                    e = lo if e < lo else hi
                    self._active(iv[2], t)
                r[iv[0]] = m[iv[1]] = e
            elif code == DEAD_ZONE:
                e = r[iv[0]]
                if fv[0] <= e <= fv[1]:
                    r[iv[0]] = 0.0
                    self._active(iv[1], t)
                else:
                    r[iv[0]] = e - (fv[0] if e < fv[0] else fv[1])
            elif code == BACKLASH:
                out, e, half = m[iv[1]], r[iv[0]], fv[0]
                if e > out + half:
                    out = e - half
                elif e < out - half:
                    out = e + half
                else:
                    self._active(iv[2], t)
                r[iv[0]] = m[iv[1]] = out
            elif code == QUANTIZE:
                r[iv[0]] = fv[0] * math.floor(r[iv[0]] / fv[0] + 0.5)
            elif code == DELAY:
                base, n = iv[1], iv[2]
                idx = int(m[base + n])
                out = m[base + idx]
                m[base + idx] = r[iv[0]]
                m[base + n] = (idx + 1) % n
                r[iv[0]] = out
            elif code == DISCRETE:
                self._discrete(self.a["blocks"][iv[0]], k)
            else:
                raise AssertionError(f"unknown op code {code}")

    def _discrete(self, blk: dict, k: int) -> None:
        if k % blk["period"]:
            return
        r, m = self.r, self.m
        u = r[blk["ins"]]
        nd, ny = blk["Ad"].shape[0], blk["Cd"].shape[0]
        xd = m[blk["state_mem"]:blk["state_mem"] + nd] if nd else np.zeros(0)
        y = blk["Cd"] @ xd + blk["Dd"] @ u
        if nd:
            m[blk["state_mem"]:blk["state_mem"] + nd] = blk["Ad"] @ xd + blk["Bd"] @ u
        if blk["delay"]:
            q, d = blk["queue_mem"], blk["delay"]
            idx = int(m[q + d * ny])
            out = m[q + idx * ny:q + (idx + 1) * ny].copy()
            m[q + idx * ny:q + (idx + 1) * ny] = y
            m[q + d * ny] = (idx + 1) % d
            y = out
        r[blk["outs"]] = y


def run(loop, w: np.ndarray, *, method: str = "rk4", x0: np.ndarray | None = None,
        bound: float | None = None, dt: float | None = None) -> Run:
    """One run of ``loop`` (a LoopSystem) under the input samples ``w`` (n_w, N + 1).

    Parameters
    ----------
    loop : wingrs.loop.LoopSystem
        The loop (F, the program, the step it was built for).
    w : ndarray (n_w, N + 1)
        The ``w`` inputs at every sample (e.g. one run of ``wingrs.generate_noise``).
    method : {"rk4", "zoh"}
        The one-step map of F.
    x0 : ndarray, optional
        Initial state.
    bound : float, optional
        Stop (NaN afterwards) when the state's 1-norm exceeds it.
    dt : float, optional
        The step of a loop without program (a loop with one has its own).
    """
    F, prog = loop.system, loop.program
    n_w = loop.n_w
    w = np.asarray(w, dtype=float)
    assert w.ndim == 2 and w.shape[0] == n_w, (w.shape, n_w)
    T = w.shape[1]
    if loop.dt is not None:
        assert dt is None or dt == loop.dt
        dt = loop.dt
    assert dt is not None, "a loop without program needs dt="
    A, B, C, D = (np.asarray(M, dtype=float) for M in (F.A, F.B, F.C, F.D))
    Phi, Gamma = (rk4_map if method == "rk4" else zoh_map)(A, B, dt)
    Gw, Gh = Gamma[:, :n_w], Gamma[:, n_w:]
    Dw, Dh = D[:, :n_w], D[:, n_w:]
    n_h = B.shape[1] - n_w
    interp = Interpreter(prog.to_arrays(), n_h) if prog is not None else None
    x = np.zeros(A.shape[0]) if x0 is None else np.array(x0, dtype=float)
    z = np.full((C.shape[0], T), np.nan)
    xs = np.full((A.shape[0], T), np.nan)
    hs = np.full((n_h, T), np.nan)
    h = np.zeros(n_h)
    diverged = math.inf
    for k in range(T):
        t = k * dt
        o = C @ x + Dw @ w[:, k]
        if interp is not None:
            interp.step(k, t, o)
            h = interp.r[interp.hold]
        z[:, k] = o + Dh @ h
        xs[:, k] = x
        hs[:, k] = h
        if k < T - 1:
            x = Phi @ x + Gw @ w[:, k] + Gh @ h
            if bound is not None and np.sum(np.abs(x)) > bound:
                diverged = (k + 1) * dt
                break
    first = interp.first if interp is not None else np.zeros(0)
    count = interp.count if interp is not None else np.zeros(0, dtype=np.int64)
    return Run(z, xs, hs, first, count, diverged)


def noise(loop, std: dict[str, float], *, t_end: float, runs: int, seed: int, hold: float | None = None,
          dt: float | None = None):
    """The engine's noise for every ``w`` input of ``loop``, shape (n_w, runs, N + 1) (``wingrs.generate_noise``)."""
    import wingrs

    unknown = set(std) - set(loop.inputs)
    assert not unknown, unknown
    s = np.array([std.get(name, 0.0) for name in loop.inputs])
    return wingrs.generate_noise(s, t_end=t_end, dt=loop.dt or dt, runs=runs, hold=hold, seed=seed)


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    """``max |a - b| / max |b|`` over finite entries."""
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))
