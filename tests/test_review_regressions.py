"""Regression tests for defects found in review: each reproduces the original failing input."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import random_wing

import wingrs
from wingrs import DesignError, InputError, MemoryLimitError, SimulationWarning, StateSpace, Step, StepSizeError
from wingrs.design import gain_for_damping, least_effort, notch_compensator, root_locus
from wingrs.metrics import suppression

SS = wingrs.thesis.wing().state_space(0.0)


def test_summary_without_statistics_still_simulates():
    a = wingrs.simulate_summary(SS, t_end=1.0, dt=0.01, runs=3, steps=[Step(0)], energy=[0, 1], stats=[])
    b = wingrs.simulate_summary(SS, t_end=1.0, dt=0.01, runs=3, steps=[Step(0)], energy=[0, 1])
    assert np.array_equal(a.energy, b.energy) and a.energy[0] > 0
    assert a.rms.shape == (3, 0) and np.array_equal(a.final_state, b.final_state)
    c = wingrs.simulate_summary(SS, t_end=1.0, dt=0.01, runs=3, steps=[Step(0)], energy=[], stats=[0])
    assert np.all(c.energy == 0) and np.array_equal(c.final_state, b.final_state)


def test_overflowing_run_keeps_finite_results():
    fast = StateSpace([[800.0]], [[0.0]], [[1.0]], [[0.0]])
    with pytest.warns(SimulationWarning):
        r = wingrs.simulate_summary(fast, t_end=2.0, dt=0.1, runs=2, initial_state=[1.0], method="zoh")
    assert r.diverged.all() and np.all(np.isfinite(r.energy)) and np.all(np.isfinite(r.rms))
    # e^(800 dt) itself overflows at dt = 1: refused before the batch, not a run of infinities
    with pytest.raises(StepSizeError, match="overflows"):
        wingrs.simulate_summary(fast, t_end=2.0, dt=1.0, runs=2, initial_state=[1.0], method="zoh")


def test_rms_of_a_diverged_run_uses_its_own_samples():
    unstable = StateSpace([[1.0]], [[0.0]], [[1.0]], [[0.0]])
    with pytest.warns(SimulationWarning):
        r = wingrs.simulate_summary(unstable, t_end=20.0, dt=0.01, runs=1, initial_state=[1.0], divergence_bound=100.0)
    k = int(round(r.diverged_at[0] / 0.01))  # samples 0 .. k-1 were produced
    t = np.arange(k) * 0.01
    assert r.rms[0, 0] == pytest.approx(np.sqrt(np.mean(np.exp(2 * t))), rel=1e-3)


def test_initial_state_beyond_the_bound_diverges_at_zero():
    with pytest.warns(SimulationWarning):
        r = wingrs.simulate_summary(SS, t_end=0.1, dt=1e-3, runs=2, initial_state=np.array([[1e12, 0, 0, 0], [0, 0, 0,
                                                                                                              0]]).T,
                                    divergence_bound=1.0)
    assert r.diverged_at[0] == 0.0 and not r.diverged[1]
    assert r.final_state[0, 0] == 1e12 and r.energy[0] == 0.0


def test_gain_for_damping_when_the_pole_is_already_damped():
    den = np.real(np.poly([-1 + 1j, -1 - 1j, -3 + 10j, -3 - 10j]))
    assert gain_for_damping(den, 0.1, 0.2) == 0.0
    G = wingrs.TransferMatrix(np.ones((2, 2, 2)) + np.eye(2)[:, :, None], den)
    with pytest.raises(DesignError, match="already has damping"):
        least_effort(G, 0.1, zeta=0.2)


def test_huge_requests_are_refused_not_aborted():
    with pytest.raises(MemoryLimitError, match="NoiseStream"):
        wingrs.generate_noise([1.0] * 4, t_end=1e5, dt=1e-3, runs=10**6)
    with pytest.raises(MemoryLimitError):
        wingrs.NoiseStream([1.0] * 4, 1e-3, runs=10**6).take(10**8)
    with pytest.raises(MemoryLimitError, match="first_run"):
        wingrs.simulate_summary(SS, t_end=0.01, dt=1e-3, runs=10**12)
    with pytest.raises(MemoryLimitError):
        wingrs.simulate_summary(SS, t_end=0.01, dt=1e-3, runs=100, max_memory=1000)


def test_notch_poles_must_be_conjugate():
    with pytest.raises(InputError, match="conjugate"):
        notch_compensator(wingrs.thesis.wing(), poles=(-12.0, -13.0 + 1.0j))


def test_energy_band_edge_cases():
    r = wingrs.simulate_summary(SS, t_end=0.1, dt=1e-3, runs=1, steps=[Step(0)], energy_interval=10e-3)
    mean, lo, hi = r.energy_band()
    assert np.all(np.isinf(lo[1:])) and np.all(np.isinf(hi[1:])) and np.all(np.isfinite(mean))
    unstable = StateSpace([[1.0]], [[0.0]], [[1.0]], [[0.0]])
    with pytest.warns(SimulationWarning):
        d = wingrs.simulate_summary(unstable, t_end=20.0, dt=0.01, runs=2, initial_state=[1.0], divergence_bound=10.0,
                                    energy_interval=0.1)
    with pytest.raises(InputError, match="every run diverged"):
        d.energy_band()


def test_dynamic_controller_shapes_are_checked():
    with pytest.raises(InputError, match="`By` must have shape"):
        wingrs.DynamicController(np.eye(2), np.zeros((2, 2)), np.zeros((3, 2)), np.zeros((2, 2)), np.eye(2),
                                 np.zeros((2, 2)), ["r[0]", "r[1]"])
    with pytest.raises(InputError, match="`C` must have shape"):
        wingrs.DynamicController(np.eye(2), np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((3, 2)), np.eye(2),
                                 np.zeros((2, 2)), ["r[0]", "r[1]"])


def test_suppression_of_a_zero_step_is_refused():
    with pytest.raises(InputError):
        suppression(0.5, 0.0)


def test_static_transfer_matrix_realisation():
    G = wingrs.TransferMatrix(np.array([[[2.0]]]), [4.0])
    ss = G.to_state_space()
    assert ss.nstates == 0 and ss.D[0, 0] == 0.5
    r = wingrs.simulate(ss, t_end=0.01, dt=1e-3, steps=[Step(0)])
    assert np.allclose(r.outputs, 0.5)


def test_closed_loop_poles_needs_speeds():
    from wingrs.analysis import closed_loop_poles

    with pytest.raises(InputError):
        closed_loop_poles(lambda v: SS, [])


def test_root_locus_with_a_pole_at_the_origin():
    rl = root_locus([1.0, 2.0, 0.0], 1.0)
    assert np.all(np.isfinite(rl.gains)) and rl.roots.shape == (400, 2)


def test_flutter_pair_born_unstable_inside_a_scan_interval():
    # 1-DOF: s^2 + (10 - v) s + 4: real poles at v = 6, an unstable complex pair at v = 12; flutter at v = 10.
    w = wingrs.WingModel([[1.0]], [[10.0]], [[4.0]], [[-1.0]], [[0.0]])
    res = w.flutter_speed(v_max=12.0, scan=2)
    assert res.found and res.speed == pytest.approx(10.0, rel=1e-8) and res.frequency == pytest.approx(2.0)


def test_reference_checks_refuse_other_models_clearly():
    from wingrs.thesis.checks import computed_values, verdict_table

    with pytest.raises(InputError, match="thesis checks"):
        computed_values(random_wing(3, 1))
    with pytest.raises(InputError, match="no computed value"):
        verdict_table(values={})


def test_claim_57_verdicts():
    from wingrs.report.thesis.claims import CONTRADICTED, PARTLY, SUPPORTED, _claim_57

    base = {0.0: np.array([55.0, 55.0])}
    assert _claim_57({**base, 20.0: np.array([57.4, 57.2])})[0] == SUPPORTED
    v, text = _claim_57({**base, 20.0: np.array([57.5, 53.3])})
    assert v == PARTLY and "delta[0]" in text and "less" in text
    assert _claim_57({**base, 20.0: np.array([50.0, 51.0])})[0] == CONTRADICTED
