"""The HTML report in a real browser: headless Chromium loads it, takes a screenshot, and the page is checked for
broken images, console errors and empty sections. Skipped, with the reason, where Chromium is not installed
(`.ci/run` installs it from Debian's packages)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import numpy as np
import pytest

from wingrs.report import reproduce

BROWSER = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)),
               None)
pytestmark = pytest.mark.skipif(BROWSER is None, reason="no chromium on PATH (apt-get install -y chromium)")

_HEAD = """<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push(String(e.message || (e.target && e.target.alt) || e.type)),
                        true);
const __err = console.error; console.error = (...a) => { window.__errors.push(a.join(' ')); __err(...a); };
</script>"""
_PROBE = """<script>
window.addEventListener('load', () => {
  const imgs = [...document.images];
  const broken = imgs.filter(i => !i.complete || i.naturalWidth === 0).map(i => i.alt);
  const empty = [...document.querySelectorAll('section')].filter(
      s => [...s.children].filter(c => !/^H[1-6]$/.test(c.tagName)).length === 0).map(s => s.id);
  const pre = document.createElement('pre'); pre.id = '__check';
  pre.textContent = JSON.stringify({images: imgs.length, broken, empty, errors: window.__errors});
  document.body.appendChild(pre);
});
</script>"""


def _chromium(*args: str) -> subprocess.CompletedProcess:
    cmd = [BROWSER, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--enable-logging=stderr",
           "--v=0", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180, check=False)


def _probe(text: str, tmp_path) -> tuple[dict, subprocess.CompletedProcess]:
    """The page's own check (images, broken images, empty sections, errors) after Chromium loaded it."""
    probe = tmp_path / "probe.html"
    probe.write_text(text.replace("<head>", "<head>" + _HEAD, 1).replace("</body>", _PROBE + "</body>"))
    res = _chromium("--virtual-time-budget=20000", "--dump-dom", probe.as_uri())
    m = re.search(r'<pre id="__check">(.*?)</pre>', res.stdout, re.S)
    assert m, f"no probe result; chromium said: {res.stderr[-2000:]}"
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")), res


@pytest.fixture(scope="module")
def html(tmp_path_factory):
    out = tmp_path_factory.mktemp("browser")
    rep = reproduce(out, runs=10, seed=1, fmt="html", progress=False, timestamp=False)
    return rep.report_path


def test_report_renders_without_broken_images_errors_or_empty_sections(html, tmp_path):
    text = html.read_text()
    assert not re.search(r'(src|href)="(https?:)?//', text), "the report must be self-contained"
    check, res = _probe(text, tmp_path)
    assert check["images"] >= 20
    assert check["broken"] == [] and check["empty"] == [] and check["errors"] == [], check
    console = [ln for ln in res.stderr.splitlines() if ":CONSOLE" in ln]  # the report has no script: any is bad
    assert console == []


def test_screenshot_shows_the_summary(html, tmp_path):
    import matplotlib.image as mpimg

    shot = tmp_path / "shot.png"
    _chromium(f"--screenshot={shot}", "--window-size=1200,2200", html.as_uri())
    assert shot.exists() and shot.stat().st_size > 20000
    img = mpimg.imread(shot)
    assert img.shape[0] == 2200 and img.shape[1] == 1200
    assert float(np.std(img[..., :3])) > 0.05  # not a blank page


@pytest.fixture(scope="module")
def lag_html(tmp_path_factory):
    import warnings

    from wingrs.models import HODGES_PIERCE_EXAMPLE, section_gust, theodorsen_section, typical_section
    from wingrs.report import Turbulence, model_report
    from wingrs.report.study.defaults import default_designs, default_settings

    model = typical_section(**HODGES_PIERCE_EXAMPLE, aero="theodorsen-jones")
    s = default_settings(model, runs=10, seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        designs, skipped = default_designs(model, s.v_design)
    gust = Turbulence(lambda v: section_gust(a=HODGES_PIERCE_EXAMPLE["a"], mu=HODGES_PIERCE_EXAMPLE["mu"], V=v),
                      0.01, 100.0)
    rep = model_report(model, tmp_path_factory.mktemp("lag-browser"), designs, s, skipped=skipped, timestamp=False,
                       progress=False, frequency_model=theodorsen_section(**HODGES_PIERCE_EXAMPLE), turbulence=gust)
    return rep.report_path


def test_lag_model_report_renders_with_its_unsteady_and_turbulence_sections(lag_html, tmp_path):
    text = lag_html.read_text()
    assert 'id="unsteady"' in text and 'id="turbulence"' in text
    check, res = _probe(text, tmp_path)
    assert check["images"] >= 8  # the study's figures and the V-g / V-omega of both methods
    assert check["broken"] == [] and check["empty"] == [] and check["errors"] == [], check
    assert [ln for ln in res.stderr.splitlines() if ":CONSOLE" in ln] == []
    shot = tmp_path / "shot.png"
    _chromium(f"--screenshot={shot}", "--window-size=1200,2200", lag_html.as_uri())
    import matplotlib.image as mpimg

    img = mpimg.imread(shot)
    assert img.shape[:2] == (2200, 1200) and float(np.std(img[..., :3])) > 0.05
