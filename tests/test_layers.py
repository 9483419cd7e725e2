"""The package's layering: no module imports from a layer above its own, and no import cycle between packages.

The layers are ``wingrs._layers.LAYERS`` (the one table; docs/architecture.md prints it), lowest first.
Every import is counted, at module level or inside a function (a lazy import is still a dependency), except those
under ``if TYPE_CHECKING:`` (annotations only). Parsed with ``ast``; nothing is imported.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from wingrs import _layers

ROOT = Path(__file__).resolve().parent.parent / "python" / "wingrs"

#: The top-level module or subpackage of wingrs -> its layer (0 lowest): the package's one table.
LAYERS = {unit.rstrip("/"): i for i, layer in enumerate(_layers.LAYERS) for unit in layer.units}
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
    # wingrs.stability: `from .lti import damping` (runtime); wingrs.models.section: `from ..model import WingModel`
    got = {(m, t) for m, _, t in EDGES}
    assert ("wingrs.stability", "wingrs.lti") in got
    assert ("wingrs.stability", "wingrs.model") not in got  # the scans are a base class of the model
    assert ("wingrs.models.section", "wingrs.model") in got
    assert ("wingrs.model", "wingrs._core") in got  # `from . import _core, modelfile`
    assert ("wingrs.model", "wingrs.modelfile") in got
    code = ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .model import WingModel\nelse:\n"
            "    from .lti import StateSpace\ndef f():\n    from .poly import PolyMatrix\n")
    seen = {mod for _, mod, _ in _imports(ast.parse(code), set())}
    assert seen == {"typing", ".lti", ".poly"}  # the else branch and the lazy import count, TYPE_CHECKING not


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
def test_every_module_says_what_it_holds(name):
    """Every module opens with a docstring saying what it holds (what it may import is the layer table's)."""
    tree = ast.parse(MODULES[name].read_text())
    assert ast.get_docstring(tree), f"{name} has no module docstring"


def _packages() -> set[str]:
    return {p.name for p in ROOT.iterdir() if p.is_dir() and (p / "__init__.py").exists()}


def test_the_table_marks_every_package_and_only_packages():
    listed = {u for layer in _layers.LAYERS for u in layer.units}
    assert {u.rstrip("/") for u in listed if u.endswith("/")} == _packages()


def test_no_planned_unit_is_built_yet():
    built = {_unit(m) for m in MODULES}
    done = sorted(u for u in _layers.PLANNED if u.rstrip("/") in built)
    assert not done, f"built, so list them under their layer in wingrs/_layers.py (no longer PLANNED): {done}"
    names = [layer.name for layer in _layers.LAYERS]
    assert all(name in names for name, _ in _layers.PLANNED.values())


def test_layer_of_reads_the_table():
    assert _layers.layer_of("design") == _layers.layer_of("design/") == LAYERS["design"]
    assert _layers.layer_of("_core") == 0
    with pytest.raises(KeyError):
        _layers.layer_of("no such unit")


DOC = ROOT.parent.parent / "docs" / "architecture.md"


def test_the_architecture_doc_prints_the_table():
    """docs/architecture.md holds the table wingrs._layers renders (``python -m wingrs._layers``)."""
    text = DOC.read_text()
    start = text.index("| layer | name |")
    end = text.index("\n\n", start)
    assert text[start:end] == _layers.markdown_table(), \
        "docs/architecture.md's layer table differs from wingrs._layers: paste `python -m wingrs._layers` there"


RUST = ROOT.parent.parent / "rust" / "src"


def _rust_uses(crate: str) -> set[str]:
    """Files of rust/src that name the crate (``use pyo3::...``, ``pyo3::types::...``, ``#[pyfunction]`` via pyo3)."""
    out = set()
    for path in sorted(RUST.rglob("*.rs")):
        code = "\n".join(line.split("//")[0] for line in path.read_text().splitlines())
        if f"{crate}::" in code or f"use {crate};" in code or f"extern crate {crate}" in code:
            out.add(path.relative_to(RUST).as_posix())
    return out


@pytest.mark.parametrize("crate", sorted(_layers.RUST_CRATES))
def test_rust_crates_stay_where_the_table_allows(crate):
    allowed = _layers.RUST_CRATES[crate]
    stray = sorted(f for f in _rust_uses(crate) if not any(f == a or (a.endswith("/") and f.startswith(a))
                                                           for a in allowed))
    assert not stray, f"{crate} used outside {allowed}: {stray}"


def test_the_rust_check_sees_the_bindings():
    assert "py/sim.rs" in _rust_uses("pyo3") and "sim/engine.rs" in _rust_uses("rayon")
    assert "poly.rs" not in _rust_uses("pyo3")


def test_no_rust_numerics_reach_into_the_bindings():
    stray = sorted(p.relative_to(RUST).as_posix() for p in RUST.rglob("*.rs")
                   if not p.relative_to(RUST).as_posix().startswith("py/") and p.name != "lib.rs"
                   and "crate::py" in p.read_text())
    assert not stray, f"numerics modules that use the bindings: {stray}"


def _part(module: str, unit: str) -> str | None:
    """The part of ``unit`` a module belongs to (``wingrs.report.study.doc`` -> ``study``; None: the unit's face)."""
    parts = module.split(".")
    return parts[2] if len(parts) > 2 and parts[1] == unit else None


@pytest.mark.parametrize("unit", sorted(_layers.SUBLAYERS))
def test_the_parts_of_a_unit_import_only_their_own_sub_layer_or_below(unit):
    level = {part: i for i, group in enumerate(_layers.SUBLAYERS[unit]) for part in group}
    parts = {_part(m, unit) for m in MODULES if _unit(m) == unit} - {None}
    assert parts == set(level), f"{unit}'s parts and its SUBLAYERS differ: {sorted(parts ^ set(level))}"
    upward = [f"{mod}:{line} imports {target}" for mod, line, target in EDGES
              if _unit(mod) == unit == _unit(target) and None not in (_part(mod, unit), _part(target, unit))
              and level[_part(target, unit)] > level[_part(mod, unit)]]
    assert not upward, "imports up the sub-layers:\n" + "\n".join(upward)
