"""The gust input of a wing model: the ``[gust]`` table of model files, ``wingrs.GustInput``,
``wingrs.aero.gust_loads`` and the turbulence comparison of ``wingrs report --model``.

Expected values: the section's gust loads are Bisplinghoff, Ashley & Halfman's (*Aeroelasticity*,
1955, section 5-7): lift ``2 pi rho U b Psi w_g`` at the quarter chord, ``Psi(p) = 0.5 * 0.13 / (p +
0.13) + 0.5 / (p + 1)`` (Kussner's approximation, ``p = s b / U``), here written out in the test and
compared with the loads read back from files; the report's RMS against a Lyapunov solve
(``scipy.linalg.solve_continuous_lyapunov``) of an augmented system assembled here by hand (plant,
Kussner states, Dryden filter), independent of ``wingrs.aero.with_gust`` and the report code.
"""

from __future__ import annotations

import json
import math
import pickle
import re
import warnings

import numpy as np
import pytest
from conftest import random_wing
from scipy.linalg import solve_continuous_lyapunov

import wingrs
from wingrs import GustInput, InputError, WingModel
from wingrs.aero import dryden, gust_loads, von_karman
from wingrs.cli import main
from wingrs.models import HODGES_PIERCE_EXAMPLE as HP
from wingrs.models import section_gust, section_gust_si, typical_section, typical_section_si

SI = {"b": 0.5, "mass": 12.0, "inertia": 0.9, "k_h": 2.0e4, "k_theta": 3.0e3, "a": -0.2, "e": -0.1, "rho": 1.225}
SPEEDS = (0.3, 1.0, 1.843, 2.5)


def _loads_of(model: WingModel, v: float):
    g = model.gust
    return gust_loads(g.force, v, model.reference_length, kussner=g.kussner, outputs=model.inputs)


def _same(a, b):
    return all(np.array_equal(getattr(a, k), getattr(b, k)) for k in "ABCD") and a.outputs == b.outputs


def _gust_wing(m, seed, **fields):
    rng = np.random.default_rng(seed)
    d = random_wing(m, seed).to_dict()
    d["reference_length"] = 0.37
    d["gust"] = {"force": rng.standard_normal(m) * 10.0 ** rng.integers(-300, 300, m), "sigma_w": 0.1 + 0.2,
                 "L_w": 1e-7 * 3, **fields}
    return WingModel.from_dict(d)


# -- the table and its round trips ---------------------------------------------------------------------------


@pytest.mark.parametrize("m", [1, 3, 7])
@pytest.mark.parametrize("suffix", [".toml", ".npz"])
@pytest.mark.parametrize("extra", [{}, {"kussner": False, "form": "MIL-F-8785C", "speeds": [0.5, 1e-3, 250.0]}])
def test_round_trip_is_exact(tmp_path, m, suffix, extra):
    w = _gust_wing(m, 10 + m, **extra)
    path = tmp_path / f"wing{suffix}"
    w.to_file(path)
    back = WingModel.from_file(path)
    assert back == w and hash(back) == hash(w)
    assert back.gust.force.tobytes() == w.gust.force.tobytes()
    assert (back.gust.sigma_w, back.gust.L_w) == (0.1 + 0.2, 1e-7 * 3)  # floats that need every digit
    assert back.gust.kussner is extra.get("kussner", True) and back.gust.form == extra.get("form", "MIL-HDBK-1797")
    assert back.gust.speeds == (None if "speeds" not in extra else tuple(extra["speeds"]))
    assert pickle.loads(pickle.dumps(back)) == w
    plain = json.loads(json.dumps(w.to_dict(plain=True)))
    assert WingModel.from_dict(plain) == w == WingModel.from_dict(w.to_dict())
    if suffix == ".toml":
        assert "[gust]" in path.read_text()
        again = tmp_path / "again.toml"
        back.to_file(again)
        assert again.read_text() == path.read_text()


def test_a_model_without_gust_has_none_and_writes_none(tmp_path):
    w = typical_section(**HP)
    assert w.gust is None and "gust" not in w.to_dict()
    w.to_file(tmp_path / "w.toml")
    assert "[gust]" not in (tmp_path / "w.toml").read_text()
    assert WingModel.from_file(tmp_path / "w.toml").gust is None


def test_gust_enters_equality():
    a, b = _gust_wing(2, 3), _gust_wing(2, 3, kussner=False)
    assert a != b and a != WingModel.from_dict({k: v for k, v in a.to_dict().items() if k != "gust"})
    assert a == _gust_wing(2, 3) and "gust" in repr(a)


def test_a_hand_written_table_and_defaults(tmp_path):
    path = tmp_path / "w.toml"
    path.write_text("reference_length = 2.0\n[matrices]\nA0 = [[1.0]]\nA1 = 0\nA2 = [[4.0]]\n"
                    "[gust]\nforce = [3]\nsigma_w = 1\nL_w = 100\n")
    g = WingModel.from_file(path).gust
    assert g == GustInput([3.0], sigma_w=1.0, L_w=100.0)
    assert g.kussner is True and g.form == "MIL-HDBK-1797" and g.speeds is None  # the documented defaults


# -- the typical section's gust table reproduces section_gust ------------------------------------------------


def _kussner_analytic(force_dir, V, b, s):
    """``f / w_g = V force Psi(s b / V)`` written out (Bisplinghoff, Ashley & Halfman, section 5-7)."""
    p = s * b / V
    psi = 0.5 * 0.13 / (p + 0.13) + 0.5 / (p + 1.0)
    return V * np.outer(psi, force_dir)


@pytest.mark.parametrize("kussner", [True, False])
@pytest.mark.parametrize("suffix", [".toml", ".npz"])
def test_section_file_gust_equals_section_gust(tmp_path, kussner, suffix):
    w = typical_section(**HP, aero="theodorsen-jones", gust={"sigma_w": 0.02, "L_w": 250.0, "kussner": kussner})
    w.to_file(tmp_path / f"s{suffix}")
    back = WingModel.from_file(tmp_path / f"s{suffix}")
    force = -np.array([2.0, -(1.0 + 2.0 * HP["a"])]) / HP["mu"]  # lift 2 pi rho U b w_g, plunge down, moment about P
    s = 1j * np.array([0.05, 0.3, 1.0, 4.0])
    for V in SPEEDS:
        mine, ref = _loads_of(back, V), section_gust(a=HP["a"], mu=HP["mu"], V=V, kussner=kussner)
        assert _same(mine, ref), V
        want = _kussner_analytic(force, V, 1.0, s) if kussner else np.tile(V * force, (s.size, 1))
        np.testing.assert_allclose(mine(s)[:, :, 0], want, rtol=1e-14, atol=1e-17)


@pytest.mark.parametrize("kussner", [True, False])
def test_si_section_file_gust_equals_section_gust_si(tmp_path, kussner):
    w = typical_section_si(**SI, gust={"sigma_w": 1.5, "L_w": 300.0, "kussner": kussner})
    assert w.reference_length == SI["b"]
    w.to_file(tmp_path / "si.toml")
    back = WingModel.from_file(tmp_path / "si.toml")
    b, rho, a = SI["b"], SI["rho"], SI["a"]
    force = -2.0 * math.pi * rho * b * np.array([1.0, -(0.5 + a) * b])
    s = 1j * np.array([1.0, 30.0])
    for U in (5.0, 40.0, 120.0):
        mine = _loads_of(back, U)
        assert _same(mine, section_gust_si(b=b, rho=rho, a=a, U=U, kussner=kussner)), U
        want = _kussner_analytic(force, U, b, s) if kussner else np.tile(U * force, (s.size, 1))
        np.testing.assert_allclose(mine(s)[:, :, 0], want, rtol=1e-13)


def test_init_template_carries_the_section_gust(tmp_path, capsys):
    path = tmp_path / "wing.toml"
    assert main(["init", str(path)]) == 0
    text = path.read_text()
    assert "[gust]" in text and "example values" in text
    w = WingModel.from_file(path)
    assert w.gust.kussner and (w.gust.sigma_w, w.gust.L_w) == (0.02, 250.0)
    for V in SPEEDS:
        assert _same(_loads_of(w, V), section_gust(a=HP["a"], mu=HP["mu"], V=V))


# -- bad input -----------------------------------------------------------------------------------------------

HEAD = "reference_length = 1.0\n[matrices]\nA0 = [[1.0, 0.0], [0.0, 1.0]]\nA1 = 0\nA2 = [[1.0, 0.0], [0.0, 2.0]]\n"
OK = {"force": "[-0.1, 0.03]", "sigma_w": "0.02", "L_w": "250.0"}


def _table(**fields):
    body = {**OK, **fields}
    return HEAD + "[gust]\n" + "".join(f"{k} = {v}\n" for k, v in body.items() if v is not None)


TOML_CASES = {
    # category: force
    "force nan": (_table(force="[nan, 0.0]"), "`gust.force` has a non-finite entry nan at index (0,)"),
    "force inf": (_table(force="[0.0, -inf]"), "`gust.force` has a non-finite entry -inf at index (1,)"),
    "force short": (_table(force="[1.0]"), "`gust.force` must have m = 2 entries (one per force input); got 1"),
    "force long": (_table(force="[1.0, 2.0, 3.0]"), "`gust.force` must have m = 2 entries"),
    "force text entry": (_table(force="[1.0, 'up']"), "`gust.force[1]` must be a number; got 'up'"),
    "force bool entry": (_table(force="[true, 1.0]"), "`gust.force[0]` must be a number; got True"),
    "force nested": (_table(force="[[1.0, 2.0]]"), "`gust.force[0]` must be a number"),
    "force a number": (_table(force="1.0"), "`gust.force` must be a list of numbers; got 1.0"),
    "force huge list": (_table(force="[" + ", ".join(["1.0"] * 17) + "]"), "`gust.force` has 17 entries; at most 16"),
    "force missing": (_table(force=None), "missing field `gust.force`"),
    # category: intensity and scale length
    "sigma_w negative": (_table(sigma_w="-0.5"), "`gust.sigma_w` must be >= 0; got -0.5"),
    "sigma_w nan": (_table(sigma_w="nan"), "`gust.sigma_w` must be finite"),
    "sigma_w text": (_table(sigma_w="'strong'"), "`gust.sigma_w` must be a number >= 0; got 'strong'"),
    "sigma_w missing": (_table(sigma_w=None), "missing field `gust.sigma_w`"),
    "L_w zero": (_table(L_w="0.0"), "`gust.L_w` must be > 0; got 0.0"),
    "L_w negative": (_table(L_w="-3"), "`gust.L_w` must be > 0; got -3.0"),
    "L_w inf": (_table(L_w="inf"), "`gust.L_w` must be finite"),
    "L_w bool": (_table(L_w="true"), "`gust.L_w` must be a number > 0; got True"),
    "L_w missing": (_table(L_w=None), "missing field `gust.L_w`"),
    # category: options
    "kussner text": (_table(kussner="'yes'"), "`gust.kussner` must be true or false"),
    "kussner integer": (_table(kussner="1"), "`gust.kussner` must be true or false"),
    "form unknown": (_table(form="'dryden'"), "`gust.form` must be one of ['MIL-HDBK-1797', 'MIL-F-8785C']"),
    "speeds empty": (_table(speeds="[]"), "`gust.speeds` is empty; it needs at least one entry"),
    "speeds zero": (_table(speeds="[1.0, 0.0]"), "`gust.speeds` must be speeds > 0 (the turbulence filters need "
                                                 "v > 0); got 0.0"),
    "speeds negative": (_table(speeds="[-1.0]"), "`gust.speeds` must be speeds > 0 (the turbulence filters need "
                                                 "v > 0); got -1.0"),
    "speeds nan": (_table(speeds="[nan]"), "`gust.speeds` has a non-finite entry"),
    "speeds text": (_table(speeds="'fast'"), "`gust.speeds` must be a list of numbers"),
    "speeds too many": (_table(speeds="[" + ", ".join(["1.0"] * 65) + "]"), "`gust.speeds` has 65 entries; at most 64"),
    # category: the table itself
    "unknown field": (_table(sigma="1.0"), "unknown field `gust.sigma`; a gust input has ['force', 'sigma_w'"),
    "gust not a table": (HEAD.replace("[matrices]", "gust = 1.0\n[matrices]"),
                         "`gust` must be a table ([gust] in TOML) with force, sigma_w and L_w; got 1.0"),
    "kussner without b": (_table().replace("reference_length = 1.0\n", ""),
                          "`gust.kussner` = true needs `reference_length`"),
}


@pytest.mark.parametrize("case", sorted(TOML_CASES))
def test_bad_gust_table(tmp_path, case):
    text, match = TOML_CASES[case]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        WingModel.from_file(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: ") and match in msg, msg


def test_quasi_steady_gust_needs_no_reference_length(tmp_path):
    path = tmp_path / "qs.toml"
    path.write_text(_table(kussner="false").replace("reference_length = 1.0\n", ""))
    w = WingModel.from_file(path)
    assert w.reference_length is None and not w.gust.kussner
    np.testing.assert_array_equal(_loads_of(w, 2.0).D.ravel(), [-0.2, 0.06])


def _npz(path, meta, **members):
    arrays = {"A0": np.eye(2), "A1": np.zeros((2, 2)), "A2": np.eye(2), **members,
              "meta": np.array(json.dumps(meta))}
    np.savez(path, **arrays)


@pytest.mark.parametrize("meta, members, match", [
    ({"reference_length": 1.0}, {"gust_force": np.ones(2)}, "member `gust_force` needs `gust`"),
    ({"reference_length": 1.0, "gust": {"force": [1.0, 1.0], "sigma_w": 1.0, "L_w": 1.0}},
     {"gust_force": np.ones(2)}, "`gust.force` is given both in `meta` and as member `gust_force`"),
    ({"reference_length": 1.0, "gust": {"sigma_w": 1.0, "L_w": 1.0}}, {}, "missing field `gust.force`"),
    ({"reference_length": 1.0, "gust": {"sigma_w": 1.0, "L_w": 1.0}}, {"gust_force": np.ones((2, 1))},
     "`gust.force` must be 1-dimensional"),
    ({"reference_length": 1.0, "gust": {"sigma_w": 1.0, "L_w": 1.0}}, {"gust_force": np.array([True, False])},
     "member `gust_force` must be a numeric array; got dtype bool"),
    ({"reference_length": 1.0, "gust": {"sigma_w": 1.0, "L_w": 1.0, "kussner": "no"}}, {"gust_force": np.ones(2)},
     "`gust.kussner` must be true or false"),
])
def test_bad_gust_npz(tmp_path, meta, members, match):
    path = tmp_path / "bad.npz"
    _npz(path, meta, **members)
    with pytest.raises(InputError) as info:
        WingModel.from_file(path)
    assert str(info.value).startswith(f"{path}: ") and match in str(info.value), str(info.value)


API_CASES = {
    "dict force length": (lambda: WingModel.from_dict({"matrices": {"A0": [[1.0]], "A1": 0, "A2": [[1.0]]},
                                                       "gust": {"force": [1.0, 2.0], "sigma_w": 1.0, "L_w": 1.0,
                                                                "kussner": False}}),
                          "model dict: `gust.force` must have m = 1 entries"),
    "model gust a list": (lambda: WingModel([[1.0]], 0, [[1.0]], gust=[1.0, 2.0]),
                          "`gust` must be a wingrs.GustInput or a table of its fields"),
    "gust input nan": (lambda: GustInput([np.nan], sigma_w=1.0, L_w=1.0), "`force` has a non-finite entry nan"),
    "gust input L_w": (lambda: GustInput([1.0], sigma_w=1.0, L_w=-1.0), "`L_w` must be > 0; got -1.0"),
    "gust input form": (lambda: GustInput([1.0], 1.0, 1.0, form="8785"), "`form` must be one of"),
    "section gust force": (lambda: typical_section(**HP, gust={"force": [1.0, 0.0], "sigma_w": 1.0, "L_w": 1.0}),
                           "`gust` must not give `force`"),
    "section gust not a dict": (lambda: typical_section(**HP, gust=0.02), "`gust` must be a dict of sigma_w, L_w"),
    "section gust sigma": (lambda: typical_section(**HP, gust={"sigma_w": -1.0, "L_w": 1.0}),
                           "`gust.sigma_w` must be >= 0; got -1.0"),
    "loads speed": (lambda: gust_loads([1.0], 0.0, 1.0), "`v` must be > 0; got 0.0"),
    "loads b": (lambda: gust_loads([1.0], 1.0), "`b` (the reference length of Kussner's Psi(s b / v)) is required"),
    "loads b zero": (lambda: gust_loads([1.0], 1.0, 0.0), "`b` must be > 0"),
    "loads kussner": (lambda: gust_loads([1.0], 1.0, 1.0, kussner=1), "`kussner` must be True or False"),
    "loads force": (lambda: gust_loads([[1.0, 2.0]], 1.0, 1.0), "`force` must be 1-dimensional"),
    "loads outputs": (lambda: gust_loads([1.0, 2.0], 1.0, 1.0, outputs=["lift"]),
                      "`outputs` must name the 2 forces; got 1 names"),
}


@pytest.mark.parametrize("case", sorted(API_CASES))
def test_bad_gust_api_input(case):
    call, match = API_CASES[case]
    with pytest.raises(InputError) as info:
        call()
    assert match in str(info.value), str(info.value)


def test_cli_refuses_a_bad_gust_table_in_one_line(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(_table(sigma_w="-1.0"))
    assert main(["report", "--model", str(path), "--out", str(tmp_path / "r"), "--runs", "2"]) == 2
    err = capsys.readouterr().err
    assert "`gust.sigma_w` must be >= 0" in err and str(path) in err and err.count("\n") == 1


# -- wingrs report --model: the turbulence comparison of the file's gust table -------------------------------


def _open_loop_rms(plant, force, V, filt):
    """RMS of the plant's outputs: plant <- Kussner loads <- shaping filter <- unit white noise, by hand."""
    betas, amps = np.array([0.13, 1.0]), np.array([0.5, 0.5])
    a = betas * V  # b = 1
    Az, Bz, Cz = np.diag(-a), np.ones((2, 1)), V * np.outer(force, amps * a)  # z_j' = -a_j z_j + w_g
    n, nz, ng = plant.A.shape[0], 2, filt.A.shape[0]
    A = np.zeros((n + nz + ng, n + nz + ng))
    A[:n, :n], A[:n, n:n + nz] = plant.A, plant.B @ Cz
    A[n:n + nz, n:n + nz], A[n:n + nz, n + nz:] = Az, Bz @ filt.C
    A[n + nz:, n + nz:] = filt.A
    B = np.vstack([np.zeros((n + nz, 1)), filt.B])
    X = solve_continuous_lyapunov(A, -B @ B.T)
    C = np.hstack([plant.C, np.zeros((plant.C.shape[0], nz + ng))])
    return np.sqrt(np.diag(C @ X @ C.T))


def _cli_report(tmp_path, model, name):
    path = tmp_path / f"{name}.toml"
    model.to_file(path)
    out = tmp_path / name
    assert main(["report", "--model", str(path), "--out", str(out), "--runs", "2", "--format", "md", "--quiet"]) == 0
    return path, out, json.loads((out / "report.json").read_text()), (out / "report.md").read_text()


def test_cli_report_turbulence_equals_an_independent_lyapunov_solve(tmp_path, capsys):
    gust = {"sigma_w": 0.02, "L_w": 250.0, "speeds": [1.0, 2.0]}
    w = typical_section(**HP, aero="theodorsen-jones", gust=gust)
    _, out, data, md = _cli_report(tmp_path, w, "jones")
    rows = data["unsteady"]["gust"]
    force = -np.array([2.0, -(1.0 + 2.0 * HP["a"])]) / HP["mu"]
    checked = 0
    for V in gust["speeds"]:
        for spectrum, make in (("Dryden", dryden), ("von Karman", von_karman)):
            r = next(x for x in rows if x["system"] == "open loop" and x["v"] == V and x["spectrum"] == spectrum)
            assert r["stable"]  # below Jones' flutter speed 2.170: the open loop is damped by its aerodynamics
            want = _open_loop_rms(w.state_space(V), force, V, make(0.02, 250.0, V))
            np.testing.assert_allclose([r["rms"]["h/b"], r["rms"]["theta"]], want, rtol=1e-11)  # agree to ~1e-14
            checked += 1
    assert checked == 4
    assert next(x for x in rows if x["spectrum"] == "Dryden")["w_g_rms"] == pytest.approx(0.02, rel=1e-9)
    section = md[md.index("## Turbulence"):]
    assert "sigma_w = 0.02" in section and "L_w = 250" in section
    assert re.search(r"\| open loop \| 1 \| Dryden \| h/b 0\.01\d+, theta 0\.00\d+ \|", section), section[:1500]
    assert "no [gust] table" not in capsys.readouterr().out


def test_cli_report_designs_under_turbulence_equal_the_api_path(tmp_path):
    """The file's gust table gives the report of ``model_report(turbulence=Turbulence(section_gust ...))``."""
    from wingrs.report import Turbulence, study_unsteady
    from wingrs.report.study.defaults import default_designs, default_settings

    w = typical_section(**HP, aero="quasi-steady", gust={"sigma_w": 0.03, "L_w": 80.0, "kussner": False,
                                                          "form": "MIL-F-8785C", "speeds": [0.6]})
    _, _, data, _ = _cli_report(tmp_path, w, "qs")
    s = default_settings(w, runs=2, seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        designs, _ = default_designs(w, s.v_design)
        t = Turbulence(lambda v: section_gust(a=HP["a"], mu=HP["mu"], V=v, kussner=False), 0.03, 80.0, (0.6,),
                       "MIL-F-8785C")
        api = study_unsteady(w, designs, s, turbulence=t)
    got = data["unsteady"]["gust"]
    assert len(got) == len(api.gust) >= 2
    for mine, ref in zip(got, api.gust, strict=True):
        assert (mine["system"], mine["v"], mine["spectrum"], mine["stable"]) == (ref.system, ref.v, ref.spectrum,
                                                                                ref.stable)
        if ref.stable:
            np.testing.assert_allclose(list(mine["rms"].values()), ref.rms, rtol=1e-12)


def test_cli_report_of_the_init_template_has_the_turbulence_section(tmp_path):
    path = tmp_path / "wing.toml"
    assert main(["init", str(path)]) == 0
    out = tmp_path / "r"
    assert main(["report", "--model", str(path), "--out", str(out), "--runs", "2", "--format", "md", "--quiet"]) == 0
    data = json.loads((out / "report.json").read_text())["unsteady"]
    # undamped, steady aerodynamics: the open-loop poles lie on the axis below flutter, no stationary response
    assert data["lags"] == 0 and data["flutter_state_space"] is None
    open_loop = [r for r in data["gust"] if r["system"] == "open loop"]
    assert open_loop and not any(r["stable"] for r in open_loop)
    assert "## Turbulence: Dryden against von Karman" in (out / "report.md").read_text()


def test_cli_report_without_a_gust_table_says_how_to_add_one(tmp_path, capsys):
    w = typical_section(**HP, aero="theodorsen-jones")
    path, out, data, md = _cli_report(tmp_path, w, "nogust")
    assert data["unsteady"]["gust"] == []
    assert "Add a [gust] table to the model file" in md
    printed = capsys.readouterr().out
    assert f"{path}: no [gust] table" in printed and "wingrs init" in printed


def test_turbulence_from_model():
    from wingrs.report import Turbulence

    assert Turbulence.from_model(typical_section(**HP)) is None
    w = typical_section(**HP, gust={"sigma_w": 0.5, "L_w": 9.0, "speeds": [1.0]})
    t = Turbulence.from_model(w)
    assert (t.sigma_w, t.L_w, t.speeds, t.form) == (0.5, 9.0, (1.0,), "MIL-HDBK-1797")
    assert _same(t.loads(1.3), section_gust(a=HP["a"], mu=HP["mu"], V=1.3))
    assert wingrs.GustInput is GustInput


def test_analyze_prints_the_gust_input(tmp_path, capsys):
    path = tmp_path / "wing.toml"
    typical_section(**HP, gust={"sigma_w": 0.02, "L_w": 250.0, "kussner": False}).to_file(path)
    assert main(["analyze", "--model", str(path)]) == 0
    assert "gust input: force [-0.1, 0.03] per unit gust angle of attack per v^2 (quasi-steady), sigma_w 0.02, " \
        "L_w 250 (MIL-HDBK-1797)" in capsys.readouterr().out
    assert main(["analyze", "--model", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["gust"] == {"force": [-0.1, 0.03], "sigma_w": 0.02, "L_w": 250.0,
                                                           "kussner": False, "form": "MIL-HDBK-1797"}
    typical_section(**HP).to_file(path)
    assert main(["analyze", "--model", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["gust"] is None


def test_an_undamped_model_below_flutter_has_no_stationary_gust_response():
    """Its axis poles round to either side (with numpy's eigenvalues max Re p < 0 at 8 of these 120 speeds
    on the machine this was written on); by the shared rule (wingrs.verdict) it is marginal at every one,
    so no RMS is computed from a near-singular Lyapunov solve."""
    from wingrs.report import Turbulence, study_unsteady
    from wingrs.report.study.defaults import default_settings

    w = typical_section(**HP, gust={"sigma_w": 0.02, "L_w": 250.0})
    speeds = tuple(float(v) for v in np.linspace(0.01, 1.8, 120))
    u = study_unsteady(w, {}, default_settings(w, runs=2), turbulence=Turbulence(Turbulence.from_model(w).loads,
                                                                                 0.02, 250.0, speeds))
    assert len(u.gust) == 2 * len(speeds)
    assert not any(r.stable for r in u.gust) and all(np.isnan(r.rms).all() for r in u.gust)
