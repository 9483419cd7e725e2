"""The op-amp active filter of figure 5.1 that realises the notch compensator.

Four ideal op-amps: A1 sums ``E1/R3`` and ``V_c/R2`` into ``Z1 = R1 || C1`` (output
``V_a``); A2 integrates ``V_a`` through ``R4`` into ``C2`` (output ``V_b``); A3
inverts with ``R5/R5`` (output ``V_c``); A4 sums ``E1/R7``, ``V_a/R8`` and
``V_c/R9`` into ``R6`` (output ``E2``). Then (equation 5.4)

    E2/E1 = -(R6/R7) (s^2 + b1 s + b2) / (s^2 + a1 s + a2)

with ``a1 = 1/(R1 C1)``, ``a2 = 1/(R2 R4 C1 C2)``, ``b1 = (1 - R1 R7/(R3 R8)) a1``,
``b2 = (1 - R2 R7/(R3 R9)) a2`` (equations 5.2, 5.3).

:meth:`ActiveFilter.nodal_response` checks this independently: it solves the
modified nodal equations of the netlist at each frequency.

Coefficients are always given and returned numerator first, ``(b1, b2, a1, a2)``, as the
transfer function reads (:class:`~wingrs.design.notch.FilterCoefficients`), and
:func:`synthesize_filter` takes them by keyword only.

Holds: :class:`ActiveFilter`, :func:`synthesize_filter`, :func:`filter_response` (the nodal
solve), :class:`RoundedFilter`, :func:`round_filter` and the preferred-number series.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_positive
from ..errors import DesignError, InputError
from .notch import FilterCoefficients

__all__ = ["ActiveFilter", "RoundedFilter", "synthesize_filter", "round_filter", "filter_response",
           "E_SERIES", "nearest_preferred"]

_E12 = [1.0, 1.2, 1.5, 1.8, 2.2, 2.7, 3.3, 3.9, 4.7, 5.6, 6.8, 8.2]
_E24 = [1.0, 1.1, 1.2, 1.3, 1.5, 1.6, 1.8, 2.0, 2.2, 2.4, 2.7, 3.0, 3.3, 3.6, 3.9, 4.3, 4.7, 5.1, 5.6, 6.2,
        6.8, 7.5, 8.2, 9.1]
#: Preferred-number series (IEC 60063): mantissas in [1, 10).
E_SERIES: dict[str, list[float]] = {
    "E12": _E12,
    "E24": _E24,
    "E96": [round(10 ** (i / 96), 2) for i in range(96)],
}


def nearest_preferred(value: float, series: str = "E24") -> float:
    """The preferred value of ``series`` nearest to ``value`` on a logarithmic scale.

    Parameters
    ----------
    value : float
        Value to round (> 0).
    series : {"E12", "E24", "E96"}, optional
        Preferred-number series.
    """
    if series not in E_SERIES:
        raise InputError(f"`series` must be one of {sorted(E_SERIES)}; got {series!r}")
    v = as_positive(value, "value")
    dec = np.floor(np.log10(v))
    cands = np.array(E_SERIES[series] + [10.0]) * 10.0**dec
    cands = np.concatenate([cands / 10.0, cands])
    return float(cands[np.argmin(np.abs(np.log(cands / v)))])


@dataclass(frozen=True)
class ActiveFilter:
    """Component values of the figure 5.1 circuit (ohms and farads).

    Attributes
    ----------
    R : dict
        ``R1`` .. ``R9``.
    C1, C2 : float
        Capacitors.
    """

    R: dict[str, float]
    C1: float
    C2: float
    free: tuple[str, ...] = field(default=("C1", "C2", "R2", "R5", "R6", "R7", "R9"))

    def __post_init__(self) -> None:
        need = {f"R{i}" for i in range(1, 10)}
        if set(self.R) != need:
            raise InputError(f"`R` needs exactly {sorted(need)}")
        for name, val in list(self.R.items()) + [("C1", self.C1), ("C2", self.C2)]:
            as_positive(val, name)

    def coefficients(self) -> FilterCoefficients:
        """``(b1, b2, a1, a2)`` from equations 5.2 and 5.3 (numerator first)."""
        R, C1, C2 = self.R, self.C1, self.C2
        a1 = 1.0 / (R["R1"] * C1)
        a2 = 1.0 / (R["R2"] * R["R4"] * C1 * C2)
        b1 = (1.0 - R["R1"] * R["R7"] / (R["R3"] * R["R8"])) * a1
        b2 = (1.0 - R["R2"] * R["R7"] / (R["R3"] * R["R9"])) * a2
        return FilterCoefficients(b1, b2, a1, a2)

    @property
    def gain(self) -> float:
        """``R6 / R7``; the circuit realises ``-(R6/R7) C(s)``."""
        return self.R["R6"] / self.R["R7"]

    def formula_response(self, s: Any) -> np.ndarray:
        """``E2/E1`` by equation 5.4.

        Parameters
        ----------
        s : complex or array_like
            Evaluation points.
        """
        b1, b2, a1, a2 = self.coefficients()
        s = np.asarray(s, dtype=complex)
        return -self.gain * (s**2 + b1 * s + b2) / (s**2 + a1 * s + a2)

    def netlist(self) -> list[tuple[str, ...]]:
        """Elements as ``(kind, name, node, node[, node])``; op-amps are ``(kind, name, +, -, out)``."""
        return [
            ("V", "E1", "in", "0"),
            ("R", "R3", "in", "n1"), ("R", "R2", "c", "n1"), ("R", "R1", "n1", "a"), ("C", "C1", "n1", "a"),
            ("OA", "A1", "0", "n1", "a"),
            ("R", "R4", "a", "n2"), ("C", "C2", "n2", "b"), ("OA", "A2", "0", "n2", "b"),
            ("R", "R5", "b", "n3"), ("R", "R5", "n3", "c"), ("OA", "A3", "0", "n3", "c"),
            ("R", "R7", "in", "n4"), ("R", "R8", "a", "n4"), ("R", "R9", "c", "n4"), ("R", "R6", "n4", "out"),
            ("OA", "A4", "0", "n4", "out"),
        ]

    def nodal_response(self, s: Any, opamp_gain: float | None = None) -> np.ndarray:
        """``E2/E1`` from the modified nodal equations of :meth:`netlist`.

        Parameters
        ----------
        s : complex or array_like
            Evaluation points.
        opamp_gain : float, optional
            Finite open-loop gain of every op-amp (default: ideal nullors).

        Returns
        -------
        ndarray
        """
        return filter_response(self, s, opamp_gain)

    def as_table(self) -> list[tuple[str, float, str]]:
        """Rows of Table 1 (in its order: a1, a2, b1, b2, then the components): name, value, unit."""
        b1, b2, a1, a2 = self.coefficients()
        rows = [("a1", a1, ""), ("a2", a2, ""), ("b1", b1, ""), ("b2", b2, "")]
        rows += [(f"R{i}", self.R[f"R{i}"] / 1e3, "kOhm") for i in range(1, 10)]
        rows += [("C1", self.C1 * 1e6, "uF"), ("C2", self.C2 * 1e6, "uF")]
        return rows


def filter_response(circuit: ActiveFilter, s: Any, opamp_gain: float | None = None) -> np.ndarray:
    """Solve the circuit's modified nodal equations (see :meth:`ActiveFilter.nodal_response`).

    Parameters
    ----------
    circuit : ActiveFilter
        Component values.
    s : complex or array_like
        Evaluation points.
    opamp_gain : float, optional
        Finite open-loop gain of every op-amp (default: ideal).
    """
    pts = np.atleast_1d(np.asarray(s, dtype=complex))
    net = circuit.netlist()
    nodes = sorted({n for el in net for n in el[2:] if n != "0"})
    idx = {n: i for i, n in enumerate(nodes)}
    extra = [el for el in net if el[0] in ("V", "OA")]
    N = len(nodes) + len(extra)
    values = dict(circuit.R, C1=circuit.C1, C2=circuit.C2)
    out = np.empty(pts.size, dtype=complex)
    for k, sk in enumerate(pts):
        Y = np.zeros((N, N), dtype=complex)
        b = np.zeros(N, dtype=complex)

        def stamp(n1: str, n2: str, y: complex, Y: np.ndarray = Y) -> None:
            for a, bb, sign in ((n1, n1, 1), (n2, n2, 1), (n1, n2, -1), (n2, n1, -1)):
                if a != "0" and bb != "0":
                    Y[idx[a], idx[bb]] += sign * y

        row = len(nodes)
        for el in net:
            kind = el[0]
            if kind == "R":
                stamp(el[2], el[3], 1.0 / values[el[1]])
            elif kind == "C":
                stamp(el[2], el[3], sk * values[el[1]])
            elif kind == "V":
                p, n = el[2], el[3]
                for node, sign in ((p, 1), (n, -1)):
                    if node != "0":
                        Y[idx[node], row] += sign
                        Y[row, idx[node]] += sign
                b[row] = 1.0
                row += 1
            elif kind == "OA":
                plus, minus, o = el[2], el[3], el[4]
                Y[idx[o], row] += 1.0  # output current enters the output node
                if opamp_gain is None:
                    # nullor: v+ - v- = 0
                    for node, sign in ((plus, 1), (minus, -1)):
                        if node != "0":
                            Y[row, idx[node]] += sign
                else:
                    # v_out = A (v+ - v-)
                    Y[row, idx[o]] += 1.0
                    for node, gain in ((plus, -opamp_gain), (minus, opamp_gain)):
                        if node != "0":
                            Y[row, idx[node]] += gain
                row += 1
        sol = np.linalg.solve(Y, b)
        out[k] = sol[idx["out"]]
    return out[0] if np.ndim(s) == 0 else out


def synthesize_filter(*, b1: float, b2: float, a1: float, a2: float, C1: float, C2: float, R2: float, R5: float,
                      R7: float, R9: float, R6: float | None = None) -> ActiveFilter:
    """Component values of figure 5.1 for ``C(s) = (s^2 + b1 s + b2) / (s^2 + a1 s + a2)``.

    Every argument is keyword-only. The free choices are ``C1, C2, R2, R5, R6, R7, R9``
    (the thesis's Table 1 values are ``wingrs.thesis.cases.FILTER_COMPONENTS``); equations 5.2
    and 5.3 then give ``R1 = 1/(a1 C1)``, ``R4 = 1/(a2 R2 C1 C2)``,
    ``R3 = R2 R7 / (R9 (1 - b2/a2))`` and ``R8 = R1 R7 / (R3 (1 - b1/a1))``.

    Parameters
    ----------
    b1, b2, a1, a2 : float
        Filter coefficients (numerator first) with ``0 <= b1 < a1`` and ``0 <= b2 < a2``
        (equation 5.3); ``notch.coefficients()._asdict()`` gives them from a :class:`NotchDesign`.
    C1, C2 : float
        Capacitors (farads, > 0).
    R2, R7, R9 : float
        Free resistors (ohms, > 0).
    R5 : float
        The inverter's two equal resistors (ohms, > 0; they do not enter ``C(s)``).
    R6 : float, optional
        Output resistor (default ``R7``: unity gain ``R6 / R7``).

    Returns
    -------
    ActiveFilter

    Raises
    ------
    DesignError
        If the coefficients violate ``b1 < a1`` or ``b2 < a2``.
    """
    vals = {name: as_positive(v, name) for name, v in (("a1", a1), ("a2", a2), ("C1", C1), ("C2", C2),
                                                         ("R2", R2), ("R5", R5), ("R7", R7), ("R9", R9))}
    b1v = as_positive(b1, "b1", allow_zero=True)
    b2v = as_positive(b2, "b2", allow_zero=True)
    a1v, a2v = vals["a1"], vals["a2"]
    if not b1v < a1v:
        raise DesignError(f"this circuit needs b1 < a1 (equation 5.3); got b1 = {b1v}, a1 = {a1v}")
    if not b2v < a2v:
        raise DesignError(f"this circuit needs b2 < a2 (equation 5.3); got b2 = {b2v}, a2 = {a2v}")
    c1, c2, r2, r7, r9 = vals["C1"], vals["C2"], vals["R2"], vals["R7"], vals["R9"]
    R1 = 1.0 / (a1v * c1)
    R4 = 1.0 / (a2v * r2 * c1 * c2)
    R3 = r2 * r7 / (r9 * (1.0 - b2v / a2v))
    R8 = R1 * r7 / (R3 * (1.0 - b1v / a1v))
    R = {"R1": R1, "R2": r2, "R3": R3, "R4": R4, "R5": vals["R5"],
         "R6": r7 if R6 is None else as_positive(R6, "R6"), "R7": r7, "R8": R8, "R9": r9}
    return ActiveFilter(R, c1, c2)


@dataclass(frozen=True, eq=False)
class RoundedFilter(ValueEquality):
    """A filter with components rounded to a preferred series, and what rounding costs.

    Attributes
    ----------
    exact, rounded : ActiveFilter
    series : str
    coefficient_error : dict
        Relative error of ``a1, a2, b1, b2`` and of the gain ``R6/R7``.
    zero_shift, pole_shift : ndarray
        Rounded minus exact zeros and poles (upper half plane first).
    """

    exact: ActiveFilter
    rounded: ActiveFilter
    series: str
    coefficient_error: dict[str, float]
    zero_shift: np.ndarray
    pole_shift: np.ndarray


def _roots(c: tuple[float, float]) -> np.ndarray:
    r = np.roots([1.0, c[0], c[1]])
    return r[np.argsort(-r.imag)]


def round_filter(circuit: ActiveFilter, series: str = "E24", round_capacitors: bool = False) -> RoundedFilter:
    """Round every resistor (and optionally the capacitors) to the nearest preferred value.

    Parameters
    ----------
    circuit : ActiveFilter
        Exact design.
    series : {"E12", "E24", "E96"}, optional
        Preferred-number series.
    round_capacitors : bool, optional
        Round ``C1, C2`` too (to the same series).

    Returns
    -------
    RoundedFilter
    """
    R = {k: nearest_preferred(v, series) for k, v in circuit.R.items()}
    C1 = nearest_preferred(circuit.C1, series) if round_capacitors else circuit.C1
    C2 = nearest_preferred(circuit.C2, series) if round_capacitors else circuit.C2
    rnd = ActiveFilter(R, C1, C2)
    e = circuit.coefficients()
    r = rnd.coefficients()
    err = {name: (rv - ev) / ev if ev != 0 else rv - ev for name, ev, rv in zip(e._fields, e, r, strict=True)}
    err["gain"] = (rnd.gain - circuit.gain) / circuit.gain
    zs = _roots((r.b1, r.b2)) - _roots((e.b1, e.b2))
    ps = _roots((r.a1, r.a2)) - _roots((e.a1, e.a2))
    return RoundedFilter(circuit, rnd, series, err, zs, ps)
