"""The wing model against independent numpy/scipy computations."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from conftest import assert_same_roots, impedance_numpy, random_wing

import wingrs

SPEEDS = [0.0, 5.0, 10.0, 15.0, 20.0]
OMEGA = np.logspace(-1, 2.5, 200)  # 200 frequencies, rad/s


def test_frazer_matrices_are_equations_3_4_and_3_5(frazer):
    # Source: thesis equations 3.4 and 3.5.
    assert np.array_equal(frazer.A0, [[5.443, 2.907], [2.907, 4.743]])
    assert np.array_equal(frazer.A1, [[29, -9], [-9, 9]])
    assert np.array_equal(frazer.A2, [[2502.7, -614.7], [-614.7, 1487.7]])
    assert np.array_equal(frazer.B, [[0.4466, 0.9076], [-0.3456, 0.8064]])
    assert np.array_equal(frazer.C, [[-0.633, 0.633], [-0.144, 0.144]])


@pytest.mark.parametrize("v", [0.0, 7.5, 20.0])
def test_impedance_coefficients(rand_wing, v):
    M = rand_wing.impedance(v).coeffs
    assert np.allclose(M[:, :, 0], rand_wing.A0, rtol=0, atol=0)
    assert np.allclose(M[:, :, 1], rand_wing.A1 + v * rand_wing.B, rtol=1e-15)
    assert np.allclose(M[:, :, 2], rand_wing.A2 + v**2 * rand_wing.C, rtol=1e-15)


@pytest.mark.parametrize("v", SPEEDS)
def test_determinant_matches_numpy_det(rand_wing, v):
    d = rand_wing.determinant(v)
    m = rand_wing.size
    assert d.shape == (2 * m + 1,)
    assert d[0] == pytest.approx(np.linalg.det(rand_wing.A0), rel=1e-12)
    for s in 1j * OMEGA[::20] + 0.3:
        want = np.linalg.det(impedance_numpy(rand_wing, v, s))
        assert np.polyval(d, s) == pytest.approx(want, rel=1e-10)


@pytest.mark.parametrize("v", SPEEDS)
def test_numerator_is_adjugate(rand_wing, v):
    N = rand_wing.numerator(v)
    m = rand_wing.size
    assert N.shape == (m, m, 2 * (m - 1) + 1)
    for s in 1j * OMEGA[::25] - 0.2:
        Ms = impedance_numpy(rand_wing, v, s)
        want = np.linalg.det(Ms) * np.linalg.inv(Ms)
        got = np.array([[np.polyval(N[i, j], s) for j in range(m)] for i in range(m)])
        assert np.allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())


def test_reduced_numerator_drops_s2_terms(frazer):
    # Thesis equation 3.8 / 3.10: the s^2 terms of adj M are removed.
    for v in SPEEDS:
        full = frazer.numerator(v)
        red = frazer.numerator(v, reduced=True)
        assert red.shape == (2, 2, 2)
        assert np.array_equal(red, full[:, :, 1:])
        assert np.array_equal(frazer.numerator(v, numerator_degree=1), red)
        assert np.array_equal(frazer.numerator(v, numerator_degree=0), full[:, :, 2:])


@pytest.mark.parametrize("v", SPEEDS)
def test_transfer_matrix_is_inverse_impedance(rand_wing, v):
    G = rand_wing.transfer_matrix(v)
    vals = G.frequency_response(OMEGA)
    for k, w in enumerate(OMEGA):
        want = np.linalg.inv(impedance_numpy(rand_wing, v, 1j * w))
        assert np.allclose(vals[k], want, rtol=1e-9, atol=1e-12 * np.abs(want).max())
    # DC gain: (A2 + v^2 C)^-1 (analytic)
    assert np.allclose(G.dcgain(), np.linalg.inv(rand_wing.A2 + v**2 * rand_wing.C), rtol=1e-10)


def test_full_model_eval_in_rust_matches(frazer):
    vals = frazer._core.eval_full(10.0, 1j * OMEGA)
    G = frazer.transfer_matrix(10.0).frequency_response(OMEGA)
    assert np.allclose(vals, G, rtol=1e-10)


def _rel_err(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.mark.parametrize("reduced", [False, True])
@pytest.mark.parametrize("v", SPEEDS)
def test_state_space_matches_transfer_matrix(rand_wing, v, reduced):
    # Issue requirement: realisations match G at 200 frequencies to 1e-9 relative.
    ss = rand_wing.state_space(v, reduced=reduced)
    G = rand_wing.transfer_matrix(v, reduced=reduced)
    m = rand_wing.size
    assert ss.nstates == (2 * m if not reduced else 2 * m * m)
    Hs = ss(1j * OMEGA)
    Hg = G.frequency_response(OMEGA)
    for k in range(OMEGA.size):
        assert _rel_err(Hs[k], Hg[k]) < 1e-9


@pytest.mark.parametrize("deg", [0, 1, 2, 3, 4, 5, 6])
def test_truncated_state_space_any_degree(deg):
    w = random_wing(4, 99)
    ss = w.state_space(3.0, numerator_degree=deg)
    G = w.transfer_matrix(3.0, numerator_degree=deg)
    Hs, Hg = ss(1j * OMEGA), G.frequency_response(OMEGA)
    for k in range(OMEGA.size):
        assert _rel_err(Hs[k], Hg[k]) < 1e-9


def test_conversions_to_control_and_scipy(frazer):
    import control
    from scipy import signal

    G = frazer.transfer_matrix(10.0, reduced=True)
    tf = G.to_control()
    assert isinstance(tf, control.TransferFunction)
    w = OMEGA[::10]
    resp = tf(1j * w)  # (outputs, inputs, freq)
    assert np.allclose(np.moveaxis(resp, -1, 0), G.frequency_response(w), rtol=1e-10)
    elems = G.to_scipy()
    for i in range(2):
        for j in range(2):
            _, h = signal.freqresp(elems[i][j], w)
            assert np.allclose(h, G.frequency_response(w)[:, i, j], rtol=1e-10)
    ss = frazer.state_space(10.0)
    sys = ss.to_control()
    assert isinstance(sys, control.StateSpace)
    assert sys.input_labels == ["f[0]", "f[1]"] and sys.output_labels == ["q[0]", "q[1]"]
    assert np.allclose(np.moveaxis(sys(1j * w), -1, 0), ss(1j * w), rtol=1e-10)
    sp = ss.to_scipy()
    assert np.allclose(sp.A, ss.A)


@pytest.mark.parametrize("v", SPEEDS)
def test_poles_match_scipy_generalised_eigenproblem(rand_wing, v):
    # Independent: eigenvalues of the linearised pencil [[0, I], [-K, -D]] - s [[I, 0], [0, A0]].
    m = rand_wing.size
    K = rand_wing.A2 + v**2 * rand_wing.C
    D = rand_wing.A1 + v * rand_wing.B
    Z, eye = np.zeros((m, m)), np.eye(m)
    a = np.block([[Z, eye], [-K, -D]])
    b = np.block([[eye, Z], [Z, rand_wing.A0]])
    want = sla.eig(a, b, right=False)
    got = rand_wing.poles(v)
    assert got.shape == (2 * m,)
    assert_same_roots(got, want, rtol=1e-9, atol=1e-9)


def test_pole_sweep_equals_single_speeds(frazer):
    vs = np.linspace(0, 100, 101)
    sw = frazer.pole_sweep(vs)
    assert sw.poles.shape == (101, 4)
    for k in (0, 37, 100):
        assert np.array_equal(sw.poles[k], frazer.poles(vs[k]))


def _max_osc_real(model, v):
    p = model.poles(v)
    return p.real[p.imag > 1e-9].max()


def test_flutter_speed_against_dense_eigen_scan(frazer):
    res = frazer.flutter_speed(v_max=200.0)
    assert res.found and res.kind == "flutter"
    # independent dense scan with numpy eigenvalues of the linearised pencil
    vs = np.linspace(0, 200, 20001)
    g = np.array([np.linalg.eigvals(frazer.state_matrix(v)).real.max() for v in vs])
    first = vs[np.argmax(g > 0)]
    assert abs(res.speed - first) <= 0.01
    # 1e-8 relative: the sign of the largest real part changes inside [v(1 - 1e-8), v(1 + 1e-8)]
    assert _max_osc_real(frazer, res.speed * (1 - 1e-8)) < 0 < _max_osc_real(frazer, res.speed * (1 + 1e-8))
    p = frazer.poles(res.speed)
    crossing = p[np.argmin(np.abs(p.real))]
    assert abs(crossing.real) < 1e-9 and res.frequency == pytest.approx(abs(crossing.imag), rel=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_flutter_speed_random_models(seed):
    w = random_wing(2 + seed % 3, 500 + seed)
    res = w.flutter_speed(v_max=300.0)
    vs = np.linspace(0, 300, 3001)
    g = np.array([_max_osc_real(w, v) if np.any(w.poles(v).imag > 1e-9) else -np.inf for v in vs])
    if res.found:
        assert g[vs < res.speed * (1 - 1e-6)].max() < 0
        assert _max_osc_real(w, res.speed * (1 + 1e-8)) > 0
    else:
        assert np.all(g < 0) and res.reason


def test_divergence_speed_is_singular_stiffness(frazer):
    res = frazer.divergence_speed(v_max=200.0)
    assert res.found
    K = frazer.A2 + res.speed**2 * frazer.C
    assert abs(np.linalg.det(K)) < 1e-9 * np.linalg.det(frazer.A2)
    # analytic: C has rank one, so det(A2 + v^2 C) = det(A2) + v^2 * slope
    (a, b), (c, d) = frazer.A2
    (p, q), (r, t) = frazer.C
    slope = a * t + p * d - b * r - q * c
    assert res.speed == pytest.approx(np.sqrt(-(a * d - b * c) / slope), rel=1e-12)


def test_boundaries_not_found_have_reason(frazer):
    f = frazer.flutter_speed(v_max=50.0)
    d = frazer.divergence_speed(v_max=50.0)
    assert not f and f.speed is None and "50" in f.reason
    assert not d and d.speed is None and d.reason


def test_frazer_open_loop_is_stable_below_flutter(frazer):
    f = frazer.flutter_speed()
    for v in np.linspace(0, f.speed * 0.999, 50):
        assert frazer.poles(v).real.max() < 0


def test_determinant_table_reconstructs_delta(frazer):
    T = frazer.determinant_table()
    for v in (0.0, 3.3, 20.0):
        want = frazer.determinant(v)[::-1]
        got = np.array([np.polyval(T[i, ::-1], v) for i in range(T.shape[0])])
        assert np.allclose(got, want, rtol=1e-10)


def test_analyze_report(frazer):
    res = frazer.analyze([0, 20])
    d = res.to_dict()
    assert [s["v"] for s in d["speeds"]] == [0.0, 20.0]
    assert len(d["speeds"][0]["poles"]) == 4
    assert d["flutter"]["speed"] == pytest.approx(frazer.flutter_speed().speed)
    text = res.to_text()
    assert "flutter speed" in text and "divergence speed" in text
    with pytest.raises(TypeError):
        frazer.analyze([0], bogus=1)


@pytest.mark.parametrize("proper", [False, True])
def test_transfer_matrix_realisation(proper):
    rng = np.random.default_rng(3)
    den = np.poly(-rng.uniform(0.5, 20, size=4))
    num = rng.normal(size=(2, 3, 5 if proper else 3))
    G = wingrs.TransferMatrix(num, den)
    ss = G.to_state_space()
    assert ss.nstates == 4 * 3
    w = 1j * np.logspace(-1, 2, 50)
    assert np.allclose(ss(w), G(w), rtol=1e-9)
    with pytest.raises(wingrs.InputError, match="improper"):
        wingrs.TransferMatrix(rng.normal(size=(2, 2, 6)), den).to_state_space()
