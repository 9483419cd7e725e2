"""A loop built from blocks with its elements removed is the linear closed loop of ``close_loop``, to 1e-12.

``LoopSystem.linear()`` against ``ClosedLoop.system`` of the same design (the thesis's least-effort
design with its notch, the Nyquist-array design, the LQG baseline, a random 3-DOF wing), both plants
(full and reduced) and both disturbance entries; and with elements present, F is that loop with
held-input columns added.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from conftest import random_wing

import wingrs
from wingrs.loop import Actuator, RateLimit, Saturation, assemble
from wingrs.thesis import cases


@pytest.fixture(scope="module")
def designs():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        c = cases.thesis_cases()
        return {"least effort": c.ch5, "Nyquist array": c.na, "LQG": cases.lqg_baseline(c.ch5, model=c.model),
                "model": c.model}


def rel(a, b):
    return float(np.max(np.abs(a - b), initial=0.0)) / max(float(np.max(np.abs(b), initial=0.0)), 1e-300)


def assert_same_system(got: wingrs.StateSpace, want: wingrs.StateSpace, tol: float = 1e-12):
    """The same inputs, states and matrices (outputs compared by name, every output of ``want``)."""
    assert got.inputs == want.inputs and got.states == want.states
    rows = [got.outputs.index(o) for o in want.outputs]
    assert rel(got.A, want.A) <= tol
    assert rel(got.B, want.B) <= tol
    assert rel(got.C[rows], want.C) <= tol
    assert rel(got.D[rows], want.D) <= tol


@pytest.mark.parametrize("name", ["least effort", "Nyquist array", "LQG"])
@pytest.mark.parametrize("v", [0.0, 20.0, 60.0])
@pytest.mark.parametrize("reduced", [True, False])
def test_linear_loop_of_a_thesis_design_is_its_closed_loop(designs, name, v, reduced):
    d = designs[name]
    cl = d.closed_loop(v, reduced=reduced)
    loop = assemble(designs["model"], v, controller=d, reduced=reduced, dt=1e-3,
                    elements={"forces": Saturation(100.0)})
    want = cl.system
    if name == "least effort":  # the design's own extra outputs (h_j |k| y_j) are not the loop's
        keep = [i for i, o in enumerate(want.outputs) if not o.startswith("inner_index")]
        want = wingrs.StateSpace(want.A, want.B, want.C[keep], want.D[keep], inputs=want.inputs,
                                 outputs=[want.outputs[i] for i in keep], states=want.states)
    assert_same_system(loop.linear().system, want)
    assert loop.linear().program is None


def test_extra_outputs_are_those_of_close_loop(designs):
    d = designs["least effort"]
    norm_k = float(np.sqrt(d.k @ d.k))
    extras = {f"inner_index[{j}]": norm_k * d.h[j] * np.eye(2)[j] for j in range(2)}
    cl = d.closed_loop(20.0, reduced=True)  # the design adds exactly these
    loop = assemble(designs["model"], 20.0, controller=d, reduced=True, extra_outputs=extras)
    assert_same_system(loop.system, cl.system)
    assert loop.program is None


@pytest.mark.parametrize("disturbance", ["output", "force"])
@pytest.mark.parametrize("seed", range(3))
def test_random_3dof_wing_with_a_dynamic_controller_and_compensator(disturbance, seed):
    wing = random_wing(3, 40 + seed)
    rng = np.random.default_rng(seed)
    nk = 2
    K = wingrs.DynamicController(-np.eye(nk) + 0.1 * rng.normal(size=(nk, nk)), rng.normal(size=(nk, 3)),
                                 rng.normal(size=(nk, 3)), rng.normal(size=(3, nk)), rng.normal(size=(3, 3)),
                                 rng.normal(size=(3, 3)), ["r[0]", "r[1]", "r[2]"])
    comp = wingrs.Compensator([1.0, 3.0, 20.0], [1.0, 8.0, 30.0])
    v = 5.0 + 10 * seed
    cl = wingrs.close_loop(wing.state_space(v), K, compensator=comp, disturbance=disturbance)
    loop = assemble(wing, v, controller=K, compensator=comp, disturbance=disturbance, dt=1e-3,
                    elements={"u[1]": RateLimit(50.0), "f[2]": Saturation(-2.0, 3.0)})
    assert_same_system(loop.linear().system, cl.system)


def test_with_elements_f_is_the_linear_loop_plus_held_inputs(designs):
    d = designs["Nyquist array"]
    loop = assemble(designs["model"], 20.0, controller=d, reduced=True, dt=1e-3,
                    elements={"forces": Saturation(100.0), "u[0]": RateLimit(1e4)})
    lin = loop.linear().system
    F = loop.system
    nw = loop.n_w
    # without compensator or actuator u[0] and f[0] are one link: its chain (rate limit, saturation) is one h
    assert F.inputs[:nw] == lin.inputs and F.inputs[nw:] == ["h[0]", "h[1]"]
    assert [n for lk in loop.links for _, n in lk.chain] == ["u[0]:rate limit", "f[0]:saturation", "f[1]:saturation"]
    rows = [F.outputs.index(o) for o in lin.outputs]
    # the w part of F is the linear loop bit for bit (the same connections, solved the same way)
    assert np.array_equal(F.A, lin.A) and np.array_equal(F.B[:, :nw], lin.B)
    assert np.array_equal(F.C[rows], lin.C) and np.array_equal(F.D[rows][:, :nw], lin.D)
    # a correction on f[i] adds to the plant input: its column of B is the plant's force column
    Bp = designs["model"].state_space(20.0, reduced=True).B
    for j, ch in enumerate(["f[0]", "f[1]"]):
        hj = next(lk.hold for lk in loop.links if any(nm.startswith(ch) for _, nm in lk.chain))
        assert np.array_equal(F.B[:Bp.shape[0], nw + hj], Bp[:, j])


def test_an_actuator_without_limits_is_linear_dynamics_only():
    wing = random_wing(2, 7)
    K = wingrs.StaticController(np.eye(2), 0.1 * np.eye(2), ["r[0]", "r[1]"])
    loop = assemble(wing, 3.0, controller=K, actuators=Actuator(1, bandwidth=40.0))
    assert loop.program is None and loop.records == ()
    # the force reaching the plant is 40 / (s + 40) times the command, from the loop's own transfer
    s = np.array([2.0j, 15.0 + 3.0j])
    T = loop.system(s)
    u, f = loop.outputs.index("u[0]"), loop.outputs.index("f[0]")
    r0 = loop.inputs.index("r[0]")
    assert np.allclose(T[:, f, r0], 40.0 / (s + 40.0) * T[:, u, r0], rtol=1e-10)
