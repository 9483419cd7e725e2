"""Compute, from the model, every quantity the thesis prints, and compare.

:func:`computed_values` returns ``{key: value}`` for the keys of
:data:`wingrs.reference.thesis.PRINTED`; :func:`verdict_table` pairs them with
the printed numbers and assigns each a verdict.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..model import WingModel
from .thesis import ERRATUM, NOT_REPRODUCIBLE, PRINTED, REPRODUCED, PrintedValue

__all__ = ["computed_values", "verdict_table", "Verdict", "register"]

_GROUPS: list[Callable[[WingModel], dict[str, float]]] = []


def register(func: Callable[[WingModel], dict[str, float]]) -> Callable[[WingModel], dict[str, float]]:
    """Add a function computing a group of values to :func:`computed_values`."""
    _GROUPS.append(func)
    return func


@register
def _chapter3(model: WingModel) -> dict[str, float]:
    out: dict[str, float] = {}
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


@dataclass(frozen=True)
class Verdict:
    """A printed value beside the computed one.

    Attributes
    ----------
    printed : PrintedValue
        The thesis entry.
    computed : float
        The value computed from the model.
    rel_diff : float
        ``|computed - printed| / |printed|`` (absolute difference if printed is 0).
    agrees : bool
        Within the entry's tolerance.
    verdict : str
        ``"reproduced"`` if it agrees; otherwise the documented ``"erratum"`` or
        ``"not reproducible"``; ``"unexplained"`` for a disagreement with no recorded cause.
    """

    printed: PrintedValue
    computed: float
    rel_diff: float
    agrees: bool
    verdict: str

    @property
    def consistent(self) -> bool:
        """The computed verdict is the one the table declares."""
        return self.verdict == self.printed.expect


def verdict_table(model: WingModel | None = None,
                  values: dict[str, float] | None = None) -> list[Verdict]:
    """Compare every printed value with the model.

    Parameters
    ----------
    model : WingModel, optional
        The model (default: the thesis wing).
    values : dict, optional
        Precomputed values (default: :func:`computed_values`).

    Returns
    -------
    list of Verdict
        In thesis order.
    """
    model = model or WingModel.frazer()
    vals = values if values is not None else computed_values(model)
    rows = []
    for p in PRINTED:
        if p.key not in vals:
            raise KeyError(f"no computed value for {p.key}")
        c = float(vals[p.key])
        diff = abs(c - p.printed)
        rel = diff / abs(p.printed) if p.printed != 0 else diff
        agrees = bool(diff <= p.atol + p.rtol * abs(p.printed))
        if agrees:
            verdict = REPRODUCED
        elif p.expect in (ERRATUM, NOT_REPRODUCIBLE) and p.cause:
            verdict = p.expect
        else:
            verdict = "unexplained"
        rows.append(Verdict(p, c, rel, agrees, verdict))
    return rows


def computed_values(model: WingModel | None = None) -> dict[str, float]:
    """Every computed value, keyed like :data:`~wingrs.reference.thesis.PRINTED`."""
    model = model or WingModel.frazer()
    out: dict[str, float] = {}
    for g in _GROUPS:
        out.update(g(model))
    return out
