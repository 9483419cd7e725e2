"""``wingrs design`` and ``wingrs sweep`` on a model: results equal to the library's.

User errors are in test_bad_input_design.py.

Model files (``--model wing.toml``) are read by ``WingModel.from_file``; until it exists the
subcommands are tested on ``--thesis`` and the file checks that come before reading.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import wingrs
from wingrs.cli import main
from wingrs.thesis.cases import CH5_F, CH5_SS, CH5_X, NA_GAINS, NOTCH_POLES


def test_design_least_effort_on_the_thesis_equals_the_library(capsys, tmp_path):
    out = tmp_path / "d.json"
    assert main(["design", "--thesis", "--method", "least-effort", "--json", "--out", str(out)]) == 0
    printed = json.loads(capsys.readouterr().out)
    written = json.loads(out.read_text())
    assert printed == written
    wing = wingrs.thesis.wing()
    notch = wingrs.design.notch_compensator(wing, poles=NOTCH_POLES)
    want = wingrs.design.design_wing(wing, x=CH5_X, b0=1.0, notch=notch, Ss=CH5_SS, F=CH5_F)
    assert np.allclose(printed["k"], want.k, rtol=1e-14) and np.allclose(printed["P"], want.P, rtol=1e-14)
    assert printed["n"] == pytest.approx(0.3411, abs=5e-5)  # the chapter-5 optimum (computed; thesis prints 0.3521)
    assert printed["stability"]["agree"] is True
    assert printed["notch"]["a1"] == pytest.approx(25.5)


def test_design_flags_override_and_text_output(capsys):
    assert main(["design", "--thesis", "--method", "least-effort", "--x", "0.1", "--b0", "2000", "--f", "0.2",
                 "--ss", "1", "0", "0", "1", "--n", "0.4", "--v-max", "150"]) == 0
    text = capsys.readouterr().out
    assert "k = [1.0, 0.4]" in text and "closed-loop flutter speed" in text and "stability:" in text


def test_design_nyquist_array_and_flutter_speed(capsys):
    assert main(["design", "--thesis", "--method", "nyquist-array", "--json", "--v-max", "150"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["gains"] == list(NA_GAINS) and rep["reduced"] is True and rep["rosenbrock"]["stable"] is True
    d = wingrs.thesis.nyquist_array_design()
    assert rep["closed_loop_flutter"]["speed"] == pytest.approx(wingrs.closed_loop_flutter(d, 150.0).speed,
                                                                rel=1e-12)


def test_sweep_writes_one_row_per_design_and_speed(tmp_path):
    out = tmp_path / "s.csv"
    assert main(["sweep", "--thesis", "--designs", "nyquist-array", "--velocities", "0", "10", "--runs", "12",
                 "--t-end", "0.3", "--out", str(out), "--quiet"]) == 0
    df = pd.read_csv(out)
    assert list(df.design) == ["nyquist-array"] * 2 and list(df.plant) == ["full"] * 2
    want = wingrs.sweep({"nyquist-array": wingrs.thesis.nyquist_array_design()}, [0.0, 10.0], runs=12, t_end=0.3)
    assert np.allclose(df["energy_mean"], want["energy_mean"], rtol=1e-12)


def test_sweep_results_file_resumes_and_progress_is_logged_off_a_terminal(tmp_path, capsys):
    argv = ["sweep", "--thesis", "--designs", "nyquist-array", "--velocities", "0", "10", "--runs", "12",
            "--t-end", "0.3", "--chunk-runs", "5", "--results", str(tmp_path / "p.csv")]
    assert main([*argv, "--out", str(tmp_path / "a.csv")]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("wingrs: sweep: 2 cells x 12 runs (2 to run), backend local, chunks of 5 runs")
    assert err[-1].startswith("wingrs: sweep: done, 2 cells (24 runs)") and len(err) == 4
    assert main([*argv, "--out", str(tmp_path / "b.csv")]) == 0
    assert capsys.readouterr().err.splitlines() == [f"wingrs: sweep: resuming from {tmp_path / 'p.csv'}: 2 of 2 "
                                                    "cells already done"]
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert main([*argv, "--out", str(tmp_path / "c.csv"), "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_unwritable_output_directory(tmp_path, capsys):
    import os

    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):
            pytest.skip("running with privileges that ignore directory permissions")
        assert main(["sweep", "--thesis", "--out", str(ro / "x.csv")]) == 2
        assert "cannot write" in capsys.readouterr().err
    finally:
        ro.chmod(0o700)


def test_cli_user_error_has_no_traceback_in_a_real_process():
    res = subprocess.run([sys.executable, "-m", "wingrs.cli", "sweep", "--thesis", "--out", "x.xlsx"],
                         capture_output=True, text=True)
    assert res.returncode == 2 and res.stderr.strip().count("\n") == 0 and "xlsx" in res.stderr


def test_design_lqg_by_weight_and_by_target_equals_the_library(capsys):
    from wingrs.design import lqg_design

    wing = wingrs.thesis.wing()
    assert main(["design", "--thesis", "--method", "lqg", "--lqg-q", "1e4", "--reduced", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    want = lqg_design(wing.state_space(0.0, reduced=True), 1e4, model=wing, v=0.0, reduced=True)
    np.testing.assert_array_equal(rep["K"], want.K)
    np.testing.assert_array_equal(rep["L"], want.L)
    assert rep["method"] == "lqg" and rep["reduced"] is True and rep["q"] == 1e4
    assert main(["design", "--thesis", "--method", "lqg", "--lqg-suppression", "55", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    d = lqg_design(wing.state_space(0.0), rep["q"], model=wing, v=0.0, reduced=False)
    assert float(np.mean(d.closed_loop(0.0).suppression())) == pytest.approx(55.0, abs=1e-6)


def test_sweep_lqg_matches_the_least_effort_suppression(tmp_path):
    """Without --lqg-q the LQG weight gives the least-effort loop's mean suppression (and its Ss)."""
    out = tmp_path / "s.csv"
    assert main(["sweep", "--thesis", "--designs", "lqg", "least-effort", "--velocities", "0", "--runs", "4",
                 "--t-end", "0.1", "--out", str(out), "--quiet"]) == 0
    df = pd.read_csv(out)
    assert list(df.design) == ["lqg", "least-effort"]
    le, lq = df.iloc[1], df.iloc[0]
    assert (lq.suppression_0 + lq.suppression_1) / 2 == pytest.approx((le.suppression_0 + le.suppression_1) / 2,
                                                                      abs=1e-6)


def test_a_flag_of_another_method_is_refused(capsys):
    assert main(["design", "--thesis", "--method", "nyquist-array", "--x", "3"]) == 2
    assert "--x is a flag of the least-effort design; it does not apply to nyquist-array" in capsys.readouterr().err
    assert main(["design", "--thesis", "--method", "lqg", "--lqg-q", "1", "--lqg-suppression", "50"]) == 2
    assert "not allowed with argument" in capsys.readouterr().err  # an exclusive group
