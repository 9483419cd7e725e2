"""One Mode type: the engine's record of a system and the closed-loop modal analysis speak of the same thing."""

from __future__ import annotations

import numpy as np
import pytest

import wingrs
from wingrs.analysis import modal_analysis
from wingrs.simulate import Mode as EngineMode
from wingrs.verdict import Mode


def test_one_type_everywhere():
    assert wingrs.analysis.Mode is Mode is EngineMode


def test_a_mode_knows_its_pole_frequency_and_damping():
    m = Mode(-0.3 + 4j)
    assert m.pole == m.eigenvalue == -0.3 + 4j
    assert m.wn == pytest.approx(np.hypot(0.3, 4.0), rel=1e-15) and m.zeta == pytest.approx(0.3 / np.hypot(0.3, 4.0))
    assert m.frequency == 4.0 and m.growth_rate == -0.3
    assert m.multiplier is None and m.hidden() == []  # nothing measured, nothing hidden
    assert str(m) == "eigenvalue -0.3+4j (4 rad/s, growth rate -0.3 1/s)"
    assert hash(Mode(1j, 0.5)) == hash(Mode(1j, 0.5))


def test_modal_analysis_and_the_engine_give_the_same_modes_of_an_unstable_loop():
    d = wingrs.thesis.nyquist_array_design()
    cl = d.closed_loop(120.0)  # beyond the loop's flutter speed
    res = wingrs.simulate_summary(cl, t_end=0.01, dt=1e-3, runs=1, unstable="allow")
    engine = {round(m.eigenvalue.imag, 6): m for m in res.stability.unstable_modes}
    modal = {round(m.pole.imag, 6): m for m in modal_analysis(cl) if m.growth_rate > 0 and m.pole.imag >= 0}
    assert engine and set(engine) == set(modal)
    for k, m in engine.items():
        assert m.eigenvalue == pytest.approx(modal[k].pole, rel=1e-9)
        assert m.multiplier > 1 and modal[k].multiplier is None and modal[k].observability is not None
