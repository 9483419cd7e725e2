"""The wing model's evaluations: impedance, determinant, numerator, transfer matrix,
state space and poles, with and without aerodynamic lag terms.

Holds :class:`ModelForms` (a base class of :class:`wingrs.WingModel`: it needs the model's
``_core``, ``size``, ``lags``, ``dofs``, ``inputs`` and ``outputs``). The computations run in
the Rust core (``rust/src/model.rs``, ``rust/src/model/lags.rs``).

The exact polynomial forms. Without lags ``G = adj M / det M`` (``det M`` of degree ``2m``).
With lags the lag denominators ``(s + a_j)``, ``a_j = beta_j v / b``, are cleared by the
lag pencil

``P(s, v) = [[M(s, v), v^2 E_1, ..., v^2 E_n], [-s F_1, (s + a_1) I, ...], ..., [-s F_n, ..., (s + a_n) I]]``

(size ``m + sum r_j``, entries of degree <= 2): ``det P = det M_lag(s, v) prod (s + a_j)^(r_j)``
is the characteristic polynomial of the state matrix (times ``det A0``) and the leading
``m x m`` block of ``adj P`` over ``det P`` is ``G(s, v)`` exactly.

The reduced numerator. The thesis's reduced plant (equation 3.8) keeps the powers 0 and 1
of the numerator over the full determinant. A lag model is reduced by the same rule on its
exact form above: ``G_r(s) = (N_0 + N_1 s) / Delta(s)`` with ``N(s) = [adj P]_(m x m)`` and
``Delta = det P``, which keeps every pole (structural and lag) and agrees with ``G`` to first
order at ``s = 0`` (``G - G_r = O(s^2)``). At ``v = 0`` the lag roots are at ``s = 0``, ``N``
and ``Delta`` share the factor ``s^(sum r_j)`` and ``N_0 = N_1 = 0``: the reduced lag model is
undefined there and refused.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_int, as_speed
from .errors import InputError
from .lags import AeroLag
from .lti import StateSpace, TransferMatrix, _points
from .poly import PolyMatrix

__all__ = ["ModelForms"]


class ModelForms:
    """The evaluations of :class:`wingrs.WingModel` (a base class)."""

    _core: Any
    _lags: tuple[AeroLag, ...]

    size: Any
    dofs: Any
    inputs: Any
    outputs: Any

    def _check_core_size(self, what: str) -> None:
        raise NotImplementedError

    def _degree(self, reduced: bool, numerator_degree: int | None, v: float) -> int | None:
        full = int(self._core.n_states) - 2
        if numerator_degree is not None:
            if reduced:
                raise InputError("give either `reduced=True` or `numerator_degree`, not both")
            deg = as_int(numerator_degree, "numerator_degree", minimum=0, maximum=full)
        elif reduced:
            deg = min(1, full)
        else:
            return None
        if self._lags and v == 0.0 and deg < full:
            what = "reduced=True" if reduced else f"numerator_degree={deg}"
            raise InputError(f"`{what}` is undefined for a model with lags at v = 0: the lag roots -beta v / b are "
                             "at s = 0 and cancel the numerator's low powers; use v > 0 or the full model")
        return deg

    def impedance(self, v: float) -> PolyMatrix:
        """The polynomial part ``A0 s^2 + (A1 + v B) s + (A2 + v^2 C)`` of ``M(s, v)``.

        For a model with lags this is ``M`` without the lag terms; :meth:`pencil` is the
        polynomial matrix that includes them.

        Parameters
        ----------
        v : float
            Air speed (>= 0).

        Returns
        -------
        PolyMatrix
            m x m, entries of degree 2.
        """
        return PolyMatrix(self._core.impedance(as_speed(v))[:, :, ::-1])

    def pencil(self, v: float) -> PolyMatrix:
        """The polynomial matrix whose determinant is :meth:`determinant`.

        ``M(s, v)`` without lags; with lags the lag pencil of :mod:`wingrs.modelforms`
        (size ``m`` plus the lag states), whose leading ``m x m`` block of the inverse is
        ``G(s, v)``.

        Parameters
        ----------
        v : float
            Air speed (>= 0).

        Returns
        -------
        PolyMatrix
            Entries of degree <= 2.
        """
        return PolyMatrix(self._core.pencil(as_speed(v))[:, :, ::-1])

    def determinant(self, v: float) -> np.ndarray:
        """The characteristic polynomial ``Delta(s, v)``.

        ``det M(s, v)`` without lags; with lags ``det M_lag(s, v) prod_j (s + beta_j v / b)^(r_j)``
        (the determinant of :meth:`pencil`). ``Delta / det A0`` is the characteristic
        polynomial of :meth:`state_matrix`.

        Parameters
        ----------
        v : float
            Air speed (>= 0).

        Returns
        -------
        ndarray, shape (n + 1,)
            Coefficients, highest power first; ``n`` = :attr:`n_states` (``2m`` without lags).
        """
        vv = as_speed(v)
        self._check_core_size("the determinant")
        return self._core.determinant(vv)[::-1].copy()

    def determinant_table(self) -> np.ndarray:
        """Coefficients of ``Delta(s, v)`` as a polynomial in both ``s`` and ``v``.

        Returns
        -------
        ndarray, shape (n + 1, n + 1)
            ``T[i, j]`` multiplies ``s^i v^j`` (ascending powers in both); ``n`` = :attr:`n_states`.

        Notes
        -----
        ``Delta(s, v)`` has degree at most ``n`` in ``v`` (2 per row of ``M``, 1 per lag row
        of the pencil); the table is the exact interpolant through ``v = 0, 1, ..., n``
        (small integers, so the Vandermonde solve is well conditioned for small ``n``).
        """
        self._check_core_size("the determinant table")
        n = int(self._core.n_states)
        nodes = np.arange(n + 1, dtype=float)
        vals = np.array([self._core.determinant(v) for v in nodes])  # (nodes, powers of s) ascending
        V = np.vander(nodes, n + 1, increasing=True)
        return np.linalg.solve(V, vals).T

    def numerator(self, v: float, reduced: bool = False, numerator_degree: int | None = None) -> np.ndarray:
        """The numerator ``N(s, v)`` of ``G(s, v) = N / Delta``.

        ``adj M(s, v)`` without lags; with lags the leading ``m x m`` block of the adjugate of
        :meth:`pencil` (see :mod:`wingrs.modelforms` for the exact form and for what
        "reduced" means with lags).

        Parameters
        ----------
        v : float
            Air speed (>= 0).
        reduced : bool, optional
            Keep only the terms of power 0 and 1, as the thesis does (equation 3.8).
        numerator_degree : int, optional
            Keep only the terms of power ``<= numerator_degree`` (0 .. n - 2).

        Returns
        -------
        ndarray, shape (m, m, d + 1)
            Coefficients of every entry, highest power first; ``d = n - 2`` for the full
            numerator (``2(m - 1)`` without lags).
        """
        vv = as_speed(v)
        deg = self._degree(reduced, numerator_degree, vv)
        self._check_core_size("the numerator")
        return self._core.numerator(vv, deg)[:, :, ::-1].copy()

    def transfer_matrix(self, v: float, reduced: bool = False,
                        numerator_degree: int | None = None) -> TransferMatrix:
        """``G(s, v) = numerator / Delta``, full or with a truncated numerator.

        Parameters
        ----------
        v : float
            Air speed (>= 0).
        reduced : bool, optional
            Use the first-degree numerator (equation 3.8; with lags see :mod:`wingrs.modelforms`).
        numerator_degree : int, optional
            Truncate the numerator to this degree instead.

        Returns
        -------
        TransferMatrix
            Inputs named by :attr:`inputs`, outputs by :attr:`outputs`.
        """
        return TransferMatrix(self.numerator(v, reduced, numerator_degree), self.determinant(v),
                              inputs=self.inputs, outputs=self.outputs)

    def transfer_at(self, s: Any, v: float) -> np.ndarray:
        """``G(s, v) = M(s, v)^-1`` at complex points by direct inversion (no polynomial form).

        Parameters
        ----------
        s : complex or array_like of complex
            Points (1-D).
        v : float
            Air speed (>= 0).

        Returns
        -------
        ndarray of complex, shape (len(s), m, m)
        """
        vv = as_speed(v)
        return self._core.eval_full(vv, _points(s))

    def state_names(self) -> list[str]:
        """Names of the states of the full first-order form.

        The :attr:`dofs`, their rates ``d<dof>``, then per lag ``j`` its states: ``lag<j>[<dof>]``
        for a full ``D`` (the state ``s / (s + a_j) q``), ``lag<j>[<k>]`` for a factored one.
        """
        names = self.dofs + [f"d{n}" for n in self.dofs]
        for j, lag in enumerate(self._lags):
            names += lag.state_labels(j, self.dofs)
        return names

    def state_space(self, v: float, reduced: bool = False,
                    numerator_degree: int | None = None) -> StateSpace:
        """A real state-space realisation of ``G(s, v)``.

        The full model uses the second-order form with ``x = [q; q'; x_1; ...; x_n]``
        (``2m`` states plus the lag states):
        ``A = [[0, I, 0], [-A0^-1 (A2 + v^2 C), -A0^-1 (A1 + v B), -v^2 A0^-1 E_j], [0, F_j, -(beta_j v / b) I]]``,
        ``B = [0; A0^-1; 0]``, ``C = [I, 0, 0]``. A truncated numerator has no second-order
        form; it is realised in block controller form: ``n`` blocks of ``m`` states (``n`` =
        ``deg Delta`` = :attr:`n_states`), block ``k`` holding ``s^k xi`` for the partial state
        ``xi = u / Delta``; ``A`` is the block companion matrix of the monic ``Delta(s)``,
        ``B = [0; ...; 0; I]`` and ``C = [N_0, N_1, ..., N_{n-1}] / det(A0)`` where ``N_k`` are
        the numerator coefficient matrices (zero above the kept degree). Block ``k`` is scaled
        by ``w0^(n - 1 - k)``, ``w0 = |Delta(0) / det A0|^(1/n)`` (the geometric mean of the pole
        magnitudes), which balances the companion matrix. The realisation has ``n m`` states
        and reproduces ``N(s) / Delta(s)`` exactly.

        Parameters
        ----------
        v : float
            Air speed (>= 0).
        reduced : bool, optional
            Realise the first-degree numerator (equation 3.8; with lags see :mod:`wingrs.modelforms`).
        numerator_degree : int, optional
            Realise a numerator truncated to this degree.

        Returns
        -------
        StateSpace
            Inputs :attr:`inputs` (forces), outputs :attr:`outputs` (deflections); the full
            model's states are named by :meth:`state_names`.
        """
        vv = as_speed(v)
        deg = self._degree(reduced, numerator_degree, vv)
        m = self.size
        if deg is None:
            A, B, C, D = self._core.state_space_full(vv)
            states = self.state_names()
        else:
            self._check_core_size("a truncated realisation")
            A, B, C, D = self._core.state_space_truncated(vv, deg)
            nb = int(self._core.n_states)
            states = [f"xi{k}[{i}]" for k in range(nb) for i in range(m)]
        return StateSpace(A, B, C, D, inputs=self.inputs, outputs=self.outputs, states=states)

    def state_matrix(self, v: float) -> np.ndarray:
        """The n x n first-order state matrix of the full model at speed ``v`` (n = :attr:`n_states`).

        Parameters
        ----------
        v : float
            Air speed (>= 0).
        """
        return self._core.state_matrix(as_speed(v))

    def poles(self, v: float) -> np.ndarray:
        """The n open-loop poles at speed ``v`` (eigenvalues of :meth:`state_matrix`).

        With lags they include the lag roots: ``-beta_j v / b`` for every lag state the
        structure does not couple to (``m - rank D_j`` of a full ``D_j``).

        Parameters
        ----------
        v : float
            Air speed (>= 0).

        Returns
        -------
        ndarray of complex, shape (n,)
            Ordered by modulus; conjugate pairs with the positive imaginary part first.
        """
        return self._core.poles(as_speed(v))
