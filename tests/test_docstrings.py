"""Every public function documents every parameter (numpydoc), as python-control checks its own."""

from __future__ import annotations

import importlib
import inspect
import re

import pytest

MODULES = ["wingrs", "wingrs.design", "wingrs.analysis", "wingrs.metrics", "wingrs.sweep", "wingrs.sweep.scaleout",
           "wingrs.report", "wingrs.poly", "wingrs.lti", "wingrs.closedloop", "wingrs.simulate", "wingrs.design.lqg",
           "wingrs.design.circuit", "wingrs.verdict", "wingrs.model", "wingrs.stability", "wingrs.modelfile",
           "wingrs.modelmeta",
           "wingrs.models", "wingrs.lags", "wingrs.lags.forms", "wingrs.lags.term", "wingrs.modelforms", "wingrs.aero",
           "wingrs.aero.functions",
           "wingrs.aero.rfa", "wingrs.aero.frequency", "wingrs.aero.pk", "wingrs.aero.gust", "wingrs.models.gust",
           "wingrs.models.section", "wingrs.loop", "wingrs.loop.describing", "wingrs.loop.program",
           "wingrs.loop.builder", "wingrs.loop.digital", "wingrs.loop.plant", "wingrs.loop.sensor",
           "wingrs.loop.elements", "wingrs.loop.connect", "wingrs.loop.parts", "wingrs.loop.fused",
           "wingrs.loop.system",
           "wingrs.surfaces", "wingrs.loader", "wingrs.aero.atmosphere",
           "wingrs.aero.flutter", "wingrs.aero.summary", "wingrs.aero.margin", "wingrs.aero.flutter_sets",
           "wingrs.models.beam", "wingrs.models.goland", "wingrs.models.strip", "wingrs.modal", "wingrs.modal.table",
           "wingrs.modal.model", "wingrs.modal.fit", "wingrs.modal.files", "wingrs.modal.op4"]


def _public():
    seen = {}
    for mod_name in MODULES:
        mod = importlib.import_module(mod_name)
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            if inspect.isfunction(obj):
                seen[f"{obj.__module__}.{obj.__qualname__}"] = obj
            elif inspect.isclass(obj) and not issubclass(obj, BaseException):
                for meth_name, meth in vars(obj).items():
                    if meth_name.startswith("_") or not inspect.isfunction(meth):
                        continue
                    seen[f"{obj.__module__}.{obj.__qualname__}.{meth_name}"] = meth
    return seen


def _documented(doc: str) -> set[str]:
    m = re.search(r"Parameters\n\s*-{5,}\n(.*?)(\n\s*\n\s*[A-Z][a-z]+\n\s*-{5,}|\Z)", doc, re.S)
    if not m:
        return set()
    names = set()
    for line in m.group(1).splitlines():
        mm = re.match(r"\s*(\*{0,2}[A-Za-z_][\w, *]*?)\s*(:|$)", line)
        if mm and not line.startswith(" " * 8):
            for part in mm.group(1).split(","):
                names.add(part.strip().lstrip("*"))
    return names


FUNCS = _public()


@pytest.mark.parametrize("qualname", sorted(FUNCS))
def test_every_parameter_is_documented(qualname):
    func = FUNCS[qualname]
    doc = inspect.getdoc(func) or ""
    assert doc.strip(), f"{qualname} has no docstring"
    params = [p for p in inspect.signature(func).parameters.values() if p.name not in ("self", "cls")]
    if not params:
        return
    documented = _documented(doc)
    missing = [p.name for p in params if p.name not in documented]
    assert not missing, f"{qualname}: undocumented parameters {missing}"


def test_unknown_keywords_raise_type_error():
    import wingrs
    from wingrs.design import design_wing, least_effort, nyquist_array

    wing = wingrs.thesis.wing()
    G = wing.transfer_matrix(0.0, reduced=True)
    ss = wing.state_space(0.0)
    calls = [
        lambda: wingrs.simulate(ss, t_end=0.1, dt=1e-3, bogus=1),
        lambda: wingrs.simulate_summary(ss, t_end=0.1, dt=1e-3, bogus=1),
        lambda: wingrs.step_response(ss, 0.1, bogus=1),
        lambda: least_effort(G, 0.1, 1.0, bogus=1),
        lambda: design_wing(wing, 0.0, x=0.1, b0=1.0, bogus=1),
        lambda: nyquist_array(G, bogus=1),
        lambda: wing.analyze(bogus=1),
        lambda: wingrs.sweep({"a": None}, [0.0], bogus=1),
    ]
    for call in calls:
        with pytest.raises(TypeError, match="bogus"):
            call()
