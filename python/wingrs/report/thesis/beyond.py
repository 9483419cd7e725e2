"""Beyond the thesis, computed: what the thesis's designs do off its path.

Holds: :class:`BeyondData` and :func:`compute_beyond`: the closed-loop flutter speed of
each design on the reduced and the full plant, fixed at v = 0 or gain scheduled; the
modes the notch hides; output against force disturbances; the energy against
suppression trade-off across n and f. The design-by-design evaluation on the full
plant (V-g, effort, margins, sweep) is the generic :mod:`wingrs.report.study`.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...analysis import Mode, closed_loop_flutter, modal_analysis, state_matrices
from ...analysis import scheduled_flutter as analysis_scheduled_flutter
from ...design import Design, EffortIndex, LeastEffortDesign
from ...design.lqg import LqgDesign, dc_suppression, lqg_design
from ...errors import DesignError, DesignWarning
from ...model import StabilityBoundary, WingModel
from ...thesis.cases import ThesisCases, chapter5_design, nyquist_array_design
from ..study.runs import DisturbanceModel, monte_carlo

__all__ = ["BeyondData", "compute_beyond", "scheduled_flutter", "V_MAX"]

#: Upper end of every flutter search beyond the thesis (m/s).
V_MAX = 150.0


@dataclass
class BeyondData:
    """Computed results of the chapter beyond the thesis.

    Attributes
    ----------
    flutter : dict
        (design, plant, "fixed" | "scheduled") -> StabilityBoundary.
    lqg : LqgDesign
        The LQG baseline (tuned to the least-effort design's mean suppression, ``lqg_target`` %).
    hidden : dict
        Design -> modes at v = 0 with their controllability and observability.
    placement : list of dict
        Output against force disturbances: design, plant, disturbance, mean E_u, RMS y.
    tradeoff : list of dict
        Least-effort designs across f and n: suppression, E_u, E_4.10 (t_end times the runs' mean square of
        the index outputs), stability.
    """

    flutter: dict[tuple[str, str, str], StabilityBoundary]
    lqg: LqgDesign
    lqg_target: float
    hidden: dict[str, list[Mode]]
    placement: list[dict[str, Any]]
    tradeoff: list[dict[str, float]]


def _flutter(c: ThesisCases, lq: LqgDesign) -> dict[tuple[str, str, str], StabilityBoundary]:
    assert c.na is not None
    fixed: dict[str, Any] = {"least effort": c.ch5, "Nyquist array": c.na, "LQG": lq}
    out: dict[tuple[str, str, str], StabilityBoundary] = {}
    for plant in ("reduced", "full"):
        for name, d in fixed.items():
            fast = state_matrices(_fixed(d, plant == "reduced"), V_MAX)
            out[(name, plant, "fixed")] = closed_loop_flutter(fast, V_MAX, scan=150)
    return out


def scheduled_flutter(model: WingModel, ch5: LeastEffortDesign, lq: LqgDesign) -> dict[str, StabilityBoundary]:
    """Closed-loop flutter speed of each thesis design redesigned at every speed (gain scheduled), on the full plant.

    Parameters
    ----------
    model : WingModel
        The wing.
    ch5 : LeastEffortDesign
        The chapter 5 design (its notch ``Ss`` is kept in the LQG redesigns).
    lq : LqgDesign
        The LQG baseline (its weights are kept).

    Returns
    -------
    dict
        Design -> StabilityBoundary (:func:`wingrs.analysis.scheduled_flutter` of each).
    """
    def le_at(v: float) -> Design:
        return chapter5_design(model=model, v=v)

    def na_at(v: float) -> Design:
        return nyquist_array_design(model=model, v=v)

    def lqg_at(v: float) -> Design:
        return lqg_design(model.state_space(v, reduced=True), lq.q, rho=lq.rho, Ss=ch5.Ss, model=model, v=v,
                          reduced=True)

    sched = {"least effort": le_at, "Nyquist array": na_at, "LQG": lqg_at}
    return {name: analysis_scheduled_flutter(at, V_MAX, scan=10, rtol=1e-5) for name, at in sched.items()}


def _fixed(d: Any, reduced: bool) -> Callable[[float], Any]:
    return lambda v: d.closed_loop(v, reduced=reduced)


def _placement(dm: DisturbanceModel, designs: dict[str, Any], runs: int, seed: int) -> list[dict[str, Any]]:
    rows = []
    for name, d in designs.items():
        for where in ("output", "force"):
            cl = d.closed_loop(0.0, reduced=False, disturbance=where)
            res = monte_carlo(cl, dm, runs, seed, energy=cl.u_labels, stats=cl.y_labels, trace=False)
            rows.append({"design": name, "plant": "full", "disturbance": where, "energy": res.mean_energy(),
                         "rms": [float(res.stat(y).mean()) for y in cl.y_labels],
                         "diverged": int(res.diverged.sum()), "runs": res.runs})
    return rows


def _tradeoff(c: ThesisCases, dm: DisturbanceModel, runs: int, seed: int) -> list[dict[str, float]]:
    grid = [(float(f), c.ch5.n) for f in np.round(np.arange(0.05, 0.96, 0.15), 2)]
    grid += [(f, float(n)) for f in (0.2, 0.55) for n in np.round(np.linspace(-1.6, 1.0, 8), 3)]
    rows = []
    for f, n in grid:
        try:
            with warnings.catch_warnings():  # the grid crosses unstable variants on purpose: each row says so
                warnings.simplefilter("ignore", DesignWarning)
                d = c.ch5.variant(n, f)
        except DesignError:
            continue
        cl = d.closed_loop(0.0, reduced=True)
        J = d.J
        assert isinstance(J, EffortIndex)  # the thesis wing is 2 x 2
        row = {"f": f, "n": n, "J": float(J(n)), "stable": float(cl.is_stable()), "suppression": np.nan,
               "energy": np.nan, "inner_energy": np.nan}
        if cl.is_stable():
            idx = ["inner_index[0]", "inner_index[1]"]
            res = monte_carlo(cl, dm, runs, seed, energy=cl.u_labels, stats=idx, trace=False)
            # E_4.10 over the horizon from the RMS of the index outputs (sample mean of z^2 times t_end).
            inner = dm.t_end * sum(float(np.mean(res.stat(i) ** 2)) for i in idx)
            row.update(suppression=float(np.mean(dc_suppression(cl))), energy=float(res.energy.mean()),
                       inner_energy=inner)
        rows.append(row)
    return rows


def compute_beyond(cases: ThesisCases, disturbance: DisturbanceModel, lqg: LqgDesign, runs: int = 250,
                   seed: int = 0, scheduled: Mapping[str, StabilityBoundary] | None = None) -> BeyondData:
    """Compute every number of the chapter beyond the thesis (from the designs alone: no thesis
    chapter's result is needed, so it can be computed beside them).

    Parameters
    ----------
    cases : ThesisCases
        The thesis's designs (:func:`wingrs.thesis.cases.thesis_cases`).
    disturbance : DisturbanceModel
        The random disturbance of the energy studies.
    lqg : LqgDesign
        The LQG baseline.
    runs : int, optional
        Monte Carlo runs per cell.
    seed : int, optional
        Noise seed.
    scheduled : mapping, optional
        :func:`scheduled_flutter` of the model, the chapter 5 design and ``lqg``, if already computed.

    Returns
    -------
    BeyondData
    """
    c = cases
    assert c.na is not None
    target = float(np.mean(dc_suppression(c.ch5.closed_loop(0.0, reduced=True))))
    designs: dict[str, Any] = {"least effort": c.ch5, "Nyquist array": c.na, "LQG": lqg}
    hidden = {name: modal_analysis(d.closed_loop(0.0, reduced=True),
                                   d.closed_loop(0.0, reduced=True, disturbance="force"))
              for name, d in designs.items()}
    sched = scheduled if scheduled is not None else scheduled_flutter(c.model, c.ch5, lqg)
    flutter = {**_flutter(c, lqg), **{(name, "full", "scheduled"): b for name, b in sched.items()}}
    return BeyondData(flutter, lqg, target, hidden, _placement(disturbance, designs, runs, seed),
                      _tradeoff(c, disturbance, max(50, runs // 2), seed))
