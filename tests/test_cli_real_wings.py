"""``wingrs init --beam / --modal`` and ``wingrs analyze / report --model`` with beam and modal files."""

from __future__ import annotations

import json

import pytest

import wingrs
from wingrs.cli import main
from wingrs.loader import load_model


@pytest.mark.parametrize("flag", ["--beam", "--modal"])
def test_templates_load_back_and_analyze(tmp_path, capsys, flag):
    path = tmp_path / "wing.toml"
    assert main(["init", str(path), flag]) == 0
    assert "wrote" in capsys.readouterr().out
    text = path.read_text()
    assert text.startswith("# wingrs ") and "[flutter]" in text
    loaded = load_model(path)
    assert loaded.kind == flag[2:] and loaded.system is not None and loaded.flutter is not None
    assert wingrs.WingModel.from_file(path) == loaded.wing
    assert main(["analyze", "--model", str(path)]) == 0
    out = capsys.readouterr().out
    assert "flutter margin PASS" in out and "p-k flutter analysis" in out
    assert main(["analyze", "--model", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["flutter_margin"]["verdict"] == "pass" and data["pk"]["crossings"]
    assert main(["analyze", "--model", str(path), "--pk-table"]) == 0
    assert "FLUTTER  SUMMARY" in capsys.readouterr().out


def test_the_report_loads_beam_files_through_the_loader(tmp_path):
    from wingrs.cli.report import _load

    path = tmp_path / "wing.toml"
    assert main(["init", str(path), "--beam", "--quiet"]) == 0
    assert _load(str(path)) == load_model(path).wing


@pytest.mark.parametrize("edit, match", [
    (lambda s: s.replace("EI = 9.77e6", "EI = -9.77e6"), "`beam.EI` must be > 0"),
    (lambda s: s.replace("span = 6.096", "spam = 6.096"), "unknown field `beam.spam`"),
    (lambda s: s.replace("density = 1.225", ""), "missing field `beam.density`"),
    (lambda s: s.replace("g = 0.02", "g = -0.02"), "`flutter.g`"),
    (lambda s: s.replace('airspeed = "equivalent"', 'airspeed = "calibrated"'), "`flutter.airspeed`"),
    (lambda s: s.replace("hinge = 0.8", "hinge = 1.8"), "`beam.flaps\\[0\\].hinge`"),
])
def test_bad_beam_files_exit_2_with_one_line(tmp_path, capsys, edit, match):
    import re

    path = tmp_path / "wing.toml"
    assert main(["init", str(path), "--beam", "--quiet"]) == 0
    capsys.readouterr()
    path.write_text(edit(path.read_text()))
    assert main(["analyze", "--model", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(path) in err and re.search(match, err), err


def test_init_refuses_to_overwrite_the_table(tmp_path, capsys):
    path = tmp_path / "m.toml"
    (tmp_path / "m.gaf.csv").write_text("x")
    assert main(["init", str(path), "--modal"]) == 2
    assert "m.gaf.csv: exists" in capsys.readouterr().err
    assert main(["init", str(path), "--beam", "--modal"]) == 2
