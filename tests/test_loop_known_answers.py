"""Loops with elements against analytic answers, through the loop reference.

* a saturated first-order loop: its trajectory while saturated, the time it leaves (or reaches) the
  limit and its steady state, analytic;
* a rate limiter on a sine: the analytic triangular wave;
* describing functions against the first harmonic computed numerically from each element's own
  definition, and harmonic-balance limit cycles against simulation on a lightly damped plant
  (amplitude within 10 %, frequency within 2 %, and the predicted stability);
* the disturbance level at which a linear design first saturates, from per-run peaks.
"""

from __future__ import annotations

import math
import warnings

import loop_reference as ref
import numpy as np
import pytest

import wingrs
from wingrs.loop import Backlash, DeadZone, RateLimit, Saturation, Sensor, assemble
from wingrs.loop.describing import (
    RHO_TRIANGLE,
    Relay,
    backlash_df,
    dead_zone_df,
    describing_function,
    limit_cycles,
    rate_limit_df,
    relay_df,
    saturation_df,
    saturation_onset,
)
from wingrs.thesis import cases

A_, B_, K_ = 2.0, 3.0, 4.0  # plant b / (s + a), static gain K: the loop pole is -(a + b K) = -14


def first_order_loop(element, where, dt):
    plant = wingrs.StateSpace([[-A_]], [[B_]], [[1.0]], [[0.0]], inputs=["f[0]"], outputs=["q[0]"])
    K = wingrs.StaticController([[K_]], [[K_]], ["r[0]"])
    return assemble(plant, controller=K, elements={where: element}, dt=dt)


def step_run(loop, t_end, r=1.0):
    n = round(t_end / loop.dt)
    w = np.zeros((loop.n_w, n + 1))
    w[loop.inputs.index("r[0]")] = r
    return ref.run(loop, w)


# --- a saturated first-order loop --------------------------------------------------------------

@pytest.mark.parametrize("L, leaves", [(1.0, True), (0.3, False)])
def test_saturated_command_trajectory_exit_time_and_steady_state(L, leaves):
    # u = K (r - y) starts at K r = 4 > L: y = (b L / a)(1 - exp(-a t)) while saturated. It leaves when
    # K (r - y) = L, at y* = r - L / K, t* = -ln(1 - a y* / (b L)) / a, if y* < b L / a; then y -> b K r / (a + b K).
    # Otherwise it stays saturated and y -> b L / a.
    # The correction is held over each step while the link stays closed, so within a step the plant receives
    # L - K (y(t) - y_k): on average L - K y' dt / 2, which to first order in dt is the time scale stretched by
    # c = 1 + b K dt / 2. The deviation from the exact trajectory is then at most (b L / a)(c - 1) / e (at t = 1 / a)
    # and the exit time is t* c.
    errs = {}
    for dt in (1e-3, 5e-4):
        loop = first_order_loop(Saturation(L), "u[0]", dt)
        run = step_run(loop, 4.0)
        t = np.arange(run.z.shape[1]) * dt
        y = run.z[loop.outputs.index("y[0]")]
        c = 1 + B_ * K_ * dt / 2
        if leaves:
            ystar = 1.0 - L / K_
            tstar = -math.log(1 - A_ * ystar / (B_ * L)) / A_
            sat = t < tstar - 2 * dt
            assert abs(run.count[0] * dt - tstar * c) <= dt  # samples at the limit: k dt < t*
            assert y[-1] == pytest.approx(B_ * K_ / (A_ + B_ * K_), rel=1e-10)
        else:
            sat = t >= 0
            assert run.count[0] == run.z.shape[1]  # every sample, the first too (u = K r at rest)
            assert y[-1] == pytest.approx(B_ * L / A_, rel=1e-3)  # exp(-4 a) = 3e-4 still to go
        exact = B_ * L / A_ * (1 - np.exp(-A_ * t[sat]))
        errs[dt] = np.max(np.abs(y[sat] - exact))
        if not leaves:  # the whole first-order trajectory
            assert errs[dt] == pytest.approx(B_ * L / A_ * (c - 1) / math.e, rel=0.05)
            stretched = B_ * L / A_ * (1 - np.exp(-A_ * t[sat] / c))
            assert np.max(np.abs(y[sat] - stretched)) <= 0.05 * errs[dt]
    assert 1.8 <= errs[1e-3] / errs[5e-4] <= 2.2  # first order in dt


def test_saturated_measurement_time_to_the_limit_and_steady_state():
    # y = y_lin (1 - exp(-(a + b K) t)), y_lin = b K r / (a + b K), reaches Ly at t1 = -ln(1 - Ly / y_lin) / (a + b K);
    # from then the controller sees Ly: u = K (r - Ly), y -> b K (r - Ly) / a (> Ly: it stays there)
    Ly, dt = 0.5, 1e-3
    loop = first_order_loop(Saturation(Ly), "y[0]", dt)
    run = step_run(loop, 15.0)  # exp(-15 a) = 1e-13: at the steady state
    ylin = B_ * K_ / (A_ + B_ * K_)
    t1 = -math.log(1 - Ly / ylin) / (A_ + B_ * K_)
    assert run.first[0] == pytest.approx(math.ceil(t1 / dt) * dt, abs=1e-12)  # the first sample above Ly
    assert run.z[loop.outputs.index("y[0]"), -1] == pytest.approx(B_ * K_ * (1 - Ly) / A_, rel=1e-9)


# --- a rate limiter on a sine --------------------------------------------------------------------

@pytest.mark.parametrize("ratio", [0.2, 0.5])
def test_rate_limited_sine_is_the_triangular_wave(ratio):
    # u = r = A sin(w t) (no feedback); R <= A w / sqrt(1 + pi^2 / 4): the output never catches the sine and is
    # the triangle of slope +-R, amplitude Y = pi R / (2 w), peaking where it meets the falling sine:
    # w t = pi - asin(Y / A) (mod 2 pi)
    amp, w, dt = 2.0, 3.0, 1e-3
    R = ratio * amp * w
    assert R <= RHO_TRIANGLE * amp * w
    plant = wingrs.StateSpace([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["f[0]"], outputs=["q[0]"])
    loop = assemble(plant, controller=wingrs.StaticController([[1.0]], [[0.0]], ["r[0]"]),
                    elements={"u[0]": RateLimit(R)}, dt=dt)
    n = round(12 * 2 * math.pi / w / dt)
    t = np.arange(n + 1) * dt
    wr = np.zeros((loop.n_w, n + 1))
    wr[loop.inputs.index("r[0]")] = amp * np.sin(w * t)
    out = ref.run(loop, wr).z[loop.outputs.index("f[0]")]
    Y = math.pi * R / (2 * w)
    psi = np.mod(w * t - (math.pi - math.asin(Y / amp)), 2 * math.pi)
    tri = np.where(psi <= math.pi, Y - 2 * Y / math.pi * psi, -Y + 2 * Y / math.pi * (psi - math.pi))
    late = t > 8 * 2 * math.pi / w  # the last four periods: the start from rest has died out
    assert np.max(np.abs(out[late] - tri[late])) <= 3 * R * dt
    assert np.max(np.abs(np.diff(out))) <= R * dt * (1 + 1e-12)


# --- describing functions ------------------------------------------------------------------------

def first_harmonic(y, theta):
    """N = (b1 + j a1) / A from samples of one period (rectangle rule on a uniform grid: spectrally exact)."""
    return complex(2 * np.mean(y * np.sin(theta)), 2 * np.mean(y * np.cos(theta)))


def periodic(step, amp, n=200_000, periods=3):
    """The element's output for amp sin(theta) after ``periods - 1`` periods, on its last period."""
    theta = np.arange(periods * n) * 2 * math.pi / n
    x = amp * np.sin(theta)
    y = np.empty_like(x)
    state = 0.0
    for k, xk in enumerate(x):
        y[k], state = step(xk, state)
    return y[-n:], theta[-n:]


@pytest.mark.parametrize("amp", [0.7, 1.3, 2.0, 10.0])
def test_memoryless_describing_functions_are_the_first_harmonic(amp):
    theta = np.arange(100_000) * 2 * math.pi / 100_000
    x = amp * np.sin(theta)
    assert saturation_df(amp, 1.0) == pytest.approx(first_harmonic(np.clip(x, -1, 1), theta).real / amp, abs=1e-8)
    dz = x - np.clip(x, -0.5, 0.5)
    assert dead_zone_df(amp, 0.5) == pytest.approx(first_harmonic(dz, theta).real / amp, abs=1e-8)
    assert describing_function(DeadZone(0.5), amp) == pytest.approx(dead_zone_df(amp, 0.5))
    assert relay_df(amp, 2.0) == pytest.approx(first_harmonic(2.0 * np.sign(x), theta) / amp, abs=1e-4)


@pytest.mark.parametrize("amp", [0.6, 1.0, 3.0])
def test_hysteresis_describing_functions_are_the_first_harmonic(amp):
    b = 0.25  # backlash play 2 b = 0.5; relay band +-0.25

    def backlash(x, out):
        out = x - b if x > out + b else (x + b if x < out - b else out)
        return out, out

    y, th = periodic(backlash, amp, n=20_000)
    assert backlash_df(amp, 2 * b) == pytest.approx(first_harmonic(y, th) / amp, abs=2e-4)
    assert describing_function(Backlash(2 * b), amp) == pytest.approx(backlash_df(amp, 2 * b))

    def relay(x, s):
        s = 1.0 if x > b else (-1.0 if x < -b else (s or 1.0))
        return s, s

    y, th = periodic(relay, amp, n=20_000)
    assert relay_df(amp, 1.0, b) == pytest.approx(first_harmonic(y, th) / amp, abs=1e-3)


@pytest.mark.parametrize("rho", [0.2, RHO_TRIANGLE - 1e-3, RHO_TRIANGLE + 1e-3, 0.7, 0.95, 1.2])
def test_rate_limiter_describing_function_is_the_first_harmonic(rho):
    # unit amplitude and frequency: the rate limit is rho; a continuous rate limiter stepped finely
    n = 20_000
    d = rho * 2 * math.pi / n

    def limiter(x, out):
        out = min(max(x, out - d), out + d)
        return out, out

    y, th = periodic(limiter, 1.0, n=n, periods=16)  # the triangle regime settles slowly from rest
    assert rate_limit_df(1.0, 1.0, rho) == pytest.approx(first_harmonic(y, th), abs=2e-4)
    assert rate_limit_df(2.0, 5.0, 10 * rho) == pytest.approx(rate_limit_df(1.0, 1.0, rho), abs=1e-12)


# --- limit cycles --------------------------------------------------------------------------------

Z0, W0, KR = 0.02, 10.0, 1.0  # lightly damped mode (2 % damping at 10 rad/s) with positive rate feedback k = 1


def rate_feedback_loop(element):
    """y'' + 2 z w y' + w^2 y = sat(k y'): linearly unstable (k > 2 z w); the element on the command."""
    wing = wingrs.WingModel([[1.0]], [[2 * Z0 * W0]], [[W0**2]])
    K = wingrs.StaticController(np.zeros((1, 0)), [[-KR]], [])
    return assemble(wing, 0.0, controller=K, sensors=[Sensor.rate([1.0], name="gyro")],
                    elements={"u[0]": element}, dt=1e-3)


def measured_cycle(loop, x0, t_end=40.0, tail=10.0):
    n = round(t_end / loop.dt)
    run = ref.run(loop, np.zeros((loop.n_w, n + 1)), x0=x0)
    e = run.z[loop.outputs.index("u[0]")]
    seg = e[-round(tail / loop.dt):]
    k = np.flatnonzero((seg[:-1] < 0) & (seg[1:] >= 0))
    tc = (k - seg[k] / (seg[k + 1] - seg[k])) * loop.dt  # upward zero crossings, interpolated
    return float(np.max(np.abs(seg))), 2 * math.pi * (len(tc) - 1) / (tc[-1] - tc[0]), e


@pytest.mark.parametrize("element", [Saturation(1.0), RateLimit(20.0)], ids=["saturation", "rate limit"])
def test_limit_cycle_prediction_matches_simulation(element):
    loop = rate_feedback_loop(element)
    L = loop.loop_transfer(loop.records[0])
    assert L(1j * W0)[0, 0] == pytest.approx(-KR / (2 * Z0 * W0), rel=1e-9)  # -k jw G(jw) at the mode
    (cyc,) = limit_cycles(element, L)
    assert cyc.stable
    x0 = np.zeros(loop.system.nstates)
    for start in (0.01, 1.0):  # from below and from above the cycle: both settle on it
        x0[0] = start
        amp, freq, _ = measured_cycle(loop, x0)
        assert amp == pytest.approx(cyc.amplitude, rel=0.10)
        assert freq == pytest.approx(cyc.frequency, rel=0.02)


def test_an_unstable_limit_cycle_separates_decay_from_growth():
    # a dead zone on the positive rate feedback: small oscillations see no feedback and decay; large ones see
    # negative damping and grow; the cycle between is unstable (Loeb)
    element = DeadZone(1.0)
    loop = rate_feedback_loop(element)
    (cyc,) = limit_cycles(element, loop.loop_transfer(loop.records[0]))
    assert not cyc.stable and cyc.frequency == pytest.approx(W0, rel=1e-6)
    x0 = np.zeros(loop.system.nstates)
    for factor, grows in ((0.8, False), (1.25, True)):
        x0[0] = factor * cyc.amplitude / (KR * W0)  # q(0) = Q gives e = k q' of amplitude ~ k w Q
        _, _, e = measured_cycle(loop, x0, t_end=6.0, tail=1.0)
        first, last = np.max(np.abs(e[:700])), np.max(np.abs(e[-700:]))
        assert (last > first) == grows


def test_relay_limit_cycle():
    # e = -L N(e), L = -k s G(s): a relay of level M gives N = 4 M / (pi A) = 2 z w / k at w = w0
    L = lambda s: -KR * s / (s * s + 2 * Z0 * W0 * s + W0**2)  # noqa: E731
    (cyc,) = limit_cycles(Relay(0.5), L, omega=np.linspace(5, 20, 301))
    assert cyc.amplitude == pytest.approx(4 * 0.5 * KR / (math.pi * 2 * Z0 * W0), rel=1e-9)
    assert cyc.frequency == pytest.approx(W0, rel=1e-9) and cyc.stable


# --- the level at which a linear design first saturates -----------------------------------------------

def test_saturation_onset_from_the_engines_peaks():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        na = cases.nyquist_array_design()
    lim = 100.0
    loop = assemble(cases.wing(), 20.0, controller=na, reduced=True, dt=1e-3, elements={"forces": Saturation(lim)})
    names = list(loop.records)
    rows = [loop.element_input(n) for n in names]
    std, runs, t_end, seed = 0.05, 6, 1.0, 3
    noise = wingrs.WhiteNoise({"delta[0]": std, "delta[1]": std}, hold=0.01)
    res = wingrs.simulate_summary(loop.linear().system, t_end=t_end, dt=1e-3, runs=runs, seed=seed, noise=noise,
                                  energy=rows, stats=rows)
    peaks = np.column_stack([res.stat(r, "peak") for r in rows])
    level = saturation_onset(peaks, [loop.elements[n].threshold for n in names], level=std)
    assert 0.05 < level < 5  # the element inputs peak below the limit at std 0.05, the level is found by scaling
    worst = int(np.argmax(np.max(peaks, axis=1)))
    unit = ref.noise(loop, {"delta[0]": 1.0, "delta[1]": 1.0}, t_end=t_end, runs=runs, seed=seed, hold=0.01)
    for scale, acts in ((1 - 1e-6, False), (1 + 1e-6, True)):
        counts = [ref.run(loop, level * scale * unit[:, r]).count.sum() for r in range(runs)]
        assert (sum(counts) > 0) == acts
        if acts:
            assert counts[worst] > 0
    with pytest.raises(wingrs.InputError, match="limits"):
        saturation_onset(peaks, [0.0, 1.0])
    assert saturation_onset(np.zeros(3), 1.0) == math.inf
