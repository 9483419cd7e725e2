"""Linear time-invariant systems: a transfer matrix over a common denominator,
and a real state-space realisation, each convertible to python-control and scipy.

Holds: :class:`TransferMatrix`, :class:`StateSpace` (both comparable and picklable),
:func:`damping`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core
from ._equality import ValueEquality
from ._validation import as_matrix, as_real_array, check_memory
from .errors import InputError, NumericOverflowError, SingularMatrixError
from .poly import poly_to_str, trim_leading

__all__ = ["TransferMatrix", "StateSpace", "damping"]


def damping(poles: Any) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequency and damping ratio of each pole.

    Parameters
    ----------
    poles : array_like of complex
        Poles ``p``.

    Returns
    -------
    wn : ndarray
        ``|p|`` in rad/s.
    zeta : ndarray
        ``-Re(p) / |p|``; a pole at the origin (marginally stable) gets 0.
    """
    p = np.asarray(poles, dtype=complex)
    wn = np.abs(p)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(wn > 0, -p.real / np.where(wn > 0, wn, 1.0), 0.0)
    return wn, zeta


class TransferMatrix(ValueEquality):
    """A p x m matrix of rational functions over one common denominator.

    ``G(s) = num(s) / den(s)`` entry by entry.

    Parameters
    ----------
    num : array_like, shape (p, m, L)
        Numerator coefficients of every entry, highest power first.
    den : array_like, shape (K,)
        Common denominator, highest power first.
    inputs, outputs : sequence of str, optional
        Signal names (default ``u[i]`` and ``y[i]``).

    Examples
    --------
    >>> from wingrs import thesis
    >>> G = thesis.wing().transfer_matrix(0.0, reduced=True)
    >>> G.dcgain().shape
    (2, 2)
    """

    def __init__(self, num: Any, den: Any, inputs: Sequence[str] | None = None,
                 outputs: Sequence[str] | None = None) -> None:
        n = as_real_array(num, "num", ndim=3)
        d = trim_leading(as_real_array(den, "den", ndim=1))
        if np.all(d == 0):
            raise InputError("`den` is the zero polynomial")
        self._num = n
        self._den = d
        self._num.setflags(write=False)
        self._den.setflags(write=False)
        p, m = n.shape[:2]
        self.inputs = list(inputs) if inputs is not None else [f"u[{i}]" for i in range(m)]
        self.outputs = list(outputs) if outputs is not None else [f"y[{i}]" for i in range(p)]
        if len(self.inputs) != m or len(self.outputs) != p:
            raise InputError("`inputs`/`outputs` names do not match the numerator shape")

    def __getstate__(self) -> dict[str, Any]:
        return {"num": self._num, "den": self._den, "inputs": self.inputs, "outputs": self.outputs}

    def __setstate__(self, state: dict[str, Any]) -> None:
        TransferMatrix.__init__(self, state["num"], state["den"], state["inputs"], state["outputs"])

    @property
    def num(self) -> np.ndarray:
        """Numerator coefficients (p, m, L), highest power first."""
        return self._num

    @property
    def den(self) -> np.ndarray:
        """Common denominator coefficients, highest power first."""
        return self._den

    @property
    def shape(self) -> tuple[int, int]:
        """(outputs, inputs)."""
        return (int(self._num.shape[0]), int(self._num.shape[1]))

    def __call__(self, s: Any) -> np.ndarray:
        """Evaluate at complex points (vectorised in Rust).

        Parameters
        ----------
        s : complex or array_like of complex
            Evaluation points.

        Returns
        -------
        ndarray
            ``(p, m)`` for a scalar ``s``, else ``(len(s), p, m)``.
        """
        pts = _points(s)
        p, m = self.shape
        check_memory(pts.size * p * m * 16.0, f"G(s) at {pts.size} points")
        out = _core.eval_rational_matrix(
            np.ascontiguousarray(self._num[:, :, ::-1]),
            np.ascontiguousarray(self._den[::-1]),
            np.ascontiguousarray(pts),
        )
        return out[0] if np.ndim(s) == 0 else out

    def frequency_response(self, omega: Any) -> np.ndarray:
        """``G(j omega)`` for real frequencies (rad/s), shape (len(omega), p, m).

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s.
        """
        w = as_real_array(np.atleast_1d(omega), "omega", ndim=1)
        return self(1j * w)

    def dcgain(self) -> np.ndarray:
        """``G(0)``; raises :class:`SingularMatrixError` if the denominator vanishes at 0."""
        if self._den[-1] == 0:
            raise SingularMatrixError("G(s) has a pole at s = 0; the DC gain is infinite")
        return np.real(self(0.0))

    def poles(self) -> np.ndarray:
        """Roots of the common denominator."""
        return np.roots(self._den)

    def to_state_space(self) -> StateSpace:
        """A state-space realisation in block controller form (``n m`` states, ``n = deg den``).

        ``A`` is the block companion matrix of the monic denominator, ``B = [0; ...; 0; I]``;
        block ``k`` is scaled by ``w0^(n - 1 - k)``, ``w0 = |den(0)/lead|^(1/n)``, which
        balances the companion matrix. A proper (not strictly proper) entry gives ``D``.

        Returns
        -------
        StateSpace

        Raises
        ------
        InputError
            If some entry is improper (numerator degree above the denominator's).
        """
        p, m = self.shape
        den = self._den
        n = den.size - 1
        num = self._num
        L = num.shape[2]
        if L > n + 1 and np.any(num[:, :, : L - n - 1] != 0):
            raise InputError("the transfer matrix is improper (a numerator degree exceeds the denominator's)")
        N = np.zeros((p, m, n + 1))
        keep = min(L, n + 1)
        N[:, :, n + 1 - keep:] = num[:, :, L - keep:]
        lead = den[0]
        a = den / lead  # monic, highest first
        D = N[:, :, 0] / lead  # coefficient of s^n
        # strictly proper remainder: N - D * den, coefficients of s^{n-1} .. s^0
        R = (N[:, :, 1:] / lead) - D[:, :, None] * a[None, None, 1:]
        if n == 0:
            return StateSpace(np.zeros((0, 0)), np.zeros((0, m)), np.zeros((p, 0)), D,
                              inputs=self.inputs, outputs=self.outputs)
        a0 = abs(a[-1])
        w0 = a0 ** (1.0 / n) if a0 > 0 else 1.0
        ns = n * m
        A = np.zeros((ns, ns))
        for blk in range(n - 1):
            A[blk * m:(blk + 1) * m, (blk + 1) * m:(blk + 2) * m] = w0 * np.eye(m)
        for blk in range(n):  # a[n - blk] multiplies s^blk
            A[(n - 1) * m:, blk * m:(blk + 1) * m] = -a[n - blk] * w0 ** (blk - n + 1) * np.eye(m)
        B = np.zeros((ns, m))
        B[(n - 1) * m:, :] = np.eye(m)
        C = np.zeros((p, ns))
        for blk in range(n):  # R[..., n - 1 - blk] multiplies s^blk
            C[:, blk * m:(blk + 1) * m] = R[:, :, n - 1 - blk] * w0 ** (blk - n + 1)
        return StateSpace(A, B, C, D, inputs=self.inputs, outputs=self.outputs)

    def to_control(self) -> Any:
        """The same system as a python-control ``TransferFunction`` (MIMO)."""
        import control

        p, m = self.shape
        num = [[trim_leading(self._num[i, j]).tolist() for j in range(m)] for i in range(p)]
        den = [[self._den.tolist() for _ in range(m)] for _ in range(p)]
        return control.TransferFunction(num, den, inputs=self.inputs, outputs=self.outputs)

    def to_scipy(self) -> list[list[Any]]:
        """Entries as ``scipy.signal.TransferFunction`` objects (scipy has no MIMO transfer type)."""
        from scipy import signal

        p, m = self.shape
        return [[signal.TransferFunction(trim_leading(self._num[i, j]), self._den) for j in range(m)]
                for i in range(p)]

    def entry_str(self, i: int, j: int, digits: int = 6) -> str:
        """Readable numerator of entry (i, j).

        Parameters
        ----------
        i, j : int
            Entry (row, column).
        digits : int, optional
            Significant digits.
        """
        return poly_to_str(trim_leading(self._num[i, j]), digits=digits)

    def __repr__(self) -> str:
        p, m = self.shape
        rows = ["[" + ", ".join(self.entry_str(i, j) for j in range(m)) + "]" for i in range(p)]
        return (f"TransferMatrix(num=[{'; '.join(rows)}],\n"
                f"               den={poly_to_str(self._den)})")


@dataclass(frozen=True, eq=False)
class StateSpace(ValueEquality):
    """A real state-space system ``x' = A x + B u``, ``y = C x + D u``.

    Parameters
    ----------
    A, B, C, D : ndarray
        System matrices, shapes (n, n), (n, m), (p, n), (p, m).
    inputs, outputs, states : list of str, optional
        Signal names; defaults ``u[i]``, ``y[i]``, ``x[i]``.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    inputs: list[str] = field(default_factory=list)
    outputs: list[str] = field(default_factory=list)
    states: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        # A static gain has no states: A, B and C may be empty, D may not.
        A = as_real_array(self.A, "A", ndim=2, allow_empty=True)
        n = A.shape[0]
        if A.shape != (n, n):
            raise InputError(f"`A` must be square; got {A.shape}")
        B = as_real_array(self.B, "B", ndim=2, allow_empty=True)
        C = as_real_array(self.C, "C", ndim=2, allow_empty=True)
        D = as_matrix(self.D, "D")
        if B.shape[0] != n:
            raise InputError(f"`B` must have {n} rows (states); got {B.shape}")
        if C.shape[1] != n:
            raise InputError(f"`C` must have {n} columns (states); got {C.shape}")
        if D.shape != (C.shape[0], B.shape[1]):
            raise InputError(f"`D` must have shape {(C.shape[0], B.shape[1])}; got {D.shape}")
        for name, val in (("A", A), ("B", B), ("C", C), ("D", D)):
            val.setflags(write=False)
            object.__setattr__(self, name, val)
        defaults = (("inputs", B.shape[1], "u"), ("outputs", C.shape[0], "y"), ("states", n, "x"))
        for attr, count, prefix in defaults:
            names = list(getattr(self, attr)) or [f"{prefix}[{i}]" for i in range(count)]
            if len(names) != count:
                raise InputError(f"`{attr}` needs {count} names; got {len(names)}")
            object.__setattr__(self, attr, names)

    def __setstate__(self, state: dict[str, Any]) -> None:
        for key, val in state.items():
            object.__setattr__(self, key, val)
        self.__post_init__()

    @property
    def nstates(self) -> int:
        """Number of states n."""
        return int(self.A.shape[0])

    @property
    def ninputs(self) -> int:
        """Number of inputs m."""
        return int(self.B.shape[1])

    @property
    def noutputs(self) -> int:
        """Number of outputs p."""
        return int(self.C.shape[0])

    def __call__(self, s: Any) -> np.ndarray:
        """``C (sI - A)^-1 B + D`` at complex points: (p, m) or (len(s), p, m).

        Parameters
        ----------
        s : complex or array_like of complex
            Finite evaluation points.
        """
        pts = _points(s)
        n = self.nstates
        check_memory(pts.size * self.noutputs * self.ninputs * 16.0, f"the state-space response at {pts.size} points")
        eye = np.eye(n)
        out = np.empty((pts.size, self.noutputs, self.ninputs), dtype=complex)
        with np.errstate(all="ignore"):
            for k, z in enumerate(pts):
                try:
                    X = np.linalg.solve(z * eye - self.A, self.B)
                except np.linalg.LinAlgError:
                    raise SingularMatrixError(f"sI - A is singular at s = {z} (a pole)") from None
                out[k] = self.C @ X + self.D
                if not np.all(np.isfinite(out[k])):
                    raise NumericOverflowError(f"C (sI - A)^-1 B + D overflows the float64 range at s = {z} "
                                               "(too close to a pole, or `s` too large for the entries of A)")
        return out[0] if np.ndim(s) == 0 else out

    def poles(self) -> np.ndarray:
        """Eigenvalues of A."""
        return np.linalg.eigvals(self.A)

    def dcgain(self) -> np.ndarray:
        """``D - C A^-1 B``."""
        try:
            return self.D - self.C @ np.linalg.solve(self.A, self.B)
        except np.linalg.LinAlgError:
            raise SingularMatrixError("A is singular; the DC gain is infinite") from None

    def is_stable(self) -> bool:
        """True when every eigenvalue of A has a negative real part."""
        return bool(np.all(self.poles().real < 0))

    def to_control(self) -> Any:
        """The same system as a python-control ``StateSpace`` with the signal names."""
        import control

        return control.StateSpace(self.A, self.B, self.C, self.D, inputs=self.inputs,
                                  outputs=self.outputs, states=self.states)

    def to_scipy(self) -> Any:
        """The same system as ``scipy.signal.StateSpace``."""
        from scipy import signal

        return signal.StateSpace(self.A, self.B, self.C, self.D)

    def output_index(self, name: str) -> int:
        """Index of an output by name.

        Parameters
        ----------
        name : str
            Output name.
        """
        try:
            return self.outputs.index(name)
        except ValueError:
            raise InputError(f"no output named {name!r}; outputs are {self.outputs}") from None

    def input_index(self, name: str) -> int:
        """Index of an input by name.

        Parameters
        ----------
        name : str
            Input name.
        """
        try:
            return self.inputs.index(name)
        except ValueError:
            raise InputError(f"no input named {name!r}; inputs are {self.inputs}") from None


def _points(s: Any) -> np.ndarray:
    """Evaluation points: a scalar or 1-D array of finite complex numbers."""
    try:
        pts = np.atleast_1d(np.asarray(s, dtype=complex))
    except (TypeError, ValueError):
        raise InputError(f"`s` must be complex numbers; got {s!r}") from None
    if pts.ndim != 1:
        raise InputError(f"`s` must be a scalar or 1-D; got shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise InputError(f"`s` has a non-finite entry {pts[~np.isfinite(pts)][0]}")
    return np.ascontiguousarray(pts)
