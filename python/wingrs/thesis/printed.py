"""A number as the thesis prints it: its value, its precision, and what agreement with it means.

Holds: the verdict names, :class:`PrintedValue` (one printed number with the precision
derived from its printed text), :class:`Cause` and :class:`Rounding` (what an erratum's
cause or a known rounded input is), :class:`Interval`, and the comparison rules
(:func:`agrees`, :func:`digit_edits`).

A printed number is *reproduced* when a computed value lies within half a unit of its
last printed digit: ``"2.372e4"`` means 23720 +- 5, ``"0.1057"`` means 0.1057 +- 0.00005.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation

__all__ = [
    "REPRODUCED",
    "ERRATUM",
    "NOT_REPRODUCIBLE",
    "UNEXPLAINED",
    "ROUND",
    "TRUNCATE",
    "CAUSE_KINDS",
    "MISPRINT_EDITS",
    "Interval",
    "PrintedValue",
    "Cause",
    "Rounding",
    "parse_printed",
    "agrees",
    "digit_edits",
    "format_like",
]

REPRODUCED = "reproduced"
ERRATUM = "erratum"
NOT_REPRODUCIBLE = "not reproducible"
UNEXPLAINED = "unexplained"

#: The printed digits are the value correctly rounded (the default).
ROUND = "round"
#: The printed digits are the value cut after the last printed digit (the thesis does this in places).
TRUNCATE = "truncate"

#: The kinds of :class:`Cause`.
CAUSE_KINDS = ("slip", "misprint", "truncated", "inherited", "not reproducible")
#: A misprint changes at most this many digits of the value the thesis computed with.
MISPRINT_EDITS = 2

_SLACK = 1e-9  # relative slack on half a unit, for ties computed in floating point


def parse_printed(text: str) -> tuple[float, float]:
    """The value and the unit of the last digit of a printed number.

    Parameters
    ----------
    text : str
        As printed, with ``e`` for the power of ten: ``"2.372e4"``, ``"-0.0297"``, ``"2966"``.

    Returns
    -------
    value, unit : float
        ``parse_printed("2.372e4") == (23720.0, 10.0)``.
    """
    try:
        d = Decimal(text.strip())
    except InvalidOperation:
        raise ValueError(f"not a printed number: {text!r}") from None
    if not d.is_finite():
        raise ValueError(f"not a printed number: {text!r}")
    exponent = d.as_tuple().exponent
    assert isinstance(exponent, int)
    return float(d), float(Decimal(1).scaleb(exponent))


@dataclass(frozen=True)
class Interval:
    """A range of values a computation gives when an input is only known to its printed precision."""

    low: float
    high: float

    def __post_init__(self) -> None:
        if not self.low <= self.high:
            raise ValueError(f"empty interval [{self.low}, {self.high}]")

    @property
    def mid(self) -> float:
        """The middle of the range."""
        return 0.5 * (self.low + self.high)


def agrees(value: float | Interval, text: str, rule: str = ROUND) -> bool:
    """Whether ``value`` gives the printed ``text``.

    Parameters
    ----------
    value : float or Interval
        A computed value, or the range a rounded input allows.
    text : str
        The printed number.
    rule : {"round", "truncate"}, optional
        ``"round"``: within half a unit of the last printed digit; ``"truncate"``: the value
        cut after that digit (towards zero) gives the printed digits.

    Returns
    -------
    bool
    """
    printed, unit = parse_printed(text)
    if isinstance(value, Interval):
        half = 0.5 * unit * (1 + _SLACK)
        return value.low <= printed + half and value.high >= printed - half
    if not math.isfinite(value):
        return False
    if rule == ROUND:
        return abs(value - printed) <= 0.5 * unit * (1 + _SLACK)
    if rule == TRUNCATE:
        if printed != 0 and math.copysign(1.0, value) != math.copysign(1.0, printed):
            return False
        excess = abs(value) - abs(printed)
        return -_SLACK * unit <= excess < unit * (1 - _SLACK)
    raise ValueError(f"`rule` must be 'round' or 'truncate'; got {rule!r}")


def format_like(value: float, text: str) -> str:
    """``value`` written with the layout of the printed ``text`` (same power of ten and decimals).

    Parameters
    ----------
    value : float
        A computed value.
    text : str
        A printed number.

    Returns
    -------
    str
        ``format_like(3345410.7, "3.456e6") == "3.345e6"``.
    """
    mantissa, _, exp = text.strip().lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    if exp:
        return f"{value / 10.0 ** int(exp):.{decimals}f}e{int(exp)}"
    return f"{value:.{decimals}f}"


def _digits(text: str) -> str:
    mantissa = text.lower().split("e")[0]
    return "".join(ch for ch in mantissa if ch.isdigit()).lstrip("0")


def digit_edits(a: str, b: str) -> int:
    """Digits inserted, deleted or changed to turn the printed ``a`` into ``b`` (Levenshtein on the digits).

    Parameters
    ----------
    a, b : str
        Printed numbers; signs, points and leading zeros are ignored.

    Returns
    -------
    int
    """
    x, y = _digits(a), _digits(b)
    prev = list(range(len(y) + 1))
    for i, cx in enumerate(x, 1):
        cur = [i]
        for j, cy in enumerate(y, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (cx != cy)))
        prev = cur
    return prev[-1]


@dataclass(frozen=True)
class Cause:
    """Why a printed number disagrees with the model, stated so it can be recomputed.

    Attributes
    ----------
    key : str
        Identifier (shared by every number it explains).
    kind : str
        ``"slip"`` (a wrong input, sign, factor or step: recomputing with it gives the
        printed digits), ``"misprint"`` (the thesis computed with another value, which its
        other numbers show; the printed digits differ from it in at most two places),
        ``"truncated"`` (the right value, its digits cut instead of rounded),
        ``"inherited"`` (computed correctly from an earlier erroneous printed number) or
        ``"not reproducible"`` (no computation found gives it: ``text`` says why).
    text : str
        The cause, stated once.
    """

    key: str
    kind: str
    text: str

    def __post_init__(self) -> None:
        if self.kind not in CAUSE_KINDS:
            raise ValueError(f"unknown kind of cause {self.kind!r}")


@dataclass(frozen=True)
class Rounding:
    """A rounded input the thesis is known to compute with (printed where ``text`` says).

    A printed number that disagrees with the exact model but agrees with the value
    recomputed from this input is reproduced; the allowance is the difference between
    the two computed values.
    """

    key: str
    text: str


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
    text : str
        The number as printed (``"2.372e4"`` for 2.372 x 10^4); its last digit sets the precision.
    expect : str
        The verdict the tests expect: ``"reproduced"``, ``"erratum"`` or ``"not reproducible"``.
    cause : str
        Key of the :class:`Cause` of an erratum or of a non-reproducible number.
    rounding : str
        Key of the :class:`Rounding` of an input the number was computed from.
    rule : {"round", "truncate"}
        How the printed digits follow from the value its cause gives (``"truncate"`` only
        where the thesis cut the digits; a reproduction always needs ``"round"``).
    note : str
        How the value is computed or read, where that is not obvious.
    """

    key: str
    source: str
    quantity: str
    text: str
    expect: str = REPRODUCED
    cause: str = ""
    rounding: str = ""
    rule: str = ROUND
    note: str = ""

    def __post_init__(self) -> None:
        parse_printed(self.text)
        if self.expect not in (REPRODUCED, ERRATUM, NOT_REPRODUCIBLE):
            raise ValueError(f"{self.key}: unknown verdict {self.expect!r}")
        if self.expect != REPRODUCED and not self.cause:
            raise ValueError(f"{self.key}: an {self.expect} needs a cause")
        if self.rule not in (ROUND, TRUNCATE):
            raise ValueError(f"{self.key}: unknown rule {self.rule!r}")

    @property
    def printed(self) -> float:
        """The printed value."""
        return parse_printed(self.text)[0]

    @property
    def unit(self) -> float:
        """The unit of the last printed digit."""
        return parse_printed(self.text)[1]

    @property
    def half_unit(self) -> float:
        """The tolerance of a reproduction: half a unit of the last printed digit."""
        return 0.5 * self.unit
