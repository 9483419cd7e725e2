"""The model report for a wing with aerodynamic lags: state space beside p-k, and turbulence.

Expected values: Hodges & Pierce, Introduction to Structural Dynamics and Aeroelasticity (2nd ed.),
Fig. 5.21 (p-k with Theodorsen's function: U/(b omega_theta) about 2.18); the p-k method on the
model's own lag terms is exact at the crossing, so it meets the state-space eigenvalues there; the
Dryden filter's output variance is sigma_w^2 (analytic); the Lyapunov RMS against the integral of
the chain's |H(j omega)|^2 (numpy quadrature, independent of the Lyapunov solve).
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from wingrs.aero import dryden, with_gust
from wingrs.errors import InputError
from wingrs.models import HODGES_PIERCE_EXAMPLE, section_gust, theodorsen_section, typical_section
from wingrs.report import Turbulence, model_report, study_unsteady
from wingrs.report.document.figures import draw, missing_labels
from wingrs.report.study.defaults import default_designs, default_settings

A, MU = HODGES_PIERCE_EXAMPLE["a"], HODGES_PIERCE_EXAMPLE["mu"]


def _gust(sigma=0.01, L=100.0):
    return Turbulence(lambda v: section_gust(a=A, mu=MU, V=v), sigma, L)


@pytest.fixture(scope="module")
def jones():
    return typical_section(**HODGES_PIERCE_EXAMPLE, aero="theodorsen-jones")


@pytest.fixture(scope="module")
def report(jones, tmp_path_factory):
    s = default_settings(jones, runs=10, seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        d, skipped = default_designs(jones, s.v_design)
    out = tmp_path_factory.mktemp("lagreport")
    return model_report(jones, out, d, s, skipped=skipped, timestamp=False, progress=False,
                        frequency_model=theodorsen_section(**HODGES_PIERCE_EXAMPLE), turbulence=_gust())


def test_state_space_and_pk_flutter_speeds(report):
    data = json.loads((report.out_dir / "report.json").read_text())["unsteady"]
    ss, pk, exact = data["flutter_state_space"], data["flutter_pk"], data["flutter_pk_exact"]
    assert data["lags"] == 2
    assert abs(pk - ss) <= 1e-6 * ss  # same aerodynamics: the p-k crossing is an eigenvalue crossing
    assert abs(exact - ss) <= 0.01 * exact  # Jones' approximation against the exact function: within 1 %
    assert abs(exact - 2.18) <= 0.01  # Hodges & Pierce Fig. 5.21, read to two decimals


def test_report_shows_both_methods_in_the_summary_and_the_section(report):
    html = report.report_path.read_text()
    summary = html[html.index('id="summary"'):html.index('id="unsteady"')]
    assert "state space with lag states 2.1704" in summary and "p-k on the same aerodynamics 2.1704" in summary
    assert "p-k with typical section (Theodorsen) 2.1839" in summary
    assert 'id="unsteady"' in html and 'id="turbulence"' in html and "von Karman" in html
    assert "U.1" in {f.spec.key for f in report.document.figures()}
    for f in report.document.figures():  # every figure of the report, the study's too, in this model's units
        assert missing_labels(draw(f.spec)) == [], f.spec.key


def test_gust_rms_against_the_spectrum_integral(jones):
    v, t = 0.9, _gust()
    u = study_unsteady(jones, {}, default_settings(jones, runs=10), turbulence=Turbulence(t.loads, t.sigma_w,
                                                                                           t.L_w, speeds=(v,)))
    dr = next(r for r in u.gust if r.system == "open loop" and r.spectrum == "Dryden")
    assert dr.stable and abs(dr.w_g_rms - t.sigma_w) <= 1e-9 * t.sigma_w  # Dryden variance is sigma_w^2
    plant = jones.state_space(v)
    chain = with_gust(plant, dryden(t.sigma_w, t.L_w, v), t.loads(v), into=list(plant.inputs))
    w = np.concatenate([[0.0], np.logspace(-5, 3, 40001)])
    H = chain(1j * w)[:, [chain.output_index(o) for o in plant.outputs], chain.input_index("gust noise")]
    var = np.trapezoid(np.abs(H) ** 2, w, axis=0) / np.pi  # two-sided unit PSD: (1 / 2 pi) * 2 * integral over w > 0
    np.testing.assert_allclose(dr.rms, np.sqrt(var), rtol=2e-3)


def test_unstable_loop_has_no_stationary_response_and_says_so(report):
    html = report.report_path.read_text()
    data = json.loads((report.out_dir / "report.json").read_text())["unsteady"]["gust"]
    unstable = [r for r in data if not r["stable"]]
    assert all(all(x is None for x in r["rms"].values()) for r in unstable)  # no number: null in strict JSON
    if unstable:
        assert "not asymptotically stable (unstable or marginal): no stationary response" in html


def test_model_without_lags_has_no_unsteady_part():
    m = typical_section(**HODGES_PIERCE_EXAMPLE)
    assert study_unsteady(m, {}, default_settings(m, runs=10)) is None


def test_turbulence_must_be_a_turbulence(jones):
    with pytest.raises(InputError, match="`turbulence`"):
        study_unsteady(jones, {}, default_settings(jones, runs=10), turbulence={"sigma_w": 1.0})


def test_a_unit_with_parentheses_is_read_whole():
    from wingrs.report.document.figures import unit_of

    assert unit_of("air speed v (U/(b omega_theta))") == "U/(b omega_theta)"
    assert unit_of("time (s)") == "s" and unit_of("no unit") == "" and unit_of("broken (s") == ""
