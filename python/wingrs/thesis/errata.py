"""Each erratum's cause and each rounded input, recomputed on the numbers they explain.

Holds: :func:`cause_values` (for every cause of :data:`~wingrs.thesis.data.CAUSES` that
can be computed, the value it gives for each number it explains) and
:func:`rounded_values` (for every rounding of :data:`~wingrs.thesis.data.ROUNDINGS`,
the value the rounded input gives). Both take the model and read the printed values
they need from :data:`~wingrs.thesis.data.PRINTED`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.polynomial import Polynomial

from ..model import WingModel
from .cases import CH4_X, CH5_F, CH5_N_PRINTED, CH5_SS, CH5_X, FILTER_COMPONENTS, NA_GAINS
from .data import FRAZER_MATRICES, printed_by_key
from .printed import Interval, parse_printed

__all__ = ["cause_values", "rounded_values", "round_like"]

Values = dict[str, "float | Interval"]
#: A cause or rounding: (model, the exact computed values) -> {printed key: value}.
_Func = Callable[[WingModel, dict[str, float]], Values]
_CAUSE_FUNCS: dict[str, _Func] = {}
_ROUNDING_FUNCS: dict[str, _Func] = {}


def _cause(key: str) -> Callable[[_Func], _Func]:
    def deco(func: _Func) -> _Func:
        _CAUSE_FUNCS[key] = func
        return func

    return deco


def _rounding(key: str) -> Callable[[_Func], _Func]:
    def deco(func: _Func) -> _Func:
        _ROUNDING_FUNCS[key] = func
        return func

    return deco


def _p(key: str) -> float:
    """A printed value."""
    return printed_by_key()[key].printed


def round_like(value: float, text: str) -> float:
    """``value`` rounded to the last printed digit of ``text``.

    Parameters
    ----------
    value : float
        A computed value.
    text : str
        A printed number whose precision to use.

    Returns
    -------
    float
    """
    _, unit = parse_printed(text)
    return float(np.round(value / unit) * unit)


def _text(key: str) -> str:
    return printed_by_key()[key].text


def _nearest(roots: np.ndarray, z: complex) -> complex:
    return complex(roots[np.argmin(np.abs(roots - z))])


def _desc(p: Polynomial) -> np.ndarray:
    return np.asarray(p.coef[::-1])


def _derivative_numerator(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """``N' D - N D'`` of ``N / D`` (highest power first)."""
    return np.polysub(np.polymul(np.polyder(num), den), np.polymul(num, np.polyder(den)))


# ---- chapter 3 -----------------------------------------------------------------------------------------------


def _slipped(b12: float) -> np.ndarray:
    mats = {k: v.copy() for k, v in FRAZER_MATRICES.items()}
    mats["B"][0, 1] = b12
    return WingModel(**mats).determinant_table()


@_cause("Delta0 misprint")
def _delta0_misprint(model: WingModel, exact: dict[str, float]) -> Values:
    used = round_like(float(model.determinant(0.0)[-1]), _text("eq3.7/s^0"))
    return {"eq3.7/s^0": used, "eq3.9/delta/s^0": used}


@_cause("B12 slip")
def _b12(model: WingModel, exact: dict[str, float]) -> Values:
    T = _slipped(0.8077)
    return {"eq3.7/s^3 v": float(T[3, 1]), "eq3.7/s^2 v": float(T[2, 1]), "eq3.7/s v": float(T[1, 1])}


@_cause("v^3 sign")
def _v3(model: WingModel, exact: dict[str, float]) -> Values:
    return {"eq3.7/s v^3": -float(_slipped(0.8077)[1, 3])}


#: Equation 3.7's printed terms of each power of s, with their power of v.
_TERMS_37 = {4: (("s^4", 0),), 3: (("s^3", 0), ("s^3 v", 1)), 2: (("s^2", 0), ("s^2 v", 1), ("s^2 v^2", 2)),
             1: (("s^1", 0), ("s v", 1), ("s v^2", 2), ("s v^3", 3))}


def _delta_from_37(v: float, power: int) -> float:
    """A Delta(s, v) coefficient from equation 3.7's printed coefficients."""
    return sum(_p(f"eq3.7/{name}") * v**k for name, k in _TERMS_37[power])


@_cause("Table 2 from eq. 3.7")
def _table2_37(model: WingModel, exact: dict[str, float]) -> Values:
    return {f"table2/v={v}/delta/s^{p}": _delta_from_37(float(v), p) for v in (5, 10, 15, 20) for p in (3, 2, 1)}


@_cause("Table 2 constant at v = 5")
def _table2_v5(model: WingModel, exact: dict[str, float]) -> Values:
    return {"table2/v=5/delta/s^0": _p("eq3.7/s^0")}


def _slipped_21(model: WingModel, v: float) -> float:
    return float(-model.A2[1, 0] + model.C[1, 0] * v * v)


@_cause("(2,1) numerator sign")
def _adj21(model: WingModel, exact: dict[str, float]) -> Values:
    return {f"table2/v={v}/num21/s^0": _slipped_21(model, v) for v in (5, 10, 15)}


@_cause("(2,1) numerator sign, misprint")
def _adj21_misprint(model: WingModel, exact: dict[str, float]) -> Values:
    return {"table2/v=20/num21/s^0": _slipped_21(model, 20.0)}


# ---- chapter 4 -----------------------------------------------------------------------------------------------


@_cause("adj Q b misprint")
def _adjqb(model: WingModel, exact: dict[str, float]) -> Values:
    return {"eq4.14/adjQb/n^1": exact["eq4.14/adjQb/n^1"]}


@_cause("J scale")
def _jscale(model: WingModel, exact: dict[str, float]) -> Values:
    from .cases import CH4_B0

    return {"eq4.14/J scale": exact["eq4.14/J scale"] / (CH4_B0**2 / 100)}


def _printed_j(eq: str) -> tuple[np.ndarray, np.ndarray]:
    """J(n)'s numerator and denominator as printed in ``eq`` (highest power first)."""
    return tuple(np.array([_p(f"{eq}/J{part}/n^{p}") for p in (4, 3, 2, 1, 0)]) for part in ("num", "den"))  # type: ignore[return-value]


def _printed_j4() -> tuple[np.ndarray, np.ndarray]:
    return _printed_j("eq4.14")


@_cause("dJ/dn of section 4.2")
def _dj4(model: WingModel, exact: dict[str, float]) -> Values:
    d = _derivative_numerator(*_printed_j4())  # degree 6 (its n^7 and n^8 terms cancel)
    d = d[-7:]
    return {"eq4.14/dJ/n^5": float(d[0]), "eq4.14/dJ/n^4": float(d[1])}


@_rounding("J4")
def _j4(model: WingModel, exact: dict[str, float]) -> Values:
    d = _derivative_numerator(*_printed_j4())[-7:]
    return {f"eq4.14/dJ/n^{p}": float(d[6 - p]) for p in (3, 2, 1, 0)}


@_cause("roots of the printed quintic")
def _roots4(model: WingModel, exact: dict[str, float]) -> Values:
    quintic = np.array([_p(f"eq4.14/dJ/n^{p}") for p in (5, 4, 3, 2, 1, 0)])
    r = np.roots(quintic)
    z = _nearest(r, -0.5956 + 0.5691j)
    return {"eq4.14/roots/4.2777": _nearest(r, 4.2777).real, "eq4.14/roots/-0.5956": z.real,
            "eq4.14/roots/0.5691": abs(z.imag), "eq4.14/roots/-0.3814": _nearest(r, -0.3814).real}


@_cause("k x h of section 4.2")
def _kh4(model: WingModel, exact: dict[str, float]) -> Values:
    n = _p("ch4/n_opt")
    return {"ch4/kh/21": n * _p("eq4.16/h1"), "ch4/kh/22": n * _p("eq4.16/h2")}


def _b0_printed() -> float:
    """b0 as equation 4.16 writes it: 1.0969e4 / 0.057587."""
    return _p("ch4/b0") / _p("eq4.12/gain")


def _p417(model: WingModel, plus_21: bool) -> np.ndarray:
    kh = np.array([[_p("eq4.16/h1"), _p("eq4.16/h2")], [_p("ch4/kh/21"), _p("ch4/kh/22")]]) * _b0_printed()
    Ginv = np.array(model.A2, dtype=float)
    if plus_21:
        Ginv[1, 0] = -Ginv[1, 0]
    return (Ginv + kh) * 0.1


@_cause("P of eq. 4.17")
def _p417_main(model: WingModel, exact: dict[str, float]) -> Values:
    P = _p417(model, plus_21=False)
    return {"eq4.17/P11": float(P[0, 0]), "eq4.17/P12": float(P[0, 1]), "eq4.17/P22": float(P[1, 1])}


@_cause("P of eq. 4.17, (2,1)")
def _p417_21(model: WingModel, exact: dict[str, float]) -> Values:
    return {"eq4.17/P21": float(_p417(model, plus_21=True)[1, 0])}


@_cause("P of eq. 4.18")
def _p418(model: WingModel, exact: dict[str, float]) -> Values:
    return {f"eq4.18/P{ij}": 2 * _p(f"eq4.17/P{ij}") for ij in ("11", "12", "21", "22")}


@_cause("0.0575875 misprint")
def _gain_misprint(model: WingModel, exact: dict[str, float]) -> Values:
    return {"ch4/0.0575875": round_like(1.0 / _p("eq3.7/s^4"), _text("ch4/0.0575875"))}


@_rounding("det A0")
def _det_a0(model: WingModel, exact: dict[str, float]) -> Values:
    det = round_like(float(model.determinant(0.0)[0]), _text("eq3.7/s^4"))
    return {"eq4.12/gain": 1.0 / det}


def _delta0_rounded(model: WingModel) -> np.ndarray:
    d = model.determinant(0.0)
    texts = [_text(f"eq3.7/s^{p}") for p in (4, 3, 2, 1, 0)]
    return np.array([round_like(float(c), t) for c, t in zip(d, texts, strict=True)])


@_rounding("Delta0")
def _delta0(model: WingModel, exact: dict[str, float]) -> Values:
    den = _delta0_rounded(model)
    r = np.roots(den)
    upper = sorted((p for p in r if p.imag > 0), key=lambda p: abs(p.real))
    slow, fast = upper[0], upper[1]
    out: Values = {"ch5/poles/slow/real": slow.real, "ch5/poles/slow/imag": slow.imag,
                   "ch5/poles/fast/real": fast.real, "ch5/poles/fast/imag": fast.imag}
    for name, p in (("slow", slow), ("fast", fast)):
        out[f"eq4.12/{name}/b1"] = float(-2 * p.real)
        out[f"eq4.12/{name}/b0"] = float(abs(p) ** 2)
    exact0 = float(model.determinant(0.0)[-1])
    for v in (10, 15, 20):
        out[f"table2/v={v}/delta/s^0"] = float(model.determinant(float(v))[-1]) - exact0 + den[-1]
    return out


@_rounding("zeta")
def _zeta(model: WingModel, exact: dict[str, float]) -> Values:
    from scipy.optimize import brentq

    den = model.transfer_matrix(0.0, reduced=True).den
    z, unit = parse_printed("0.456")
    b = exact["ch4/b0"] * den[0]  # the gain of damping 0.456 (checks.py, gain_for_damping)
    point = _branch_point(den, b, z)

    def damping_at(g: float, target: float) -> float:
        r = np.roots(np.polyadd(den, g * np.array([1.0, CH4_X])))
        p = r[np.argmin(np.abs(r - point))]
        return float(-p.real / abs(p) - target)

    # Along the branch through that point, the gains of the damping ratios that round to 0.456.
    g = sorted(brentq(damping_at, 0.8 * b, 1.2 * b, args=(zz,), xtol=1e-9 * b) / den[0]
               for zz in (z - unit / 2, z + unit / 2))
    return {"ch4/b0": Interval(g[0], g[1])}


def _branch_point(den: np.ndarray, b: float, zeta: float) -> complex:
    r = np.roots(np.polyadd(den, b * np.array([1.0, CH4_X])))
    upper = r[r.imag > 0]
    return complex(upper[np.argmin(np.abs(-upper.real / np.abs(upper) - zeta))])


# ---- chapter 5 -----------------------------------------------------------------------------------------------


@_rounding("gain")
def _gain(model: WingModel, exact: dict[str, float]) -> Values:
    g = _p("eq4.12/gain")
    N = model.numerator(0.0, reduced=True)[:, :, 1]
    return {"eq5.5/num11/s^0": g * N[0, 0], "eq5.5/num12/s^0": g * N[0, 1], "eq5.5/num22/s^0": g * N[1, 1]}


@_cause("(2,2) ratio factor 10")
def _ratio22(model: WingModel, exact: dict[str, float]) -> Values:
    return {"eq5.5/num22/ratio": 10 * exact["eq5.5/num22/ratio"]}


def _q5_printed(h2_slip: float = 0.0) -> dict[str, Polynomial]:
    """Q(n) of section 5.1 from its printed entries, det Q and adj Q [x; 1] (ascending polynomials)."""
    a11, a12, a22 = _p("eq5.5/num11/s^0"), _p("eq5.5/num12/s^0"), _p("eq5.5/num22/s^0")
    s11, s22 = _p("ch5/Q/s1/11"), _p("ch5/Q/s1/22")
    P = Polynomial
    q00, q01, q10, q11 = P([a11, a12]), P([a12, a22]), P([s11, s11]), P([s11, s22])
    x = CH5_X
    return {"det": q00 * q11 - q01 * q10, "h1": x * q11 - q01, "h2": q00 - x * q10 + h2_slip}


def _j57(h2_slip: float) -> tuple[Polynomial, Polynomial]:
    q = _q5_printed(h2_slip)
    num = Polynomial([1.0, 0.0, 1.0]) * (q["h1"] ** 2 + q["h2"] ** 2) / 1e4
    return num, q["det"] ** 2 / 1e3


@_rounding("Q5")
def _q5(model: WingModel, exact: dict[str, float]) -> Values:
    q = _q5_printed()
    num, den = _j57(0.0)
    out: Values = {f"ch5/detQ/n^{p}": float(q["det"].coef[p]) for p in (2, 1, 0)}
    out["eq5.7/Jnum/n^4"] = float(num.coef[4])
    out.update({f"eq5.7/Jden/n^{p}": float(den.coef[p]) for p in range(5)})
    n = CH5_N_PRINTED
    det = q["det"](n)
    out["eq5.8/h1"], out["eq5.8/h2"] = q["h1"](n) / det, q["h2"](n) / det
    return out


@_cause("J of eq. 5.7")
def _jnum57(model: WingModel, exact: dict[str, float]) -> Values:
    num, _ = _j57(3.0)
    return {f"eq5.7/Jnum/n^{p}": float(num.coef[p]) for p in (3, 2, 1, 0)}


def _printed_j5() -> tuple[np.ndarray, np.ndarray]:
    return _printed_j("eq5.7")


@_cause("dJ/dn of section 5.1")
def _dj5(model: WingModel, exact: dict[str, float]) -> Values:
    d = _derivative_numerator(*_printed_j5())
    d = d[-7:]
    out: Values = {f"ch5/dJ/n^{p}": float(d[6 - p]) for p in range(7)}
    r = np.roots(d)
    z = _nearest(r, -0.2411 + 0.7622j)
    out.update({"ch5/roots/4.7406": _nearest(r, 4.7406).real, "ch5/roots/-0.2411": z.real,
                "ch5/roots/0.7622": abs(z.imag)})
    return out


@_cause("n of section 5.1")
def _n5(model: WingModel, exact: dict[str, float]) -> Values:
    r = np.roots(_derivative_numerator(*_printed_j5()))
    real = r[np.abs(r.imag) < 1e-9].real
    return {"ch5/roots/-1.2184": float(real[np.argmin(np.abs(real + 1.2184))]),
            "ch5/n_opt": float(real[np.argmin(np.abs(real - 0.3521))])}


@_cause("k x h truncated")
def _kh21_5(model: WingModel, exact: dict[str, float]) -> Values:
    return {"ch5/kh/21": CH5_N_PRINTED * _p("eq5.8/h1")}


@_rounding("n and h5")
def _kh22_5(model: WingModel, exact: dict[str, float]) -> Values:
    return {"ch5/kh/22": CH5_N_PRINTED * _p("eq5.8/h2")}


def _printed_g0inv5() -> np.ndarray:
    return np.array([[_p("ch5/G0inv/11"), _p("ch5/G0inv/12")], [_p("ch5/G0inv/12"), _p("ch5/G0inv/22")]])


def _printed_kh5() -> np.ndarray:
    return np.array([[_p("eq5.8/h1"), _p("eq5.8/h2")], [_p("ch5/kh/21"), _p("ch5/kh/22")]])


@_cause("eq. 5.9 from G^-1(0)")
def _m59(model: WingModel, exact: dict[str, float]) -> Values:
    M = _printed_g0inv5() + _printed_kh5()
    return {f"eq5.9/M{i + 1}{j + 1}": float(M[i, j]) for i in range(2) for j in range(2)}


@_cause("eq. 5.9 denominator sign")
def _den59(model: WingModel, exact: dict[str, float]) -> Values:
    off = CH5_SS[0, 1]
    return {"eq5.9/den f^2": 1.0 + off * off}  # (1 - f)^2 + (0.1 f)^2


def _printed_p510() -> np.ndarray:
    return np.array([[_p(f"eq5.10/P{i}{j}") for j in (1, 2)] for i in (1, 2)])


@_cause("P / 100")
def _p511(model: WingModel, exact: dict[str, float]) -> Values:
    out: Values = {}
    for ij in ("11", "12", "21", "22"):
        out[f"eq5.11/P{ij}"] = _p(f"eq5.10/P{ij}") / 100
        out[f"eq5.15/K{ij}"] = _p(f"eq5.13/K{ij}") / 100
    return out


@_cause("H of eq. 5.14")
def _h514(model: WingModel, exact: dict[str, float]) -> Values:
    f = CH5_F
    H = np.linalg.solve(_printed_p510(), _printed_kh5()) + np.array([[0.0, f], [-f, 0.0]])
    return {f"eq5.14/H{i + 1}{j + 1}": float(H[i, j]) for i in range(2) for j in range(2)}


@_cause("100 H")
def _h516(model: WingModel, exact: dict[str, float]) -> Values:
    return {f"eq5.16/H{ij}": 100 * _p(f"eq5.14/H{ij}") for ij in ("11", "12", "21", "22")}


@_rounding("R8")
def _r3(model: WingModel, exact: dict[str, float]) -> Values:
    from ..design import synthesize_filter

    a1, b1 = _p("eq5.1/a1"), _p("eq5.1/b1")
    f = synthesize_filter(b1=b1, b2=_p("eq5.1/b2"), a1=a1, a2=_p("eq5.1/a2"), **FILTER_COMPONENTS)
    R8 = _p("table1/R8") * 1e3
    return {"table1/R3": f.R["R1"] * f.R["R7"] / (R8 * (1 - b1 / a1)) / 1e3}


# ---- chapters 8 and 9 ------------------------------------------------------------------------------------------


@_cause("printed gains simulated")
def _ch8_printed(model: WingModel, exact: dict[str, float]) -> Values:
    from ..closedloop import Compensator, close_loop, dual_loop

    notch = Compensator(np.array([1.0, _p("eq5.1/b1"), _p("eq5.1/b2")]),
                        np.array([1.0, _p("eq5.1/a1"), _p("eq5.1/a2")]))
    ctrl = dual_loop([1.0, CH5_N_PRINTED], [_p("eq5.8/h1"), _p("eq5.8/h2")], _printed_p510(), CH5_F)
    cl = close_loop(model.state_space(20.0, reduced=True), ctrl, compensator=notch)
    return {"ch8/suppression v=20": float(cl.suppression()[0])}


@_cause("loop gain read as suppression")
def _ch9(model: WingModel, exact: dict[str, float]) -> Values:
    return {"ch9/suppression": 100 * NA_GAINS[0]}


def cause_values(model: WingModel, exact: dict[str, float]) -> dict[str, Values]:
    """For each computable cause, the value it gives for every number it explains.

    Parameters
    ----------
    model : WingModel
        The wing (the thesis wing for the thesis's numbers).
    exact : dict
        The values computed from the model (:func:`wingrs.thesis.checks.computed_values`).

    Returns
    -------
    dict
        Cause key -> {printed key -> value}.
    """
    return {key: func(model, exact) for key, func in _CAUSE_FUNCS.items()}


def rounded_values(model: WingModel, exact: dict[str, float]) -> dict[str, Values]:
    """For each rounded input, the value it gives for every number computed from it.

    Parameters
    ----------
    model : WingModel
        The wing.
    exact : dict
        The values computed from the model.

    Returns
    -------
    dict
        Rounding key -> {printed key -> value}.
    """
    return {key: func(model, exact) for key, func in _ROUNDING_FUNCS.items()}
