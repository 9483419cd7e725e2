"""Disk margins of a closed loop (wingrs.analysis.margins), against python-control and independent computations."""

from __future__ import annotations

import numpy as np
import pytest

from wingrs import thesis
from wingrs.analysis import disk_margins, margin_grid, sensitivity_disk_margin
from wingrs.closedloop import close_loop, conventional
from wingrs.lti import StateSpace


def _siso_loop(k: float):
    # Plant 1 / (s^2 + 0.4 s + 1), static gain k: both loop-breaking points see L = k G.
    plant = StateSpace(np.array([[0.0, 1.0], [-1.0, -0.4]]), np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]),
                       np.zeros((1, 1)))
    ctrl = conventional(np.array([[k]]), np.array([[1.0]]))
    return close_loop(plant, ctrl), close_loop(plant, ctrl, disturbance="force")


def test_siso_margin_equals_python_control_disk_margin_with_skew_1():
    control = pytest.importorskip("control")
    out, force = _siso_loop(2.0)
    w = margin_grid(out.poles(), 2000)
    m = disk_margins(out, force, w)
    L = control.tf([2.0], [1.0, 0.4, 1.0])
    dm, _, _ = control.disk_margins(L, w, skew=1.0, returnall=True)
    assert m["output"].disk_margin == pytest.approx(float(dm.min()), rel=1e-9)
    assert m["input"].disk_margin == pytest.approx(float(dm.min()), rel=1e-9)  # SISO: input and output agree


def test_margin_is_one_over_the_sensitivity_peak():
    S = np.array([[[2.0, 0.0], [0.0, 0.5]], [[1.0, 0.0], [0.0, 1.0]]])
    m = sensitivity_disk_margin(S, np.array([1.0, 2.0]), "output")
    assert m.disk_margin == 0.5 and m.frequency == 1.0
    lo, hi = m.gain_margins
    assert lo == pytest.approx(-20 * np.log10(1.5)) and hi == pytest.approx(20 * np.log10(2.0))
    assert m.phase_margin == pytest.approx(np.degrees(2 * np.arcsin(0.25)))


def test_thesis_design_margins_and_unstable_loops():
    m = thesis.wing()
    d = thesis.chapter5_design(model=m)
    out, force = d.closed_loop(0.0, reduced=False), d.closed_loop(0.0, reduced=False, disturbance="force")
    mm = disk_margins(out, force, margin_grid(out.poles()))
    # Independent: S_o = (I + G C Ky)^-1 evaluated directly at the worst frequency.
    w = mm["output"].frequency
    G = m.transfer_matrix(0.0)(1j * w)
    C = d.notch.compensator(1j * w)
    Ky = d.controller().Ky
    S = np.linalg.inv(np.eye(2) + G @ (C * Ky))
    assert 1 / np.linalg.svd(S, compute_uv=False)[0] == pytest.approx(mm["output"].disk_margin, rel=1e-9)
    beyond = d.closed_loop(140.0, reduced=False)
    assert not beyond.is_stable()
    assert disk_margins(beyond, d.closed_loop(140.0, reduced=False, disturbance="force"),
                        np.logspace(-1, 3, 50))["output"].disk_margin == 0.0


def test_disk_margins_default_grid_and_refusals():
    d = thesis.chapter5_design()
    out, force = d.closed_loop(0.0), d.closed_loop(0.0, disturbance="force")
    assert disk_margins(out, force) == disk_margins(out, force, margin_grid(out.poles()))
    m = disk_margins(out, force)["input"]
    lo, hi = m.gain_margins
    assert lo < 0 < hi and m.gain_margin == pytest.approx(min(-lo, hi), rel=1e-12)
    from wingrs import InputError

    with pytest.raises(InputError, match="`force_loop` force disturbances"):
        disk_margins(out, out)
    with pytest.raises(InputError, match="`output_loop` must be a ClosedLoop"):
        disk_margins(out.system, force)


def test_python_control_names_for_one_loop():
    """DM, DGM and DPM of python-control's disk_margins(L, omega, skew=1) for one loop."""
    control = pytest.importorskip("control")
    out, force = _siso_loop(0.7)
    w = margin_grid(out.poles(), 2000)
    m = disk_margins(out, force, w)["output"]
    dm, dgm, dpm = control.disk_margins(control.tf([0.7], [1.0, 0.4, 1.0]), w, skew=1.0)
    assert m.disk_margin == pytest.approx(dm, rel=1e-9)
    assert m.gain_margin == pytest.approx(dgm, rel=1e-9) and m.phase_margin == pytest.approx(dpm, rel=1e-9)
