"""A design method added as one module plus one registry entry runs through the CLI, a sweep and a report."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import toy_method

import wingrs
from wingrs.cli import main
from wingrs.design.registry import METHODS, register_method, unregister_method


@pytest.fixture
def toy():
    register_method(toy_method.METHOD)
    try:
        yield toy_method.METHOD
    finally:
        unregister_method(toy_method.METHOD.name)
    assert "uniform-gain" not in METHODS


def test_the_cli_designs_it_with_its_own_flag(toy, capsys):
    assert main(["design", "--thesis", "--method", "uniform-gain", "--uniform-k", "0.05", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    want = toy_method.uniform_gain(wingrs.thesis.wing(), 0.0, k=0.05)
    assert rep["method"] == "uniform-gain" and rep["k"] == 0.05
    assert rep["stability"] == json.loads(json.dumps(want.stability.to_dict()))
    assert main(["design", "--thesis", "--method", "uniform-gain"]) == 0  # the option's default
    assert "k = 0.01" in capsys.readouterr().out
    assert main(["design", "--thesis", "--method", "nyquist-array", "--uniform-k", "1"]) == 2  # not its flag
    assert "--uniform-k is a flag of the uniform-gain design" in capsys.readouterr().err


def test_a_sweep_of_it_equals_the_library_sweep(toy, tmp_path):
    out = tmp_path / "s.csv"
    assert main(["sweep", "--thesis", "--designs", "uniform-gain", "nyquist-array", "--velocities", "0", "10",
                 "--runs", "12", "--t-end", "0.3", "--out", str(out), "--quiet"]) == 0
    df = pd.read_csv(out)
    assert list(df.design) == ["uniform-gain"] * 2 + ["nyquist-array"] * 2
    d = toy_method.uniform_gain(wingrs.thesis.wing(), 0.0, k=0.01)
    want = wingrs.sweep({"uniform-gain": d}, [0.0, 10.0], runs=12, t_end=0.3)
    np.testing.assert_allclose(df["energy_mean"][:2], want["energy_mean"], rtol=1e-12)


@pytest.mark.filterwarnings("ignore::wingrs.DesignWarning")  # the NLEVP wing is unstable at v = 0 under these loops
def test_a_report_makes_its_default_design(toy, tmp_path, capsys):
    from wingrs.report.study.defaults import default_designs, report_choices

    designs, _ = default_designs(wingrs.thesis.wing())
    assert isinstance(designs["uniform gain"], toy_method.UniformGain) and report_choices()["uniform gain"]
    model = wingrs.models.nlevp_wing()
    model.to_file(tmp_path / "w.toml")
    assert main(["report", "--model", str(tmp_path / "w.toml"), "--runs", "4", "--out", str(tmp_path / "r"),
                 "--format", "md", "--quiet"]) == 0
    text = (tmp_path / "r" / "report.md").read_text()
    assert "| uniform gain |" in text
    summary = json.loads((tmp_path / "r" / "report.json").read_text())
    assert "uniform gain" in summary["designs"]
