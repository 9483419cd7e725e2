"""Control-surface inputs: ``M(s, v) q = f + E(s, v) d``, their model files, and the strip-theory flaps.

Expected values: ``E(s, v)`` evaluated term by term here; ``G E`` as ``numpy.linalg.solve(M(s, v), E)``;
the flap loads against thin-airfoil theory (steady lift slope ``2 (sqrt(1 - c^2) + arccos c)``, quarter-
chord moment ``-sqrt(1 - c^2) (1 + c) / 2`` per radian: Glauert, Abbott & von Doenhoff section 8.2) and
against the exact identity of a flap hinged at the leading edge, which is a rotation of the whole strip
about its leading edge (Theodorsen, NACA Report 496).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import wingrs
from wingrs.errors import InputError
from wingrs.models import goland_beam
from wingrs.models.strip import flap_loads, strip_loads


def _model(lags=True):
    rng = np.random.default_rng(3)
    m = 3
    kw = dict(A0=np.eye(m) + 0.1 * np.ones((m, m)), A1=0.01 * np.eye(m), A2=np.diag([1.0, 4.0, 9.0]),
              B=0.1 * rng.normal(size=(m, m)), C=0.05 * rng.normal(size=(m, m)))
    if lags:
        kw.update(lags=[(0.02 * rng.normal(size=(m, m)), 0.3), (0.01 * rng.normal(size=(m, m)), 1.2)],
                  reference_length=0.5)
    cols = {t: rng.normal(size=(m, 2)) for t in ("E0", "E1", "EB", "E2", "EC")}
    lag_cols = [rng.normal(size=(m, 2)) for _ in range(2 if lags else 0)]
    surfaces = [{"name": n, "unit": "rad", **{t: cols[t][:, i] for t in cols},
                 **({"lags": [c[:, i] for c in lag_cols]} if lags else {})} for i, n in enumerate(("ail", "elev"))]
    return wingrs.WingModel(**kw, control_surfaces=surfaces), cols, lag_cols


def test_e_of_s_v_term_by_term_and_the_surface_transfer():
    w, cols, lag_cols = _model()
    s = np.array([0.3 + 2j, -0.1 + 0.5j])
    v = 1.7
    E = w.surface_matrix(s, v)
    for n, sk in enumerate(s):
        want = cols["E0"] * sk**2 + (cols["E1"] + v * cols["EB"]) * sk + cols["E2"] + v * v * cols["EC"]
        for c, beta in zip(lag_cols, (0.3, 1.2), strict=True):
            want = want + v * v * c * sk / (sk + beta * v / 0.5)
        np.testing.assert_allclose(E[n], -want, rtol=1e-13)
        M = w.A0 * sk**2 + (w.A1 + v * w.B) * sk + w.A2 + v * v * w.C
        for lag in w.lags:
            M = M + v * v * lag.D * sk / (sk + lag.beta * v / 0.5)
        np.testing.assert_allclose(w.surface_transfer(s, v)[n], np.linalg.solve(M, E[n]), rtol=1e-10)
    assert w.control_surfaces.names == ("ail", "elev") and w.control_surfaces.count == 2


@pytest.mark.parametrize("suffix", [".toml", ".npz"])
def test_model_files_round_trip_exactly(tmp_path, suffix):
    w, _, _ = _model()
    p = tmp_path / f"w{suffix}"
    w.to_file(p)
    back = wingrs.WingModel.from_file(p)
    assert back == w
    for t in ("E0", "E1", "EB", "E2", "EC"):
        assert np.array_equal(back.control_surfaces.term(t), w.control_surfaces.term(t))
    assert wingrs.WingModel.from_dict(w.to_dict(plain=True)) == w


@pytest.mark.parametrize("edit, match", [
    (lambda s: s.replace('name = "ail"', 'title = "ail"'), "unknown field `control_surfaces\\[0\\].title`"),
    (lambda s: s.replace('name = "elev"', 'name = "ail"'), "names must be distinct"),
    (lambda s: s.replace("E0 = [", "E0 = [1.0, ", 1), "`control_surfaces\\[0\\].E0` must have 3 entries"),
    (lambda s: re.sub(r"\nlags = \[\[.*\]\]\n", "\nlags = [[1.0, 2.0, 3.0]]\n", s, count=1),
     "`control_surfaces\\[0\\].lags` has 1 columns; the model has 2 lag terms"),
])
def test_bad_surface_tables_are_refused_naming_file_and_field(tmp_path, edit, match):
    w, _, _ = _model()
    p = tmp_path / "w.toml"
    w.to_file(p)
    p.write_text(edit(p.read_text()), encoding="utf-8")
    with pytest.raises(InputError, match=match) as info:
        wingrs.WingModel.from_file(p)
    assert str(p) in str(info.value)


def test_lag_columns_must_match_the_model():
    w, _, _ = _model()
    bad = w.to_dict()
    bad["control_surfaces"][0]["lags"] = bad["control_surfaces"][0]["lags"][:1]
    with pytest.raises(InputError, match="model has 2 lag terms"):
        wingrs.WingModel.from_dict(bad)
    plain, _, _ = _model(lags=False)
    with pytest.raises(InputError, match="no control surfaces"):
        wingrs.WingModel(np.eye(2), 0, np.eye(2)).surface_matrix([1j], 1.0)
    assert plain.control_surfaces.lag_columns == ()


# -- strip-theory flaps --------------------------------------------------------------------------------------


@pytest.mark.parametrize("c", [-0.5, 0.2, 0.6])
def test_steady_flap_loads_are_thin_airfoil_theory(c):
    b, a = 0.8, -0.3
    f = flap_loads(b, a, c)
    # steady: force = -(V^2 K_nc + V^2 K_c) beta per unit density; lift = -force_h, moment about the quarter
    # chord = moment about the elastic axis + (distance) lift
    # per unit density and V^2 the lift is K_h = K_nc + K_c (h row, force down = -lift); cl = lift / (V^2 b)
    lift = f["Knc"][0, 0] + f["Kc"][0, 0]
    cl = lift / b
    assert cl == pytest.approx(2 * (math.sqrt(1 - c * c) + math.acos(c)), rel=1e-12)
    m_ea = -(f["Knc"][1, 0] + f["Kc"][1, 0])
    m_qc = m_ea - (0.5 + a) * b * (f["Knc"][0, 0] + f["Kc"][0, 0])  # the lift acts b (1/2 + a) ahead of the axis
    assert m_qc / (2 * b * b) == pytest.approx(-0.5 * math.sqrt(1 - c * c) * (1 + c), rel=1e-12)
    assert lift > 0


def test_a_flap_hinged_at_the_leading_edge_is_a_rotation_of_the_strip():
    b, a = 0.7, -0.2
    f = flap_loads(b, a, -1.0 + 1e-12)
    sl = strip_loads(b, a)
    x = np.array([[b * (1 + a)], [1.0]])  # h = b (1 + a) beta, theta = beta
    for t in ("Mnc", "Bnc", "Kc", "Dc"):
        np.testing.assert_allclose(f[t], (sl[t] @ x), rtol=1e-5, atol=1e-5 * np.abs(sl[t]).max())
    np.testing.assert_allclose(f["Knc"], 0.0, atol=1e-5)


def test_beam_flaps_become_the_wing_models_control_surfaces():
    bw = goland_beam(2, flaps=[{"name": "aileron", "start": 4.5, "end": 6.096, "hinge": 0.8}])
    qs = bw.wing_model(density=1.225, aero="quasi-steady")
    k, v = 0.4, 130.0
    s = 1j * k * v / bw.reference_length
    # quasi-steady columns: E(s, v) = q Q_hc(ik) with C(k) = 1, from the exact columns' two parts
    exact = bw.flap_forces([k])[0]
    C = complex(wingrs.aero.theodorsen(k))
    circ = -2 * sum(f["Kc"].sum(0) + f["Dc"].sum(0) * (1j * k / bw.reference_length) for f in bw._flap_nodes)
    q_hc_qs = exact - C * circ[:, None] + circ[:, None]
    np.testing.assert_allclose(qs.surface_matrix([s], v)[0], 0.5 * 1.225 * v * v * q_hc_qs, rtol=1e-10)
    jones = bw.wing_model(density=1.225, aero="theodorsen-jones")
    assert len(jones.control_surfaces.lag_columns) == 2 and jones.control_surfaces.names == ("aileron",)
