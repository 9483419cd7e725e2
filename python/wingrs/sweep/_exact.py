"""Exact, mergeable sums of float64 values: sweep statistics that do not depend on the chunking.

A sweep cell's runs are simulated in chunks (on this machine or as Dask tasks) and reduced
per chunk, so the client receives a few integers per chunk instead of every run's numbers.
Floating-point sums depend on the order of the additions; these do not: every finite double
is an integer multiple of ``2**-1126`` once its significand is scaled to an integer, so the
sum (and the sum of squares, in units of ``2**-2252``) is held exactly as a Python integer.
Merging two chunks adds integers, and the mean and the standard deviation are rounded once,
correctly, at the end. Any split of the runs into chunks, reduced in any order, gives the
same bits.

Holds: :class:`ExactMoments`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ExactMoments"]

#: ``x = M * 2**(e - 53)`` with integer ``|M| < 2**53`` and ``e >= -1073`` (frexp of the least subnormal).
_SCALE = 1126
#: Values reduced per block: every per-shift partial sum of limb products stays below 2**53 (each
#: product is below 2**37), so float64 ``bincount`` adds these integers exactly.
_BLOCK = 1 << 15


def _significands(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Integer significands ``M`` (as exact float64) and shifts ``s >= 0`` with ``x = M * 2**(s - 1126)``."""
    mant, expo = np.frexp(x)
    return np.ldexp(mant, 53), expo.astype(np.intp) + (_SCALE - 53)


def _binned(weights: np.ndarray, shift: np.ndarray, into: dict[int, int], scale: int = 1, lift: int = 0) -> None:
    """``into[scale * s] += (sum of the integer weights with shift s) << lift``, exactly."""
    sums = np.bincount(shift, weights=weights)
    for s in np.flatnonzero(sums):
        key = scale * int(s)
        into[key] = into.get(key, 0) + (int(sums[s]) << lift)


def _sum_block(sig: np.ndarray, shift: np.ndarray, into: dict[int, int]) -> None:
    """Bin ``M`` split in limbs ``hi * 2**26 + lo`` (``|hi| <= 2**27``, ``0 <= lo < 2**26``)."""
    hi = np.floor(sig * 2.0**-26)
    _binned(hi, shift, into, lift=26)
    _binned(sig - hi * 2.0**26, shift, into)


def _squares_block(sig: np.ndarray, shift: np.ndarray, into: dict[int, int]) -> None:
    """Bin ``M**2`` from ``|M| = a 2**36 + b 2**18 + c`` (18-bit limbs, products below 2**37), at shift ``2 s``."""
    m = np.abs(sig)
    a = np.floor(m * 2.0**-36)
    ab = np.floor(m * 2.0**-18)
    b = ab - a * 2.0**18
    c = m - ab * 2.0**18
    for coef, lift in ((c * c, 0), (2 * b * c, 18), (b * b + 2 * a * c, 36), (2 * a * b, 54), (a * a, 72)):
        _binned(coef, shift, into, scale=2, lift=lift)


def _total(binned: dict[int, int]) -> int:
    return sum(v << s for s, v in binned.items())


@dataclass(frozen=True)
class ExactMoments:
    """Count, exact sum and exact sum of squares of a set of float64 values.

    ``total`` is the sum in units of ``2**-1126`` and ``squares`` the sum of squares in
    units of ``2**-2252`` (kept only if ``with_squares``). Non-finite values are not summed; they
    are counted in ``nan``, ``posinf``, ``neginf`` and make the mean and deviation NaN or
    infinite as numpy's would be.
    """

    count: int = 0
    total: int = 0
    squares: int = 0
    nan: int = 0
    posinf: int = 0
    neginf: int = 0
    with_squares: bool = False

    @classmethod
    def of(cls, values: np.ndarray, squares: bool = False) -> ExactMoments:
        """The moments of a 1-D array (sum of squares too if ``squares``)."""
        x = np.ascontiguousarray(values, dtype=np.float64).ravel()
        finite = np.isfinite(x)
        nan = int(np.isnan(x).sum())
        posinf = int((x == np.inf).sum())
        neginf = int((x == -np.inf).sum())
        xf = x if finite.all() else x[finite]
        sums: dict[int, int] = {}
        sqs: dict[int, int] = {}
        for start in range(0, xf.size, _BLOCK):
            sig, shift = _significands(xf[start:start + _BLOCK])
            _sum_block(sig, shift, sums)
            if squares:
                _squares_block(sig, shift, sqs)
        return cls(int(x.size), _total(sums), _total(sqs), nan, posinf, neginf, squares)

    def __add__(self, other: ExactMoments) -> ExactMoments:
        return ExactMoments(self.count + other.count, self.total + other.total, self.squares + other.squares,
                            self.nan + other.nan, self.posinf + other.posinf, self.neginf + other.neginf,
                            self.with_squares and other.with_squares)

    def _nonfinite(self) -> float | None:
        if self.nan or (self.posinf and self.neginf):
            return math.nan
        if self.posinf:
            return math.inf
        if self.neginf:
            return -math.inf
        return None

    def mean(self) -> float:
        """The mean, correctly rounded (NaN for no values)."""
        if self.count == 0:
            return math.nan
        bad = self._nonfinite()
        if bad is not None:
            return bad
        try:
            return self.total / (self.count << _SCALE)  # int / int is correctly rounded
        except OverflowError:
            return math.copysign(math.inf, self.total)

    def std(self, ddof: int = 1) -> float:
        """The standard deviation (``ddof`` as numpy's), from the exact variance rounded once."""
        if not self.with_squares:
            raise ValueError("these moments were reduced without squares: ExactMoments.of(..., squares=True)")
        n = self.count
        if n - ddof <= 0:
            return math.nan
        if self._nonfinite() is not None:
            return math.nan
        num = n * self.squares - self.total * self.total  # n^2 var (ddof 0), exactly, in units of 2**-2252
        try:
            var = num / ((n * (n - ddof)) << (2 * _SCALE))
        except OverflowError:
            return math.inf
        return math.sqrt(var)
