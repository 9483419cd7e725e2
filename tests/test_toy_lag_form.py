"""A lag form added as one module plus one registration: the model, its files and the p-k method take it."""

from __future__ import annotations

import numpy as np
import pytest
import toy_lag_form

import wingrs
from wingrs import InputError, WingModel
from wingrs.aero import FrequencyModel
from wingrs.lags import LAG_FORMS, register_lag_form, unregister_lag_form

A0, A1, A2 = np.array([[1.0, 0.2], [0.2, 0.5]]), np.diag([0.01, 0.02]), np.diag([1.0, 4.0])
B, C = np.array([[0.1, 0.0], [0.05, 0.1]]), np.array([[0.0, 0.3], [0.0, -0.2]])
BETA, D, E = [0.2, 0.6], np.array([[0.02, 0.01], [-0.01, 0.03]]), np.array([[1.0, 0.5], [0.0, 1.0]])


@pytest.fixture
def toy():
    register_lag_form(toy_lag_form.FORM)
    try:
        yield toy_lag_form.FORM
    finally:
        unregister_lag_form(toy_lag_form.FORM.name)
    assert "toy-minimum-state" not in LAG_FORMS


def _wing(lags):
    return WingModel(A0, A1, A2, B, C, lags=lags, reference_length=1.5)


def _by_hand():
    """The same aerodynamics as r factored Roger terms, written out."""
    return _wing([(D[:, [j]], E[[j], :], BETA[j]) for j in range(2)])


def test_the_model_takes_the_new_form(toy):
    w = _wing([{"form": "toy-minimum-state", "beta": BETA, "D": D, "E": E}])
    assert w == _by_hand() and w.n_states == 6
    np.testing.assert_array_equal(w.state_matrix(0.7), _by_hand().state_matrix(0.7))
    with pytest.raises(InputError, match="unknown field `lags\\[0\\].F`; a toy-minimum-state lag has beta, D, E"):
        _wing([{"form": "toy-minimum-state", "beta": BETA, "D": D, "E": E, "F": E}])
    with pytest.raises(InputError, match="`lags\\[0\\]`: D must be 2 x 2"):
        _wing([{"form": "toy-minimum-state", "beta": BETA, "D": D[:, :1], "E": E}])


def test_a_model_file_names_the_form(toy, tmp_path):
    path = tmp_path / "w.toml"
    _by_hand().to_file(path)
    text = path.read_text()
    start = text.index("[[lags]]")
    toml = text[:start] + ('[[lags]]\nform = "toy-minimum-state"\nbeta = [0.2, 0.6]\n'
                           "D = [[0.02, 0.01], [-0.01, 0.03]]\nE = [[1.0, 0.5], [0.0, 1.0]]\n")
    path.write_text(toml)
    assert WingModel.from_file(path) == _by_hand()
    bad = tmp_path / "bad.toml"
    bad.write_text(toml.replace("toy-minimum-state", "minimum"))
    with pytest.raises(InputError, match="`lags\\[0\\].form` must be a registered lag form \\(one of roger, factored, "
                                         "toy-minimum-state\\)"):
        WingModel.from_file(bad)


def test_an_npz_archive_holds_its_arrays_as_members(toy, tmp_path):
    import json

    meta = {"version": 1, "reference_length": 1.5, "lags": [{"form": "toy-minimum-state"}]}
    path = tmp_path / "w.npz"
    np.savez(path, A0=A0, A1=A1, A2=A2, B=B, C=C, lag0_beta=np.array(BETA), lag0_D=D, lag0_E=E,
             meta=np.array(json.dumps(meta)))
    assert WingModel.from_file(path) == _by_hand()


def test_the_p_k_method_sees_the_terms_the_form_realises(toy):
    """The frequency form is the terms' D p / (p + beta), whatever form stated them (checked against the
    minimum-state formula D (p I - R)^-1 E p evaluated directly)."""
    w = _wing([{"form": "toy-minimum-state", "beta": BETA, "D": D, "E": E}])
    k = np.array([0.05, 0.3, 1.2])
    Q = FrequencyModel.from_wing_model(w).Q(k)
    for i, kk in enumerate(k):
        p = 1j * kk
        lag = D @ np.linalg.inv(p * np.eye(2) + np.diag(BETA)) @ E * p
        np.testing.assert_allclose(Q[i], -(B * p / 1.5 + C + lag), rtol=1e-13)
    a = wingrs.aero.pk_flutter(w, np.linspace(0.1, 4.0, 40))
    b = wingrs.aero.pk_flutter(_by_hand(), np.linspace(0.1, 4.0, 40))
    assert a.flutter == b.flutter
