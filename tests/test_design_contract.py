"""The design contract: every design method returns a wingrs.design.Design, and consumers ask nothing else of it."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

import wingrs
from wingrs._plain import plain
from wingrs.design import Design, DesignStability, StaticGains, static_gains
from wingrs.design.lqg import lqg_design

WING = wingrs.thesis.wing()


def _designs():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        na = wingrs.thesis.nyquist_array_design()
        return {
            "least effort": wingrs.thesis.chapter5_design(),
            "Nyquist array": na,
            "LQG": lqg_design(WING.state_space(0.0, reduced=True), 1e4, model=WING, v=0.0, reduced=True),
            "static": static_gains(WING, na.controller().Ky, na.controller().Kr),
        }


DESIGNS = _designs()


@pytest.mark.parametrize("label", sorted(DESIGNS))
def test_every_design_answers_the_contract(label):
    d = DESIGNS[label]
    assert isinstance(d, Design) and isinstance(d.stability, DesignStability)
    table = d.gain_table()
    assert table and all(isinstance(v, np.ndarray) and np.all(np.isfinite(v)) for v in table.values())
    json.dumps(plain(d.summary()))  # plain data
    assert d.summary()["stability"] == d.stability.to_dict()
    assert "\n" not in d.describe() and d.describe()
    cl = d.closed_loop(10.0, reduced=False, disturbance="force")
    assert isinstance(cl, wingrs.ClosedLoop) and cl.disturbance == "force"
    with pytest.raises(TypeError):
        d.closed_loop(0.0, bogus=1)


def test_static_gains_close_the_same_loop_as_the_design_they_come_from():
    na, st = DESIGNS["Nyquist array"], DESIGNS["static"]
    for v in (0.0, 30.0):
        a, b = na.closed_loop(v).system, st.closed_loop(v).system
        np.testing.assert_array_equal(a.A, b.A)
        np.testing.assert_array_equal(a.B, b.B)
    p = np.linalg.eigvals(st.closed_loop(0.0).system.A)
    assert st.stability.full is st.stability.design_plant  # designed on the full plant
    assert st.stability.verdict == ("stable" if p.real.max() < 0 else "unstable")
    assert wingrs.closed_loop_flutter(st, 150.0).speed == pytest.approx(
        wingrs.closed_loop_flutter(na, 150.0).speed, rel=1e-12)


def test_static_gains_are_checked():
    with pytest.raises(wingrs.InputError, match="`Ky`"):
        static_gains(WING, np.eye(3))
    with pytest.raises(wingrs.InputError, match="`Kr`"):
        static_gains(WING, np.eye(2), [[1.0, np.nan], [0.0, 1.0]])
    with pytest.raises(wingrs.InputError, match="`model`"):
        static_gains("wing", np.eye(2))
    with pytest.raises(TypeError):
        static_gains(WING, np.eye(2), bogus=1)
    with pytest.warns(wingrs.DesignWarning, match="static gains: .*unstable"):
        static_gains(WING, -1e4 * np.eye(2))


class LooksLikeADesign:
    """Has a closed_loop method, but is no Design: consumers do not guess by attribute."""

    def closed_loop(self, v=None, **kwargs):
        return DESIGNS["Nyquist array"].closed_loop(v, **kwargs)


def test_an_object_that_is_no_design_is_refused_by_name():
    with pytest.raises(wingrs.InputError, match="wingrs.design.Design or a callable"):
        wingrs.closed_loop_flutter(LooksLikeADesign(), 100.0)
    with pytest.raises(wingrs.InputError, match="wingrs.design.Design or a callable"):
        wingrs.sweep({"x": LooksLikeADesign()}, [0.0], runs=2, t_end=0.01)


def test_static_gains_pickle_and_compare_by_value():
    import pickle

    st = DESIGNS["static"]
    assert pickle.loads(pickle.dumps(st)) == st and isinstance(st, StaticGains)


def test_a_report_refuses_what_is_no_design(tmp_path):
    from wingrs.report import StudySettings, model_report

    with pytest.raises(wingrs.InputError, match="design 'x' in `designs` must be a wingrs.design.Design"):
        model_report(WING, tmp_path / "r", {"x": LooksLikeADesign()}, StudySettings(runs=2))
