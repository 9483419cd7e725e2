"""The thesis's data and printed numbers, with the verdict expected for each.

The matrices of equations 3.4 and 3.5 define the built-in wing. Every other
number below is a value *printed* in the thesis. :mod:`wingrs.reference.checks`
computes the same quantity from the model; a printed value is *reproduced*
when the two agree within the stated tolerance. Where they do not, the entry
is an *erratum* and ``cause`` says what went wrong, with the evidence; the tests
check that every listed erratum really disagrees and every other entry really
agrees.

Tolerances: by default ``rtol = 1e-3`` (three significant figures). The thesis
prints four to five figures and carries rounded intermediates (for example
``1/17.365 = 0.057587`` and the factored ``Delta``), which move results in the
fourth figure; a disagreement beyond 0.1 % is not rounding. Entries printed to
fewer figures get a tolerance of half a unit in the last printed digit
(``atol``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["FRAZER_MATRICES", "PrintedValue", "PRINTED", "printed_by_key"]

#: Equations 3.4 and 3.5: inertia, structural damping and stiffness,
#: aerodynamic damping and stiffness (scaled units; leading/trailing edge).
FRAZER_MATRICES: dict[str, np.ndarray] = {
    "A0": np.array([[5.443, 2.907], [2.907, 4.743]]),
    "A1": np.array([[29.0, -9.0], [-9.0, 9.0]]),
    "A2": np.array([[2502.7, -614.7], [-614.7, 1487.7]]),
    "B": np.array([[0.4466, 0.9076], [-0.3456, 0.8064]]),
    "C": np.array([[-0.633, 0.633], [-0.144, 0.144]]),
}

REPRODUCED = "reproduced"
ERRATUM = "erratum"
NOT_REPRODUCIBLE = "not reproducible"


@dataclass(frozen=True)
class PrintedValue:
    """One number printed in the thesis.

    Attributes
    ----------
    key : str
        Unique identifier, also the key of the computed value.
    source : str
        Where it is printed (equation, table, figure, page text).
    quantity : str
        What it is.
    printed : float
        The printed value.
    expect : str
        ``"reproduced"``, ``"erratum"`` or ``"not reproducible"``.
    cause : str
        For an erratum: what is wrong and the evidence; for a non-reproducible
        value: why it cannot be computed.
    rtol, atol : float
        Agreement tolerance ``|computed - printed| <= atol + rtol * |printed|``.
    """

    key: str
    source: str
    quantity: str
    printed: float
    expect: str = REPRODUCED
    cause: str = ""
    rtol: float = 1e-3
    atol: float = 0.0


# Causes shared by several entries -------------------------------------------------

_B12_SLIP = (
    "Equation 3.7's expansion of det M(s, v) used B12 = 0.8076 instead of the 0.9076 of "
    "equation 3.5: with B12 = 0.8076 the expansion gives 5.1644 s^3 v, 31.563 s^2 v, "
    "2966.6 s v and -3.0008 s^2 v^2, which are the printed 5.164, 31.564, 2966 and -3 "
    "(a search over single-entry slips of A0, A1, B and C finds no other change that "
    "explains more than three of them)."
)
_V3_SIGN = (
    "The v^3 s coefficient is B11 C22 + C11 B22 - B12 C21 - C12 B21 = -0.0967; with the "
    "B12 = 0.8076 slip it is -0.1111, so the printed +0.11 is that value with its sign lost."
)
_DELTA0 = (
    "det(A2) = 2502.7 * 1487.7 - 614.7^2 = 3.34541e6; the printed 3.456e6 drops a digit. "
    "The thesis's own factorisation 17.365 (s^2 + 0.895 s + 161.5)(s^2 + 12.86 s + 1193) "
    "has constant 3.3457e6 and its printed poles are those of 3.3454e6, not of 3.456e6."
)
_TABLE2_FROM_37 = (
    "Table 2's Delta(s) was evaluated from the printed equation 3.7, whose v-coefficients "
    "carry the B12 = 0.8076 slip ({}); the model gives the computed value."
)
_ADJ21_SIGN = (
    "Equation 3.7 writes the (2,1) numerator constant as 614.7 - 0.144 v^2, but "
    "-(A2 + v^2 C)_21 = 614.7 - (-0.144) v^2 = 614.7 + 0.144 v^2 (C21 = -0.144); Table 2 "
    "inherits the sign slip{}."
)


def _t2_delta(v: int, power: int, printed: float, explain: str, expect: str = ERRATUM,
              rtol: float = 1e-3) -> PrintedValue:
    return PrintedValue(
        key=f"table2/v={v}/delta/s^{power}", source="Table 2",
        quantity=f"coefficient of s^{power} in Delta(s) at v = {v}", printed=printed,
        expect=expect, cause=_TABLE2_FROM_37.format(explain) if expect == ERRATUM else "", rtol=rtol,
    )


def _t2_num(v: int, i: int, j: int, power: int, printed: float, expect: str = REPRODUCED,
            cause: str = "", atol: float = 0.0) -> PrintedValue:
    return PrintedValue(
        key=f"table2/v={v}/num{i}{j}/s^{power}", source="Table 2",
        quantity=f"coefficient of s^{power} in the ({i},{j}) numerator at v = {v}",
        printed=printed, expect=expect, cause=cause, atol=atol,
    )


_CH3: list[PrintedValue] = [
    # Equation 3.7: Delta(s, v) as a polynomial in s and v.
    PrintedValue("eq3.7/s^4", "Equation 3.7", "coefficient of s^4 in Delta(s, v)", 17.365),
    PrintedValue("eq3.7/s^3", "Equation 3.7", "coefficient of s^3", 238.86),
    PrintedValue("eq3.7/s^2", "Equation 3.7", "coefficient of s^2", 2.372e4),
    PrintedValue("eq3.7/s^1", "Equation 3.7", "coefficient of s", 5.46e4),
    PrintedValue("eq3.7/s^0", "Equation 3.7", "constant term (det A2)", 3.456e6, ERRATUM, _DELTA0),
    PrintedValue("eq3.7/s^3 v", "Equation 3.7", "coefficient of s^3 v", 5.164, ERRATUM, _B12_SLIP),
    PrintedValue("eq3.7/s^2 v", "Equation 3.7", "coefficient of s^2 v", 31.564, ERRATUM, _B12_SLIP),
    PrintedValue("eq3.7/s v", "Equation 3.7", "coefficient of s v", 2966.0, ERRATUM, _B12_SLIP),
    PrintedValue("eq3.7/s^2 v^2", "Equation 3.7", "coefficient of s^2 v^2 (printed to one figure)",
                 -3.0, atol=0.5),
    PrintedValue("eq3.7/s v^2", "Equation 3.7", "coefficient of s v^2", 2.88),
    PrintedValue("eq3.7/v^2", "Equation 3.7", "coefficient of v^2", -280.737),
    PrintedValue("eq3.7/s v^3", "Equation 3.7", "coefficient of s v^3", 0.11, ERRATUM, _V3_SIGN),
    # Equations 3.9 and 3.10 at v = 0 (numerators are exact data).
    PrintedValue("eq3.9/num11/s^2", "Equation 3.9", "(1,1) numerator s^2 coefficient", 4.743),
    PrintedValue("eq3.9/num11/s^1", "Equation 3.9", "(1,1) numerator s coefficient", 9.0),
    PrintedValue("eq3.9/num11/s^0", "Equation 3.9", "(1,1) numerator constant", 1487.7),
    PrintedValue("eq3.9/num12/s^2", "Equation 3.9", "(1,2) numerator s^2 coefficient", -2.907),
    PrintedValue("eq3.9/num12/s^1", "Equation 3.9", "(1,2) numerator s coefficient", 9.0),
    PrintedValue("eq3.9/num12/s^0", "Equation 3.9", "(1,2) numerator constant", 614.7),
    PrintedValue("eq3.9/num22/s^2", "Equation 3.9", "(2,2) numerator s^2 coefficient", 5.443),
    PrintedValue("eq3.9/num22/s^1", "Equation 3.9", "(2,2) numerator s coefficient", 29.0),
    PrintedValue("eq3.9/num22/s^0", "Equation 3.9", "(2,2) numerator constant", 2502.7),
    PrintedValue("eq3.9/delta/s^0", "Equation 3.9", "constant of Delta_0(s)", 3.456e6, ERRATUM, _DELTA0),
    PrintedValue("eq3.10/num21/s^1", "Equation 3.10", "(2,1) reduced numerator s coefficient", 9.0),
    PrintedValue("eq3.10/num21/s^0", "Equation 3.10", "(2,1) reduced numerator constant", 614.7),
    PrintedValue("eq3.10/num22/s^1", "Equation 3.10", "(2,2) reduced numerator s coefficient", 29.0),
    # Open-loop poles at v = 0 (chapter 5 and 7 text).
    PrintedValue("ch5/poles/slow/real", "Chapter 5 (poles of G0)", "real part of the slow pole pair", -0.4475),
    PrintedValue("ch5/poles/slow/imag", "Chapter 5 (poles of G0)", "imaginary part of the slow pole pair", 12.6991),
    PrintedValue("ch5/poles/fast/real", "Chapter 5 (poles of G0)", "real part of the fast pole pair", -6.4301),
    PrintedValue("ch5/poles/fast/imag", "Chapter 5 (poles of G0)", "imaginary part of the fast pole pair", 33.9359),
    # Equation 4.12: the factored Delta_0.
    PrintedValue("eq4.12/gain", "Equation 4.12", "1 / det(A0)", 0.057587),
    PrintedValue("eq4.12/slow/b1", "Equation 4.12", "s coefficient of the slow quadratic factor", 0.895),
    PrintedValue("eq4.12/slow/b0", "Equation 4.12", "constant of the slow quadratic factor", 161.5),
    PrintedValue("eq4.12/fast/b1", "Equation 4.12", "s coefficient of the fast quadratic factor", 12.86),
    PrintedValue("eq4.12/fast/b0", "Equation 4.12", "constant of the fast quadratic factor", 1193.0),
]

_S = "s^{}"
_TABLE2: list[PrintedValue] = [
    # v = 5
    _t2_delta(5, 4, 17.365, "", REPRODUCED),
    _t2_delta(5, 3, 264.68, "238.86 + 5.164 * 5 = 264.68"),
    _t2_delta(5, 2, 2.3803e4, "", REPRODUCED),
    _t2_delta(5, 1, 6.9516e4, "54600 + 2966 * 5 + 2.88 * 25 + 0.11 * 125 = 69515.8"),
    _t2_delta(5, 0, 3.456e6, "the constant was not updated for v = 5: it repeats the erroneous 3.456e6 of v = 0"),
    _t2_num(5, 1, 1, 1, 13.032), _t2_num(5, 1, 1, 0, 1491.3),
    _t2_num(5, 1, 2, 1, 4.462), _t2_num(5, 1, 2, 0, 598.875),
    _t2_num(5, 2, 1, 1, 10.728),
    _t2_num(5, 2, 1, 0, 611.1, ERRATUM, _ADJ21_SIGN.format(" (614.7 - 0.144 * 25 = 611.1)")),
    _t2_num(5, 2, 2, 1, 31.233), _t2_num(5, 2, 2, 0, 2486.9),
    # v = 10
    _t2_delta(10, 4, 17.365, "", REPRODUCED),
    _t2_delta(10, 3, 290.5, "238.86 + 5.164 * 10 = 290.50"),
    _t2_delta(10, 2, 2.3736e4, "23720 + 315.64 - 300 = 23735.6", REPRODUCED),
    _t2_delta(10, 1, 84658.0, "54600 + 29660 + 288 + 110 = 84658"),
    _t2_delta(10, 0, 3.3169e6, "", REPRODUCED),
    _t2_num(10, 1, 1, 1, 17.064), _t2_num(10, 1, 1, 0, 1502.1),
    _t2_num(10, 1, 2, 1, -0.076, atol=5e-4), _t2_num(10, 1, 2, 0, 551.4),
    _t2_num(10, 2, 1, 1, 12.456),
    _t2_num(10, 2, 1, 0, 600.3, ERRATUM, _ADJ21_SIGN.format(" (614.7 - 14.4 = 600.3)")),
    _t2_num(10, 2, 2, 1, 33.466), _t2_num(10, 2, 2, 0, 2439.4),
    # v = 15
    _t2_delta(15, 4, 17.365, "", REPRODUCED),
    _t2_delta(15, 3, 316.32, "238.86 + 5.164 * 15 = 316.32"),
    _t2_delta(15, 2, 2.3518e4, "", REPRODUCED),
    _t2_delta(15, 1, 1.0011e5, "54600 + 44490 + 648 + 371 = 100109"),
    _t2_delta(15, 0, 3.2818e6, "", REPRODUCED),
    _t2_num(15, 1, 1, 1, 21.096), _t2_num(15, 1, 1, 0, 1520.1),
    _t2_num(15, 1, 2, 1, -4.614), _t2_num(15, 1, 2, 0, 472.275),
    _t2_num(15, 2, 1, 1, 14.184),
    _t2_num(15, 2, 1, 0, 582.3, ERRATUM, _ADJ21_SIGN.format(" (614.7 - 32.4 = 582.3)")),
    _t2_num(15, 2, 2, 1, 35.699), _t2_num(15, 2, 2, 0, 2360.3),
    # v = 20
    _t2_delta(20, 4, 17.365, "", REPRODUCED),
    _t2_delta(20, 3, 342.14, "238.86 + 5.164 * 20 = 342.14"),
    _t2_delta(20, 2, 2.3151e4, "23720 + 631.28 - 1200 = 23151.3"),
    _t2_delta(20, 1, 115952.0, "54600 + 59320 + 1152 + 880 = 115952"),
    _t2_delta(20, 0, 3.2327e6, "", REPRODUCED),
    _t2_num(20, 1, 1, 1, 25.128), _t2_num(20, 1, 1, 0, 1545.3),
    _t2_num(20, 1, 2, 1, -9.152), _t2_num(20, 1, 2, 0, 361.5),
    _t2_num(20, 2, 1, 1, 15.912),
    _t2_num(20, 2, 1, 0, 577.1, ERRATUM, _ADJ21_SIGN.format(
        "; moreover 614.7 - 0.144 * 400 = 557.1, so the printed 577.1 adds a digit slip")),
    _t2_num(20, 2, 2, 1, 37.932), _t2_num(20, 2, 2, 0, 2249.5),
]

#: Every printed value checked so far, in thesis order.
PRINTED: tuple[PrintedValue, ...] = tuple(_CH3 + _TABLE2)


def printed_by_key() -> dict[str, PrintedValue]:
    """The printed values indexed by key (keys are unique)."""
    out: dict[str, PrintedValue] = {}
    for p in PRINTED:
        if p.key in out:
            raise RuntimeError(f"duplicate key {p.key}")
        out[p.key] = p
    return out
