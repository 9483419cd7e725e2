"""Compute, from the model, every quantity the thesis prints, and compare.

:func:`computed_values` returns ``{key: value}`` for the keys of
:data:`wingrs.thesis.data.PRINTED`; :func:`verdict_table` pairs them with
the printed numbers and assigns each a verdict.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial

from ..errors import InputError
from ..lti import TransferMatrix
from ..model import WingModel
from .cases import CH4_B0, CH4_X, CH5_B0, CH5_F, CH5_N_PRINTED, CH5_SS, CH5_X, FILTER_COMPONENTS, NOTCH_POLES, wing
from .data import CAUSES, PRINTED, ROUNDINGS
from .printed import (
    ERRATUM,
    MISPRINT_EDITS,
    NOT_REPRODUCIBLE,
    REPRODUCED,
    TRUNCATE,
    UNEXPLAINED,
    Cause,
    Interval,
    PrintedValue,
    Rounding,
    agrees,
    digit_edits,
    format_like,
)

__all__ = ["computed_values", "verdict_table", "Verdict", "register"]

_GROUPS: list[Callable[[WingModel], dict[str, float]]] = []


def register(func: Callable[[WingModel], dict[str, float]]) -> Callable[[WingModel], dict[str, float]]:
    """Add a function computing a group of values to :func:`computed_values`."""
    _GROUPS.append(func)
    return func


@register
def _chapter3(model: WingModel) -> dict[str, float]:
    out: dict[str, float] = {"ch3/q max": 0.01 * 25.4, "ch3/f max": 100 * 4.4482216152605, "ch3/v max": 200 * 0.3048}
    T = model.determinant_table()  # T[i, j] multiplies s^i v^j
    names = {(4, 0): "s^4", (3, 0): "s^3", (2, 0): "s^2", (1, 0): "s^1", (0, 0): "s^0",
             (3, 1): "s^3 v", (2, 1): "s^2 v", (1, 1): "s v", (2, 2): "s^2 v^2",
             (1, 2): "s v^2", (0, 2): "v^2", (1, 3): "s v^3"}
    for (i, j), name in names.items():
        out[f"eq3.7/{name}"] = float(T[i, j])
    full = model.numerator(0.0)  # highest power first, degree 2
    for i in range(2):
        for j in range(2):
            for p in range(3):
                out[f"eq3.9/num{i + 1}{j + 1}/s^{p}"] = float(full[i, j, 2 - p])
    red = model.numerator(0.0, reduced=True)
    for i in range(2):
        for j in range(2):
            for p in range(2):
                out[f"eq3.10/num{i + 1}{j + 1}/s^{p}"] = float(red[i, j, 1 - p])
    out["eq3.9/delta/s^0"] = float(model.determinant(0.0)[-1])
    poles = model.poles(0.0)
    upper = sorted((p for p in poles if p.imag > 0), key=lambda p: abs(p.real))
    if model.size != 2 or len(upper) != 2:
        raise InputError("the thesis checks apply to a 2 x 2 wing with two oscillatory pole pairs at v = 0, "
                         f"like the thesis wing; this model has m = {model.size} and {len(upper)} pairs")
    slow, fast = upper[0], upper[1]
    out.update({"ch5/poles/slow/real": slow.real, "ch5/poles/slow/imag": slow.imag,
                "ch5/poles/fast/real": fast.real, "ch5/poles/fast/imag": fast.imag})
    d0 = model.determinant(0.0)
    out["eq4.12/gain"] = float(1.0 / d0[0])
    for name, p in (("slow", slow), ("fast", fast)):
        out[f"eq4.12/{name}/b1"] = float(-2 * p.real)
        out[f"eq4.12/{name}/b0"] = float(abs(p) ** 2)
    for v in (5, 10, 15, 20):
        d = model.determinant(float(v))
        for p in range(5):
            out[f"table2/v={v}/delta/s^{p}"] = float(d[4 - p])
        n = model.numerator(float(v), reduced=True)
        for i in range(2):
            for j in range(2):
                for p in range(2):
                    out[f"table2/v={v}/num{i + 1}{j + 1}/s^{p}"] = float(n[i, j, 1 - p])
    return out


def _desc(p: Polynomial) -> np.ndarray:  # numpy Polynomial -> highest power first
    return np.asarray(p.coef[::-1])


def _nearest_root(roots: np.ndarray) -> Callable[[complex], complex]:
    """The root nearest to a printed value (to pair printed and computed roots)."""
    return lambda z: complex(roots[np.argmin(np.abs(roots - z))])


@register
def _chapter4(model: WingModel) -> dict[str, float]:
    from ..design import effort_index, gain_for_damping, inner_gains, outer_gain

    out: dict[str, float] = {}
    G0 = model.transfer_matrix(0.0, reduced=True)
    lead = G0.den[0]
    b_zeta = gain_for_damping(G0.den, CH4_X, 0.456)
    out["ch4/b0"] = b_zeta / lead
    out["ch4/0.0575875"] = 1.0 / lead
    cl = np.roots(np.polyadd(G0.den, b_zeta * np.array([1.0, CH4_X])))
    s0 = cl[np.argmin(np.abs(-cl.real / np.abs(cl) - 0.456) + 1e3 * (cl.imag <= 0))]
    ol = np.roots(G0.den)
    slow = ol[np.argmin(np.abs(ol.real))]
    fast = ol[np.argmax(np.abs(ol.real))]
    for name, p in (("fast+", complex(fast.real, abs(fast.imag))), ("fast-", complex(fast.real, -abs(fast.imag))),
                    ("slow+", complex(slow.real, abs(slow.imag))), ("slow-", complex(slow.real, -abs(slow.imag)))):
        out[f"ch4/dist/pole {name}"] = abs(s0 - p)
    out["ch4/dist/zero"] = abs(s0 + CH4_X)
    J = effort_index(G0, CH4_X, CH4_B0)
    det = _desc(J.det)
    for p, v in zip((2, 1, 0), det, strict=True):
        out[f"eq4.13/detQ/n^{p}"] = float(v)
    adjb = _desc(J.numerator // np.polynomial.Polynomial([1.0, 0.0, 1.0])) / (CH4_B0**2 * 1e6)
    for p, v in zip((2, 1, 0), adjb, strict=True):
        out[f"eq4.14/adjQb/n^{p}"] = float(v)
    num = _desc(J.numerator) / (CH4_B0**2 * 1e6)
    den = _desc(J.denominator) / 1e8
    for p in range(5):
        out[f"eq4.14/Jnum/n^{p}"] = float(num[4 - p])
        out[f"eq4.14/Jden/n^{p}"] = float(den[4 - p])
    out["eq4.14/J scale"] = float(J(0.3) / (np.polyval(num, 0.3) / np.polyval(den, 0.3)))
    dnum = _desc(J.derivative_numerator) / (CH4_B0**2 * 1e6 * 1e8)  # degree 6
    for p in range(6):
        out[f"eq4.14/dJ/n^{p}"] = float(dnum[6 - p])
    roots = J.derivative_numerator.roots()
    nearest = _nearest_root(roots)
    out["eq4.14/roots/4.2777"] = nearest(4.2777).real
    out["eq4.14/roots/-0.5956"] = nearest(-0.5956 + 0.5691j).real
    out["eq4.14/roots/0.5691"] = abs(nearest(-0.5956 + 0.5691j).imag)
    out["eq4.14/roots/-0.3814"] = nearest(-0.3814).real
    out["ch4/n_opt"] = J.n_opt
    k = np.array([1.0, J.n_opt])
    h = inner_gains(G0, k, CH4_X, CH4_B0)
    out["eq4.16/h1"], out["eq4.16/h2"] = h / CH4_B0
    kh = np.outer(k, h) / CH4_B0
    out["ch4/kh/21"], out["ch4/kh/22"] = kh[1, 0], kh[1, 1]
    Ginv = np.linalg.inv(G0.dcgain())
    out["ch4/G0inv/11"], out["ch4/G0inv/12"], out["ch4/G0inv/22"] = Ginv[0, 0], Ginv[0, 1], Ginv[1, 1]
    for f, eq in ((0.0, "4.17"), (0.5, "4.18")):
        P = outer_gain(G0.dcgain(), k, h, 0.1 * np.eye(2), f)
        for i in range(2):
            for j in range(2):
                out[f"eq{eq}/P{i + 1}{j + 1}"] = float(P[i, j])
    return out


@register
def _chapter5(model: WingModel) -> dict[str, float]:
    from ..design import compensated_plant, effort_index, notch_compensator

    out: dict[str, float] = {}
    notch = notch_compensator(model, 0.0, poles=NOTCH_POLES)
    out.update({"eq5.1/b1": notch.b1, "eq5.1/b2": notch.b2, "eq5.1/a1": notch.a1, "eq5.1/a2": notch.a2})
    G = compensated_plant(model.transfer_matrix(0.0, reduced=True), notch)
    for i, j in ((1, 1), (1, 2), (2, 2)):
        s1, s0 = G.num[i - 1, j - 1]
        out[f"eq5.5/num{i}{j}/s^0"] = float(s0)
        out[f"eq5.5/num{i}{j}/ratio"] = float(s1 / s0)
    q, _ = np.polydiv(G.den, notch.compensator.den)
    out["eq5.5/den/b1"], out["eq5.5/den/b0"] = float(q[1]), float(q[2])
    out["ch5/Q/s1/11"], out["ch5/Q/s1/22"] = float(G.num[0, 0, 0]), float(G.num[1, 1, 0])
    J = effort_index(G, CH5_X, CH5_B0)
    for p, v in zip((2, 1, 0), _desc(J.det), strict=True):
        out[f"ch5/detQ/n^{p}"] = float(v)
    num = _desc(J.numerator) / 1e4
    den = _desc(J.denominator) / 1e3
    for p in range(5):
        out[f"eq5.7/Jnum/n^{p}"] = float(num[4 - p])
        out[f"eq5.7/Jden/n^{p}"] = float(den[4 - p])
    dnum = _desc(J.derivative_numerator) / 1e7
    for p in range(7):
        out[f"ch5/dJ/n^{p}"] = float(dnum[6 - p])
    roots = J.derivative_numerator.roots()
    nearest = _nearest_root(roots)
    out["ch5/roots/4.7406"] = nearest(4.7406).real
    out["ch5/roots/-1.2184"] = nearest(-1.2184).real
    out["ch5/roots/-0.2411"] = nearest(-0.2411 + 0.7622j).real
    out["ch5/roots/0.7622"] = abs(nearest(-0.2411 + 0.7622j).imag)
    out["ch5/roots/-0.3527"] = nearest(-0.3527).real
    out["ch5/n_opt"] = J.n_opt
    out.update(_chapter5_outer(G))
    return out


def _chapter5_outer(G: TransferMatrix) -> dict[str, float]:
    """Section 5.1 downstream of n, at the printed n, to isolate each step's slips."""
    from ..design import conventional_gains, inner_gains, outer_gain

    out: dict[str, float] = {}
    k = np.array([1.0, CH5_N_PRINTED])
    h = inner_gains(G, k, CH5_X, CH5_B0)
    out["eq5.8/h1"], out["eq5.8/h2"] = h
    Ginv = np.linalg.inv(G.dcgain())
    out["ch5/G0inv/11"], out["ch5/G0inv/12"], out["ch5/G0inv/22"] = Ginv[0, 0], Ginv[0, 1], Ginv[1, 1]
    kh = np.outer(k, h)
    out["ch5/kh/21"], out["ch5/kh/22"] = kh[1, 0], kh[1, 1]
    M = Ginv + kh
    for i in range(2):
        for j in range(2):
            out[f"eq5.9/M{i + 1}{j + 1}"] = float(M[i, j])
    # det(I - f Ss) and Ss adj(I - f Ss) as polynomials in f (exact by interpolation at f = 0, 1, 2).
    fs = np.array([0.0, 1.0, 2.0])
    dets = [np.linalg.det(np.eye(2) - f * CH5_SS) for f in fs]
    out["eq5.9/den f^2"] = float(np.polyfit(fs, dets, 2)[0])
    diag = [(CH5_SS @ (np.linalg.det(np.eye(2) - f * CH5_SS) * np.linalg.inv(np.eye(2) - f * CH5_SS)))[0, 0]
            for f in (0.1, 0.4, 0.7)]
    out["eq5.9/num f"] = float(np.polyfit([0.1, 0.4, 0.7], diag, 1)[0])
    P = outer_gain(G.dcgain(), k, h, CH5_SS, CH5_F)
    K, H = conventional_gains(P, k, h, CH5_F)
    for i in range(2):
        for j in range(2):
            ij = f"{i + 1}{j + 1}"
            out[f"eq5.10/P{ij}"] = float(P[i, j])
            out[f"eq5.11/P{ij}"] = float(P[i, j] / 100)
            out[f"eq5.14/H{ij}"] = float(H[i, j])
            out[f"eq5.16/H{ij}"] = float(100 * H[i, j])
            out[f"eq5.13/K{ij}"] = float(K[i, j])
            out[f"eq5.15/K{ij}"] = float(K[i, j] / 100)
    out["eq5.12/f"] = 100 * CH5_F
    return out


@register
def _table1(model: WingModel) -> dict[str, float]:
    from ..design import synthesize_filter

    f = synthesize_filter(b1=0.895, b2=161.5, a1=25.5, a2=162.5, **FILTER_COMPONENTS)
    return {f"table1/{k}": f.R[k] / 1e3 for k in ("R1", "R3", "R4", "R8")}


@register
def _chapters6to9(model: WingModel) -> dict[str, float]:
    from ..simulate import Step, simulate
    from .cases import chapter4_design, chapter5_design, nyquist_array_design

    out: dict[str, float] = {}
    na = nyquist_array_design(model=model)
    out["eq6.2/G0inv/11"], out["eq6.2/G0inv/12"], out["eq6.2/G0inv/22"] = na.Kp[0, 0], na.Kp[0, 1], na.Kp[1, 1]
    out["eq6.3/k"] = float(na.prefilter[0])
    both = simulate(model.state_space(0.0), t_end=5.0, dt=1e-3, steps=[Step(0), Step(1)]).y
    out["ch7/open peak q1"], out["ch7/open peak q2"] = np.abs(both).max(axis=1)
    ch4 = chapter4_design(0.0, model=model)
    inner = simulate(ch4.closed_loop(0.0, reduced=True, structure="inner"), t_end=2.0, dt=1e-3, steps=[Step("rbar")],
                     output_indices=["y[0]", "y[1]"]).y
    out["ch7/inner peak q1"], out["ch7/inner peak q2"] = np.abs(inner).max(axis=1)
    ch5 = chapter5_design(model=model)
    out["ch8/suppression v=0"] = float(ch5.closed_loop(0.0, reduced=True).suppression().min())
    out["ch8/suppression v=20"] = float(ch5.closed_loop(20.0, reduced=True).suppression()[0])
    out["ch9/suppression"] = float(na.closed_loop(0.0, reduced=True).suppression().min())
    return out


@dataclass(frozen=True)
class Verdict:
    """A printed value beside the computed one, and what explains any difference.

    Attributes
    ----------
    printed : PrintedValue
        The thesis entry.
    computed : float
        The value computed from the model.
    exact_agrees : bool
        ``computed`` gives the printed digits (within half a unit of the last one).
    rounded : float, Interval or None
        The value the entry's rounded input gives (``None`` without a rounding).
    from_cause : float, Interval or None
        The value the entry's cause gives (``None`` if the cause cannot be computed).
    cause_agrees : bool
        The cause reproduces the printed digits (for a misprint: the value the thesis computed
        with differs from the printed one in at most two digits).
    verdict : str
        ``"reproduced"``, ``"erratum"``, ``"not reproducible"`` or ``"unexplained"`` (a
        disagreement whose recorded cause does not give the printed number).
    """

    printed: PrintedValue
    computed: float
    exact_agrees: bool
    rounded: float | Interval | None
    from_cause: float | Interval | None
    cause_agrees: bool
    verdict: str

    @property
    def consistent(self) -> bool:
        """The computed verdict is the one the table declares."""
        return self.verdict == self.printed.expect

    @property
    def difference(self) -> float:
        """``computed - printed``."""
        return self.computed - self.printed.printed

    @property
    def rel_diff(self) -> float:
        """``|computed - printed| / |printed|`` (the absolute difference if the printed value is 0)."""
        p = self.printed.printed
        return abs(self.difference) / abs(p) if p != 0 else abs(self.difference)

    @property
    def allowance(self) -> float:
        """How far the rounded input moves the computed value (0 without a rounding)."""
        r = self.rounded
        if r is None:
            return 0.0
        if isinstance(r, Interval):
            return max(0.0, r.low - self.computed, self.computed - r.high, 0.5 * (r.high - r.low))
        return abs(self.computed - r)

    @property
    def cause(self) -> Cause | None:
        """The recorded cause (errata and non-reproducible values)."""
        return CAUSES.get(self.printed.cause)

    @property
    def rounding(self) -> Rounding | None:
        """The recorded rounded input."""
        return ROUNDINGS.get(self.printed.rounding)


def _cause_agrees(p: PrintedValue, value: float | Interval | None) -> bool:
    cause = CAUSES.get(p.cause)
    if cause is None or value is None:
        return False
    if cause.kind == "misprint":
        if isinstance(value, Interval) or agrees(value, p.text):
            return False
        return digit_edits(format_like(value, p.text), p.text) <= MISPRINT_EDITS
    if cause.kind == "truncated":
        return not agrees(value, p.text) and agrees(value, p.text, TRUNCATE)
    return agrees(value, p.text, p.rule)


def _verdict(p: PrintedValue, computed: float, rounded: float | Interval | None,
             from_cause: float | Interval | None) -> Verdict:
    exact = agrees(computed, p.text)
    by_cause = _cause_agrees(p, from_cause)
    if exact or (rounded is not None and agrees(rounded, p.text)):
        verdict = REPRODUCED
    elif p.expect == ERRATUM and by_cause:
        verdict = ERRATUM
    elif p.expect == NOT_REPRODUCIBLE:
        verdict = NOT_REPRODUCIBLE
    else:
        verdict = UNEXPLAINED
    return Verdict(p, computed, exact, rounded, from_cause, by_cause, verdict)


def verdict_table(model: WingModel | None = None,
                  values: dict[str, float] | None = None) -> list[Verdict]:
    """Compare every printed value with the model, its rounded inputs and its causes.

    Parameters
    ----------
    model : WingModel, optional
        The model (default: :func:`wingrs.thesis.wing`).
    values : dict, optional
        Precomputed values (default: :func:`computed_values`).

    Returns
    -------
    list of Verdict
        In thesis order.
    """
    from .errata import cause_values, rounded_values

    model = model if model is not None else wing()
    vals = values if values is not None else computed_values(model)
    missing = [p.key for p in PRINTED if p.key not in vals]
    if missing:
        raise InputError(f"no computed value for the printed value {missing[0]!r}")
    causes = cause_values(model, vals)
    roundings = rounded_values(model, vals)
    rows = []
    for p in PRINTED:
        rounded = roundings.get(p.rounding, {}).get(p.key) if p.rounding else None
        from_cause = causes.get(p.cause, {}).get(p.key) if p.cause else None
        rows.append(_verdict(p, float(vals[p.key]), rounded, from_cause))
    return rows


def computed_values(model: WingModel | None = None) -> dict[str, float]:
    """Every computed value, keyed like :data:`~wingrs.thesis.data.PRINTED`."""
    model = model if model is not None else wing()
    out: dict[str, float] = {}
    for g in _GROUPS:
        out.update(g(model))
    return out
