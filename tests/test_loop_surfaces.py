"""Control-surface inputs ``M(s, v) q = f + E(s, v) d`` with an actuator and accelerometers.

A 3-DOF wing with one flap (matrices chosen here), a second-order actuator and accelerometers on
every coordinate: the plant's surface columns and the loop's state space against the equations
written out by hand, and the transfer from the command to the accelerometers against
``s^2 M(s, v)^-1 E(s, v) A(s)`` from numpy solves of the impedance.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import impedance_numpy, random_wing

import wingrs
from wingrs import InputError
from wingrs.loop import Actuator, Saturation, Sensor, assemble
from wingrs.loop.plant import as_surfaces, surface_plant

V = 12.0
W, Z = 60.0, 0.6  # actuator natural frequency (rad/s) and damping
FLAP = {"E0": [[0.05], [0.02], [-0.01]], "E1": [[0.1], [0.0], [0.05]], "E2": [[0.4], [-0.1], [0.0]],
        "EB": [[0.3], [0.1], [-0.2]], "EC": [[1.5], [-0.5], [0.8]], "names": ["flap"]}


@pytest.fixture(scope="module")
def wing():
    return random_wing(3, 21)


def columns(v):
    E = {k: np.array(FLAP[k]) for k in ("E0", "E1", "E2", "EB", "EC")}
    return E["E0"], E["E1"] + v * E["EB"], E["E2"] + v * v * E["EC"]


def open_loop_controller():
    """u = r: the command is the reference; the three accelerometers are inputs with zero gain."""
    return wingrs.StateSpace(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((1, 0)), [[1.0, 0.0, 0.0, 0.0]],
                             inputs=["r", "a0", "a1", "a2"], outputs=["u"])


def accelerometers():
    return [Sensor.accelerometer(np.eye(3)[i], name=f"a{i}") for i in range(3)]


def test_surface_plant_is_the_hand_derived_state_space(wing):
    srf = as_surfaces(FLAP, 3)
    got = surface_plant(wing.state_space(V), srf, V)
    E0, E1v, E2v = columns(V)
    A0i = np.linalg.inv(wing.A0)
    z = np.zeros((3, 1))
    # A0 q'' = f - (A1 + v B) q' - (A2 + v^2 C) q - E0 d'' - (E1 + v EB) d' - (E2 + v^2 EC) d
    want_B = np.hstack([np.vstack([np.zeros((3, 3)), A0i]), np.vstack([z, -A0i @ E2v]), np.vstack([z, -A0i @ E1v]),
                        np.vstack([z, -A0i @ E0])])
    want_A = np.block([[np.zeros((3, 3)), np.eye(3)],
                       [-A0i @ (wing.A2 + V**2 * wing.C), -A0i @ (wing.A1 + V * wing.B)]])
    assert got.inputs == ["f[0]", "f[1]", "f[2]", "flap", "flap_rate", "flap_acc"]
    assert np.allclose(got.A, want_A, rtol=1e-12, atol=1e-12 * np.abs(want_A).max())
    assert np.allclose(got.B, want_B, rtol=1e-12, atol=1e-14)


def test_loop_with_actuator_and_accelerometers_is_the_hand_derived_state_space(wing):
    act = Actuator(2, bandwidth=W, damping=Z)
    loop = assemble(wing, V, controller=open_loop_controller(), surfaces=FLAP, actuators=act,
                    sensors=accelerometers(), disturbance="force")
    F = loop.system
    E0, E1v, E2v = columns(V)
    A0i = np.linalg.inv(wing.A0)
    K, Dm = wing.A2 + V**2 * wing.C, wing.A1 + V * wing.B
    # states [q, q', d, d'];  d'' = W^2 (c - d) - 2 Z W d';  A0 q'' = delta - Dm q' - K q - E2 d - E1 d' - E0 d''
    dd_x = np.hstack([np.zeros((1, 6)), [[-W * W, -2 * Z * W]]])
    dd_c = W * W
    qdd_x = np.hstack([-A0i @ K, -A0i @ Dm, -A0i @ E2v, -A0i @ E1v]) - A0i @ E0 @ dd_x
    qdd_c = (-A0i @ E0 * dd_c).ravel()
    A = np.vstack([np.hstack([np.zeros((3, 3)), np.eye(3), np.zeros((3, 2))]), qdd_x,
                   np.hstack([np.zeros((1, 7)), [[1.0]]]), dd_x])
    B_r = np.concatenate([np.zeros(3), qdd_c, [0.0, dd_c]])
    B_delta = np.vstack([np.zeros((3, 3)), A0i, np.zeros((2, 3))])
    assert F.states == ["q[0]", "q[1]", "q[2]", "dq[0]", "dq[1]", "dq[2]", "flap:d", "flap:rate"]
    assert np.allclose(F.A, A, rtol=1e-12, atol=1e-12 * np.abs(A).max())
    assert np.allclose(F.B[:, F.inputs.index("r")], B_r, rtol=1e-12, atol=1e-12)
    assert np.allclose(F.B[:, [F.inputs.index(f"delta[{i}]") for i in range(3)]], B_delta, rtol=1e-12, atol=1e-14)
    acc = [F.outputs.index(f"a{i}") for i in range(3)]
    assert np.allclose(F.C[acc], qdd_x, rtol=1e-12, atol=1e-12 * np.abs(qdd_x).max())
    assert np.allclose(F.D[acc, F.inputs.index("r")], qdd_c, rtol=1e-12, atol=1e-14)  # feedthrough via d''
    assert np.allclose(F.D[acc][:, [F.inputs.index(f"delta[{i}]") for i in range(3)]], A0i, rtol=1e-12)
    # the deflection, its rate and acceleration the plant receives are observed
    assert {"flap", "flap_rate", "flap_acc"} <= set(F.outputs)


def test_command_to_accelerometers_is_s2_G_E_A_in_the_frequency_domain(wing):
    act = Actuator(2, bandwidth=W, damping=Z)
    loop = assemble(wing, V, controller=open_loop_controller(), surfaces=FLAP, actuators=act,
                    sensors=accelerometers())
    s = np.array([0.5j, 3.0j, 11.0j, 40.0j, 2.0 + 25.0j])
    T = loop.system(s)
    E0 = np.array(FLAP["E0"])
    E1, E2, EB, EC = (np.array(FLAP[k]) for k in ("E1", "E2", "EB", "EC"))
    acc = [loop.outputs.index(f"a{i}") for i in range(3)]
    r = loop.inputs.index("r")
    for k, sk in enumerate(s):
        E = -(E0 * sk**2 + (E1 + V * EB) * sk + (E2 + V**2 * EC))
        q = np.linalg.solve(impedance_numpy(wing, V, sk), E)[:, 0]  # G(s, v) E(s, v)
        want = sk**2 * q * W * W / (sk**2 + 2 * Z * W * sk + W * W)
        assert np.allclose(T[k, acc, r], want, rtol=1e-9, atol=0)


def test_third_order_actuator_gives_the_same_plant_response_times_its_pole(wing):
    p = 150.0
    act = Actuator(3, bandwidth=W, damping=Z, pole=p)
    loop = assemble(wing, V, controller=open_loop_controller(), surfaces=FLAP, actuators=act,
                    sensors=accelerometers())
    lo2 = assemble(wing, V, controller=open_loop_controller(), surfaces=FLAP,
                   actuators=Actuator(2, bandwidth=W, damping=Z), sensors=accelerometers())
    s = np.array([1.0j, 20.0j, 90.0j])
    r = loop.inputs.index("r")
    acc = [loop.outputs.index(f"a{i}") for i in range(3)]
    assert np.allclose(loop.system(s)[:, acc, r], (p / (s + p))[:, None] * lo2.system(s)[:, acc, r], rtol=1e-9)


def test_non_square_loop_with_limits_builds_a_program(wing):
    act = Actuator(2, bandwidth=W, damping=Z, position_limit=0.2, rate_limit=1.5)
    K = wingrs.StateSpace([[-20.0]], [[0.0, 1.0, -0.5, 0.2]], [[30.0]], [[0.0, 0.0, 0.0, 0.0]],
                          inputs=["r", "a0", "a1", "a2"], outputs=["u"])
    loop = assemble(wing, V, controller=K, surfaces=FLAP, actuators=act, sensors=accelerometers(), dt=1e-3)
    assert loop.records == ("flap:actuator rate", "flap:actuator position")
    assert loop.system.inputs[-1] == "h[0]"  # one held input: the command after both limits


def test_surface_checks_name_the_surface(wing):
    with pytest.raises(InputError, match="first-order actuator on the control surface 'flap'.*E0"):
        assemble(wing, V, controller=open_loop_controller(), surfaces=FLAP, actuators=Actuator(1, bandwidth=40.0),
                 sensors=accelerometers())
    no_inertia = {**FLAP, "E0": 0}
    loop = assemble(wing, V, controller=open_loop_controller(), surfaces=no_inertia,
                    actuators=Actuator(1, bandwidth=40.0), sensors=accelerometers())
    assert "flap_acc" not in loop.outputs
    with pytest.raises(InputError, match="'flap' loads the wing through its rate"):
        assemble(wing, V, controller=open_loop_controller(), surfaces=FLAP, sensors=accelerometers())
    with pytest.raises(InputError, match="deflection of the control surface 'flap'"):
        assemble(wing, V, controller=open_loop_controller(), surfaces=FLAP, actuators=Actuator(2, bandwidth=W,
                 damping=Z), sensors=accelerometers(), elements={"flap": Saturation(0.1)}, dt=1e-3)
    with pytest.raises(InputError, match="lag columns of control surfaces are not supported"):
        assemble(wing, V, controller=open_loop_controller(), surfaces={**FLAP, "lags": [(np.ones((3, 1)), 0.3)]})
    with pytest.raises(InputError, match="E1.*must have shape \\(3, 1\\)"):
        assemble(wing, V, controller=open_loop_controller(), surfaces={**FLAP, "E1": np.ones((2, 1))})


def test_non_square_sampled_loop_holds_its_command_between_samples(wing):
    import loop_reference as ref
    from scipy.signal import cont2discrete

    from wingrs.loop import SampledController

    act = Actuator(2, bandwidth=W, damping=Z, rate_limit=2.0)
    K = wingrs.StateSpace([[-20.0]], [[0.0, 1.0, -0.5, 0.2]], [[30.0]], [[0.1, 0.0, 0.0, 0.0]],
                          inputs=["r", "a0", "a1", "a2"], outputs=["u"])
    loop = assemble(wing, V, controller=SampledController(K, rate_hz=200.0), surfaces=FLAP, actuators=act,
                    sensors=[Sensor.accelerometer(np.eye(3)[i], name=f"a{i}", filter=(2, 80.0)) for i in range(3)],
                    dt=1e-3)
    n = 200
    w = np.zeros((loop.n_w, n + 1))
    w[loop.inputs.index("r")] = 0.5
    run = ref.run(loop, w)
    u = run.z[loop.outputs.index("u[0]")]
    assert np.all(u[:200].reshape(40, 5) == u[:200:5, None])  # held for the 5 steps of a sample
    # at the samples: the ZOH-discretised law on the sampled reference and filtered accelerometers
    Ad, Bd, Cd, Dd, _ = cont2discrete((K.A, K.B, K.C, K.D), 1 / 200.0)
    acc = [loop.outputs.index(f"a{i}") for i in range(3)]
    xd = np.zeros(1)
    for k in range(0, n + 1, 5):
        uin = np.concatenate([[0.5], run.z[acc, k]])  # the filtered accelerometers have no feedthrough
        assert u[k] == pytest.approx((Cd @ xd + Dd @ uin)[0], rel=1e-12, abs=1e-14)
        xd = Ad @ xd + Bd @ uin
    assert loop.records == ("flap:actuator rate",)
    assert np.allclose(np.sort_complex(loop.linear().system.poles()),
                       np.sort_complex(assemble(wing, V, controller=K, surfaces=FLAP, actuators=act, sensors=[
                           Sensor.accelerometer(np.eye(3)[i], name=f"a{i}", filter=(2, 80.0)) for i in range(3)],
                           dt=1e-3).linear().system.poles()), rtol=1e-9)
