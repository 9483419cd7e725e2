"""wingrs's own copies of two python-control computations, checked against python-control itself.

The report path does not import python-control (with scipy.signal it costs about 2 s of import): the
LQG gains come from scipy's Riccati solver as ``control.lqr`` / ``control.lqe`` compute them, and the
step metrics from :func:`wingrs.metrics.step_info`, which follows ``control.step_info``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import wingrs
from wingrs.design.lqg import _lqr
from wingrs.errors import InputError
from wingrs.metrics import step_info

control = pytest.importorskip("control")


def _plants():
    wing = wingrs.thesis.wing()
    yield wing.state_space(0.0, reduced=True)
    yield wing.state_space(15.0, reduced=False)
    rng = np.random.default_rng(3)
    A = rng.normal(size=(7, 7)) - 2 * np.eye(7)
    yield wingrs.StateSpace(A, rng.normal(size=(7, 3)), rng.normal(size=(3, 7)), np.zeros((3, 3)))


@pytest.mark.parametrize("plant", list(_plants()))
def test_lqr_and_lqe_gains_equal_python_control(plant):
    A, B, C = plant.A, plant.B, plant.C
    m = B.shape[1]
    Q = 10.0 * C.T @ C
    Q = 0.5 * (Q + Q.T)
    K_ref, _, _ = control.lqr(A, B, Q, np.eye(m))
    assert np.array_equal(_lqr(A, B, Q, np.eye(m)), np.asarray(K_ref))
    G = np.hstack([B, np.eye(A.shape[0])[:, :m]])
    L_ref, _, _ = control.lqe(A, G, C, np.eye(2 * m), 1e-3 * np.eye(m))
    assert np.array_equal(_lqr(A.T, C.T, G @ G.T, 1e-3 * np.eye(m)).T, np.asarray(L_ref))


def _responses():
    t = np.linspace(0.0, 8.0, 801)
    for zeta, wn, gain in [(0.1, 5.0, 1.0), (0.4, 2.0, -3.0), (1.0, 1.5, 0.7), (2.5, 3.0, 2.0)]:
        sys = control.tf([gain * wn**2], [1.0, 2 * zeta * wn, wn**2])
        yield control.step_response(sys, t).outputs, t, None
    # non-minimum phase: an undershoot before the rise
    yield control.step_response(control.tf([-1.0, 2.0], [1.0, 3.0, 2.0]), t).outputs, t, None
    # a given final value other than the last sample
    yield np.tanh(t), t, 1.05
    # never settles within the record
    yield np.sin(3 * t) + 1.0, t, 1.0


@pytest.mark.parametrize("y, t, yfinal", list(_responses()))
def test_step_info_equals_control_step_info(y, t, yfinal):
    mine = step_info(y, t, yfinal=yfinal)
    ref = control.step_info(y, T=t, yfinal=yfinal)
    assert mine.keys() == ref.keys()
    for key, value in ref.items():
        assert mine[key] == pytest.approx(value, rel=0, abs=0, nan_ok=True), key


def test_step_info_rise_not_completed_is_nan():
    """python-control raises IndexError when the output never reaches 90 % of the final value."""
    t = np.linspace(0.0, 1.0, 101)
    y = 0.5 * t  # reaches 0.5 of a final value of 1
    with pytest.raises(IndexError):
        control.step_info(y, T=t, yfinal=1.0)
    info = step_info(y, t, yfinal=1.0)
    assert np.isnan(info["RiseTime"])
    ref = control.step_info(y, T=t, yfinal=1.0, RiseTimeLimits=(0.0, 0.0))
    for key in ("SettlingMin", "SettlingMax", "Overshoot", "Peak", "PeakTime", "SettlingTime"):
        assert info[key] == pytest.approx(ref[key], rel=0, abs=0, nan_ok=True), key


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-5, 5, allow_nan=False), min_size=3, max_size=40),
       st.one_of(st.none(), st.floats(0.1, 4.0), st.floats(-4.0, -0.1)))
def test_step_info_matches_on_arbitrary_records(values, yfinal):
    y = np.asarray(values)
    t = np.arange(y.size) * 0.1
    if yfinal is None and abs(y[-1]) < 1e-3:
        return  # a (near) zero final value has no meaningful relative metrics in either
    try:
        ref = control.step_info(y, T=t, yfinal=yfinal)
    except IndexError:
        assert np.isnan(step_info(y, t, yfinal=yfinal)["RiseTime"])
        return
    mine = step_info(y, t, yfinal=yfinal)
    for key, value in ref.items():
        assert mine[key] == pytest.approx(value, rel=0, abs=0, nan_ok=True), key


def test_step_info_refuses_mismatched_lengths():
    with pytest.raises(InputError, match="`y` and `t`"):
        step_info(np.ones(4), np.arange(5.0))


def test_time_response_follows_python_controls_squeeze_setting():
    """The squeeze default is python-control's configuration, read without importing it anew: the shapes
    are python-control's own under its default and under ``squeeze_time_response = True``."""
    t = np.linspace(0.0, 1.0, 11)
    A, B, C = -np.eye(2), np.array([[1.0], [2.0]]), np.eye(2)
    systems = [(control.tf([1.0], [1.0, 1.0]), control.tf([1.0], [1.0, 1.0])),
               (wingrs.StateSpace(A, B, C, np.zeros((2, 1))), control.ss(A, B, C, np.zeros((2, 1)))),
               (wingrs.StateSpace(A, np.diag([1.0, 2.0]), np.ones((1, 2)), np.zeros((1, 2))),
                control.ss(A, np.diag([1.0, 2.0]), np.ones((1, 2)), np.zeros((1, 2))))]

    def shapes():
        return [(wingrs.step_response(w, t).outputs.shape, control.step_response(c, t).outputs.shape)
                for w, c in systems]

    for mine, ref in shapes():
        assert mine == ref
    with _Defaults():
        control.config.defaults["control.squeeze_time_response"] = True
        for mine, ref in shapes():
            assert mine == ref
    assert wingrs.step_response(systems[1][0], t).outputs.shape == (2, 1, 11)  # the setting restored


class _Defaults:
    def __enter__(self):
        self.saved = dict(control.config.defaults)

    def __exit__(self, *exc):
        control.config.defaults.clear()
        control.config.defaults.update(self.saved)


def test_channel_is_the_named_signal_as_a_plain_array():
    wing = wingrs.thesis.wing()
    r = wingrs.step_response(wing.state_space(10.0), np.linspace(0.0, 1.0, 101))
    for out in r.output_labels:
        for inp in r.trace_keys:
            ch = r.channel(out, inp)
            assert type(ch) is np.ndarray
            assert np.array_equal(ch, np.asarray(r.outputs[out, inp]))
    assert np.array_equal(r.channel(1, 0), np.asarray(r.outputs[1, 0]))
    with pytest.raises(InputError, match="no output named 'q\\[7\\]'"):
        r.channel("q[7]", r.trace_keys[0])
    with pytest.raises(InputError, match="no trace named 'nope'"):
        r.channel(r.output_labels[0], "nope")
    with pytest.raises(InputError, match="`trace` is required"):
        r.channel(r.output_labels[0])
