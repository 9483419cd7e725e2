"""Gain scheduling (wingrs.analysis.scheduled_flutter) and design variants (LeastEffortDesign.variant)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import wingrs
from wingrs.analysis import closed_loop_flutter, scheduled_flutter
from wingrs.design import design_wing, least_effort, nyquist_design

WING = wingrs.thesis.wing()


def test_a_scheduled_design_is_the_loop_of_the_design_made_at_each_speed():
    """Independent: a dense scan of max Re of the eigenvalues of the loop redesigned at each speed."""
    at = lambda v: nyquist_design(model=WING, v=v, gains=(0.1, 0.1), reduced=True)  # noqa: E731
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        b = scheduled_flutter(at, 150.0, rtol=1e-8)
        vs = np.linspace(0.0, 150.0, 301)
        worst = np.array([np.linalg.eigvals(at(v).closed_loop(v).system.A).real.max() for v in vs])
    first = vs[np.argmax(worst > 0)]
    assert b.found and first - 0.5 <= b.speed <= first
    same = closed_loop_flutter(lambda v: at(v).closed_loop(v), 150.0, scan=10, rtol=1e-8)
    assert b.speed == same.speed


def test_scheduling_refuses_what_is_no_design():
    with pytest.raises(wingrs.InputError, match="must return a wingrs.design.Design"):
        scheduled_flutter(lambda v: WING.state_space(v), 100.0)
    with pytest.raises(wingrs.InputError, match="`design_at`"):
        scheduled_flutter(3, 100.0)
    with pytest.raises(TypeError):
        scheduled_flutter(lambda v: None, 100.0, bogus=1)


def test_a_variant_is_the_design_made_with_those_gains():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", wingrs.DesignWarning)
        d = wingrs.thesis.chapter5_design()
        v = d.variant(0.2, 0.3)
        want = least_effort(d.plant, d.x, d.b0, n=0.2, Ss=d.Ss, F=0.3, model=d.model, v=d.v, notch=d.notch)
    assert v == want and v.n == 0.2 and np.allclose(np.diag(v.F), 0.3)
    assert v.stability is not None and v.stability != d.stability or v.stability.verdict == d.stability.verdict
    np.testing.assert_array_equal(v.closed_loop(0.0).system.A, want.closed_loop(0.0).system.A)
    assert d.variant() == design_wing(WING, 0.0, x=d.x, b0=d.b0, notch=d.notch, Ss=d.Ss, F=d.F)
