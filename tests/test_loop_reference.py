"""The loop reference itself: its one-step maps, its op semantics on hand-computed sequences, and agreement
with today's engine on a loop whose elements never act.
"""

from __future__ import annotations

import math
import warnings
from types import SimpleNamespace

import loop_reference as ref
import numpy as np
import pytest

import wingrs
from wingrs.loop import Saturation, assemble
from wingrs.loop import program as P
from wingrs.thesis import cases


def random_stable(n, p, seed):
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(n, n))
    return M - (np.max(np.linalg.eigvals(M).real) + 1.0) * np.eye(n), rng.normal(size=(n, p))


@pytest.mark.parametrize("seed", range(3))
def test_rk4_map_is_the_four_stages_and_the_engines(seed):
    A, B = random_stable(5, 2, seed)
    h = 0.01
    Phi, Gam = ref.rk4_map(A, B, h)
    x, w = np.random.default_rng(seed).normal(size=5), np.array([0.3, -1.2])
    f = lambda y: A @ y + B @ w  # noqa: E731
    k1 = f(x)
    k2 = f(x + h / 2 * k1)
    k3 = f(x + h / 2 * k2)
    k4 = f(x + h * k3)
    assert np.allclose(Phi @ x + Gam @ w, x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), rtol=1e-14, atol=1e-14)
    ePhi, eGam = wingrs.step_map(wingrs.StateSpace(A, B, np.eye(5), np.zeros((5, 2))), h)
    assert np.allclose(Phi, ePhi, rtol=0, atol=1e-14) and np.allclose(Gam, eGam, rtol=0, atol=1e-14)
    zPhi, zGam = ref.zoh_map(A, B, h)
    ePhi, eGam = wingrs.step_map(wingrs.StateSpace(A, B, np.eye(5), np.zeros((5, 2))), h, method="zoh")
    assert np.allclose(zPhi, ePhi, rtol=0, atol=1e-13) and np.allclose(zGam, eGam, rtol=0, atol=1e-13)


def passthrough(ops, n_regs, n_mem, n_h, records=(), blocks=(), init=None, n_w=1):
    """A loop whose F has no states: o = w (n_w rows) and one output per held input (z = h)."""
    F = wingrs.StateSpace(np.zeros((0, 0)), np.zeros((0, n_w + n_h)), np.zeros((n_w + n_h, 0)),
                          np.eye(n_w + n_h))
    prog = P.Program(tuple(ops), n_regs, n_mem, tuple(range(n_regs - n_h, n_regs)),
                     tuple(P.ReadRow(i, ()) for i in range(n_w)), tuple(blocks), tuple(records),
                     np.zeros(n_mem) if init is None else np.asarray(init, float))
    return SimpleNamespace(system=F, program=prog, n_w=n_w, dt=0.5)


def outputs(loop, w):
    run = ref.run(loop, np.atleast_2d(np.asarray(w, float)))
    return run.z[loop.n_w:], run


def test_saturate_dead_zone_quantize_and_records():
    x = [0.0, 2.0, -3.0, 0.4, 1.0, -0.25, 0.25]
    loop = passthrough([P.Read(0, 0), P.Copy(1, 0), P.Saturate(1, -1.0, 1.0, 0), P.Copy(2, 0),
                        P.DeadZone(2, -0.5, 0.5, 1), P.Copy(3, 0), P.Quantize(3, 0.5)], 4, 0, 3, records=("s", "d"))
    z, run = outputs(loop, x)
    assert z[0].tolist() == [0.0, 1.0, -1.0, 0.4, 1.0, -0.25, 0.25]
    assert z[1].tolist() == [0.0, 1.5, -2.5, 0.0, 0.5, 0.0, 0.0]
    assert z[2].tolist() == [0.0, 2.0, -3.0, 0.5, 1.0, 0.0, 0.5]  # floor(x / q + 0.5): -0.25 -> 0, 0.25 -> 0.5
    assert run.count.tolist() == [2, 4] and run.first.tolist() == [0.5, 0.0]  # dt = 0.5


def test_rate_limit_starts_from_its_memory_and_backlash_holds_in_the_play():
    x = [1.0, 1.0, 1.0, -1.0, 0.2, 0.3]
    loop = passthrough([P.Read(0, 0), P.Copy(1, 0), P.RateLimit(1, 0, -0.5, 0.4, 0), P.Copy(2, 0),
                        P.Backlash(2, 1, 0.25, 1)], 3, 2, 2, records=("r", "b"), init=[0.5, 0.0])
    z, run = outputs(loop, x)
    assert np.allclose(z[0], [0.9, 1.0, 1.0, 0.5, 0.2, 0.3])
    assert np.allclose(z[1], [0.75, 0.75, 0.75, -0.75, -0.05, 0.05])
    assert run.count.tolist() == [2, 2] and run.first.tolist() == [0.0, 0.5]


def test_delay_ring_and_discrete_block_on_its_clock():
    x = np.arange(1.0, 9.0)
    # y = xd + u, xd+ = 0.5 xd + u, every 2 steps, then 1 sample of delay; and a 3-step delay line of the input
    blk = P.DiscreteBlock(np.array([[0.5]]), np.array([[1.0]]), np.array([[1.0]]), np.array([[1.0]]), 2, 1, 4, 5,
                          (0,), (1,))
    loop = passthrough([P.Read(0, 0), P.Discrete(0), P.Copy(2, 0), P.Delay(2, 0, 3)], 3, 7, 2, blocks=(blk,))
    z, _ = outputs(loop, x)
    assert z[1].tolist() == [0, 0, 0, 1, 2, 3, 4, 5]
    # samples at k = 0, 2, 4, 6: u = 1, 3, 5, 7; xd = 0, 1, 3.5, 6.75; y = xd + u = 1, 4, 8.5, 13.75;
    # delayed one sample (zeros first) and held between samples
    assert z[0].tolist() == [0, 0, 1, 1, 4, 4, 8.5, 8.5]


def test_reads_see_holds_written_earlier_in_the_step_and_last_steps_otherwise():
    # F: o0 = w; z rows are h0, h1.  Read 0 reads w + 2 h1 (h1 written after it: last step's value).
    F = wingrs.StateSpace(np.zeros((0, 0)), np.zeros((0, 3)), np.zeros((3, 0)),
                          np.array([[1.0, 0.0, 2.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
    prog = P.Program((P.Read(0, 0), P.Copy(1, 0), P.Gain(2, 0, 0.5)), 3, 0, (1, 2),
                     (P.ReadRow(0, ((1, 2.0),)),))
    loop = SimpleNamespace(system=F, program=prog, n_w=1, dt=1.0)
    run = ref.run(loop, np.array([[1.0, 1.0, 1.0]]))
    # h1_0 = 0.5 (w + 0); h1_1 = 0.5 (1 + 2 * 0.5) = 1; h1_2 = 0.5 (1 + 2) = 1.5
    assert run.z[2].tolist() == [0.5, 1.0, 1.5]


@pytest.mark.parametrize("method", ["rk4", "zoh"])
def test_a_loop_whose_elements_never_act_is_todays_engine_path(method):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        d = cases.chapter5_design()
    loop = assemble(cases.wing(), 20.0, controller=d, reduced=True, dt=1e-3, elements={"forces": Saturation(1e9)})
    w = ref.noise(loop, {"delta[0]": 1.0, "delta[1]": 1.0}, t_end=1.0, runs=2, seed=7, hold=0.01)
    lin = loop.linear()
    res = wingrs.simulate(lin.system, t_end=1.0, dt=1e-3, inputs=w, runs=2, method=method)
    rows = [loop.outputs.index(o) for o in lin.outputs]
    for r in range(2):
        run = ref.run(loop, w[:, r], method=method)
        assert run.count.tolist() == [0, 0] and np.all(run.h == 0)
        assert ref.rel_err(run.z[rows], res.outputs[:, r]) <= 1e-12
    assert math.isinf(run.first[0])
