"""p-k as flutter engineers run it: sets, structural damping, EAS, matched point, the SOL 145 table and
the CS/FAR 25.629 margin verdict, against a case computed by hand.

The hand case. Two uncoupled modes ``m_i p^2 + c_i p + k_i - q Q_ii(k) = 0`` with tabulated forces
``Q_ii(k) = a_i + i k e_i`` (linear in k, so cubic and linear interpolation are exact),
``q = rho V^2 / 2`` and viscous structural damping ``c_i = g_i omega_i m_i`` (NASTRAN's KDAMP = 1).
With ``p = x + i y`` and the p-k condition ``k = y b / V`` the imaginary part gives
``x = (rho V e b / 2 - g omega m) / (2 m)``, the real part ``y^2 = x^2 + (g omega m x + k - q a) / m``;
NASTRAN's damping is ``2 x / y``. Flutter (``x = 0``) at ``V_f = 2 g omega m / (rho e b)``.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from wingrs.aero import FlutterSummary, flutter_margin, matched_point, pk_analysis
from wingrs.aero.atmosphere import RHO0, isa
from wingrs.errors import InputError
from wingrs.modal import GafTable, ModalModel

M_ = np.array([2.0, 1.0])
K_ = np.array([200.0, 400.0])
A_ = np.array([-5.0, 2.0])
E_ = np.array([0.5, -1.0])
B = 0.5
RHO = 1.2
G = np.array([0.03, 0.02])
KS = np.linspace(0.0, 12.0, 13)


def _model(e=E_, a=A_, machs=None, e_mach=None):
    if machs is None:
        Q = np.array([np.diag(a + 1j * k * e) for k in KS])
    else:
        Q = np.array([[np.diag(a + 1j * k * e * (1.0 + mm * e_mach)) for k in KS] for mm in machs])
    return ModalModel(np.diag(M_), np.diag(K_), GafTable(KS, Q, machs), reference_length=B, name="hand case")


def _hand(V, i, g=G, rho=RHO, e=E_, a=A_):
    w = math.sqrt(K_[i] / M_[i])
    q = 0.5 * rho * V * V
    x = (0.5 * rho * V * e[i] * B - g[i] * w * M_[i]) / (2 * M_[i])
    y = math.sqrt(x * x + (g[i] * w * M_[i] * x + K_[i] - q * a[i]) / M_[i])
    return x, y


def test_the_table_of_the_hand_case():
    vs = np.linspace(1.1, 8.1, 15)  # the flutter speed 4.0 between two of them
    s = pk_analysis(_model(), vs, densities=[RHO], g=G)
    assert s.eigenvalue.shape == (1, 15, 2)
    for i in range(2):  # mode 0 (omega 10) and mode 1 (omega 20) are the points in frequency order
        for j, V in enumerate(vs):
            x, y = _hand(V, i)
            assert s.eigenvalue[0, j, i] == pytest.approx(complex(x, y), rel=1e-9, abs=1e-12)
            assert s.damping[0, j, i] == pytest.approx(2 * x / y, rel=1e-9, abs=1e-10)
            assert s.reduced_frequency[0, j, i] == pytest.approx(y * B / V, rel=1e-9)
    f = s.flutter
    vf = 2 * G[0] * 10.0 * M_[0] / (RHO * E_[0] * B)
    assert f.mode == 0 and f.speed == pytest.approx(vf, rel=1e-9)
    assert f.frequency == pytest.approx(_hand(vf, 0)[1], rel=1e-9)
    assert f.eas == pytest.approx(f.speed * math.sqrt(RHO / RHO0), rel=1e-14)
    assert [c.mode for c in s.crossings] == [0]  # mode 1 is aerodynamically damped (e < 0)
    text = s.to_text()
    assert "FLUTTER  SUMMARY" in text and "POINT =   2" in text and "METHOD = PK" in text
    first = text.splitlines()[5].split()
    assert float(first[2]) == pytest.approx(1.1) and float(first[4]) == pytest.approx(2 * _hand(1.1, 0)[0] /
                                                                                       _hand(1.1, 0)[1], rel=1e-4)
    df = s.to_frame()
    assert len(df) == 30 and set(df.point) == {0, 1}
    assert df.damping.to_numpy() == pytest.approx(s.damping[0].T.ravel())


def test_equivalent_airspeeds_and_several_densities():
    eas = np.linspace(1.0, 8.0, 8)
    rhos = [RHO, 0.6]
    s = pk_analysis(_model(), eas, densities=rhos, airspeed="equivalent", g=G)
    for c, rho in enumerate(rhos):
        tas = eas * math.sqrt(RHO0 / rho)
        np.testing.assert_allclose(s.speed[c], tas, rtol=1e-14)
        np.testing.assert_allclose(s.eas[c], eas, rtol=1e-14)
        vf = 2 * G[0] * 10.0 * M_[0] / (rho * E_[0] * B)
        assert s.flutter_at(c).speed == pytest.approx(vf, rel=1e-9)
    assert s.flutter.condition == 0  # the lower flutter EAS: 2 g w m sqrt(rho / rho0) / (rho e b) falls with rho


def test_structural_damping_as_complex_stiffness():
    s = pk_analysis(_model(), np.linspace(1.1, 8.1, 15), densities=[RHO], g=G, damping="structural")
    # x = 0: y^2 = (k - q a) / m and k g = q e b y / V  ->  one equation in V
    def f(V):
        y = math.sqrt((K_[0] - 0.5 * RHO * V * V * A_[0]) / M_[0])
        return K_[0] * G[0] - 0.5 * RHO * V * E_[0] * B * y
    assert s.flutter.speed == pytest.approx(brentq(f, 1.0, 8.0, xtol=1e-14), rel=1e-9)


def test_altitudes_use_the_standard_atmosphere():
    s = pk_analysis(_model(), np.linspace(1.0, 12.0, 23), altitudes=[0.0, 5000.0], g=G)
    for c, h in enumerate([0.0, 5000.0]):
        rho = float(isa(h).density[0])
        assert s.conditions[c].density == rho
        assert s.flutter_at(c).speed == pytest.approx(2 * G[0] * 10.0 * M_[0] / (rho * E_[0] * B), rel=1e-9)


def test_matched_point_against_the_closed_form():
    # e_1(M) = 0.01 (1 + M) tabulated at M = 0 and 0.8 (linear in Mach: interpolation exact); at altitude 0,
    # V_f e_1(V_f / a) = 2 g omega m / (rho b)  ->  V_f^2 / a + V_f - c = 0, c = 2 g omega m / (0.01 rho b)
    model = _model(e=np.array([0.01, -0.01]), a=np.array([-1.0, -1.0]), machs=[0.0, 0.8], e_mach=1.0)
    air = isa(0.0)
    a, rho = float(air.speed_of_sound[0]), float(air.density[0])
    c = 2 * G[0] * 10.0 * M_[0] / (0.01 * rho * B)
    vf = (-1.0 + math.sqrt(1.0 + 4.0 * c / a)) * a / 2.0
    s = pk_analysis(model, np.linspace(100.0, 200.0, 11), altitudes=[0.0], matched=True, g=G)
    assert s.flutter.speed == pytest.approx(vf, rel=1e-8)
    assert s.flutter.mach == pytest.approx(vf / a, rel=1e-8)
    cross, history = matched_point(model, 0.0, np.linspace(100.0, 200.0, 11), g=G)
    assert cross.speed == pytest.approx(vf, rel=1e-7) and len(history) > 2
    with pytest.raises(InputError, match="outside the tabulated Mach"):
        pk_analysis(model, np.linspace(100.0, 400.0, 4), altitudes=[0.0], matched=True)
    with pytest.raises(InputError, match="depend on Mach"):
        pk_analysis(model, [1.0, 2.0], densities=[1.0])


def test_margin_verdicts_on_two_models():
    vs = np.linspace(1.1, 8.1, 29)
    safe = pk_analysis(_model(), vs, densities=[RHO], g=G)  # flutter at 4.0 TAS = 3.96 EAS
    weak = pk_analysis(_model(), vs, densities=[RHO], g=np.array([0.02, 0.02]))  # 2.67 TAS = 2.64 EAS
    vd = 3.0  # 1.15 V_D = 3.45 EAS
    ok, bad = flutter_margin(safe, vd), flutter_margin(weak, vd)
    assert ok.verdict == "pass" and ok.passed and ok.required_speed == pytest.approx(3.45)
    assert ok.flutter_eas == pytest.approx(4.0 * math.sqrt(RHO / RHO0), rel=1e-9)
    assert bad.verdict == "fail" and not bad.passed and "point 1" in bad.reason
    assert bad.flutter_eas == pytest.approx(2 * 0.02 * 10 * 2 / (RHO * 0.5 * 0.5) * math.sqrt(RHO / RHO0), rel=1e-9)
    short = flutter_margin(safe, 7.5)  # 1.15 V_D = 8.6 EAS: beyond the velocities
    assert short.verdict == "fail"  # the crossing at 3.96 EAS lies inside the envelope
    none = pk_analysis(_model(e=np.array([-0.5, -1.0])), vs, densities=[RHO], g=G)
    assert flutter_margin(none, 3.0).verdict == "pass"
    undet = flutter_margin(none, 7.5)
    assert undet.verdict == "undetermined" and "reach only" in undet.reason
    assert "PASS" in ok.describe() and "CS/FAR 25.629" in ok.rule
    with pytest.raises(InputError, match="`dive_speed`"):
        flutter_margin(safe, -1.0)
    with pytest.raises(InputError, match="FlutterSummary"):
        flutter_margin("not a summary", 3.0)


def test_points_beyond_the_table_are_flagged_and_make_the_verdict_undetermined():
    short = ModalModel(np.diag(M_), np.diag(K_), GafTable(KS[:5], _model().gaf.Q[0, :5]), reference_length=B)
    with pytest.warns(UserWarning, match="outside the tabulated k"):
        s = pk_analysis(short, np.linspace(1.1, 8.1, 15), densities=[RHO], g=G)
    assert s.extrapolated[0, 0].all() and not s.extrapolated[0, -1, 0]
    # the table is linear in k, so its linear continuation is still exact
    assert s.flutter.speed == pytest.approx(2 * G[0] * 10.0 * M_[0] / (RHO * E_[0] * B), rel=1e-9)
    assert flutter_margin(s, 3.0).verdict == "undetermined"
    assert "*" in s.to_text()


def test_summary_plot_and_dict():
    import matplotlib

    matplotlib.use("Agg")
    s = pk_analysis(_model(), np.linspace(1.0, 8.0, 8), densities=[RHO], g=G)
    ax = s.plot()
    assert len(ax) == 2 and len(ax[0].lines) >= 2
    d = s.to_dict()
    assert d["crossings"][0]["mode"] == 0 and len(d["speed"]) == 8
    assert isinstance(s, FlutterSummary) and s == s


@pytest.mark.parametrize("kwargs, match", [
    ({"velocities": [2.0, 1.0], "densities": [1.0]}, "increasing"),
    ({"velocities": [1.0, 2.0]}, "exactly one of"),
    ({"velocities": [1.0, 2.0], "densities": [-1.0]}, "`densities` must be > 0"),
    ({"velocities": [1.0, 2.0], "densities": [1.0], "g": [0.1]}, "one per generalised coordinate"),
    ({"velocities": [1.0, 2.0], "densities": [1.0], "g": -0.1}, "must be >= 0"),
    ({"velocities": [1.0, 2.0], "densities": [1.0], "damping": "hysteretic"}, "`damping` must be one of"),
    ({"velocities": [1.0, 2.0], "densities": [1.0], "airspeed": "calibrated"}, "`airspeed` must be one of"),
    ({"velocities": [1.0, 2.0], "densities": [1.0], "matched": True}, "needs `altitudes`"),
    ({"velocities": [1.0, 2.0], "altitudes": [1e6]}, "outside the standard atmosphere"),
])
def test_bad_sets_are_refused(kwargs, match):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(InputError, match=match):
            pk_analysis(_model(), **kwargs)


def test_unknown_keywords_and_systems():
    with pytest.raises(TypeError, match="bogus"):
        pk_analysis(_model(), [1.0, 2.0], densities=[1.0], bogus=1)
    with pytest.raises(InputError, match="FlutterSystem"):
        pk_analysis(object(), [1.0, 2.0], densities=[1.0])
