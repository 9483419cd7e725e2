"""The numba peers of ``wingrs bench``: W1 on groups of runs held in SIMD lanes, a ``prange`` over threads.

Two kernels, compiled for the system's sizes (``n`` states, ``p`` noise inputs, ``q``
outputs, compile-time constants of the closure) and cached on disk (``cache=True``):

- ``rk4``: classic four-stage RK4 with the input held over the step, on noise fed to it
  (the engine's, so that every run can be compared with ``scipy.signal.lsim``);
- ``onestep``: the RK4 one-step matrix ``[x_{k+1}; z_k] = M [x_k; w_k]``, the standard
  normals drawn in the kernel with numba's ``np.random.standard_normal`` (one Mersenne
  Twister per thread, reseeded at the start of every run with that run's seed: the
  energies do not depend on the thread count; numba's generator is numpy's legacy
  ``RandomState``, so ``RandomState(seed).standard_normal((steps, p))`` reproduces a run's
  noise outside the kernel).

Both kernels are ``fastmath=True`` and allocate nothing: the state, stages and energies of
a group of :data:`LANES` runs live in per-thread scratch rows passed in, ``(rows, LANES)``
contiguous, and the output and its energy are accumulated in the step that computes them.

How they are written, and why. Measured on W1 (n = 12, p = q = 2), 1,024 runs x 1 s, one
thread, CPU time, the best of 5 in one process, as a multiple of wingrs on one thread in the
same process (two series, load average 1.1 and 4.1 on the 2-core AVX-512 machine):

- Loop order. The lanes are the innermost loop of every product (``out[i, :] = sum_j M[i, j]
  v[j, :]``) and the ``j`` loop's trip count is a compile-time constant: LLVM unrolls it and
  vectorises the lane loop with the accumulator in a register over all ``j``
  (``vfmadd231pd zmm`` on a broadcast ``M[i, j]``). RK4 2.1-2.3x, one-step 4.0-4.5x.
- Tried and dropped: the same with the sizes known only at run time (the accumulator stored
  and reloaded at every ``j``): RK4 4.7-5.3x, one-step 4.7-4.8x. Eight lanes in eight scalar
  accumulators: with ``fastmath`` LLVM vectorises the ``j`` reduction instead (8 wide, never
  entered at n = 12) and the lanes stay scalar; numba leaves LLVM's SLP vectoriser off (numba
  issue 8705, a miscompilation), and forced on (``NUMBA_SLP_VECTORIZE=1``) that form gave RK4
  4.2x. One run per iteration, the state in local rows, dot products over ``j``: RK4 8.3-9.9x,
  one-step 5.5-5.8x.
- Lanes: 32, one whole vector iteration of the lane loop as LLVM vectorises it on AVX-512 (8
  doubles, interleaved 4) and two on AVX2; at 8 and 16 lanes the loop falls into its scalar
  remainder (RK4 14.8x and 13.3x where 32 lanes gave 3.0x), 64 lanes gave 3.4x. Compiled for
  AVX2 (``NUMBA_CPU_NAME=haswell`` on the same machine, against the engine's AVX-512 path,
  which cannot be forced to AVX2 here): RK4 3.7x at 32 lanes and 3.3x at 64, one-step 6.9x at
  32 and 5.5x at 16 (load average 5: within the noise of each other); 16 ymm registers cannot
  hold the 12 hoisted ``M[i, j]`` broadcasts and the accumulators, so AVX2 spills. 32 is kept
  for both.
- The one-step kernel's time is mostly numba's generator: drawing the normals alone took
  3.2x wingrs's whole run (about 28 ns per normal). Each run's normals are drawn with its own
  seed into a per-thread buffer ``(steps, p, LANES)`` before the group's time loop, since one
  thread's generator cannot serve 32 runs' streams at once.
- Threads: a ``prange`` over one contiguous chunk of groups per numba thread, each with its
  own scratch rows (no false sharing, nothing allocated in the kernel).

Imported only by :mod:`wingrs.bench_peers` (numba is the optional extra ``wingrs[bench]``).

Imports: numba, numpy.
"""

from __future__ import annotations

import functools
from typing import Any

import numba
import numpy as np

__all__ = ["LANES", "kernels"]

#: Runs per group, the lanes of every product (see the module docstring for the choice).
LANES = 32


@numba.njit(inline="always", fastmath=True)
def _product(M: Any, v: Any, b: Any, out: Any, nj: int, bias: bool) -> None:  # pragma: no cover - compiled
    """``out[i, :] = (b[i, :] if bias else 0) + sum_{j < nj} M[i, j] v[j, :]``.

    Inlined where ``nj`` and ``bias`` are constants of the kernel, so that the ``j`` loop is
    unrolled and the lane loop vectorised with its accumulator in a register.
    """
    for i in range(M.shape[0]):
        o = out[i]
        for lane in range(LANES):
            s = b[i, lane] if bias else 0.0
            for j in range(nj):
                s += M[i, j] * v[j, lane]
            o[lane] = s


@functools.lru_cache(maxsize=8)
def kernels(n: int, p: int, q: int) -> tuple[Any, Any]:
    """The compiled ``(rk4, onestep)`` kernels for ``n`` states, ``p`` inputs and ``q`` outputs.

    Parameters
    ----------
    n, p, q : int
        State, input and output dimensions (compile-time constants of the kernels).

    Returns
    -------
    (rk4, onestep)
        ``rk4(X, E, W, A, B, C, D, dt, S, Z)``: advance every group ``g`` (state ``X[g]``,
        ``(n, LANES)``) over the noise block ``W[g]`` ``(steps, p, LANES)``, adding
        ``dt |C x_k + D w_k|^2`` of each step to ``E[g]`` ``(LANES,)``; scratch ``S``
        ``(chunks, 5, n, LANES)`` and ``Z`` ``(chunks, q + 1, LANES)``, one chunk of groups
        per row.

        ``onestep(E, seeds, M, steps, dt, Sa, Sb, Se, N)``: from rest, ``steps`` steps of
        ``[x; z] = M [x; w]`` (``M`` ``(n + q, n + p)``) on standard normals drawn in the
        kernel, ``E[g] = dt sum_k |z_k|^2``; run ``(g, lane)`` seeds numba's generator with
        ``seeds[g, lane]``; scratch ``Sa`` ``(chunks, n + p, LANES)``, ``Sb`` ``(chunks,
        n + q, LANES)``, ``Se`` ``(chunks, LANES)``, ``N`` ``(chunks, steps, p, LANES)``.
    """
    nl, npp = n * LANES, n + p

    @numba.njit(parallel=True, fastmath=True, cache=True)
    def rk4(X: Any, E: Any, W: Any, A: Any, B: Any, C: Any, D: Any, dt: float, S: Any,
            Z: Any) -> None:  # pragma: no cover - compiled
        groups, m, chunks = X.shape[0], W.shape[1], S.shape[0]
        h2, h6 = 0.5 * dt, dt / 6.0
        for c in numba.prange(chunks):
            x, bw, xs, ka, acc = S[c, 0], S[c, 1], S[c, 2], S[c, 3], S[c, 4]
            xf, xsf, kaf, accf = x.reshape(nl), xs.reshape(nl), ka.reshape(nl), acc.reshape(nl)
            z, e = Z[c, :q], Z[c, q]
            for g in range(c * groups // chunks, (c + 1) * groups // chunks):
                for i in range(n):
                    for lane in range(LANES):
                        x[i, lane] = X[g, i, lane]
                for lane in range(LANES):
                    e[lane] = 0.0
                for k in range(m):
                    w = W[g, k]
                    _product(C, x, z, z, n, False)
                    _product(D, w, z, z, p, True)  # z += D w
                    for i in range(q):
                        zi = z[i]
                        for lane in range(LANES):
                            e[lane] += zi[lane] * zi[lane]
                    _product(B, w, bw, bw, p, False)
                    _product(A, x, bw, ka, n, True)
                    for t in range(nl):
                        accf[t] = kaf[t]
                        xsf[t] = xf[t] + h2 * kaf[t]
                    _product(A, xs, bw, ka, n, True)
                    for t in range(nl):
                        accf[t] += 2.0 * kaf[t]
                        xsf[t] = xf[t] + h2 * kaf[t]
                    _product(A, xs, bw, ka, n, True)
                    for t in range(nl):
                        accf[t] += 2.0 * kaf[t]
                        xsf[t] = xf[t] + dt * kaf[t]
                    _product(A, xs, bw, ka, n, True)
                    for t in range(nl):
                        xf[t] += h6 * (accf[t] + kaf[t])
                for i in range(n):
                    for lane in range(LANES):
                        X[g, i, lane] = x[i, lane]
                for lane in range(LANES):
                    E[g, lane] += e[lane] * dt

    @numba.njit(parallel=True, fastmath=True, cache=True)
    def onestep(E: Any, seeds: Any, M: Any, m: int, dt: float, Sa: Any, Sb: Any, Se: Any,
                N: Any) -> None:  # pragma: no cover - compiled
        groups, chunks = E.shape[0], Sa.shape[0]
        for c in numba.prange(chunks):
            a, b, e, normals = Sa[c], Sb[c], Se[c], N[c]
            for g in range(c * groups // chunks, (c + 1) * groups // chunks):
                for lane in range(LANES):
                    np.random.seed(seeds[g, lane])  # noqa: NPY002 - numba's per-thread generator
                    for k in range(m):
                        for j in range(p):
                            normals[k, j, lane] = np.random.standard_normal()  # noqa: NPY002
                for i in range(n):
                    for lane in range(LANES):
                        a[i, lane] = 0.0
                for lane in range(LANES):
                    e[lane] = 0.0
                for k in range(m):
                    for j in range(p):
                        for lane in range(LANES):
                            a[n + j, lane] = normals[k, j, lane]
                    _product(M, a, a, b, npp, False)
                    for i in range(n, n + q):
                        bi = b[i]
                        for lane in range(LANES):
                            e[lane] += bi[lane] * bi[lane]
                    for i in range(n):
                        for lane in range(LANES):
                            a[i, lane] = b[i, lane]
                for lane in range(LANES):
                    E[g, lane] = e[lane] * dt

    return rk4, onestep
