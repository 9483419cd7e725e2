"""The thesis's data and printed numbers, with the verdict expected for each and the causes of its errata.

Holds: the matrices of equations 3.4 and 3.5 (the thesis wing), every number the
thesis prints that can be computed from them (:data:`PRINTED`, each with its printed
text), the causes of the errata (:data:`CAUSES`) and the rounded inputs the thesis
computes with (:data:`ROUNDINGS`). The computations live in
:mod:`~wingrs.thesis.checks` (from the model) and :mod:`~wingrs.thesis.errata`
(from each cause and each rounded input).

The rule, applied to every number: it is *reproduced* when the model gives it to
within half a unit of its last printed digit; or when an input the thesis rounded,
and prints rounded (a :class:`~wingrs.thesis.printed.Rounding`), gives it to that
precision (the allowance is the difference this rounding makes, and is reported). It
is an *erratum* when it is neither and its :class:`~wingrs.thesis.printed.Cause`,
recomputed, gives the printed digits. It is *not reproducible* when no computation
found gives it; the cause then says why. The tests recompute every cause on every
number it explains.
"""

from __future__ import annotations

import numpy as np

from .printed import (
    ERRATUM,
    NOT_REPRODUCIBLE,
    REPRODUCED,
    TRUNCATE,
    Cause,
    PrintedValue,
    Rounding,
)

__all__ = [
    "FRAZER_MATRICES",
    "PrintedValue",
    "PRINTED",
    "CAUSES",
    "ROUNDINGS",
    "printed_by_key",
    "REPRODUCED",
    "ERRATUM",
    "NOT_REPRODUCIBLE",
]

#: Equations 3.4 and 3.5: inertia, structural damping and stiffness,
#: aerodynamic damping and stiffness (scaled units; leading/trailing edge).
FRAZER_MATRICES: dict[str, np.ndarray] = {
    "A0": np.array([[5.443, 2.907], [2.907, 4.743]]),
    "A1": np.array([[29.0, -9.0], [-9.0, 9.0]]),
    "A2": np.array([[2502.7, -614.7], [-614.7, 1487.7]]),
    "B": np.array([[0.4466, 0.9076], [-0.3456, 0.8064]]),
    "C": np.array([[-0.633, 0.633], [-0.144, 0.144]]),
}

_ROUNDINGS = [
    Rounding("det A0", "det A0 = 17.3655 rounded to 17.365, as equation 3.7 prints it (1/17.365 = 0.057587, "
             "equation 4.12)."),
    Rounding("Delta0", "Delta0(s) with the coefficients equation 3.7 prints (17.365, 238.86, 2.372e4, 5.46e4) and "
             "det A2 = 3.34541e6 at the same four figures, 3.345e6 (printed as 3.456e6: see the erratum)."),
    Rounding("zeta", "The damping ratio 0.456 of the chosen root-locus point, printed to three decimals: any "
             "damping in [0.4555, 0.4565]."),
    Rounding("gain", "1/det A0 = 0.057587 as equation 4.12 prints it (the exact value is 0.0575854)."),
    Rounding("Q5", "Q(n) of section 5.1 with the entries it prints: 85.6722, 35.3987, 144.123 and 0.5183, 1.67 "
             "(0.057587 times the numerators of equation 3.10)."),
    Rounding("J4", "J(n) of section 4.2 with the coefficients it prints (6.6258, 4.894, 9.2131, ...; 0.2207, "
             "-1.9374, ...)."),
    Rounding("n and h5", "The gain ratio n = 0.3521 and the inner-loop gains h = [-1.6495, 1.9488] of equation "
             "5.8, as printed."),
    Rounding("R8", "R8 = 0.2501 kOhm as Table 1 prints it, with R3 taken from the b1 condition of equation 5.3."),
]
#: Rounded inputs the thesis computes with, by key.
ROUNDINGS: dict[str, Rounding] = {r.key: r for r in _ROUNDINGS}

_CAUSES = [
    Cause("Delta0 misprint", "misprint",
          "det A2 = 2502.7 x 1487.7 - 614.7^2 = 3.34541e6. The thesis computed with 3.345e6 (four figures): the "
          "poles it prints in chapter 5, the factors of equation 4.12 and its Table 2 constants at 10, 15 and "
          "20 m/s follow from 3.345e6 (see the reproduced rows that name this input). The printed 3.456e6 is a "
          "misprint of 3.345e6."),
    Cause("B12 slip", "slip",
          "Equation 3.7's velocity terms were expanded with B12 = 0.8077 in place of the 0.9076 of equation 3.5 "
          "(0.8076, the nearer slip, gives 31.563 for the printed 31.564; every other single-entry slip explains "
          "fewer of the printed coefficients). The s v coefficient, 2966.64 with the slip, is printed truncated."),
    Cause("v^3 sign", "slip",
          "The v^3 s coefficient is B11 C22 + C11 B22 - B12 C21 - C12 B21 = -0.0967; with the B12 slip of the "
          "other velocity terms it is -0.1111, and the printed +0.11 is that value with its sign lost."),
    Cause("Table 2 from eq. 3.7", "inherited",
          "Table 2's Delta(s) coefficients are equation 3.7 evaluated at the speed with its printed coefficients, "
          "which carry the B12 slip; the model gives the computed value."),
    Cause("Table 2 constant at v = 5", "inherited",
          "The constant was not updated for v = 5: it repeats the misprinted 3.456e6 of v = 0."),
    Cause("(2,1) numerator sign", "slip",
          "Equation 3.7 writes the (2,1) numerator constant as 614.7 - 0.144 v^2, but -(A2 + v^2 C)_21 = 614.7 + "
          "0.144 v^2 (C21 = -0.144); Table 2 evaluates the slipped form."),
    Cause("(2,1) numerator sign, misprint", "misprint",
          "The sign slip of the (2,1) numerator gives 614.7 - 0.144 x 400 = 557.1 at 20 m/s; the printed 577.1 "
          "misprints that value as well."),
    Cause("adj Q b misprint", "misprint",
          "A misprint: the expansion gives 4.894 (2 x 2499.8 x 613.8 + 2 x 613.8 x 1486.8 = 4.8939e6), the "
          "value the next line of the thesis, J's numerator, uses."),
    Cause("J scale", "slip",
          "The printed J(n) leaves out the constant factor b0^2 / 100 of equation 4.11 (it divides the numerator "
          "by 1e6 and the denominator by 1e8 and drops b0^2); the minimiser is unaffected."),
    Cause("dJ/dn of section 4.2", "slip",
          "The printed 'quintic' drops the n^4 term (96.21) of the derivative's numerator N'D - ND' of the "
          "printed J(n) and moves its two leading coefficients down one power: the printed n^5 and n^4 "
          "coefficients are the n^6 and n^5 coefficients of that derivative."),
    Cause("roots of the printed quintic", "inherited",
          "Roots of the mis-printed quintic of section 4.2. The derivative of J has roots 4.7416 and -0.3527 "
          "(poles of J, where det Q = 0) and the stationary points -1.1745, -0.2455 +- 0.7311i and 0.3298; the "
          "printed list also omits the minimiser 0.3298 it goes on to use."),
    Cause("h of eq. 4.16", "not reproducible",
          "Both printed entries are one common factor, 0.885, times the values Q(0.3298)^-1 [0.1; 1] gives "
          "(their ratio, the direction of h, is right), as a determinant 1.598e4 instead of det Q(0.3298) = "
          "1.4146e4 would give; no single slip in Q(n), n or x found reproduces them."),
    Cause("k x h of section 4.2", "inherited",
          "0.3298 times the printed h of equation 4.16: follows from that erroneous h."),
    Cause("P of eq. 4.17", "inherited",
          "Equation 4.3 with the printed k(0) x h(0) of section 4.2 (which carries the error of h of "
          "equation 4.16), b0 = 1.0969e4 / 0.057587 and Ss = 0.1 I."),
    Cause("P of eq. 4.17, (2,1)", "slip",
          "As the other entries of equation 4.17, and the (2,1) entry also takes +614.7 for G0^-1(0)_21, whose "
          "value is -614.7 (equation 3.10): (614.7 - 0.0297 b0) / 10 = -504.247, printed truncated."),
    Cause("P of eq. 4.18", "inherited", "Twice the printed equation 4.17 (1 / (1 - f) = 2 at f = 0.5)."),
    Cause("root-locus pick", "not reproducible",
          "Distances from the closed-loop point picked by eye on figure 4.6; the thesis does not print the "
          "point. The exact point of damping 0.456 gives the computed values, and no single point reproduces "
          "all five printed distances together (the best, near -5.84 + 11.40j, misses the two fast-pole "
          "distances by 6e-4)."),
    Cause("0.0575875 misprint", "misprint",
          "1/17.365 = 0.0575871 (equation 4.12 prints 0.057587); the printed 0.0575875 misprints its last digit."),
    Cause("(2,2) ratio factor 10", "slip",
          "1.67 / 144.123 = 0.0116: the printed 0.116 is ten times too large (a misplaced decimal point)."),
    Cause("J of eq. 5.7", "slip",
          "Equation 5.7's numerator is (1 + n^2) [(134.103 n + 32.2889)^2 + (32.2889 n + 85.5624)^2] / 1e4: "
          "h2's constant 85.6722 - 6 x 0.5183 = 82.5624 was taken as 85.5624 (a slip of 3). The n^2 "
          "coefficient this gives, 2.73897, is printed truncated."),
    Cause("dJ/dn of section 5.1", "inherited",
          "The derivative (and its roots) of the erroneous J(n) of equation 5.7, as printed."),
    Cause("n of section 5.1", "inherited",
          "Stationary point of the erroneous J(n) of equation 5.7. The correct J has minima at n = 0.34114 and "
          "n = -1.19914 with equal value (the numerator of G is symmetric, so (h, k) -> (k, h) maps designs "
          "onto designs with the same J); the smallest |n| is 0.34114."),
    Cause("G^-1(0) of section 5.1", "not reproducible",
          "The printed inverse is the inverse of the printed numerators of equation 5.5 times 193864.199, where "
          "G(0) has (162.5)(1193) = 193862.5; no rounded "
          "input found gives that factor."),
    Cause("k x h truncated", "truncated",
          "0.3521 x -1.6495 = -0.580789, printed with its digits cut (-0.58078) instead of rounded (-0.58079)."),
    Cause("eq. 5.9 from G^-1(0)", "inherited",
          "The printed G^-1(0) plus the printed k(0) x h(0) of section 5.1: inherits the unexplained error of "
          "that G^-1(0)."),
    Cause("eq. 5.9 denominator sign", "slip",
          "det(I - F Ss) = (1 - f)^2 - (0.1 f)^2 = 1 - 2f + 0.99 f^2 for F = f I and Ss = [[1, 0.1], [0.1, 1]]; "
          "the printed 1.01 f^2 adds the 0.01 f^2 term instead of subtracting it."),
    Cause("P of eq. 5.10", "not reproducible",
          "No combination of the printed G^-1(0), k(0) x h(0), Ss and f = 0.55 in equation 4.3 or 5.9 gives "
          "these entries together: the printed P is M X with M the printed equation 5.9 matrix and X not of the "
          "form Ss (I - f Ss)^-1 for any f (its two off-diagonal entries differ, 0.4848 and 0.4898)."),
    Cause("P / 100", "inherited", "Equation 5.10 divided by 100 (correctly); inherits the error of 5.10."),
    Cause("H of eq. 5.14", "slip",
          "The printed H puts f on the anti-diagonal: it is P^-1 k h + [[0, f], [-f, 0]] with the printed P of "
          "equation 5.10, digits truncated; equation 4.6 adds F = f I, which puts f on the diagonal."),
    Cause("100 H", "inherited", "Equation 5.14 times 100 (correctly); inherits the error of 5.14."),
    Cause("printed gains simulated", "inherited",
          "The thesis simulated its printed gains (h of equation 5.8 at n = 0.3521 and P of 5.10, which carry "
          "the chapter-5 errata): with them the model gives the printed percentage."),
    Cause("loop gain read as suppression", "slip",
          "With G(0) K_p = I and loop gains k = 0.1 the output-disturbance sensitivity at DC is 1 / (1 + k): the "
          "suppression is 1 - 1/1.1 = 9.09 %; the printed 10 % is the loop gain itself, 100 k."),
    Cause("figure reading", "not reproducible",
          "Read off a thesis figure whose simulation settings the text does not give; every interpretation tried "
          "(full or reduced model, printed or recomputed gains, one or both inputs) misses at least one of the "
          "values read off the same figure."),
]
#: The causes of the errata and the reasons for the non-reproducible numbers, by key.
CAUSES: dict[str, Cause] = {c.key: c for c in _CAUSES}

_IMPERIAL = ("Frazer, Duncan & Collar's wing data are imperial; the scale values are unit conversions (1 in = 25.4 "
             "mm, 1 lbf = 4.4482216152605 N, 1 ft = 0.3048 m).")


def _pv(key: str, source: str, quantity: str, text: str, expect: str = REPRODUCED, cause: str = "",
        rounding: str = "", rule: str = "round", note: str = "") -> PrintedValue:
    return PrintedValue(key, source, quantity, text, expect, cause, rounding, rule, note)


def _er(key: str, source: str, quantity: str, text: str, cause: str, rule: str = "round") -> PrintedValue:
    return PrintedValue(key, source, quantity, text, ERRATUM, cause, "", rule)


def _nr(key: str, source: str, quantity: str, text: str, cause: str, note: str = "") -> PrintedValue:
    return PrintedValue(key, source, quantity, text, NOT_REPRODUCIBLE, cause, note=note)


_E37 = "Equation 3.7"
_CH3: list[PrintedValue] = [
    _pv("ch3/q max", "Section 3.1", "deflection scale (100 %): 0.01 in in mm", "0.254", note=_IMPERIAL),
    _pv("ch3/f max", "Section 3.1", "force scale (100 %): 100 lbf in N", "444.8", note=_IMPERIAL),
    _pv("ch3/v max", "Section 3.1", "maximum air speed: 200 ft/s in m/s", "60.96", note=_IMPERIAL),
    _pv("eq3.7/s^4", _E37, "coefficient of s^4 in Delta(s, v) (det A0)", "17.365"),
    _pv("eq3.7/s^3", _E37, "coefficient of s^3", "238.86"),
    _pv("eq3.7/s^2", _E37, "coefficient of s^2", "2.372e4"),
    _pv("eq3.7/s^1", _E37, "coefficient of s", "5.46e4"),
    _er("eq3.7/s^0", _E37, "constant term (det A2)", "3.456e6", "Delta0 misprint"),
    _er("eq3.7/s^3 v", _E37, "coefficient of s^3 v", "5.164", "B12 slip"),
    _er("eq3.7/s^2 v", _E37, "coefficient of s^2 v", "31.564", "B12 slip"),
    _er("eq3.7/s v", _E37, "coefficient of s v", "2966", "B12 slip", rule=TRUNCATE),
    _pv("eq3.7/s^2 v^2", _E37, "coefficient of s^2 v^2", "-3"),
    _pv("eq3.7/s v^2", _E37, "coefficient of s v^2", "2.88"),
    _pv("eq3.7/v^2", _E37, "coefficient of v^2", "-280.737"),
    _er("eq3.7/s v^3", _E37, "coefficient of s v^3", "0.11", "v^3 sign"),
    # Equations 3.9 and 3.10 at v = 0 (numerators are exact data).
    _pv("eq3.9/num11/s^2", "Equation 3.9", "(1,1) numerator s^2 coefficient", "4.743"),
    _pv("eq3.9/num11/s^1", "Equation 3.9", "(1,1) numerator s coefficient", "9"),
    _pv("eq3.9/num11/s^0", "Equation 3.9", "(1,1) numerator constant", "1487.7"),
    _pv("eq3.9/num12/s^2", "Equation 3.9", "(1,2) numerator s^2 coefficient", "-2.907"),
    _pv("eq3.9/num12/s^1", "Equation 3.9", "(1,2) numerator s coefficient", "9"),
    _pv("eq3.9/num12/s^0", "Equation 3.9", "(1,2) numerator constant", "614.7"),
    _pv("eq3.9/num22/s^2", "Equation 3.9", "(2,2) numerator s^2 coefficient", "5.443"),
    _pv("eq3.9/num22/s^1", "Equation 3.9", "(2,2) numerator s coefficient", "29"),
    _pv("eq3.9/num22/s^0", "Equation 3.9", "(2,2) numerator constant", "2502.7"),
    _er("eq3.9/delta/s^0", "Equation 3.9", "constant of Delta_0(s)", "3.456e6", "Delta0 misprint"),
    _pv("eq3.10/num21/s^1", "Equation 3.10", "(2,1) reduced numerator s coefficient", "9"),
    _pv("eq3.10/num21/s^0", "Equation 3.10", "(2,1) reduced numerator constant", "614.7"),
    _pv("eq3.10/num22/s^1", "Equation 3.10", "(2,2) reduced numerator s coefficient", "29"),
    # Open-loop poles at v = 0 (chapter 5 and 7 text) and the factored Delta_0 of equation 4.12.
    _pv("ch5/poles/slow/real", "Chapter 5 (poles of G0)", "real part of the slow pole pair", "-0.4475",
        rounding="Delta0"),
    _pv("ch5/poles/slow/imag", "Chapter 5 (poles of G0)", "imaginary part of the slow pole pair", "12.6991",
        rounding="Delta0"),
    _pv("ch5/poles/fast/real", "Chapter 5 (poles of G0)", "real part of the fast pole pair", "-6.4301",
        rounding="Delta0"),
    _pv("ch5/poles/fast/imag", "Chapter 5 (poles of G0)", "imaginary part of the fast pole pair", "33.9359",
        rounding="Delta0"),
    _pv("eq4.12/gain", "Equation 4.12", "1 / det(A0)", "0.057587", rounding="det A0"),
    _pv("eq4.12/slow/b1", "Equation 4.12", "s coefficient of the slow quadratic factor", "0.895", rounding="Delta0"),
    _pv("eq4.12/slow/b0", "Equation 4.12", "constant of the slow quadratic factor", "161.5", rounding="Delta0"),
    _pv("eq4.12/fast/b1", "Equation 4.12", "s coefficient of the fast quadratic factor", "12.86", rounding="Delta0"),
    _pv("eq4.12/fast/b0", "Equation 4.12", "constant of the fast quadratic factor", "1193", rounding="Delta0"),
]


def _t2_delta(v: int, power: int, text: str, expect: str = ERRATUM, cause: str = "Table 2 from eq. 3.7",
              rounding: str = "") -> PrintedValue:
    return PrintedValue(f"table2/v={v}/delta/s^{power}", "Table 2",
                        f"coefficient of s^{power} in Delta(s) at v = {v}", text, expect,
                        cause if expect == ERRATUM else "", rounding)


def _t2_num(v: int, i: int, j: int, power: int, text: str, cause: str = "") -> PrintedValue:
    return PrintedValue(f"table2/v={v}/num{i}{j}/s^{power}", "Table 2",
                        f"coefficient of s^{power} in the ({i},{j}) numerator at v = {v}", text,
                        ERRATUM if cause else REPRODUCED, cause)


def _t2_row(v: int, delta: tuple[str, str, str, str, str], nums: tuple[str, ...]) -> list[PrintedValue]:
    d4, d3, d2, d1, d0 = delta
    row = [_t2_delta(v, 4, d4, REPRODUCED), _t2_delta(v, 3, d3), _t2_delta(v, 2, d2), _t2_delta(v, 1, d1)]
    if v == 5:
        row.append(_t2_delta(v, 0, d0, cause="Table 2 constant at v = 5"))
    else:
        row.append(_t2_delta(v, 0, d0, REPRODUCED, rounding="Delta0"))
    sign = "(2,1) numerator sign, misprint" if v == 20 else "(2,1) numerator sign"
    cells = [(1, 1), (1, 2), (2, 1), (2, 2)]
    for (i, j), (s1, s0) in zip(cells, zip(nums[::2], nums[1::2], strict=True), strict=True):
        row.append(_t2_num(v, i, j, 1, s1))
        row.append(_t2_num(v, i, j, 0, s0, sign if (i, j) == (2, 1) else ""))
    return row


_TABLE2: list[PrintedValue] = [
    *_t2_row(5, ("17.365", "264.68", "2.3803e4", "6.9516e4", "3.456e6"),
             ("13.032", "1491.3", "4.462", "598.875", "10.728", "611.1", "31.233", "2486.9")),
    *_t2_row(10, ("17.365", "290.5", "2.3736e4", "84658", "3.3169e6"),
             ("17.064", "1502.1", "-0.076", "551.4", "12.456", "600.3", "33.466", "2439.4")),
    *_t2_row(15, ("17.365", "316.32", "2.3518e4", "1.0011e5", "3.2818e6"),
             ("21.096", "1520.1", "-4.614", "472.275", "14.184", "582.3", "35.699", "2360.3")),
    *_t2_row(20, ("17.365", "342.14", "2.3151e4", "115952", "3.2327e6"),
             ("25.128", "1545.3", "-9.152", "361.5", "15.912", "577.1", "37.932", "2249.5")),
]

_PICK = ("the distances from the closed-loop point the thesis picks on figure 4.6 (damping 0.456) to the "
         "open-loop poles and the zero")
_S42 = "Section 4.2"
_CH4: list[PrintedValue] = [
    _pv("ch4/b0", "Section 4.2, figure 4.6", "0.0575875 b0: root-locus gain for damping 0.456 (x = 0.1)",
        "1.0969e4", rounding="zeta"),
    _er("ch4/0.0575875", "Sections 4.2 and 7.1", "the factor 1/det A0 written in 0.0575875 b0", "0.0575875",
        "0.0575875 misprint"),
    _nr("ch4/dist/pole fast+", _S42, "|s - p|, fast pole above the axis", "22.543", "root-locus pick", _PICK),
    _nr("ch4/dist/pole fast-", _S42, "|s - p|, fast pole below the axis", "45.3391", "root-locus pick", _PICK),
    _nr("ch4/dist/pole slow+", _S42, "|s - p|, slow pole above the axis", "5.5468", "root-locus pick", _PICK),
    _nr("ch4/dist/pole slow-", _S42, "|s - p|, slow pole below the axis", "24.6951", "root-locus pick", _PICK),
    _nr("ch4/dist/zero", _S42, "|s + 0.1| from the chosen closed-loop point", "12.7635", "root-locus pick", _PICK),
    _pv("eq4.13/detQ/n^2", "Equation 4.13", "n^2 coefficient of det Q(n)", "-0.4698e4"),
    _pv("eq4.13/detQ/n^1", "Equation 4.13", "n coefficient of det Q(n)", "2.0619e4"),
    _pv("eq4.13/detQ/n^0", "Equation 4.13", "constant of det Q(n)", "0.7857e4"),
    _pv("eq4.14/adjQb/n^2", "Section 4.2 (J(n) before expansion)", "n^2 coefficient of |adj Q(n) [0.1; 1]|^2 / 1e6",
        "6.6258"),
    _er("eq4.14/adjQb/n^1", "Section 4.2 (J(n) before expansion)", "n coefficient of |adj Q(n) [0.1; 1]|^2 / 1e6",
        "4.864", "adj Q b misprint"),
    _pv("eq4.14/adjQb/n^0", "Section 4.2 (J(n) before expansion)", "constant of |adj Q(n) [0.1; 1]|^2 / 1e6",
        "2.5873"),
    *[_pv(f"eq4.14/Jnum/n^{p}", "Section 4.2, J(n)", f"n^{p} coefficient of J's numerator", t)
      for p, t in ((4, "6.6258"), (3, "4.894"), (2, "9.2131"), (1, "4.894"), (0, "2.5873"))],
    *[_pv(f"eq4.14/Jden/n^{p}", "Section 4.2, J(n)", f"n^{p} coefficient of J's denominator", t)
      for p, t in ((4, "0.2207"), (3, "-1.9374"), (2, "3.5132"), (1, "3.2401"), (0, "0.6173"))],
    _er("eq4.14/J scale", "Section 4.2, J(n)", "factor between J of equation 4.11 and the printed J(n)", "1",
        "J scale"),
    _er("eq4.14/dJ/n^5", "Section 4.2, dJ/dn", "printed n^5 coefficient of dJ/dn's numerator", "-13.9169",
        "dJ/dn of section 4.2"),
    _er("eq4.14/dJ/n^4", "Section 4.2, dJ/dn", "printed n^4 coefficient", "42.4889", "dJ/dn of section 4.2"),
    *[_pv(f"eq4.14/dJ/n^{p}", "Section 4.2, dJ/dn", f"printed n^{p} coefficient", t, rounding="J4")
      for p, t in ((3, "64.7537"), (2, "36.7589"), (1, "-6.8049"), (0, "-5.362"))],
    *[_er(f"eq4.14/roots/{t}", _S42, f"printed root {q} of dJ/dn", t, "roots of the printed quintic")
      for t, q in (("4.2777", "4.2777"), ("-0.5956", "-0.5956 +- 0.5691i (real part)"),
                   ("0.5691", "-0.5956 +- 0.5691i (imaginary part)"), ("-0.3814", "-0.3814"))],
    _pv("ch4/n_opt", "Section 4.2, figure 4.7", "minimiser of J(n)", "0.3298"),
    _nr("eq4.16/h1", "Equation 4.16", "h1 / b0", "-0.09", "h of eq. 4.16"),
    _nr("eq4.16/h2", "Equation 4.16", "h2 / b0", "0.1057", "h of eq. 4.16"),
    _er("ch4/kh/21", "Section 4.2, k(0) x h(0)", "(2,1) entry / b0", "-0.0297", "k x h of section 4.2"),
    _er("ch4/kh/22", "Section 4.2, k(0) x h(0)", "(2,2) entry / b0", "0.0349", "k x h of section 4.2"),
    _pv("ch4/G0inv/11", _S42, "G0^-1(0) (1,1)", "2502.7"),
    _pv("ch4/G0inv/12", _S42, "G0^-1(0) (1,2)", "-614.7"),
    _pv("ch4/G0inv/22", _S42, "G0^-1(0) (2,2)", "1487.7"),
    _er("eq4.17/P11", "Equation 4.17", "P (f = 0), entry (1,1)", "-1464.02", "P of eq. 4.17"),
    _er("eq4.17/P12", "Equation 4.17", "P (f = 0), entry (1,2)", "1951.87", "P of eq. 4.17"),
    _er("eq4.17/P21", "Equation 4.17", "P (f = 0), entry (2,1)", "-504.24", "P of eq. 4.17, (2,1)", TRUNCATE),
    _er("eq4.17/P22", "Equation 4.17", "P (f = 0), entry (2,2)", "813.53", "P of eq. 4.17"),
    *[_er(f"eq4.18/P{ij}", "Equation 4.18", f"P (f = 0.5), entry ({ij[0]},{ij[1]})", t, "P of eq. 4.18")
      for ij, t in (("11", "-2928.04"), ("12", "3903.74"), ("21", "-1008.48"), ("22", "1627.06"))],
]

_S51 = "Section 5.1"
_CH5: list[PrintedValue] = [
    _pv("eq5.1/b1", "Equation 5.1", "compensator numerator s coefficient", "0.895"),
    _pv("eq5.1/b2", "Equation 5.1", "compensator numerator constant", "161.5"),
    _pv("eq5.1/a1", "Equation 5.1", "compensator denominator s coefficient", "25.5"),
    _pv("eq5.1/a2", "Equation 5.1", "compensator denominator constant", "162.5"),
    _pv("eq5.5/num11/s^0", "Equation 5.5", "(1,1) numerator constant", "85.6722", rounding="gain"),
    _pv("eq5.5/num11/ratio", "Equation 5.5", "(1,1) numerator s/constant ratio", "0.006"),
    _pv("eq5.5/num12/s^0", "Equation 5.5", "(1,2) numerator constant", "35.3987", rounding="gain"),
    _pv("eq5.5/num12/ratio", "Equation 5.5", "(1,2) numerator s/constant ratio", "0.0146"),
    _pv("eq5.5/num22/s^0", "Equation 5.5", "(2,2) numerator constant", "144.123", rounding="gain"),
    _er("eq5.5/num22/ratio", "Equation 5.5", "(2,2) numerator s/constant ratio", "0.116", "(2,2) ratio factor 10"),
    _pv("eq5.5/den/b1", "Equation 5.5", "s coefficient of the remaining plant factor", "12.86"),
    _pv("eq5.5/den/b0", "Equation 5.5", "constant of the remaining plant factor", "1193"),
    _pv("ch5/Q/s1/11", "Section 5.1, Q(n)", "s coefficient of g11 (0.057587 x 9)", "0.5183"),
    _pv("ch5/Q/s1/22", "Section 5.1, Q(n)", "s coefficient of g22 (0.057587 x 29)", "1.67"),
    *[_pv(f"ch5/detQ/n^{p}", "Section 5.1, Q^-1(n)", f"n^{p} coefficient of det Q(n)", t, rounding="Q5")
      for p, t in ((2, "-15.5831"), (1, "68.3736"), (0, "26.0568"))],
    _pv("eq5.7/Jnum/n^4", "Equation 5.7", "n^4 coefficient of J's numerator", "1.9026", rounding="Q5"),
    *[_er(f"eq5.7/Jnum/n^{p}", "Equation 5.7", f"n^{p} coefficient of J's numerator", t, "J of eq. 5.7", rule)
      for p, t, rule in ((3, "1.4186", "round"), (2, "2.7389", TRUNCATE), (1, "1.4186", "round"),
                         (0, "0.8363", "round"))],
    *[_pv(f"eq5.7/Jden/n^{p}", "Equation 5.7", f"n^{p} coefficient of J's denominator", t, rounding="Q5")
      for p, t in ((4, "0.2428"), (3, "-2.1309"), (2, "3.8629"), (1, "3.5632"), (0, "0.679"))],
    *[_er(f"ch5/dJ/n^{p}", "Section 5.1, dJ/dn", f"n^{p} coefficient of dJ/dn's numerator", t, "dJ/dn of section 5.1")
      for p, t in ((6, "-4.3987"), (5, "13.3691"), (4, "30.621"), (3, "20.5105"), (2, "12.5152"), (1, "-2.7417"),
                   (0, "-2.0167"))],
    _er("ch5/roots/4.7406", _S51, "root of dJ/dn near 4.74 (a pole of J)", "4.7406", "dJ/dn of section 5.1"),
    _er("ch5/roots/-1.2184", _S51, "root of dJ/dn near -1.2", "-1.2184", "n of section 5.1"),
    _er("ch5/roots/-0.2411", _S51, "complex root (real part)", "-0.2411", "dJ/dn of section 5.1"),
    _er("ch5/roots/0.7622", _S51, "complex root (imaginary part)", "0.7622", "dJ/dn of section 5.1"),
    _pv("ch5/roots/-0.3527", _S51, "root of dJ/dn near -0.35 (a pole of J)", "-0.3527"),
    _er("ch5/n_opt", "Section 5.1, figure 5.3", "minimiser of J(n)", "0.3521", "n of section 5.1"),
    _pv("eq5.8/h1", "Equation 5.8", "h1 at the printed n = 0.3521", "-1.6495", rounding="Q5"),
    _pv("eq5.8/h2", "Equation 5.8", "h2 at the printed n = 0.3521", "1.9488", rounding="Q5"),
    _nr("ch5/G0inv/11", _S51, "G^-1(0) (1,1) of the compensated plant", "2518.44409", "G^-1(0) of section 5.1"),
    _nr("ch5/G0inv/12", _S51, "G^-1(0) (1,2)", "-618.56641", "G^-1(0) of section 5.1"),
    _nr("ch5/G0inv/22", _S51, "G^-1(0) (2,2)", "1497.05908", "G^-1(0) of section 5.1"),
    _er("ch5/kh/21", "Section 5.1, k(0) x h(0)", "(2,1) entry at n = 0.3521", "-0.58078", "k x h truncated"),
    _pv("ch5/kh/22", "Section 5.1, k(0) x h(0)", "(2,2) entry at n = 0.3521", "0.68617", rounding="n and h5"),
    *[_er(f"eq5.9/M{ij}", "Equation 5.9", f"(G^-1(0) + k h) ({ij[0]},{ij[1]})", t, "eq. 5.9 from G^-1(0)")
      for ij, t in (("11", "2516.79459"), ("12", "-616.61761"), ("21", "-619.14719"), ("22", "1497.74525"))],
    _er("eq5.9/den f^2", "Equation 5.9", "f^2 coefficient of det(I - F Ss)", "1.01", "eq. 5.9 denominator sign"),
    _pv("eq5.9/num f", "Equation 5.9", "f coefficient of the diagonal of Ss adj(I - F Ss)", "-0.99"),
    *[_nr(f"eq5.10/P{ij}", "Equation 5.10", f"P (f = 0.55), entry ({ij[0]},{ij[1]})", t, "P of eq. 5.10")
      for ij, t in (("11", "5.2806e3"), ("12", "-145.5411"), ("21", "-639.8245"), ("22", "3.0169e3"))],
    *[_er(f"eq5.11/P{ij}", "Equation 5.11", f"P / 100, entry ({ij[0]},{ij[1]})", t, "P / 100")
      for ij, t in (("11", "52.806"), ("12", "-1.455411"), ("21", "-6.398245"), ("22", "30.169"))],
    _pv("eq5.12/f", "Equation 5.12", "distributed outer feedback gain 100 f", "55"),
    *[_nr(f"eq5.13/K{ij}", "Equation 5.13", f"K = P (f = 0.55), entry ({ij[0]},{ij[1]})", t, "P of eq. 5.10")
      for ij, t in (("11", "5.2806e3"), ("12", "-145.5411"), ("21", "-639.8245"), ("22", "3.0169e3"))],
    *[_er(f"eq5.14/H{ij}", "Equation 5.14", f"H (f = 0.55), entry ({ij[0]},{ij[1]})", t, "H of eq. 5.14", TRUNCATE)
      for ij, t in (("11", "-3.1954e-4"), ("12", "0.5503"), ("21", "-0.5502"), ("22", "3.075e-4"))],
    *[_er(f"eq5.15/K{ij}", "Equation 5.15", f"K / 100, entry ({ij[0]},{ij[1]})", t, "P / 100")
      for ij, t in (("11", "52.806"), ("12", "-1.455411"), ("21", "-6.398245"), ("22", "30.169"))],
    *[_er(f"eq5.16/H{ij}", "Equation 5.16", f"100 H, entry ({ij[0]},{ij[1]})", t, "100 H")
      for ij, t in (("11", "-3.1954e-2"), ("12", "55.03"), ("21", "-55.02"), ("22", "3.075e-2"))],
]

_TABLE1: list[PrintedValue] = [
    _pv("table1/R1", "Table 1", "R1 (kOhm) = 1 / (a1 C1)", "1.96078"),
    _pv("table1/R3", "Table 1", "R3 (kOhm) from b2 (equation 5.3)", "79.96801", rounding="R8"),
    _pv("table1/R4", "Table 1", "R4 (kOhm) = 1 / (a2 R2 C1 C2)", "3.0769"),
    _pv("table1/R8", "Table 1", "R8 (kOhm) from b1 (equation 5.3)", "0.2501"),
]

_FIG = "read off the thesis's figures; computed under the interpretation the quantity column states"
_CH6_9: list[PrintedValue] = [
    _pv("eq6.2/G0inv/11", "Equation 6.2", "precompensator G0(0)^-1 (1,1)", "2502.7"),
    _pv("eq6.2/G0inv/12", "Equation 6.2", "precompensator G0(0)^-1 (1,2)", "-614.7"),
    _pv("eq6.2/G0inv/22", "Equation 6.2", "precompensator G0(0)^-1 (2,2)", "1487.7"),
    _pv("eq6.3/k", "Equation 6.3", "reference gain k giving unit steady state with k1 = k2 = 0.1", "11"),
    _nr("ch7/open peak q1", "Section 7.1 (figures 7.1, 7.2)", "open-loop peak of q1, unit steps on both forces, "
        "full model", "1.3e-3", "figure reading", _FIG),
    _pv("ch7/open peak q2", "Section 7.1 (figures 7.1, 7.2)", "open-loop peak of q2, unit steps on both forces, "
        "full model", "1.8e-3", note=_FIG),
    _nr("ch7/inner peak q1", "Section 7.1 (figure 7.3)", "inner-loop peak of q1, unit step on rbar", "6.2e-4",
        "figure reading", _FIG),
    _nr("ch7/inner peak q2", "Section 7.1 (figure 7.3)", "inner-loop peak of q2, unit step on rbar", "5.2e-4",
        "figure reading", _FIG),
    _pv("ch8/suppression v=0", "Chapter 8 (figures 8.1a, b)", "steady-state disturbance suppression at v = 0, % "
        "(the smaller of the two channels)", "55"),
    _er("ch8/suppression v=20", "Chapter 8 (figures 8.1i, j)", "steady-state suppression of delta[0] at v = 20, %",
        "57", "printed gains simulated"),
    _er("ch9/suppression", "Chapter 9 (figures 9.3, 9.4)", "steady-state suppression of the Nyquist-array loop at "
        "v = 0, %", "10", "loop gain read as suppression"),
]


#: Every printed value checked, in thesis order.
PRINTED: tuple[PrintedValue, ...] = tuple(_CH3 + _CH4 + _CH5 + _CH6_9 + _TABLE1 + _TABLE2)


def printed_by_key() -> dict[str, PrintedValue]:
    """The printed values indexed by key (keys are unique; every cause and rounding named exists).

    Returns
    -------
    dict
    """
    out: dict[str, PrintedValue] = {}
    for p in PRINTED:
        if p.key in out:
            raise RuntimeError(f"duplicate key {p.key}")
        if p.cause and p.cause not in CAUSES:
            raise RuntimeError(f"{p.key}: unknown cause {p.cause!r}")
        if p.rounding and p.rounding not in ROUNDINGS:
            raise RuntimeError(f"{p.key}: unknown rounding {p.rounding!r}")
        out[p.key] = p
    return out
