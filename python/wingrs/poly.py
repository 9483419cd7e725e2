"""Polynomial matrices, computed by the Rust core.

Holds: :class:`PolyMatrix` (comparable, picklable) and polynomial text helpers.

Coefficients are ordered highest power first, as in :func:`numpy.polyval` and
python-control. A polynomial matrix with entries of degree ``d`` is an array of
shape ``(rows, cols, d + 1)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from ._equality import ValueEquality
from ._validation import as_real_array, check_memory
from .errors import InputError

__all__ = ["PolyMatrix", "poly_to_str", "trim_leading"]


def _as_poly_array(p: Any, name: str) -> np.ndarray:
    arr = as_real_array(p, name, ndim=3)
    if arr.shape[0] != arr.shape[1]:
        raise InputError(f"`{name}` must be square (m, m, L); got shape {arr.shape}")
    return arr


def trim_leading(c: np.ndarray, rtol: float = 0.0) -> np.ndarray:
    """Drop leading (highest-power) coefficients that are zero (or below ``rtol * max``).

    Parameters
    ----------
    c : array_like
        Coefficients, highest power first.
    rtol : float, optional
        Relative threshold for a coefficient to count as zero.
    """
    c = np.asarray(c, dtype=float)
    if c.size == 0:
        return np.zeros(1)
    thresh = rtol * np.max(np.abs(c)) if rtol > 0 else 0.0
    nz = np.flatnonzero(np.abs(c) > thresh)
    return c[nz[0]:] if nz.size else np.zeros(1)


def poly_to_str(c: np.ndarray, var: str = "s", digits: int = 6) -> str:
    """Readable text for coefficients ordered highest power first.

    Parameters
    ----------
    c : array_like
        Coefficients, highest power first.
    var : str, optional
        Name of the variable.
    digits : int, optional
        Significant digits.
    """
    c = np.asarray(c, dtype=float)
    deg = c.size - 1
    terms: list[str] = []
    for k, a in enumerate(c):
        p = deg - k
        if a == 0:
            continue
        mag = f"{abs(a):.{digits}g}"
        if p == 0:
            body = mag
        elif p == 1:
            body = var if mag == "1" else f"{mag} {var}"
        else:
            body = f"{var}^{p}" if mag == "1" else f"{mag} {var}^{p}"
        sign = "-" if a < 0 else "+"
        terms.append(f"{sign} {body}")
    if not terms:
        return "0"
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else "-" + text[2:]


class PolyMatrix(ValueEquality):
    """A square matrix of real polynomials in ``s``.

    Parameters
    ----------
    coeffs : array_like, shape (m, m, L)
        Coefficients of every entry, highest power first.

    Examples
    --------
    >>> import numpy as np
    >>> from wingrs.poly import PolyMatrix
    >>> P = PolyMatrix(np.array([[[1.0, 2.0], [0.0, 1.0]], [[0.0, 3.0], [1.0, 0.0]]]))
    >>> P.det()
    array([ 1.,  2., -3.])
    """

    def __init__(self, coeffs: Any) -> None:
        self._c = _as_poly_array(coeffs, "coeffs")
        self._c.setflags(write=False)

    def __setstate__(self, state: dict[str, Any]) -> None:
        PolyMatrix.__init__(self, state["_c"])

    @property
    def coeffs(self) -> np.ndarray:
        """Coefficient array (m, m, L), highest power first (read-only)."""
        return self._c

    @property
    def size(self) -> int:
        """Number of rows (= columns) m."""
        return int(self._c.shape[0])

    @property
    def degree(self) -> int:
        """Largest degree of any entry."""
        nz = np.flatnonzero(np.any(self._c != 0, axis=(0, 1)))
        return int(self._c.shape[2] - 1 - nz[0]) if nz.size else 0

    def _asc(self) -> np.ndarray:
        return np.ascontiguousarray(self._c[:, :, ::-1])

    def __call__(self, s: Any) -> np.ndarray:
        """Evaluate at complex points: shape ``(m, m)`` for a scalar, else ``(len(s), m, m)``."""
        pts = np.atleast_1d(np.asarray(s, dtype=complex))
        if pts.ndim != 1:
            raise InputError(f"`s` must be a scalar or 1-D; got shape {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise InputError(f"`s` has a non-finite entry {pts[~np.isfinite(pts)][0]}")
        check_memory(pts.size * self.size**2 * 16.0, f"P(s) at {pts.size} points")
        ones = np.ones(1)
        out = _core.eval_rational_matrix(self._asc(), ones, np.ascontiguousarray(pts))
        return out[0] if np.ndim(s) == 0 else out

    def det(self) -> np.ndarray:
        """Determinant polynomial, highest power first (exact expansion in Rust)."""
        return _core.poly_det(self._asc())[::-1].copy()

    def adjugate(self) -> PolyMatrix:
        """The adjugate matrix: ``adj(P) P = P adj(P) = det(P) I``."""
        return PolyMatrix(_core.poly_adjugate(self._asc())[:, :, ::-1])

    def derivative(self) -> PolyMatrix:
        """Entry-wise derivative with respect to ``s``."""
        return PolyMatrix(_core.poly_derivative(self._asc())[:, :, ::-1])

    def __matmul__(self, other: PolyMatrix) -> PolyMatrix:
        if not isinstance(other, PolyMatrix):
            return NotImplemented
        return PolyMatrix(_core.poly_matmul(self._asc(), other._asc())[:, :, ::-1])

    def __add__(self, other: PolyMatrix) -> PolyMatrix:
        if not isinstance(other, PolyMatrix):
            return NotImplemented
        if other.size != self.size:
            raise InputError(f"sizes differ: {self.size} and {other.size}")
        L = max(self._c.shape[2], other._c.shape[2])
        return PolyMatrix(_pad(self._c, L) + _pad(other._c, L))

    def __sub__(self, other: PolyMatrix) -> PolyMatrix:
        if not isinstance(other, PolyMatrix):
            return NotImplemented
        return self + PolyMatrix(-other._c)

    def truncate(self, degree: int) -> PolyMatrix:
        """Keep only the terms of power ``<= degree`` (the thesis's numerator reduction).

        Parameters
        ----------
        degree : int
            Highest power kept (>= 0).
        """
        L = self._c.shape[2]
        if degree < 0:
            raise InputError(f"`degree` must be >= 0; got {degree}")
        keep = min(L, degree + 1)
        return PolyMatrix(self._c[:, :, L - keep:])

    def to_str(self, var: str = "s", digits: int = 6) -> list[list[str]]:
        """Entries as readable strings.

        Parameters
        ----------
        var : str, optional
            Name of the variable.
        digits : int, optional
            Significant digits.
        """
        return [[poly_to_str(trim_leading(self._c[i, j]), var, digits) for j in range(self.size)]
                for i in range(self.size)]

    def __repr__(self) -> str:
        rows = self.to_str()
        return "PolyMatrix([" + ",\n           ".join("[" + ", ".join(r) + "]" for r in rows) + "])"


def _pad(c: np.ndarray, L: int) -> np.ndarray:
    if c.shape[2] == L:
        return c
    out = np.zeros(c.shape[:2] + (L,))
    out[:, :, L - c.shape[2]:] = c
    return out
