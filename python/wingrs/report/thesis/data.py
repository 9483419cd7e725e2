"""Everything the thesis reproduction shows, computed (no plotting, no text).

Holds: :class:`ReproductionData` (the thesis's designs, every figure's data, Table 1, the
Monte Carlo energy study, the chapter-by-chapter loops) and :func:`compute_all`. The
thesis choices come from :mod:`wingrs.thesis.cases`; every engine call goes through
:mod:`wingrs.report.study.runs`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...closedloop import ClosedLoop
from ...design import NyquistArray, nyquist_array, round_filter, synthesize_filter
from ...design.circuit import RoundedFilter
from ...model import PoleSweep, StabilityBoundary
from ...simulate import SummaryResult, TimeResponse
from ...thesis.cases import FILTER_COMPONENTS, SPEEDS, ThesisCases, thesis_cases
from ..study.runs import DisturbanceModel, monte_carlo, steps

__all__ = ["DisturbanceModel", "EnergyStudy", "ReproductionData", "compute_all"]


@dataclass
class EnergyStudy:
    """Monte Carlo energy of several designs on common random numbers.

    Attributes
    ----------
    results : dict
        Design label -> SummaryResult (energy of u[0], u[1]; trace every ``every`` steps).
    inner : dict
        Design label -> SummaryResult of the inner-loop index of equation 4.10 (least-effort designs).
    runs : int
    seed : int
    model : DisturbanceModel
    """

    results: dict[str, SummaryResult]
    inner: dict[str, SummaryResult]
    runs: int
    seed: int
    model: DisturbanceModel

    def mean(self, label: str, which: str = "u") -> tuple[float, float]:
        """Mean total energy and its 95 % half-width."""
        res = (self.results if which == "u" else self.inner)[label]
        return res.mean_energy()

    def paired_difference(self, a: str, b: str, which: str = "u") -> tuple[float, float]:
        """Mean of ``E_a - E_b`` over the same noise realisations, and its 95 % half-width."""
        src = self.results if which == "u" else self.inner
        d = src[a].energy - src[b].energy
        return float(d.mean()), float(1.959963984540054 * d.std(ddof=1) / np.sqrt(d.size))


@dataclass
class ReproductionData:
    """All computed data of the thesis chapters."""

    cases: ThesisCases
    flutter: StabilityBoundary
    divergence: StabilityBoundary
    pole_sweep: PoleSweep
    open_loop: dict[str, TimeResponse]
    ch4_inner: TimeResponse
    ch4_outer: dict[float, TimeResponse]
    ch5_inner: dict[float, TimeResponse]
    ch5_steps: dict[float, TimeResponse]
    ch5_dist: dict[float, TimeResponse]
    na_steps: dict[float, TimeResponse]
    na_dist: dict[float, TimeResponse]
    arrays: dict[str, NyquistArray]
    table1: dict[str, Any]
    rounded: dict[str, RoundedFilter]
    energy: EnergyStudy
    loops: dict[str, ClosedLoop] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)


#: Every loop of chapters 7-9 is the thesis's: the reduced plant, the design fixed at v = 0.
_REDUCED = True


def _chapter4(cases: ThesisCases, loops: dict[str, ClosedLoop]) -> tuple[TimeResponse, dict[float, TimeResponse]]:
    loops["ch4 inner"] = cases.ch4.closed_loop(0.0, reduced=_REDUCED, structure="inner")
    inner = steps(loops["ch4 inner"], ["rbar"], 2.0, 1e-3)
    outer = {}
    for f, d in ((0.5, cases.ch4_f05), (0.0, cases.ch4)):
        loops[f"ch4 dual f={f:g}"] = d.closed_loop(0.0, reduced=_REDUCED)
        outer[f] = steps(loops[f"ch4 dual f={f:g}"], ["r[0]", "r[1]"], 5.0, 1e-3)
    return inner, outer


def _chapter5(cases: ThesisCases, loops: dict[str, ClosedLoop]) -> tuple[dict[float, TimeResponse], ...]:
    inner, ref, dist = {}, {}, {}
    for v in SPEEDS:
        loops[f"ch5 dual v={v:g}"] = dual = cases.ch5.closed_loop(v, reduced=_REDUCED)
        inner[v] = steps(cases.ch5.closed_loop(v, reduced=_REDUCED, structure="inner"), ["rbar"], 2.0, 1e-3)
        ref[v] = steps(dual, ["r[0]", "r[1]"], 2.0, 1e-3)
        dist[v] = steps(dual, ["delta[0]", "delta[1]"], 2.0, 1e-3)
    return inner, ref, dist


def _chapter9(cases: ThesisCases, loops: dict[str, ClosedLoop]) -> tuple[dict[float, TimeResponse], ...]:
    assert cases.na is not None
    ref, dist = {}, {}
    for v in (0.0, 20.0):
        loops[f"na v={v:g}"] = cl = cases.na.closed_loop(v, reduced=_REDUCED)
        ref[v] = steps(cl, ["r[0]", "r[1]"], 10.0, 1e-3)
        dist[v] = steps(cl, ["delta[0]", "delta[1]"], 10.0, 1e-3)
    return ref, dist


def _energy(cases: ThesisCases, runs: int, seed: int, dm: DisturbanceModel) -> EnergyStudy:
    assert cases.na is not None
    designs = {f"least effort, n = {cases.ch5.n:.4f} (optimum)": cases.ch5}
    designs.update({f"least effort, n = {nv:g}": d for nv, d in cases.ch5_by_n.items()})
    results: dict[str, SummaryResult] = {}
    inner: dict[str, SummaryResult] = {}
    for label, d in designs.items():
        cl = d.closed_loop(0.0, reduced=_REDUCED)
        # one batch: E_u, and equation 4.10's index from the same runs
        both = monte_carlo(cl, dm, runs, seed, energy=cl.u_labels, stats=cl.y_labels,
                           groups={"inner": ["inner_index[0]", "inner_index[1]"]})
        results[label], inner[label] = both, both.group("inner")
    na = cases.na.closed_loop(0.0, reduced=_REDUCED)
    results["Nyquist array"] = monte_carlo(na, dm, runs, seed, energy=na.u_labels, stats=na.y_labels)
    return EnergyStudy(results, inner, runs, seed, dm)


def _circuit(cases: ThesisCases) -> tuple[dict[str, Any], dict[str, RoundedFilter]]:
    filt = synthesize_filter(**cases.notch.coefficients()._asdict(), **FILTER_COMPONENTS)
    printed = synthesize_filter(b1=0.895, b2=161.5, a1=25.5, a2=162.5, **FILTER_COMPONENTS)
    table1 = {"computed": filt, "from printed coefficients": printed}
    return table1, {s: round_filter(filt, s) for s in ("E12", "E24", "E96")}


def compute_all(runs: int = 2000, seed: int = 0, disturbance: DisturbanceModel | None = None,
                progress: Callable[[str], None] | None = None, cases: ThesisCases | None = None) -> ReproductionData:
    """Compute every figure's data, table and Monte Carlo study of the thesis chapters.

    Parameters
    ----------
    runs : int, optional
        Monte Carlo runs per energy curve.
    seed : int, optional
        Seed of the random disturbances.
    disturbance : DisturbanceModel, optional
        Random disturbance of the energy study.
    progress : callable, optional
        Called with a short label before each stage.
    cases : ThesisCases, optional
        The thesis's designs, if already made (default: :func:`~wingrs.thesis.cases.thesis_cases`).

    Returns
    -------
    ReproductionData
    """
    say = progress or (lambda _label: None)
    dm = disturbance or DisturbanceModel()
    if cases is None:
        say("designs")
        cases = thesis_cases()
    model = cases.model
    flutter = model.flutter_speed(v_max=300.0)
    divergence = model.divergence_speed(v_max=300.0)
    vtop = 1.5 * (flutter.speed if flutter.speed else 100.0)
    sweep = model.pole_sweep(np.linspace(0.0, vtop, 301))
    plants = {kind: model.state_space(0.0, reduced=(kind == "reduced")) for kind in ("full", "reduced")}
    open_loop = {kind: steps(p, p.inputs, 5.0, 1e-3) for kind, p in plants.items()}
    loops: dict[str, ClosedLoop] = {}
    say("loops")
    ch4_inner, ch4_outer = _chapter4(cases, loops)
    ch5_inner, ch5_steps, ch5_dist = _chapter5(cases, loops)
    na_steps, na_dist = _chapter9(cases, loops)
    assert cases.na is not None
    G0 = model.transfer_matrix(0.0, reduced=True)
    arrays = {"reduced": nyquist_array(G0, label="G0 (reduced, eq. 6.1)"),
              "full": nyquist_array(model.transfer_matrix(0.0), label="G0 (full, eq. 3.9)"),
              "precompensated": nyquist_array(G0, precompensator=cases.na.Kp, label="G0 G0(0)^-1")}
    table1, rounded = _circuit(cases)
    say("Monte Carlo energy")
    energy = _energy(cases, runs, seed, dm)
    settings = {"runs": runs, "seed": seed, "disturbance": dm.describe(), "v_top": vtop}
    return ReproductionData(cases, flutter, divergence, sweep, open_loop, ch4_inner, ch4_outer, ch5_inner,
                            ch5_steps, ch5_dist, na_steps, na_dist, arrays, table1, rounded, energy, loops, settings)
