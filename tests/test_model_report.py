"""The report for any wing model (`wingrs report --model`), on the thesis wing and on a random 3-DOF wing."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import random_wing

from wingrs.cli import main
from wingrs.report import model_report
from wingrs.report.document.blocks import Paragraph, Table
from wingrs.report.document.figures import draw, missing_labels
from wingrs.report.study.defaults import default_designs, default_settings


def test_cli_report_on_the_thesis_wing(tmp_path, capsys):
    assert main(["report", "--model", "thesis", "--out", str(tmp_path), "--runs", "10"]) == 0
    assert "wrote" in capsys.readouterr().out
    html = (tmp_path / "report.html").read_text()
    assert html.index('id="summary"') < html.index("Contents") and html.count("data:image/png;base64,") >= 6
    data = json.loads((tmp_path / "report.json").read_text())
    assert data["m"] == 2 and data["flutter"] == pytest.approx(68.0159847, rel=1e-6)


def test_report_on_a_random_three_dof_wing(tmp_path):
    wing = random_wing(3, 7)
    designs, skipped = default_designs(wing)
    assert "least effort" in skipped and "m = 3" in skipped["least effort"]
    settings = default_settings(wing, runs=10, v_max=None)
    rep = model_report(wing, tmp_path, designs, settings, fmt="md", timestamp=False, skipped=skipped)
    doc = rep.document
    text = " ".join(b.text for b in doc.summary.blocks if isinstance(b, Paragraph))
    assert "m = 3" in text and "least effort: not designed" in text
    table = next(b for b in doc.summary.blocks if isinstance(b, Table))
    assert [r[0] for r in table.rows] == list(rep.study.designs)
    for d in rep.study.designs.values():  # every channel of an m = 3 loop is covered
        assert d.suppression.shape == (3,) and d.effort.peak.shape == (3, 3)
    for f in doc.figures():
        assert missing_labels(draw(f.spec)) == [], f.spec.key
    again = model_report(wing, tmp_path / "again", designs, settings, fmt="md", timestamp=False, skipped=skipped)
    assert again.report_path.read_bytes() == rep.report_path.read_bytes()
    assert np.isfinite(rep.study.flutter.v_max)


def test_a_loop_unstable_at_the_design_speed_is_never_reported_as_flutter_free():
    from wingrs.model import StabilityBoundary
    from wingrs.report.study.doc import boundary_text

    b = StabilityBoundary("closed-loop flutter", None, None, 150.0,
                          "the closed loop is already unstable at v = 0 (largest real part 0.3368)")
    text = boundary_text(b, "m/s")
    assert "unstable already" in text and "none below" not in text


@pytest.mark.filterwarnings("ignore::wingrs.DesignWarning")
def test_a_design_unstable_at_its_design_speed_has_no_suppression(tmp_path):
    """Hodges & Pierce's section with Jones' lags: the report's default LQG loop is unstable at the design speed
    (an eigenvalue check here), so its suppression is n/a and null in strict JSON, not a DC gain of an unstable loop."""
    import json

    from wingrs.models import HODGES_PIERCE_EXAMPLE, typical_section

    model = typical_section(aero="theodorsen-jones", **HODGES_PIERCE_EXAMPLE)
    settings = default_settings(model, runs=4)
    designs, _ = default_designs(model, settings.v_design)
    lqg = designs["LQG"].closed_loop(settings.v_design)
    assert np.linalg.eigvals(lqg.system.A).real.max() > 0
    rep = model_report(model, tmp_path / "r", designs, settings, fmt="md", timestamp=False)
    assert np.all(np.isnan(rep.study.designs["LQG"].suppression))
    summary = json.loads((tmp_path / "r" / "report.json").read_text(),
                         parse_constant=lambda c: pytest.fail(f"report.json holds {c}"))
    assert summary["designs"]["LQG"]["suppression"] == [None, None]
