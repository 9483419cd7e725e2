"""Closed-loop builders against the transfer-matrix algebra of chapter 4."""

from __future__ import annotations

import control
import numpy as np
import pytest

import wingrs
from wingrs import DesignError, InputError

W = np.logspace(-1, 2.5, 60)
NOTCH = wingrs.Compensator([1, 0.895, 161.5], [1, 25.5, 162.5])  # equation 5.1


def gains():
    k = np.array([1.0, 0.3521])
    h = np.array([-1.6495, 1.9488])
    P = np.array([[5280.6, -145.5411], [-639.8245, 3016.9]])
    return k, h, P, 0.55


def expected(G, c, Kr, Ky, disturbance):
    """y, u, f responses from [r; delta] by the loop algebra (independent of any state space)."""
    m = G.shape[0]
    S = np.linalg.inv(np.eye(m) + G @ (c * Ky))
    if disturbance == "output":
        Yr, Yd = S @ G @ (c * Kr), S
    else:
        Yr, Yd = S @ G @ (c * Kr), S @ G
    Ur, Ud = Kr - Ky @ Yr, -Ky @ Yd
    return np.block([[Yr, Yd], [Ur, Ud], [c * Ur, c * Ud]])


@pytest.mark.parametrize("disturbance", ["output", "force"])
@pytest.mark.parametrize("reduced", [False, True])
@pytest.mark.parametrize("with_comp", [False, True])
def test_dual_loop_matches_loop_algebra(disturbance, reduced, with_comp):
    wing = wingrs.thesis.wing()
    v = 10.0
    plant = wing.state_space(v, reduced=reduced)
    tm = wing.transfer_matrix(v, reduced=reduced)
    k, h, P, f = gains()
    ctrl = wingrs.dual_loop(k, h, P, f)
    comp = NOTCH if with_comp else None
    cl = wingrs.close_loop(plant, ctrl, compensator=comp, disturbance=disturbance)
    assert cl.system.inputs == ["r[0]", "r[1]", "delta[0]", "delta[1]"]
    assert cl.system.outputs == ["y[0]", "y[1]", "u[0]", "u[1]", "f[0]", "f[1]"]
    got = cl.system(1j * W)
    for i, w in enumerate(W):
        c = NOTCH(1j * w) if with_comp else 1.0
        want = expected(tm(1j * w), c, ctrl.Kr, ctrl.Ky, disturbance)
        assert np.allclose(got[i], want, rtol=1e-8, atol=1e-10 * np.abs(want).max())


def test_structures_give_their_laws():
    k, h, P, f = gains()
    inner = wingrs.inner_loop(k, h)
    assert np.allclose(inner.Ky, np.outer(k, h)) and inner.references == ["rbar"]
    dual = wingrs.dual_loop(k, h, P, f, rbar=True)
    assert np.allclose(dual.Ky, np.outer(k, h) + P * f)
    assert np.allclose(dual.Kr, np.hstack([P, k[:, None]]))
    K, H = P, np.linalg.inv(P) @ np.outer(k, h) + f * np.eye(2)  # equations 4.5, 4.6
    conv = wingrs.conventional(K, H)
    assert np.allclose(conv.Ky, dual.Ky) and np.allclose(conv.Kr, P)
    ml = wingrs.multi_loop(np.eye(2) * 3, [0.1, 0.2], 11)
    assert np.allclose(ml.Kr, np.diag([3.3, 6.6])) and np.allclose(ml.Ky, np.diag([0.3, 0.6]))
    ol = wingrs.open_loop(2)
    assert np.allclose(ol.Kr, np.eye(2)) and np.allclose(ol.Ky, 0)


def test_conventional_equals_dual_loop_closed_loop():
    # Equations 4.4-4.6: the conventional structure has the same closed loop.
    plant = wingrs.thesis.wing().state_space(0.0, reduced=True)
    k, h, P, f = gains()
    a = wingrs.close_loop(plant, wingrs.dual_loop(k, h, P, f), compensator=NOTCH)
    H = np.linalg.inv(P) @ np.outer(k, h) + f * np.eye(2)
    b = wingrs.close_loop(plant, wingrs.conventional(P, H), compensator=NOTCH)
    assert np.allclose(a.system(1j * W), b.system(1j * W), rtol=1e-9)


def test_compensator_realisation():
    a, b, c, d = NOTCH.state_space()
    ss = wingrs.StateSpace(a, b, c, d)
    for w in W[::10]:
        assert ss(1j * w)[0, 0] == pytest.approx(NOTCH(1j * w), rel=1e-12)
    assert np.allclose(np.sort_complex(NOTCH.poles()), [-13, -12.5])
    with pytest.raises(InputError, match="proper"):
        wingrs.Compensator([1, 0, 0], [1, 0])


def test_extra_outputs_and_dcgain():
    plant = wingrs.thesis.wing().state_space(0.0, reduced=True)
    k, h, P, f = gains()
    cl = wingrs.close_loop(plant, wingrs.dual_loop(k, h, P, f), compensator=NOTCH,
                           extra_outputs={"q_diff": [1.0, -1.0]})
    G = cl.system.dcgain()
    iy0, iy1, iz = (cl.system.output_index(n) for n in ("y[0]", "y[1]", "q_diff"))
    assert np.allclose(G[iz], G[iy0] - G[iy1])
    assert cl.dcgain().shape == (2, 2)
    assert isinstance(cl.to_control(), control.StateSpace)
    assert cl.is_stable()


def test_bad_closed_loop_arguments():
    plant = wingrs.thesis.wing().state_space(0.0)
    with pytest.raises(InputError):
        wingrs.close_loop(plant, wingrs.open_loop(3))
    with pytest.raises(InputError):
        wingrs.close_loop(plant, wingrs.open_loop(2), disturbance="input")
    with pytest.raises(InputError):
        wingrs.close_loop("plant", wingrs.open_loop(2))
    with pytest.raises(InputError):
        wingrs.dual_loop([1, 0.3], [1, 2, 3], np.eye(2), 0.5)
    # a plant with feedthrough and a loop gain of exactly -1 is ill-posed
    ss = wingrs.StateSpace([[-1.0]], [[1.0]], [[1.0]], [[1.0]])
    with pytest.raises(DesignError, match="ill-posed"):
        wingrs.close_loop(ss, wingrs.conventional([[1.0]], [[-1.0]]))


@pytest.mark.parametrize("reduced", [False, True])
def test_suppression_of_the_precompensated_loop_is_k_over_1_plus_k(reduced):
    """u = G(0)^-1 diag(k) (kr r - y) makes S(0) = (I + diag(k))^-1: 100 k / (1 + k) % on channel i (analytic)."""
    from wingrs.design import nyquist_design

    k = np.array([0.1, 0.7])
    d = nyquist_design(model=wingrs.thesis.wing(), v=0.0, gains=k, reduced=reduced)
    cl = d.closed_loop(0.0, reduced=reduced)
    np.testing.assert_allclose(cl.suppression(), 100 * k / (1 + k), rtol=1e-10)


def test_suppression_is_the_sensitivity_at_zero_of_a_static_loop():
    """100 (1 - diag (I + G(0) Ky)^-1) from the transfer matrix, apart from any state space."""
    wing = wingrs.thesis.wing()
    k, h, P, f = gains()
    cl = wingrs.close_loop(wing.state_space(5.0), wingrs.dual_loop(k, h, P, f))
    Ky = np.outer(k, h) + P * f
    G0 = np.real(np.linalg.inv(wing.A2 + 25.0 * wing.C))  # M(0, v)^-1 = (A2 + v^2 C)^-1
    S0 = np.linalg.inv(np.eye(2) + G0 @ Ky)
    np.testing.assert_allclose(cl.suppression(), 100 * (1 - np.diag(S0)), rtol=1e-9)


def test_a_loop_that_is_not_stable_has_no_suppression():
    wing = wingrs.thesis.wing()
    cl = wingrs.close_loop(wing.state_space(80.0), wingrs.open_loop(2))  # beyond the flutter speed 68.016
    with pytest.raises(DesignError, match="unstable: a loop that is not stable has no steady-state suppression"):
        cl.suppression()
