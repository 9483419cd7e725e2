"""Bad input to the loop package is refused naming the argument; the one algebraic-loop semantics allowed
(a sampled controller samples before it updates) is defined and checked."""

from __future__ import annotations

import warnings

import loop_reference as ref
import numpy as np
import pytest

import wingrs
from wingrs import InputError, StepSizeError
from wingrs.loop import (
    Actuator,
    Backlash,
    DeadZone,
    Freeplay,
    Quantizer,
    RateLimit,
    SampledController,
    Saturation,
    Sensor,
    TransportDelay,
    assemble,
)
from wingrs.thesis import cases

WING = wingrs.WingModel([[2.0]], [[0.3]], [[50.0]])
K1 = wingrs.StaticController([[1.0]], [[0.5]], ["r[0]"])


@pytest.mark.parametrize("make, match", [
    (lambda: Saturation(0.0), "`limit` must be > 0"),
    (lambda: Saturation(-1.0), "`limit` must be > 0"),
    (lambda: Saturation(2.0, 1.0), "`lower` = 2.0 must be below `upper` = 1.0"),
    (lambda: Saturation(float("nan")), "`limit` must be finite"),
    (lambda: Saturation("1"), "`limit` must be a real number"),
    (lambda: RateLimit(0.0), "`rate` must be > 0"),
    (lambda: RateLimit(1.0, 2.0), "`falling` < 0 < `rising`"),
    (lambda: RateLimit(1.0, initial=float("inf")), "`initial` must be finite"),
    (lambda: DeadZone(-0.1), "`half_width` must be > 0"),
    (lambda: Freeplay(0.0), "`gap` must be > 0"),
    (lambda: Backlash(-0.2), "`width` must be > 0"),
    (lambda: Quantizer(0.0), "`step` must be > 0"),
    (lambda: TransportDelay(0.0), "`seconds` must be > 0"),
    (lambda: Actuator(4, bandwidth=10.0), "`order` of an Actuator must be 1, 2 or 3"),
    (lambda: Actuator(2, bandwidth=0.0, damping=0.7), "`bandwidth` must be > 0"),
    (lambda: Actuator(2, bandwidth=10.0), "needs `damping`"),
    (lambda: Actuator(1, bandwidth=10.0, damping=0.5), "`damping` applies to actuators of order 2 and 3"),
    (lambda: Actuator(3, bandwidth=10.0, damping=0.5), "needs `pole`"),
    (lambda: Actuator(2, bandwidth=10.0, damping=0.5, pole=3.0), "`pole` applies to actuators of order 3"),
    (lambda: Actuator(1, bandwidth=10.0, position_limit=0.0), "`position_limit` must be > 0"),
    (lambda: Actuator(1, bandwidth=10.0, rate_limit=-2.0), "`rate_limit` must be > 0"),
    (lambda: Sensor(), "needs weights"),
    (lambda: Sensor.rate([1.0], noise=0.0), "`noise` must be > 0"),
    (lambda: Sensor.rate([1.0], filter=(0, 10.0)), "filter order must be an integer in 1..12"),
    (lambda: Sensor.rate([1.0], filter=(2, -5.0)), "`cutoff_hz` must be > 0"),
    (lambda: Sensor(Sq=[1.0, 0.0], Sa=[1.0]), "one length"),
    (lambda: SampledController(K1), "`rate_hz` or `period`"),
    (lambda: SampledController(K1, rate_hz=-5.0), "`rate_hz` must be > 0"),
    (lambda: SampledController(K1, rate_hz=100.0, method="foh"), "`method` must be one of 'zoh', 'tustin'"),
    (lambda: SampledController(K1, rate_hz=100.0, delay=-1), "`delay` is a whole number of samples >= 0"),
    (lambda: SampledController(K1, rate_hz=100.0, delay=1.5), "`delay` is a whole number of samples"),
])
def test_bad_element_values_are_refused_naming_the_argument(make, match):
    with pytest.raises(InputError, match=match):
        make()


def test_a_delay_that_is_not_a_whole_number_of_steps_names_the_delay_and_dt():
    with pytest.raises(StepSizeError, match="transport delay 'y\\[0\\]:delay' = 0.0025 s is not a whole number of "
                                            "engine steps dt = 0.001 s"):
        assemble(WING, 0.0, controller=K1, elements={"y[0]": TransportDelay(0.0025)}, dt=1e-3)


def test_a_controller_period_that_is_not_a_whole_number_of_steps_names_both():
    with pytest.raises(StepSizeError, match="controller period `period` = 0.00333333 s is not a whole number of "
                                            "engine steps dt = 0.001 s"):
        assemble(WING, 0.0, controller=SampledController(K1, rate_hz=300.0), dt=1e-3)


def test_assemble_refuses_what_does_not_fit_naming_it():
    with pytest.raises(InputError, match="`actuators`: no channel named 'f\\[5\\]'; the channels are \\['f\\[0\\]'\\]"):
        assemble(WING, 0.0, controller=K1, actuators={"f[5]": Actuator(1, bandwidth=20.0)})
    with pytest.raises(InputError, match="`elements`: no signal named 'q\\[7\\]'"):
        assemble(WING, 0.0, controller=K1, elements={"q[7]": Saturation(1.0)}, dt=1e-3)
    with pytest.raises(InputError, match="`elements\\['u\\[0\\]'\\]` must be loop elements"):
        assemble(WING, 0.0, controller=K1, elements={"u[0]": 3.0}, dt=1e-3)
    with pytest.raises(InputError, match="`dt` \\(the engine step\\) is needed"):
        assemble(WING, 0.0, controller=K1, elements={"u[0]": Saturation(1.0)})
    with pytest.raises(InputError, match="`dt` must be > 0"):
        assemble(WING, 0.0, controller=K1, elements={"u[0]": Saturation(1.0)}, dt=0.0)
    with pytest.raises(InputError, match="give the plant speed `v`"):
        assemble(WING, controller=K1)
    with pytest.raises(InputError, match="`controller` has 2 outputs .* drives 1 channels"):
        two = wingrs.StateSpace(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((2, 0)), np.ones((2, 2)),
                                inputs=["r", "y[0]"])
        assemble(WING, 0.0, controller=two)
    with pytest.raises(InputError, match="takes 1 measurements but the loop has 2"):
        assemble(WING, 0.0, controller=K1, sensors=[Sensor.rate([1.0]), Sensor.displacement([1.0])])
    with pytest.raises(InputError, match="`sensors\\[0\\]` has 2 weights; the plant has 1 outputs"):
        assemble(WING, 0.0, controller=K1, sensors=[Sensor.rate([1.0, 2.0])])
    with pytest.raises(InputError, match="measurement name 'commands' is also the name of"):
        assemble(WING, 0.0, controller=K1, sensors=[Sensor.rate([1.0], name="commands")])
    with pytest.raises(InputError, match="`channels`: the plant has no input 'f\\[3\\]'"):
        assemble(WING, 0.0, controller=K1, channels=["f[3]"])
    with pytest.raises(InputError, match="`disturbance` must be 'output' or 'force'"):
        assemble(WING, 0.0, controller=K1, disturbance="gust")
    with pytest.raises(TypeError, match="unexpected keyword argument\\(s\\): bogus"):
        assemble(WING, 0.0, controller=K1, bogus=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        le = cases.chapter5_design()
    with pytest.raises(InputError, match="a design with its own compensator"):
        assemble(cases.wing(), 0.0, controller=le, compensator=le.notch.compensator)


def test_an_algebraic_loop_through_an_element_is_refused_naming_it():
    # a raw accelerometer feeds the force straight through (q'' = A0^-1 f + ...), a static gain closes the loop:
    # the saturation's input would depend on its own output within the step
    acc = [Sensor.accelerometer([1.0], name="acc")]
    K = wingrs.StaticController(np.zeros((1, 0)), [[0.4]], [])
    with pytest.raises(InputError, match="algebraic loop runs through the loop elements \\['u\\[0\\]:saturation'\\]"):
        assemble(WING, 0.0, controller=K, sensors=acc, elements={"u[0]": Saturation(1.0)}, dt=1e-3)
    # an anti-alias filter or actuator dynamics break it
    assemble(WING, 0.0, controller=K, sensors=[Sensor.accelerometer([1.0], name="acc", filter=(2, 50.0))],
             elements={"u[0]": Saturation(1.0)}, dt=1e-3)
    assemble(WING, 0.0, controller=K, sensors=acc, actuators=Actuator(1, bandwidth=100.0),
             elements={"u[0]": Saturation(1.0)}, dt=1e-3)


def test_a_sampled_controller_samples_before_it_updates():
    # the same feedthrough loop, sampled at every engine step: at sample k the controller reads the accelerometer
    # with the command it holds from the previous step (the converter semantics), u_k = -K (C x_k + D u_{k-1})
    dt, Kg = 1e-3, 0.4
    acc = [Sensor.accelerometer([1.0], name="acc")]
    K = wingrs.StaticController([[1.0]], [[Kg]], ["r[0]"])
    loop = assemble(WING, 0.0, controller=SampledController(K, period=dt), sensors=acc, dt=dt)
    F = loop.system
    a, hh = F.outputs.index("acc"), F.inputs.index("h[0]")
    C, D = F.C[a], F.D[a, hh]
    assert D == pytest.approx(1 / 2.0)  # q'' = f / A0 + ...
    n = 200
    w = np.zeros((loop.n_w, n + 1))
    w[loop.inputs.index("r[0]")] = 1.0
    run = ref.run(loop, w)
    Phi, Gam = ref.rk4_map(F.A, F.B, dt)
    x, u = np.zeros(F.nstates), 0.0
    for k in range(n + 1):
        u = 1.0 - Kg * (C @ x + D * u)
        assert run.h[0, k] == pytest.approx(u, rel=1e-12, abs=1e-15)
        assert run.z[a, k] == pytest.approx(C @ x + D * u, rel=1e-12, abs=1e-15)  # observed after the update
        x = Phi @ x + Gam[:, [loop.inputs.index("r[0]")]].ravel() * 1.0 + Gam[:, hh] * u


def test_the_engine_refuses_a_loop_with_a_program_and_runs_its_linear_loop():
    loop = assemble(WING, 0.0, controller=K1, elements={"u[0]": Saturation(1.0)}, dt=1e-3)
    with pytest.raises(InputError, match="per-step program does not run in the engine yet"):
        wingrs.simulate(loop, t_end=0.01, dt=1e-3)
    res = wingrs.simulate(loop.linear(), t_end=0.01, dt=1e-3, steps=[wingrs.Step("r[0]")])
    assert res.outputs.shape[0] == len(loop.linear().outputs)


def test_loop_transfer_needs_an_element_alone_on_a_continuous_loop():
    loop = assemble(WING, 0.0, controller=K1, elements={"u[0]": [RateLimit(5.0), Saturation(1.0)]}, dt=1e-3)
    with pytest.raises(InputError, match="shares its link"):
        loop.loop_transfer("u[0]:saturation")
    with pytest.raises(InputError, match="no element named 'x'"):
        loop.loop_transfer("x")
    loop = assemble(WING, 0.0, controller=K1, elements={"u[0]": Saturation(1.0), "y[0]": TransportDelay(2e-3)},
                    dt=1e-3)
    with pytest.raises(InputError, match="needs a continuous loop"):
        loop.loop_transfer("u[0]:saturation")
