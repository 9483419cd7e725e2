"""wingrs reproduce in a reduced mode: completeness, verdicts, the document's shape, figures, determinism."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wingrs.cli import main
from wingrs.errors import InputError
from wingrs.report import reproduce
from wingrs.report.document.blocks import Figure, Paragraph, Table
from wingrs.report.document.figures import draw, missing_labels
from wingrs.thesis.data import CAUSES, PRINTED
from wingrs.thesis.printed import ERRATUM, NOT_REPRODUCIBLE, REPRODUCED

RUNS = 40


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    return reproduce(out, runs=RUNS, seed=3, fmt="md", progress=False, timestamp=False)


def test_verdict_table_is_complete(report):
    keys = [v.printed.key for v in report.verdicts]
    assert keys == [p.key for p in PRINTED]
    for v in report.verdicts:
        assert v.verdict in (REPRODUCED, ERRATUM, NOT_REPRODUCIBLE), v.printed.key
        if v.verdict == REPRODUCED:
            assert v.exact_agrees or v.rounded is not None
        else:
            assert not v.exact_agrees and v.printed.cause


def test_summary_comes_first_with_the_numbers_a_reader_acts_on(report):
    doc = report.document
    text = " ".join(b.text for b in doc.summary.blocks if isinstance(b, Paragraph))
    assert "flutter" in text and "divergence" in text and "m/s" in text
    tables = [b for b in doc.summary.blocks if isinstance(b, Table)]
    head = " ".join(tables[0].head)
    for word in ("suppression", "E_u", "E_4.10", "flutter", "margin", "peak"):
        assert word in head
    assert {lk.target for b in doc.summary.blocks if isinstance(b, Paragraph) for lk in b.links} >= {"errata",
                                                                                                      "claims"}
    md = report.report_path.read_text()
    assert md.index("## Summary") < md.index("## Contents") < md.index("## Chapter 3")


def test_errata_grouped_by_cause_each_cause_once(report):
    md = report.report_path.read_text()
    used = {v.printed.cause for v in report.verdicts if v.verdict != REPRODUCED}
    for key in used:
        assert md.count(CAUSES[key].text) == 1, key


def test_every_section_has_content(report):
    for sec in [report.document.summary, *report.document.sections]:
        for s in sec.walk():
            assert s.blocks or s.children, s.title


def test_every_figure_is_a_nonempty_image(report):
    import matplotlib.image as mpimg

    thesis = {"3.2-3.3", "4.5-4.6", "4.7-5.3", "6.1-6.2", "7.3-7.5", "7.6", "7.7", "8.1", "8.2", "9.1-9.2",
              "9.3-9.4", "9.5"}
    assert thesis <= set(report.figures)
    for key, path in report.figures.items():
        raw = path.read_bytes()
        assert raw[:8] == b"\x89PNG\r\n\x1a\n" and len(raw) > 5000, key
        img = mpimg.imread(path)
        assert img.shape[0] > 200 and img.shape[1] > 300 and float(np.std(img)) > 0.01, key


def test_every_axis_is_labelled_with_its_unit(report):
    specs = [f.spec for f in report.document.figures() if isinstance(f, Figure)]
    assert len(specs) >= 20
    for spec in specs:
        fig = draw(spec)
        assert missing_labels(fig) == [], spec.key
        assert all(ax.get_title() for ax in fig.get_axes() if ax.get_label() != "<colorbar>"), spec.key


def test_same_seed_same_report_parallel_or_serial(report, tmp_path):
    # The same seed gives the same bytes: the HTML of a parallel and a serial run, and both runs' figures
    # and JSON against the module's (Markdown) run.
    par = reproduce(tmp_path / "par", runs=RUNS, seed=3, fmt="html", progress=False, timestamp=False, workers=2)
    ser = reproduce(tmp_path / "ser", runs=RUNS, seed=3, fmt="html", progress=False, timestamp=False, workers=1)
    assert par.report_path.read_bytes() == ser.report_path.read_bytes()
    for again in (par, ser):
        assert (again.out_dir / "report.json").read_bytes() == (report.out_dir / "report.json").read_bytes()
        for key, path in report.figures.items():
            assert again.figures[key].read_bytes() == path.read_bytes(), key


def test_workers_is_checked(tmp_path):
    with pytest.raises(InputError, match="`workers`"):
        reproduce(tmp_path, runs=RUNS, workers=0, progress=False)


def test_report_json_and_energy(report):
    data = json.loads((report.out_dir / "report.json").read_text())
    assert data["runs"] == RUNS and len(data["verdicts"]) == len(PRINTED)
    assert "Nyquist array" in data["energy"] and set(data["designs"]) == {"least effort", "Nyquist array", "LQG"}
    res = report.data.energy.results["Nyquist array"]
    assert res.runs == RUNS and res.energy_trace.shape[0] == RUNS


def test_cli_reproduce_html(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path), "--runs", "10", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "printed numbers" in out and "claims" in out
    html = (tmp_path / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= 20
    assert 'id="errata"' in html and 'id="claims"' in html and 'id="summary"' in html
    assert "<style>" in html and "<script" not in html
