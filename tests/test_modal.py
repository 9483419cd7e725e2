"""Modal models with tabulated generalised aerodynamic forces: the table path, RFA fits, files.

The reference: Hodges & Pierce's typical section (Introduction to Structural Dynamics and
Aeroelasticity, 2nd ed., chapter 5) with Theodorsen's exact function, whose p-k flutter speed is
2.18391 (:func:`wingrs.aero.pk_flutter` on :func:`wingrs.models.theodorsen_section`; H&P Fig. 5.21:
about 2.18). Its forces are tabulated at 15 reduced frequencies from 0 to 2 (an MKAERO1-like list,
denser where the flutter k = 0.297 lies), written to a file, read back and analysed as a table.
The section is nondimensional with ``q_inf = V^2`` (its forces hold the 1/mu), so its density is 2.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from wingrs.aero import pk_analysis, pk_flutter
from wingrs.errors import InputError
from wingrs.modal import GafTable, ModalModel, fit_modal, read_modal, write_modal, write_op4
from wingrs.models import HODGES_PIERCE_EXAMPLE as HP
from wingrs.models import theodorsen_section

K15 = np.array([0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0])
EXACT = 2.18391
VS = np.linspace(0.5, 3.0, 51)


@pytest.fixture(scope="module")
def section():
    return theodorsen_section(**HP)


@pytest.fixture(scope="module")
def table_model(section):
    return ModalModel(section.A0, section.A2, GafTable(K15, section.Q(K15)), reference_length=1.0,
                      name="H&P section, tabulated", dofs=["h/b", "theta"])


def _pk(model):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the low speeds' k of the pitch mode is beyond the table (flagged)
        return pk_analysis(model, VS, densities=[2.0])


def test_the_exact_function_gives_the_reference(section):
    assert pk_flutter(section, VS).flutter.speed == pytest.approx(EXACT, abs=5e-6)


@pytest.mark.parametrize("suffix", [".npz", ".toml", ".op4"])
def test_the_table_written_and_read_back_gives_the_exact_flutter_speed(tmp_path, table_model, suffix):
    if suffix == ".op4":
        m, Q = 2, table_model.gaf.Q[0]
        write_op4(tmp_path / "hp.op4", {"MHH": table_model.mass, "KHH": table_model.stiffness,
                                        "QHHL": Q.transpose(1, 0, 2).reshape(m, -1)})
        (tmp_path / "hp.toml").write_text(
            "[modal]\nreference_length = 1.0\nop4 = \"hp.op4\"\nmass = \"MHH\"\nstiffness = \"KHH\"\n"
            f"gaf = \"QHHL\"\nk = [{', '.join(repr(float(x)) for x in K15)}]\n", encoding="utf-8")
        path = tmp_path / "hp.toml"
    else:
        path = tmp_path / f"hp{suffix}"
        write_modal(table_model, path)
    back = read_modal(path)
    assert np.array_equal(back.gaf.Q, table_model.gaf.Q) and np.array_equal(back.gaf.k, K15)
    assert np.array_equal(back.mass, table_model.mass)
    s = _pk(back)
    assert abs(s.flutter.speed - EXACT) < 1e-4
    assert s.flutter.reduced_frequency == pytest.approx(0.2972, abs=1e-3)


def test_fits_with_more_lags_are_closer(table_model):
    fits = {n: fit_modal(table_model, n, density=2.0, velocities=VS) for n in (2, 4)}
    for f in fits.values():
        assert f.table_flutter.speed == pytest.approx(_pk(table_model).flutter.speed, rel=1e-12)
        assert abs(f.speed_error) < 5e-3  # close to the table's flutter speed
        # the fitted model's own p-k crossing is its state-space flutter speed
        assert f.wing.flutter_speed(3.0).speed == pytest.approx(f.fit_flutter_speed, rel=1e-8)
        assert f.rfa.rms_error.shape == (2, 2) and f.wing.n_states == 4 + sum(x.states for x in f.wing.lags)
        assert "table p-k" in f.describe()
    assert fits[4].rfa.rms_error.max() < fits[2].rfa.rms_error.max()
    assert fits[4].rfa.max_error.max() < fits[2].rfa.max_error.max()
    assert abs(fits[4].speed_error) < abs(fits[2].speed_error)


def test_interpolation_in_k_and_mach():
    k = np.linspace(0.0, 2.0, 7)
    cube = lambda kk: (1 + 2 * kk - kk**2 + 0.5j * kk**3)  # noqa: E731 - a cubic: the spline is exact
    Q = np.array([[np.full((2, 2), cube(x) * (1 + mm)) for x in k] for mm in (0.0, 1.0)])
    t = GafTable(k, Q, machs=[0.2, 0.6])
    kk = np.array([0.13, 0.9, 1.77])
    np.testing.assert_allclose(t(kk, 0.2)[:, 0, 0], cube(kk), rtol=1e-13)
    np.testing.assert_allclose(t(kk, 0.5)[:, 0, 0], cube(kk) * 1.75, rtol=1e-13)  # linear in Mach
    lin = GafTable(k, Q[0], interpolation="linear")
    np.testing.assert_allclose(lin(np.array([0.5]))[0, 0, 0], (cube(1 / 3) + cube(2 / 3)) / 2, rtol=1e-13)
    assert np.all(np.isfinite(t(np.array([3.0]), 0.3)))  # beyond the table: linear continuation (flagged by p-k)
    with pytest.raises(InputError, match="outside the tabulated Mach"):
        t(kk, 0.9)
    with pytest.raises(InputError, match="give `mach`"):
        t(kk)


# -- wrong files: refused naming the file and the field ----------------------------------------------------


def _npz(path, **members):
    import json

    meta = members.pop("meta", {"reference_length": 1.0})
    np.savez(path, meta=np.array(json.dumps(meta)), **members)
    return path


def _good():
    return {"mass": np.eye(2), "stiffness": np.diag([1.0, 4.0]), "k": K15,
            "gaf": np.zeros((K15.size, 2, 2), dtype=complex)}


@pytest.mark.parametrize("change, match", [
    ({"gaf": None}, "missing member `gaf`"),
    ({"k": K15[::-1]}, "`k` must be strictly increasing"),
    ({"gaf": np.zeros((K15.size, 3, 3))}, "member `gaf` must have shape|3 x 3 forces"),
    ({"stiffness": np.eye(3)}, "member `stiffness` is \\(3, 3\\)"),
    ({"gaf": np.full((K15.size, 2, 2), np.nan)}, "member `gaf` has a non-finite entry"),
    ({"meta": {}}, "missing `reference_length`"),
])
def test_wrong_npz_files(tmp_path, change, match):
    members = {**_good(), **change}
    members = {k: v for k, v in members.items() if v is not None}
    path = _npz(tmp_path / "bad.npz", **members)
    with pytest.raises(InputError, match=match) as info:
        read_modal(path)
    assert str(path) in str(info.value)


_TOML = """[modal]
reference_length = 1.0
mass = [[1.0, 0.0], [0.0, 1.0]]
stiffness = [[1.0, 0.0], [0.0, 4.0]]
gaf = "bad.gaf.csv"
"""


def _csv(rows, mach=False):
    head = "mach,k,row,col,real,imag" if mach else "k,row,col,real,imag"
    return "\n".join([head, *rows]) + "\n"


def _full_rows(k=(0.0, 0.5, 1.0, 2.0), value="0.5"):
    return [f"{x},{i},{j},{value},0.0" for x in k for i in (1, 2) for j in (1, 2)]


@pytest.mark.parametrize("toml, rows, match", [
    ("name = \"x\"\n", None, "missing table `\\[modal\\]`"),
    (_TOML.replace('gaf = "bad.gaf.csv"\n', ""), None, "missing field `modal.gaf`"),
    (_TOML.replace("stiffness = [[1.0, 0.0], [0.0, 4.0]]", "stiffness = [[1.0, 0.0, 0.0], [0.0, 4.0, 0.0], "
                   "[0.0, 0.0, 1.0]]"), _full_rows(), "`modal.stiffness` is 3 x 3; `modal.mass` is 2 x 2"),
    (_TOML, _full_rows(value="nan"), "line 2: `real` is not finite"),
    (_TOML, _full_rows()[:-1], "entry \\(2, 2\\) at k = 2 is missing"),
    (_TOML, _full_rows() + ["2.0,1,1,0.1,0.0"], "given twice"),
    (_TOML, ["k,row,col,real,imag".replace("real", "re")], "the header must be"),
    (_TOML.replace("reference_length = 1.0", "reference_length = -1.0"), _full_rows(),
     "`modal.reference_length` must be a length > 0"),
    (_TOML.replace("mass =", "masses ="), _full_rows(), "unknown field `modal.masses`"),
])
def test_wrong_toml_and_csv_files(tmp_path, toml, rows, match):
    path = tmp_path / "bad.toml"
    path.write_text(toml, encoding="utf-8")
    if rows is not None:
        text = _csv(rows) if not rows[0].startswith("k,") else "\n".join(rows) + "\n"
        (tmp_path / "bad.gaf.csv").write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=match) as info:
        read_modal(path)
    assert "bad.toml" in str(info.value) or "bad.gaf.csv" in str(info.value)


def test_k_not_increasing_in_an_op4_table(tmp_path):
    write_op4(tmp_path / "m.op4", {"MHH": np.eye(2), "KHH": np.eye(2), "QHHL": np.ones((2, 6))})
    path = tmp_path / "m.toml"
    path.write_text("[modal]\nreference_length = 1.0\nop4 = \"m.op4\"\nmass = \"MHH\"\nstiffness = \"KHH\"\n"
                    "gaf = \"QHHL\"\nk = [0.0, 0.5, 0.2]\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"m.toml: `modal.k` must be strictly increasing; modal.k\[2\] = 0.2"):
        read_modal(path)
    path.write_text(path.read_text().replace("[0.0, 0.5, 0.2]", "[0.0, 0.5]"), encoding="utf-8")
    with pytest.raises(InputError, match="`modal.gaf` \\(OP4 matrix QHHL\\) is 2 x 6; .* must be 2 x 4"):
        read_modal(path)
    path.write_text(path.read_text().replace('gaf = "QHHL"', 'gaf = "QHH"'), encoding="utf-8")
    with pytest.raises(InputError, match="no such matrix in the OP4 file"):
        read_modal(path)


def test_a_callable_model_cannot_be_fitted_without_a_table(section):
    m = ModalModel(section.A0, section.A2, lambda k, mach: section.Q(k), reference_length=1.0)
    with pytest.raises(InputError, match="fitting needs tabulated forces"):
        fit_modal(m, 2, density=2.0)
    assert m.forces([0.3]).shape == (1, 2, 2) and m.k_range() is None
