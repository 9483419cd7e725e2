"""The package's layers: the one table of what may import what.

A module imports only from its own layer or below, and two units of one layer never import each other
in a circle; ``tests/test_layers.py`` checks every import of the package against :data:`LAYERS`, and
``docs/architecture.md`` prints the table :func:`markdown_table` renders (a test keeps the two equal;
``python -m wingrs._layers`` prints it). A *unit* is a top-level module or subpackage of ``wingrs``;
a subpackage is written with its ``/``.
:data:`PLANNED` places the units the next capabilities add, so that each is built once, where it belongs.
:data:`SUBLAYERS` orders the parts of a unit that has layers of its own (the reports over their document
layer), and :data:`RUST_CRATES` says which files of the Rust core may use which crate.

This module imports nothing: it is data.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Layer", "LAYERS", "PLANNED", "SUBLAYERS", "RUST_CRATES", "layer_of", "markdown_table"]


@dataclass(frozen=True)
class Layer:
    """One layer: its name, its units and what they own."""

    name: str
    units: tuple[str, ...]
    owns: str


#: The layers, lowest first (a layer's number is its index).
LAYERS: tuple[Layer, ...] = (
    Layer("foundation", ("_core", "errors", "_validation", "_equality", "_warnings", "_progress", "_blas", "plotting",
                         "_layers", "_registry", "_plain"),
          "the compiled extension; exception classes; argument checks (one validation site per argument); value "
          "equality; warnings pointed at the caller; the progress rule (a bar on a terminal, else one log line per "
          "stage); BLAS on one thread for work on small matrices; shared plotting helpers; this table; the "
          "registry each extension point keeps its entries in; plain data for strict JSON"),
    Layer("linear systems", ("poly", "lti"),
          "polynomial matrices; `TransferMatrix`, `StateSpace` (to python-control and scipy)"),
    Layer("model", ("model", "modelforms", "modelmeta", "modelfile", "modeltoml", "gustinput", "lags/", "stability",
                    "verdict", "surfaces"),
          "`WingModel` and its metadata, its evaluations and model files (and the TOML text of their values); its "
          "aerodynamic lag terms and the registry of the forms they are stated in (`lags/`, one module per form); "
          "the gust input (`GustInput`, a model file's `[gust]` table); poles, flutter and divergence scans; the "
          "stability vocabulary (`verdict`: stable / marginal / unstable, `AXIS_TOL`, `Mode`); control-surface inputs "
          "(`surfaces`: a deflection d enters `M(s, v) q = f + E(s, v) d`)"),
    Layer("aerodynamics", ("aero/", "modal/"),
          "Theodorsen's function, rational-function fits, frequency-domain models, p-k and k methods (over density, "
          "Mach and velocity sets, the SOL 145-style summary, the flutter margin), the standard atmosphere, gust "
          "filters and gust loads (`gust_loads`); modal models with tabulated forces Q(ik, Mach) (`modal/`: "
          "tables, files, OP4, RFA fits)"),
    Layer("cases", ("models/", "loader"),
          "standard models with published answers (typical sections, the NLEVP wing, beam wings and the Goland "
          "wing), each citing its source; `loader` reads every kind of model file (matrices, `[beam]`, `[modal]`)"),
    Layer("closed loops", ("closedloop", "loop/"),
          "controllers, the closed-loop state space and its steady-state disturbance suppression; aeroservoelastic "
          "loops (`loop/`: actuators, sensors, delays, sampled controllers, nonlinear elements; one fused system and "
          "the per-step program the engine runs)"),
    Layer("simulation", ("simulate/", "metrics"),
          "the engine boundary (`_spec`: argument checks and the grid rule; `_drive`: the `EngineSpec`), noise, "
          "results, time responses; step-response metrics"),
    Layer("design", ("design/",),
          "`contract.py` (`Design`, what every method returns), `registry.py` (one entry per method: the CLI, "
          "sweeps and reports read it), `least_effort/` (effort index, minimisation, root locus, gains, the "
          "design), `notch.py`, `circuit.py`, `nyquist/`, `lqg.py`, `static.py`, `stability.py`"),
    Layer("analysis and sweeps", ("analysis/", "sweep/"),
          "closed-loop flutter of a design, fixed or gain scheduled, and its poles; the closed-loop state matrix "
          "against speed; modes and their visibility; disk margins; Monte Carlo sweeps (cells, chunks, exact sums, "
          "partial results, Dask)"),
    Layer("the thesis", ("thesis/",),
          "the thesis as one case: `data` (matrices, printed numbers, causes), `printed`, `errata`, `cases` (its "
          "designs), `checks`"),
    Layer("reports", ("report/",),
          "one subpackage per thing written over a shared `document/` (blocks, writers, jinja2 templates, figures "
          "drawn in forked workers, the output directory): `study/` (any wing model and its designs; `runs`: its "
          "engine calls), `unsteady/` (lag states and turbulence), `model.py` (the report of any model), "
          "`thesis/` (the reproduction; `_forked` computes a part in a forked process and brings back its "
          "warnings); each computes first, then writes"),
    Layer("commands", ("bench", "bench_peers", "bench_roofline", "_numba_kernels", "_jax_scan", "cli/", "__main__"),
          "`wingrs bench` and its peers (numpy, numba, JAX, scipy, python-control) and its roofline; the command "
          "line, one module per subcommand"),
)

#: Units not built yet -> (the layer they belong to, what they will own): the table shows them as planned,
#: and docs/architecture.md says what goes where. Once one is built it moves into its layer's units (a test
#: says so).
PLANNED: dict[str, tuple[str, str]] = {
    "units": ("foundation", "a unit system a model states once; every label and default derives from it"),
}

#: Layers inside a unit, lowest first: unit -> its parts (the next name of a module's path) per sub-layer.
#: A part imports only parts of its own sub-layer or below (the unit's ``__init__`` may import any).
SUBLAYERS: dict[str, tuple[tuple[str, ...], ...]] = {
    "report": (("document",), ("study",), ("unsteady",), ("model", "thesis")),
}

#: Rust crates whose use is confined: crate -> the files of ``rust/src`` (a path, or a folder ending in
#: ``/``) that may use it. ``pyo3`` and ``numpy`` only in the bindings: the numerics are plain Rust.
RUST_CRATES: dict[str, tuple[str, ...]] = {
    "pyo3": ("lib.rs", "py/"),
    "numpy": ("lib.rs", "py/"),
    "rayon": ("py/", "model/scan.rs", "sim/engine.rs", "sim/engine_tests.rs"),
}


def layer_of(unit: str) -> int:
    """The number of the layer of a unit (built or planned).

    Parameters
    ----------
    unit : str
        A top-level module or subpackage of ``wingrs`` (``"design"``, ``"_core"``; a package may be
        written with its ``/``).

    Returns
    -------
    int
        Its index in :data:`LAYERS` (0 lowest).
    """
    for i, layer in enumerate(LAYERS):
        if unit in layer.units or f"{unit}/" in layer.units:
            return i
    for name in (unit, f"{unit}/"):
        if name in PLANNED:
            return [layer.name for layer in LAYERS].index(PLANNED[name][0])
    raise KeyError(f"{unit!r} has no layer in wingrs._layers")


def _file(unit: str) -> str:
    if unit == "_core":
        return "`_core` (Rust)"
    return f"`{unit}`" if unit.endswith("/") else f"`{unit}.py`"


def markdown_table() -> str:
    """The layer table of ``docs/architecture.md``, one row per layer, lowest first.

    Returns
    -------
    str
        A Markdown table (no trailing newline).
    """
    rows = ["| layer | name | Python (`python/wingrs/`) | owns |", "|---|---|---|---|"]
    for i, layer in enumerate(LAYERS):
        planned = [f"{_file(u)} (planned)" for u, (name, _) in PLANNED.items() if name == layer.name]
        units = ", ".join([_file(u) for u in layer.units] + planned)
        rows.append(f"| {i} | {layer.name} | {units} | {layer.owns} |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(markdown_table())
