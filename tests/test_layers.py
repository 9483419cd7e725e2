"""The package's layering: no module imports from a layer above its own, and no import cycle between packages.

The layers are the architecture's (docs/architecture.md, issue 12), lowest first. Every import is
counted, at module level or inside a function (a lazy import is still a dependency), except those
under ``if TYPE_CHECKING:`` (annotations only). Parsed with ``ast``; nothing is imported.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "python" / "wingrs"

#: The top-level module or subpackage of wingrs -> its layer (0 lowest).
LAYERS = {
    "_core": 0, "errors": 0, "_validation": 0, "_equality": 0, "_warnings": 0, "plotting": 0, "_progress": 0,
    "_blas": 0,
    "poly": 1, "lti": 1,
    "model": 2, "modelfile": 2, "modeltoml": 2, "modelforms": 2, "modelmeta": 2, "gustinput": 2, "lags": 2,
    "stability": 2, "verdict": 2, "aero": 2, "surfaces": 2,
    "models": 3, "modal": 3, "loader": 3,
    "closedloop": 4,
    "simulate": 5, "metrics": 5,
    "design": 6,
    "analysis": 7, "sweep": 7,
    "thesis": 8,
    "report": 9,
    "bench": 10, "bench_peers": 10, "_numba_rk4": 10, "cli": 10, "__main__": 10,
}
TOP = "__init__"  # the package's exports: above every layer


def _modules() -> dict[str, Path]:
    """Dotted name (``wingrs.design.notch``) -> file, for every module of the package."""
    out = {}
    for path in sorted(ROOT.rglob("*.py")):
        parts = ["wingrs", *path.relative_to(ROOT).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or \
        (isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST, skip: set[int]) -> list[tuple[int, str, str | None]]:
    """(line, module, imported name or None) of every import outside TYPE_CHECKING blocks."""
    found = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.If) and _is_type_checking(node):
            skip.update(id(n) for n in ast.walk(node) if n is not node)
            for n in node.orelse:  # the else branch runs
                skip.difference_update(id(x) for x in ast.walk(n))
        elif isinstance(node, ast.Import):
            found += [(node.lineno, a.name, None) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            found += [(node.lineno, "." * node.level + (node.module or ""), a.name) for a in node.names]
    return found


def _resolve(importer: str, module: str, name: str | None) -> str | None:
    """The wingrs module an import refers to (None for modules outside wingrs)."""
    if module.startswith("."):
        level = len(module) - len(module.lstrip("."))
        is_pkg = MODULES[importer].name == "__init__.py"
        base = importer.split(".")
        base = base if is_pkg else base[:-1]
        base = base[: len(base) - (level - 1)]
        rest = module.lstrip(".")
        target = ".".join(base + ([rest] if rest else []))
    else:
        target = module
    if target != "wingrs" and not target.startswith("wingrs."):
        return None
    if name is not None and (f"{target}.{name}" in MODULES or f"{target}.{name}" == "wingrs._core"):
        return f"{target}.{name}"  # ``from . import errors``: the submodule
    return target


def _unit(module: str) -> str:
    """The top-level module or subpackage of a wingrs module (``wingrs.design.notch`` -> ``design``)."""
    parts = module.split(".")
    return TOP if len(parts) == 1 else parts[1]


def _edges() -> list[tuple[str, int, str]]:
    """(importer, line, imported wingrs module) for every runtime import inside the package."""
    edges = []
    for mod, path in MODULES.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        for line, module, name in _imports(tree, set()):
            target = _resolve(mod, module, name)
            if target is not None:
                edges.append((mod, line, target))
    return edges


EDGES = _edges()


def test_every_module_has_a_layer():
    units = {_unit(m) for m in MODULES} - {TOP}
    assert units <= set(LAYERS), f"modules without a layer in this table: {sorted(units - set(LAYERS))}"
    assert set(LAYERS) <= units | {"_core"}, f"layers naming no module: {sorted(set(LAYERS) - units - {'_core'})}"


def test_the_import_parser_sees_relative_lazy_and_type_checking_imports():
    # wingrs.stability: `from .lti import damping` (runtime) and `from .model import WingModel`
    # under TYPE_CHECKING (not counted); wingrs.models.section: `from ..model import WingModel`
    got = {(m, t) for m, _, t in EDGES}
    assert ("wingrs.stability", "wingrs.lti") in got
    assert ("wingrs.stability", "wingrs.model") not in got
    assert ("wingrs.models.section", "wingrs.model") in got
    assert ("wingrs.model", "wingrs._core") in got  # `from . import _core, modelfile`
    assert ("wingrs.model", "wingrs.modelfile") in got


def test_no_module_imports_from_a_layer_above_its_own():
    upward = []
    for mod, line, target in EDGES:
        src, dst = _unit(mod), _unit(target)
        if src == TOP:
            continue
        if dst == TOP:
            upward.append(f"{mod}:{line} imports the package root `wingrs` (import the module it needs)")
        elif LAYERS[dst] > LAYERS[src]:
            upward.append(f"{mod}:{line} ({src}, layer {LAYERS[src]}) imports {target} ({dst}, layer {LAYERS[dst]})")
    assert not upward, "upward imports:\n" + "\n".join(upward)


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle_between_packages():
    graph: dict[str, set[str]] = {}
    for mod, _, target in EDGES:
        src, dst = _unit(mod), _unit(target)
        if src != dst and TOP not in (src, dst):
            graph.setdefault(src, set()).add(dst)
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_cycles():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


@pytest.mark.parametrize("name", sorted(MODULES))
def test_every_module_says_what_it_may_import_or_holds(name):
    """Every module opens with a docstring (what it holds and what it may import)."""
    tree = ast.parse(MODULES[name].read_text())
    assert ast.get_docstring(tree), f"{name} has no module docstring"
