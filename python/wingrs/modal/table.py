"""Tabulated generalised aerodynamic forces ``Q(ik_j, M_l)`` and their interpolation in k and Mach.

A table holds ``Q`` per unit dynamic pressure (NASTRAN's ``QHH``: the force is ``q_inf Q q``) at
increasing reduced frequencies ``k_j = omega b / V`` (``j = 1 .. K``) and Mach numbers ``M_l``
(``l = 1 .. L``). Between tabulated reduced frequencies every entry is interpolated by a cubic
spline (not-a-knot; NASTRAN's ``IMETH = TCUB`` termwise cubic) or linearly (``IMETH = L``);
beyond the table it is continued linearly from the end of the spline (the p-k analysis flags
such points). Between Mach numbers it is linear; outside them it is refused (no extrapolation in
Mach).

Holds: :class:`GafTable`, :data:`INTERPOLATIONS`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import as_real_array, check_memory
from ..errors import InputError

__all__ = ["GafTable", "INTERPOLATIONS", "check_increasing"]

#: Interpolation in k.
INTERPOLATIONS = ("cubic", "linear")


def check_increasing(x: Any, name: str, minimum: float = 0.0) -> np.ndarray:
    """A finite, strictly increasing 1-D array with every entry >= ``minimum``.

    Parameters
    ----------
    x : array_like
        The values.
    name : str
        Their name in messages.
    minimum : float, optional
        The lowest value allowed.
    """
    arr = as_real_array(np.atleast_1d(x) if np.ndim(x) == 0 else x, name, ndim=1)
    if np.any(arr < minimum):
        raise InputError(f"`{name}` must be >= {minimum:g}; got {arr[arr < minimum][0]:g}")
    d = np.flatnonzero(np.diff(arr) <= 0)
    if d.size:
        i = int(d[0]) + 1
        raise InputError(f"`{name}` must be strictly increasing; {name}[{i}] = {arr[i]:g} follows "
                         f"{name}[{i - 1}] = {arr[i - 1]:g}")
    return arr


class GafTable:
    """``Q(ik, M)`` tabulated (see the module).

    Parameters
    ----------
    k : array_like, shape (K,)
        Strictly increasing reduced frequencies >= 0 (at least 2; 4 for cubic interpolation).
    Q : array_like, shape (K, m, m) or (L, K, m, m)
        Complex forces per unit dynamic pressure (one Mach number, or ``L``).
    machs : array_like, shape (L,), optional
        Strictly increasing Mach numbers >= 0; required with a 4-D ``Q``. Without it the table
        holds for every Mach number.
    interpolation : {"cubic", "linear"}, optional
        In k.
    """

    def __init__(self, k: Any, Q: Any, machs: Any = None, *, interpolation: str = "cubic") -> None:
        kk = check_increasing(k, "k")
        if interpolation not in INTERPOLATIONS:
            raise InputError(f"`interpolation` must be one of {list(INTERPOLATIONS)}; got {interpolation!r}")
        need = 4 if interpolation == "cubic" else 2
        if kk.size < need:
            raise InputError(f"`k` has {kk.size} reduced frequencies; {interpolation} interpolation needs at "
                             f"least {need}")
        try:
            q = np.asarray(Q)
        except Exception as exc:
            raise InputError(f"`Q` cannot be read as an array: {exc}") from None
        if q.dtype.kind not in "fiuc":
            raise InputError(f"`Q` must be numeric (complex); got dtype {q.dtype}")
        if machs is None:
            if q.ndim != 3:
                raise InputError(f"`Q` must have shape (len(k), m, m) = ({kk.size}, m, m) without `machs`; "
                                 f"got {q.shape}")
            q = q[None]
            mm = None
        else:
            mm = check_increasing(machs, "machs")
            if q.ndim == 3 and mm.size == 1:
                q = q[None]
            if q.ndim != 4:
                raise InputError(f"`Q` must have shape (len(machs), len(k), m, m) = ({mm.size}, {kk.size}, m, m); "
                                 f"got {q.shape}")
        L = 1 if mm is None else mm.size
        if q.shape[:2] != (L, kk.size) or q.shape[2] != q.shape[3] or q.shape[2] == 0:
            raise InputError(f"`Q` must have shape ({'' if mm is None else str(L) + ', '}{kk.size}, m, m) for "
                             f"{kk.size} reduced frequencies{'' if mm is None else f' and {L} Mach numbers'}; "
                             f"got {q.shape[1:] if mm is None else q.shape}")
        check_memory(16.0 * q.size, f"`Q` ({q.size} entries)")
        q = q.astype(complex)
        if not np.all(np.isfinite(q)):
            bad = tuple(int(i) for i in np.argwhere(~np.isfinite(q))[0])
            where = bad[1:] if mm is None else bad
            raise InputError(f"`Q` has a non-finite entry at index {where}")
        q.setflags(write=False)
        kk.setflags(write=False)
        self.k, self.Q, self.machs, self.interpolation = kk, q, mm, interpolation
        self._splines = [self._spline(q[i]) for i in range(L)]

    def _spline(self, q: np.ndarray) -> Any:
        from scipy.interpolate import CubicSpline, make_interp_spline

        y = np.concatenate([q.real, q.imag], axis=2).reshape(q.shape[0], -1)
        if self.interpolation == "cubic":
            return CubicSpline(self.k, y, axis=0, extrapolate=False)
        return make_interp_spline(self.k, y, k=1, axis=0)

    @property
    def size(self) -> int:
        """Degrees of freedom m."""
        return int(self.Q.shape[2])

    @property
    def data(self) -> np.ndarray:
        """The tabulated forces, (L, K, m, m) (L = 1 without Mach numbers)."""
        return self.Q

    def k_range(self) -> tuple[float, float]:
        """``(k_1, k_K)``."""
        return float(self.k[0]), float(self.k[-1])

    def mach_range(self) -> tuple[float, float] | None:
        """``(M_1, M_L)``, or None when the table holds for every Mach number."""
        return None if self.machs is None else (float(self.machs[0]), float(self.machs[-1]))

    def _at(self, i: int, k: np.ndarray) -> np.ndarray:
        sp = self._splines[i]
        lo, hi = self.k[0], self.k[-1]
        kin = np.clip(k, lo, hi)
        y = np.asarray(sp(kin))
        below, above = k < lo, k > hi
        if below.any() or above.any():  # linear continuation from the ends
            d1 = sp.derivative(1)
            for mask, end in ((below, lo), (above, hi)):
                if mask.any():
                    slope = np.asarray(d1(np.array([end])))
                    y[mask] = np.asarray(sp(np.array([end]))) + (k[mask] - end)[:, None] * slope
        m = self.size
        y = y.reshape(k.size, m, 2 * m)
        return y[:, :, :m] + 1j * y[:, :, m:]

    def __call__(self, k: Any, mach: float | None = None) -> np.ndarray:
        """``Q`` at reduced frequencies ``k`` and Mach number ``mach``, shape (len(k), m, m).

        Parameters
        ----------
        k : array_like
            Reduced frequencies (>= 0).
        mach : float, optional
            Mach number; required when the table has several, inside their range.
        """
        kk = np.atleast_1d(np.asarray(k, dtype=float)).ravel()
        if self.machs is None or self.machs.size == 1:
            if self.machs is not None and mach is not None and abs(float(mach) - self.machs[0]) > 1e-12:
                raise InputError(f"the table holds Mach {self.machs[0]:g} only; got mach = {float(mach):g}")
            return self._at(0, kk)
        if mach is None:
            raise InputError(f"the table has {self.machs.size} Mach numbers: give `mach`")
        mv = float(mach)
        lo, hi = self.machs[0], self.machs[-1]
        if not lo - 1e-12 <= mv <= hi + 1e-12:
            raise InputError(f"mach = {mv:g} lies outside the tabulated Mach numbers [{lo:g}, {hi:g}]")
        j = int(np.clip(np.searchsorted(self.machs, mv, side="right") - 1, 0, self.machs.size - 2))
        t = (mv - self.machs[j]) / (self.machs[j + 1] - self.machs[j])
        if t <= 0.0:
            return self._at(j, kk)
        if t >= 1.0:
            return self._at(j + 1, kk)
        return (1.0 - t) * self._at(j, kk) + t * self._at(j + 1, kk)

    def at_mach(self, mach: float | None) -> np.ndarray:
        """The tabulated forces at the table's own ``k`` for one Mach number, (K, m, m).

        Parameters
        ----------
        mach : float or None
            A tabulated Mach number (or one between them: linear), None for a Mach-independent table.
        """
        if self.machs is None:
            return self.Q[0].copy()
        return self(self.k, self.machs[0] if mach is None and self.machs.size == 1 else mach)

    def __repr__(self) -> str:
        machs = "" if self.machs is None else f", machs={self.machs.tolist()}"
        return f"GafTable(m={self.size}, k={self.k.size} from {self.k[0]:g} to {self.k[-1]:g}{machs})"
