"""Beam wings from spanwise properties and the Goland wing.

Expected values: Goland's published flutter point (M. Goland, J. Appl. Mech. 12, 1945: 137.2 m/s at
70.7 rad/s), the analytic natural frequencies of a uniform cantilever, and an independent p-k on the
same strip model written here with numpy and scipy only (its own mode shapes, Simpson quadrature on a
fine grid, Theodorsen's function from scipy's Hankel functions, and the flutter point as the root of
the complex determinant of harmonic motion).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import simpson
from scipy.optimize import brentq, fsolve
from scipy.special import hankel2

from wingrs.aero import pk_flutter
from wingrs.errors import InputError
from wingrs.models import GOLAND, GOLAND_FLUTTER, BeamWing, goland_beam, goland_wing

VS = np.linspace(100.0, 180.0, 33)


# -- an independent strip-theory model and flutter solution ---------------------------------------------


def _theodorsen(k):
    k = np.atleast_1d(np.asarray(k, dtype=float))
    out = np.ones(k.shape, dtype=complex)
    pos = k > 0
    h1, h0 = hankel2(1, k[pos]), hankel2(0, k[pos])
    out[pos] = h1 / (h1 + 1j * h0)
    return out


def _reference_model(n, span, chord, ea, cg, mass, inertia, EI, GJ, rho, points=4001):
    """Generalised M, K and the strip loads on a fine grid (chord, ea, cg, mass, ... callables of y)."""
    y = np.linspace(0.0, span, points)
    eta = y / span
    roots = [brentq(lambda x: np.cos(x) * np.cosh(x) + 1.0, (2 * i + 1) * np.pi / 2 - 1.0 if i else 1.0,
                    (2 * i + 1) * np.pi / 2 + 1.0) for i in range(n)]
    phi, phi2, th, th1 = [], [], [], []
    for b in roots:
        s = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
        x = b * eta
        phi.append(np.cosh(x) - np.cos(x) - s * (np.sinh(x) - np.sin(x)))
        phi2.append(b**2 * (np.cosh(x) + np.cos(x) - s * (np.sinh(x) + np.sin(x))) / span**2)
    for j in range(n):
        g = (2 * j + 1) * np.pi / 2
        th.append(np.sqrt(2) * np.sin(g * eta))
        th1.append(np.sqrt(2) * g * np.cos(g * eta) / span)
    m = 2 * n
    H = np.zeros((m, y.size))
    T = np.zeros((m, y.size))
    H[:n], T[n:] = phi, th
    c, a_ = chord(y), 2 * ea(y) - 1
    bb = c / 2
    S = mass(y) * (cg(y) - ea(y)) * c

    def integ(f):
        return simpson(f, x=y)

    def gen(hh, ht, th_, tt):  # int (H^T hh H + H^T ht T + T^T th H + T^T tt T)
        out = np.empty((m, m), dtype=complex if np.iscomplexobj(hh) else float)
        for i in range(m):
            for k in range(m):
                out[i, k] = integ(H[i] * hh * H[k] + H[i] * ht * T[k] + T[i] * th_ * H[k] + T[i] * tt * T[k])
        return out

    M = gen(mass(y), S, S, inertia(y))
    D2 = np.zeros((m, y.size))
    D1 = np.zeros((m, y.size))
    D2[:n], D1[n:] = phi2, th1
    K = np.array([[integ(EI(y) * D2[i] * D2[k] + GJ(y) * D1[i] * D1[k]) for k in range(m)] for i in range(m)])
    pr = np.pi * rho
    # Theodorsen: L = pi rho b^2 (h'' + V th' - b a th'') + 2 pi rho V b C (h' + V th + b (1/2 - a) th'),
    # M = pi rho b^2 (b a h'' - V b (1/2 - a) th' - b^2 (1/8 + a^2) th'') + 2 pi rho V b^2 (1/2 + a) C (...)
    # with h positive down: the force is [-L, M].
    parts = {
        "Mnc": gen(pr * bb**2, -pr * bb**3 * a_, -pr * bb**3 * a_, pr * bb**4 * (1 / 8 + a_**2)),
        "Bnc": gen(0 * y, pr * bb**2, 0 * y, pr * bb**3 * (0.5 - a_)),
        "Kc": gen(0 * y, 2 * pr * bb, 0 * y, -2 * pr * bb**2 * (0.5 + a_)),
        "Dc": gen(2 * pr * bb, 2 * pr * bb**2 * (0.5 - a_), -2 * pr * bb**2 * (0.5 + a_),
                  -2 * pr * bb**3 * (0.5 + a_) * (0.5 - a_)),
    }
    return M, K, parts, (y, H, T, bb, a_, pr)


def _reference_flutter(model, b_ref, guess, variable=False):
    M, K, parts, (y, H, T, bb, a_, pr) = model

    def det(V, w):
        s = 1j * w
        if variable:  # C per strip at its own k
            C = _theodorsen(w * bb / V)
            Kc = _gen_c(H, T, y, C * 2 * pr * bb, C * -2 * pr * bb**2 * (0.5 + a_))
            Dc = _gen_full(H, T, y, C * 2 * pr * bb, C * 2 * pr * bb**2 * (0.5 - a_), C * -2 * pr * bb**2 * (0.5 + a_),
                           C * -2 * pr * bb**3 * (0.5 + a_) * (0.5 - a_))
        else:
            C = _theodorsen([w * b_ref / V])[0]
            Kc, Dc = C * parts["Kc"], C * parts["Dc"]
        Z = (M + parts["Mnc"]) * s * s + V * (parts["Bnc"] + Dc) * s + K + V * V * Kc
        return np.linalg.det(Z / np.abs(np.diag(K))[:, None])

    sol = fsolve(lambda x: [det(*x).real, det(*x).imag], guess, xtol=1e-13)
    assert np.abs(det(*sol)) < 1e-10
    return sol


def _gen_c(H, T, y, ht, tt):
    m = H.shape[0]
    return np.array([[simpson(H[i] * ht * T[k] + T[i] * tt * T[k], x=y) for k in range(m)] for i in range(m)])


def _gen_full(H, T, y, hh, ht, th, tt):
    m = H.shape[0]
    return np.array([[simpson(H[i] * hh * H[k] + H[i] * ht * T[k] + T[i] * th * H[k] + T[i] * tt * T[k], x=y)
                      for k in range(m)] for i in range(m)])


def _const(x):
    return lambda y: np.full_like(y, x)


def _goland_reference(n):
    g = GOLAND
    return _reference_model(n, g["span"], _const(g["chord"]), _const(g["elastic_axis"]), _const(g["mass_centre"]),
                            _const(g["mass"]), _const(g["inertia"]), _const(g["EI"]), _const(g["GJ"]), 1.225)


# -- the Goland wing ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 2, 4, 6])
def test_goland_pk_flutter_against_an_independent_pk_and_the_published_point(n):
    d = pk_flutter(goland_beam(n).frequency_model(1.225), VS)
    V, w = _reference_flutter(_goland_reference(n), GOLAND["chord"] / 2, [GOLAND_FLUTTER["speed"],
                                                                        GOLAND_FLUTTER["frequency"]])
    assert d.flutter.speed == pytest.approx(V, rel=1e-7)
    assert d.flutter.frequency == pytest.approx(w, rel=1e-7)
    assert abs(d.flutter.speed / GOLAND_FLUTTER["speed"] - 1) < 0.02
    assert abs(d.flutter.frequency / GOLAND_FLUTTER["frequency"] - 1) < 0.03


def test_goland_structure_against_the_independent_integrals():
    M, _, K = goland_beam(4).structure()
    Mr, Kr, _, _ = _goland_reference(4)
    np.testing.assert_allclose(M, Mr, rtol=1e-8, atol=1e-9 * np.abs(Mr).max())
    np.testing.assert_allclose(K, Kr, rtol=1e-7, atol=1e-9 * np.abs(Kr).max())


def test_goland_converges_in_the_modes():
    vs = np.linspace(120.0, 150.0, 7)
    speeds = [pk_flutter(goland_beam(n).frequency_model(1.225), vs).flutter.speed for n in (4, 6, 8)]
    assert max(speeds) - min(speeds) < 1e-5 * speeds[-1]


def test_uncoupled_cantilever_frequencies_are_analytic():
    # mass centre on the elastic axis: bending beta_i^2 sqrt(EI / (m L^4)), torsion (2j - 1) pi / 2 sqrt(GJ / (I L^2))
    g = dict(GOLAND, mass_centre=GOLAND["elastic_axis"])
    w = BeamWing(**g, modes=5).natural_frequencies()
    L = g["span"]
    beta = np.array([1.8751040687119611, 4.6940911329741746, 7.8547574382376126, 10.995540734875467,
                     14.137168391046471])
    bend = beta**2 * np.sqrt(g["EI"] / (g["mass"] * L**4))
    tors = (2 * np.arange(1, 6) - 1) * np.pi / 2 * np.sqrt(g["GJ"] / (g["inertia"] * L**2))
    np.testing.assert_allclose(w, np.sort(np.concatenate([bend, tors])), rtol=1e-9)


def test_jones_lag_model_pk_equals_its_state_space_flutter_and_is_near_the_exact_function():
    wing = goland_wing(2, aero="theodorsen-jones")
    assert wing.n_states == 16 and wing.reference_length == pytest.approx(GOLAND["chord"] / 2)
    ss = wing.flutter_speed(250.0)
    pk = pk_flutter(wing, VS)
    assert pk.flutter.speed == pytest.approx(ss.speed, rel=1e-8)
    assert pk.flutter.frequency == pytest.approx(ss.frequency, rel=1e-7)
    exact = pk_flutter(goland_beam(2).frequency_model(1.225), VS).flutter.speed
    assert abs(ss.speed / exact - 1) < 0.005  # Jones' approximation of C(k), about 0.3 % here


def test_quasi_steady_and_steady_models_are_the_loads_with_c_equal_one():
    bw = goland_beam(2)
    qs = bw.wing_model(density=1.225, aero="quasi-steady")
    # quasi-steady: A0 s^2 + v B s + v^2 C = M s^2 + K - q Q(k) with C(k) -> 1, at s = i k v / b
    v, k = 120.0, 0.4
    s = 1j * k * v / bw.reference_length
    Zqs = qs.A0 * s * s + v * qs.B * s + qs.A2 + v * v * qs.C
    M, _, K = bw.structure()
    Q = bw.forces([k])[0]
    C = complex(_theodorsen([k])[0])
    # remove C(k) from the exact forces: Q = Q_nc + C Q_c, with Q_c from two reduced frequencies' worth of algebra
    Qc = -2 * (bw._loads["Kc"] + bw._loads["Dc"] * (1j * k / bw.reference_length))
    Qnc = Q - C * Qc
    np.testing.assert_allclose(Zqs, M * s * s + K - 0.5 * 1.225 * v * v * (Qnc + Qc), rtol=1e-10, atol=1e-6)
    steady = bw.wing_model(density=1.225, aero="steady")
    np.testing.assert_allclose(steady.C, 1.225 * bw._loads["Kc"], rtol=1e-12)
    assert not np.any(steady.B)


# -- tabulated properties ----------------------------------------------------------------------------------


def test_constant_properties_as_tables_give_the_same_model():
    st = np.array([0.0, 2.0, 6.096])
    table = {k: np.full(3, v) for k, v in GOLAND.items() if k != "span"}
    a = BeamWing(**GOLAND, modes=3)
    b = BeamWing(span=GOLAND["span"], stations=st, modes=3, **table)
    for x, y in zip(a.structure(), b.structure(), strict=True):
        np.testing.assert_allclose(x, y, rtol=1e-11, atol=1e-13 * np.abs(x).max())
    fa, fb = a.forces([0.3]), b.forces([0.3])
    np.testing.assert_allclose(fa, fb, rtol=1e-11, atol=1e-13 * np.abs(fa).max())


def test_tapered_wing_against_the_independent_pk():
    L = 6.096
    chord = lambda y: 2.2 - 0.8 * y / L  # noqa: E731 - linear taper, root 2.2 m, tip 1.4 m
    mass = lambda y: 40.0 - 10.0 * y / L  # noqa: E731
    bw = BeamWing(span=L, stations=[0.0, L], chord=[2.2, 1.4], mass=[40.0, 30.0], EI=[1.2e7, 8e6], GJ=1.0e6,
                  inertia=9.0, elastic_axis=0.35, mass_centre=0.42, modes=3)
    ref = _reference_model(3, L, chord, _const(0.35), _const(0.42), mass, _const(9.0),
                           lambda y: 1.2e7 - 4e6 * y / L, _const(1.0e6), 1.225)
    np.testing.assert_allclose(bw.structure()[0], ref[0], rtol=1e-8, atol=1e-8)
    d = pk_flutter(bw.frequency_model(1.225), np.linspace(60.0, 300.0, 49))
    V, w = _reference_flutter(ref, 1.1, [d.flutter.speed * 1.01, d.flutter.frequency * 0.99], variable=True)
    assert d.flutter.speed == pytest.approx(V, rel=1e-7)
    assert d.flutter.frequency == pytest.approx(w, rel=1e-7)
    with pytest.raises(InputError, match="constant chord"):
        bw.wing_model(density=1.225, aero="theodorsen-jones")


# -- bad input --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("change, match", [
    ({"EI": -1.0}, "`EI` must be > 0"),
    ({"elastic_axis": 1.5}, "`elastic_axis` is a fraction"),
    ({"inertia": 0.1}, "must exceed mass"),
    ({"chord": [1.0, 2.0]}, "give `stations` too"),
    ({"modes": 0}, "`modes` must be >= 1"),
    ({"modes": (2, 2, 2)}, "`modes` must be"),
    ({"span": float("nan")}, "`span`"),
    ({"flaps": [{"name": "a", "start": 5.0, "end": 7.0, "hinge": 0.8}]}, "end <= span"),
    ({"flaps": [{"name": "a", "start": 1.0, "end": 2.0, "hinge": 0.2}]}, "aft of the elastic axis"),
    ({"flaps": [{"name": "a", "start": 1.0, "end": 2.0}]}, "missing field `flaps\\[0\\].hinge`"),
])
def test_bad_beams_are_refused_naming_the_field(change, match):
    with pytest.raises(InputError, match=match):
        BeamWing(**{**GOLAND, **change})


def test_stations_must_span_the_wing():
    with pytest.raises(InputError, match="from 0"):
        BeamWing(**{**GOLAND, "stations": [0.5, 6.096], "chord": [1.8, 1.8]})
    with pytest.raises(InputError, match="`stations` has 3"):
        BeamWing(**{**GOLAND, "stations": [0.0, 3.0, 6.096], "chord": [1.8, 1.8]})
