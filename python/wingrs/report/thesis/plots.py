"""The thesis chapters' figures, drawn from :class:`~wingrs.report.thesis.data.ReproductionData`.

Holds: :func:`thesis_figures` (the specs of chapters 3-9, each panel titled with the
thesis figure it reproduces), :func:`tradeoff_figure` and the panels of its step and energy figures.
Every axis carries its unit: time in s, speed in m/s, frequency in rad/s, deflections
and forces in the model's percentage units.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ...design import EffortIndex
from ...simulate import SummaryResult, TimeResponse
from ...thesis.cases import SPEEDS
from ..document.figures import FigureSpec
from ..document.panels import gershgorin_panels, root_locus_panels, time_axes
from .data import ReproductionData

__all__ = ["thesis_figures", "tradeoff_figure", "DEFLECTION", "FORCE", "SPEED", "step_panels", "energy_panels"]

#: Axis units of the thesis wing (section 3.1: 100 % = 0.254 mm, 444.8 N).
DEFLECTION = "deflection (% of 0.254 mm)"
FORCE = "force (% of 444.8 N)"
SPEED = "air speed v (m/s)"
_Y = ["y[0]", "y[1]"]
_NAMES = {"y[0]": "q1, leading edge", "y[1]": "q2, trailing edge", "q[0]": "q1, leading edge",
          "q[1]": "q2, trailing edge"}


def _thin(n: int) -> np.ndarray:
    """Indices of about 800 of ``n`` samples, the last one included (a time axis ends on it)."""
    return np.unique(np.r_[np.arange(0, n, max(1, n // 800)), n - 1])


def step_panels(fig: Any, rows: Sequence[tuple[str, dict[str, TimeResponse], str]], outputs: Sequence[str],
                ylabel: str = DEFLECTION, legend: str = "best") -> None:
    """Small multiples of step responses: one row per (title, {curve: response}, stepped input), one column
    per output, one curve per entry of the dict.

    A legend is drawn where a panel has several curves that the legend before it does not name already
    (the curves of every panel share their colours), in the first column.

    Parameters
    ----------
    fig : matplotlib Figure
    rows : sequence of (str, dict, str)
        Row title, curves (label -> TimeResponse) and the stepped input.
    outputs : sequence of str
        The outputs drawn (one column each).
    ylabel : str, optional
        Label of the y axes, with its unit.
    legend : str, optional
        Where the legend goes in its panel (a matplotlib ``loc``).
    """
    axes = fig.subplots(len(rows), len(outputs), squeeze=False, sharex=True)
    named: list[str] = []
    for r, (title, curves, inp) in enumerate(rows):
        for c, out in enumerate(outputs):
            ax = axes[r, c]
            for label, resp in curves.items():
                k = _thin(resp.time.size)
                ax.plot(resp.time[k], resp.channel(out, inp)[k], lw=1.1, label=label)
            ax.set_title(f"{title}: {_NAMES.get(out, out)}", fontsize="small")
            ax.set_ylabel(ylabel, fontsize="small")
            ax.grid(True, alpha=0.3)
        if len(curves) > 1 and list(curves) != named:
            axes[r, 0].legend(fontsize="x-small", loc=legend)
            named = list(curves)
    time_axes(axes)


def energy_panels(fig: Any, curves: dict[str, SummaryResult], what: str, log: bool, runs: int) -> None:
    """Mean cumulative energy with its 95 % band (top) and the band's half-width relative to the mean (bottom).

    Parameters
    ----------
    fig : matplotlib Figure
    curves : dict
        Label -> SummaryResult with an energy trace.
    what : str
        What the energy is (axis label).
    log : bool
        Logarithmic energy axis.
    runs : int
        Runs per curve (for the title).
    """
    ax1, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for lab, res in curves.items():
        mean, lo, hi = res.energy_band()
        t = res.energy_time
        k = 1 if log else 0  # E(0) = 0 has no place on a logarithmic axis
        ax1.plot(t[k:], mean[k:], lw=1.2, label=lab)
        ax1.fill_between(t[k:], lo[k:], hi[k:], alpha=0.3)
        with np.errstate(invalid="ignore", divide="ignore"):
            ax2.plot(t[1:], 100 * (hi - mean)[1:] / mean[1:], lw=1.0, label=lab)
    if log:
        ax1.set_yscale("log")
    ax1.set_ylabel(f"{what}\n(model units: %^2 s)", fontsize="small")
    ax1.set_title(f"mean of {runs} runs with its 95 % confidence band", fontsize="small")
    ax2.set_ylabel("95 % half-width / mean (%)", fontsize="small")
    ax2.set_title("relative width of the 95 % band", fontsize="small")
    time_axes(np.array([[ax1], [ax2]]), start=0.0)
    # Cumulative energies rise and the relative band narrows as time goes on: those corners stay empty.
    for ax, loc in ((ax1, "lower right"), (ax2, "upper right")):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="x-small", loc=loc)


def _relative_panels(fig: Any, data: ReproductionData) -> None:
    """Figure 8.2: the two energy measures for each n, as paired differences from the optimum."""
    E = data.energy
    le = [k for k in E.results if k.startswith("least effort")]
    axes = fig.subplots(2, 2, sharex=True)
    for row, (src, what) in enumerate(((E.results, "E_u = integral of u1^2 + u2^2"),
                                       (E.inner, "E_4.10 = integral of sum k^2 sum h^2 y^2"))):
        ref = src[le[0]]
        for i, lab in enumerate(le):
            res = src[lab]
            mean, lo, hi = res.energy_band()
            colour = f"C{i}"  # each n in the same colour in every panel
            short = lab.removeprefix("least effort, ")  # every curve is least effort (the titles say so)
            axes[row, 0].plot(res.energy_time, mean, lw=1.2, color=colour, label=short)
            axes[row, 0].fill_between(res.energy_time, lo, hi, color=colour, alpha=0.3)
            if lab == le[0]:
                continue
            d = res.energy_trace - ref.energy_trace
            m0 = ref.energy_trace.mean(axis=0)
            with np.errstate(invalid="ignore", divide="ignore"):
                rel = 100 * d.mean(axis=0) / m0
                half = 100 * 1.96 * d.std(axis=0, ddof=1) / np.sqrt(d.shape[0]) / m0
            axes[row, 1].plot(res.energy_time[1:], rel[1:], lw=1.2, color=colour, label=short)
            axes[row, 1].fill_between(res.energy_time[1:], (rel - half)[1:], (rel + half)[1:], color=colour,
                                      alpha=0.3)
        axes[row, 0].set_ylabel(f"{what}\n(%^2 s)", fontsize="x-small")
        axes[row, 1].set_ylabel("paired difference from the\noptimum, % of its mean (%)", fontsize="x-small")
        axes[row, 1].axhline(0.0, color="k", lw=0.8)
    for ax in axes.ravel():
        ax.grid(True, alpha=0.3)
    for ax in axes[:, 0]:
        ax.legend(fontsize="x-small", loc="upper left")  # the energies grow from the lower left corner
    for ax in axes[:, 1]:
        ax.legend(fontsize="x-small", loc="best")  # the differences lie where the noise puts them
    time_axes(axes, start=0.0)
    for row, name in enumerate(("E_u", "E_4.10")):
        axes[row, 0].set_title(f"{name} of least effort: mean of {E.runs} runs, 95 % band", fontsize="small")
        axes[row, 1].set_title(f"{name}: paired difference from the optimum n (same noise)", fontsize="small")


def _gershgorin(fig: Any, data: ReproductionData) -> None:
    gershgorin_panels(fig, data.arrays["reduced"], "g", "% per %",
                      [f"figure 6.{i}: g{i}{i} of the reduced G0 and its row bands" for i in (1, 2)])


def _dominance(fig: Any, data: ReproductionData) -> None:
    ax = fig.add_subplot()
    for key, ls in (("reduced", "-"), ("full", "--"), ("precompensated", ":")):
        arr = data.arrays[key]
        for i in range(2):
            ax.semilogx(arr.omega, arr.row_ratio[:, i], ls=ls, label=f"{arr.label}, row {i + 1}")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("frequency (rad/s)")
    ax.set_ylabel("row band radius / |g_ii| (dimensionless)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small", ncol=2)
    ax.set_title("row dominance ratio: diagonally dominant where below 1", fontsize="small")


def _effort_index(fig: Any, data: ReproductionData) -> None:
    axes = fig.subplots(1, 2)
    for ax, d, title in zip(axes, (data.cases.ch4, data.cases.ch5),
                            ("figure 4.7: before compensation (x = 0.1)", "figure 5.3: after (x = 6)"), strict=True):
        J = d.J
        assert isinstance(J, EffortIndex)  # the thesis wing is 2 x 2: J(n) is exact
        lo = min(J.minimisers.min(), -0.35) - 0.5
        hi = max(J.minimisers.max(), 0.6) + 0.5
        J.plot(ax=ax, n=np.linspace(lo, hi, 1201))
        ax.set_yscale("log")
        ax.set_xlabel("gain ratio n = k2 / k1 (dimensionless)")
        ax.set_ylabel("J(n) = (1 + n^2) |h|^2 (dimensionless)")
        ax.set_title(title, fontsize="small")  # one curve, named by the y label: no legend


def _output_panels(fig: Any, panels: Sequence[tuple[str, TimeResponse, str]], outputs: Sequence[str],
                   shape: tuple[int, int], legend: str) -> None:
    """One panel per (title, response, stepped input), one curve per output; the outputs have the same colours
    in every panel, so one legend (in the first) names them."""
    axes = fig.subplots(*shape, squeeze=False, sharex=True)
    for ax, (title, resp, inp) in zip(axes.ravel(), panels, strict=True):
        k = _thin(resp.time.size)
        for out in outputs:
            ax.plot(resp.time[k], resp.channel(out, inp)[k], lw=1.1, label=_NAMES.get(out, out))
        ax.set_title(title, fontsize="small")
        ax.set_ylabel(DEFLECTION, fontsize="small")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize="x-small", loc=legend)
    time_axes(axes)


def _open_loop(fig: Any, data: ReproductionData) -> None:
    panels = [(f"{kind} model, step on {inp}", data.open_loop[kind], inp) for kind in ("full", "reduced")
              for inp in ("f[0]", "f[1]")]
    _output_panels(fig, panels, ["q[0]", "q[1]"], (2, 2), "upper right")


def _uncompensated(fig: Any, data: ReproductionData) -> None:
    panels = [("figure 7.3: inner loop, unit step on rbar", data.ch4_inner, "rbar"),
              ("figure 7.4: dual loop with f = 0.5, unit step on r[0]", data.ch4_outer[0.5], "r[0]"),
              ("figure 7.5: dual loop with f = 0, unit step on r[0]", data.ch4_outer[0.0], "r[0]")]
    _output_panels(fig, panels, _Y, (3, 1), "lower right")


def _by_speed(resp: dict[float, TimeResponse], speeds: Sequence[float] = SPEEDS) -> dict[str, TimeResponse]:
    return {f"v = {v:g} m/s": resp[v] for v in speeds}


def _spec(key: str, title: str, draw: Callable[[Any], None], size: tuple[float, float]) -> FigureSpec:
    return FigureSpec(key, title, draw, size)


def thesis_figures(data: ReproductionData) -> dict[str, FigureSpec]:
    """Every figure of chapters 3-9, keyed by the thesis figures it reproduces."""
    d = data
    c = d.cases
    specs = [
        _spec("3.2-3.3", "Open-loop unit-step responses at v = 0, full model (eq. 3.9) and reduced model (eq. 3.10); "
              "also figures 7.1 and 7.2", lambda f: _open_loop(f, d), (9.0, 5.6)),
        _spec("4.5-4.6", "Inner-loop root locus of Delta0(s) + b0 (s + 0.1) = 0 (eq. 4.12) with the chosen gain, "
              "framed on the poles and the zero (left) and over all gains (right)",
              lambda f: root_locus_panels(f, c.ch4.root_locus, 0.456, "x = 0.1"), (9.5, 4.6)),
        _spec("4.7-5.3", "Performance index J(n) against the gain ratio n, before and after compensation",
              lambda f: _effort_index(f, d), (9.5, 3.8)),
        _spec("6.1-6.2", "Nyquist diagrams of g11 and g22 of the reduced G0 with their Gershgorin row bands "
              "(neither band covers the origin)", lambda f: _gershgorin(f, d), (9.5, 4.6)),
        _spec("6.x", "Row dominance ratio against frequency: reduced, full and precompensated G0",
              lambda f: _dominance(f, d), (7.0, 4.0)),
        _spec("7.3-7.5", "Uncompensated loops at v = 0: inner loop (step on rbar), dual loop with f = 0.5 and "
              "with f = 0 (step on r[0]); both edges in each panel", lambda f: _uncompensated(f, d), (9.0, 7.2)),
        _spec("7.6", "Compensated inner loop, unit step on rbar, at 0 to 20 m/s (figures 7.6a-e)",
              lambda f: step_panels(f, [("7.6a-e rbar step", _by_speed(d.ch5_inner), "rbar")], _Y,
                                    legend="lower right"), (9.0, 3.6)),
        _spec("7.7", "Compensated dual loop (f = 0.55), unit steps on the references at 0 to 20 m/s "
              "(figures 7.7a-j)", lambda f: step_panels(f, [
                  ("7.7a,c,e,g,i r[0] step", _by_speed(d.ch5_steps), "r[0]"),
                  ("7.7b,d,f,h,j r[1] step", _by_speed(d.ch5_steps), "r[1]")], _Y, legend="lower right"),
              (9.0, 6.2)),
        _spec("8.1", "Compensated dual loop, unit (1 %) steps on the output disturbances at 0 to 20 m/s "
              "(figures 8.1a-j)", lambda f: step_panels(f, [
                  ("8.1a,c,e,g,i delta[0] step", _by_speed(d.ch5_dist), "delta[0]"),
                  ("8.1b,d,f,h,j delta[1] step", _by_speed(d.ch5_dist), "delta[1]")], _Y, legend="upper right"),
              (9.0, 6.2)),
        _spec("8.2", "Control energy under random disturbances for the gain ratios of figure 8.2 and the optimum: "
              "both measures (rows), absolute (left) and as paired differences from the optimum (right)",
              lambda f: _relative_panels(f, d), (10.0, 6.4)),
        _spec("9.1-9.2", "Nyquist-array closed loop, unit step on r[0], at 0 and 20 m/s", lambda f: step_panels(
            f, [("9.1-9.2 r[0] step", _by_speed(d.na_steps, (0.0, 20.0)), "r[0]")], _Y, legend="upper right"),
              (9.0, 3.6)),
        _spec("9.3-9.4", "Nyquist-array closed loop, unit steps on the output disturbances at 0 and 20 m/s",
              lambda f: step_panels(f, [("9.3a/9.4a delta[0] step", _by_speed(d.na_dist, (0.0, 20.0)), "delta[0]"),
                                        ("9.3b/9.4b delta[1] step", _by_speed(d.na_dist, (0.0, 20.0)), "delta[1]")],
                                    _Y, legend="upper right"), (9.0, 6.2)),
        _spec("9.5", "Control energy E_u under random disturbances: Nyquist array against least effort (log scale), "
              "with the relative width of the 95 % bands", lambda f: energy_panels(
                  f, {k: d.energy.results[k] for k in ("Nyquist array",
                                                       next(iter(d.energy.results)))},
                  "E_u = integral of u1^2 + u2^2", True, d.energy.runs), (8.0, 5.6)),
    ]
    return {s.key: s for s in specs}


def tradeoff_figure(tradeoff: list[dict[str, float]], n_opt: float, minimisers: Sequence[float]) -> FigureSpec:
    """Energy against suppression across the outer gain f, and the inner-loop energy across n."""

    def draw(fig: Any) -> None:
        ax1, ax2 = fig.subplots(1, 2)
        pts = sorted([t for t in tradeoff if t["n"] == n_opt and t["stable"]], key=lambda t: t["f"])
        ax1.plot([t["suppression"] for t in pts], [t["energy"] for t in pts], "o-", ms=3)
        for t in pts[:: max(1, len(pts) // 5)]:
            ax1.annotate(f"f = {t['f']:g}", (t["suppression"], t["energy"]), fontsize="x-small",
                         textcoords="offset points", xytext=(4, -9))
        ax1.set_xlabel("mean steady-state suppression (%)")
        ax1.set_ylabel("mean E_u over 10 s (%^2 s)")
        ax1.set_yscale("log")
        ax1.set_title(f"what suppression costs: the outer gain f (n = {n_opt:.4f})", fontsize="small")
        for f in sorted({t["f"] for t in tradeoff if t["n"] != n_opt}):
            p2 = sorted([t for t in tradeoff if t["f"] == f and t["stable"] and t["n"] != n_opt],
                        key=lambda t: t["n"])
            ax2.plot([t["n"] for t in p2], [t["inner_energy"] for t in p2], "o-", ms=3, label=f"f = {f:g}")
        for m in minimisers:
            ax2.axvline(m, color="k", ls=":", lw=0.8)
        ax2.set_xlabel("gain ratio n (dimensionless; dotted: minimisers of J)")
        ax2.set_ylabel("mean E_4.10 over 10 s (%^2 s)")
        ax2.set_yscale("log")
        ax2.set_title("what n changes: the inner-loop energy", fontsize="small")
        for ax in (ax1, ax2):
            ax.grid(True, which="both", alpha=0.3)
        ax2.legend(fontsize="x-small", loc="upper right")  # the curves peak in the middle (a singular n)

    return FigureSpec("B.1", "Least effort at v = 0: control energy against disturbance suppression across the "
                      "outer gain f, and the inner-loop energy across the gain ratio n", draw, (10.0, 4.2))
