"""The aerodynamic lag term a wing model is built from (Roger's form, realised as states) and its checks.

A wing model with lags is

``[A0 s^2 + (A1 + v B) s + (A2 + v^2 C) + sum_j v^2 D_j s / (s + beta_j v / b)] q = f + delta``

where ``b`` is the model's ``reference_length`` (the semichord of a section) and the lag
roots ``-beta_j v / b`` scale with the air speed ``v``. With the reduced frequency
variable ``p = s b / v`` a lag term is ``v^2 D_j p / (p + beta_j)``: Roger's form of a
rational-function approximation of the generalised aerodynamic forces, and the form of
R. T. Jones' approximation of Theodorsen's function.

``D_j`` is held factored, ``D_j = E_j F_j`` with ``E_j`` ``m x r`` and ``F_j`` ``r x m`` (``r`` lag
states ``x_j' = F_j q' - a_j x_j``, force ``v^2 E_j x_j``); a full ``D`` is ``E = D``, ``F = I`` (``m``
states, ``x_j = s / (s + a_j) q``). This is what the Rust core integrates, whatever form a lag was
stated in (:mod:`wingrs.lags.forms`).

Holds: :class:`AeroLag` (its forces at harmonic motion and the names of its states),
:func:`full_term` and :func:`factored_term` (the checks of the two shapes), :func:`as_beta`,
:func:`as_reference_length`, :func:`lag_to_dict` (the model-file form of a term) and
:data:`MAX_LAG_STATES`.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_matrix, as_positive, show
from ..errors import InputError

__all__ = ["AeroLag", "full_term", "factored_term", "as_beta", "as_reference_length", "lag_to_dict", "MAX_LAG_STATES"]

#: Largest total number of lag states of one model.
MAX_LAG_STATES = 64


@dataclass(frozen=True, eq=False)
class AeroLag:
    """One aerodynamic lag term ``v^2 E F s / (s + beta v / b)``.

    Attributes
    ----------
    beta : float
        The lag coefficient (> 0); the lag root is ``-beta v / b``.
    E : ndarray, shape (m, r)
        How the lag states force the structure (read-only).
    F : ndarray, shape (r, m)
        Which rates drive the lag states (read-only; the identity for a full ``D``).
    full : bool
        True when the term was given as a full ``D`` (then ``E = D`` and ``F = I``).
    """

    beta: float
    E: np.ndarray
    F: np.ndarray
    full: bool

    @property
    def D(self) -> np.ndarray:
        """The coefficient matrix ``D = E F`` (m x m)."""
        return self.E.copy() if self.full else self.E @ self.F

    @property
    def states(self) -> int:
        """Number of lag states ``r``."""
        return int(self.F.shape[0])

    def root(self, v: float, reference_length: float) -> float:
        """The lag root ``-beta v / b``.

        Parameters
        ----------
        v : float
            Air speed.
        reference_length : float
            The model's ``b``.
        """
        return -self.beta * float(v) / reference_length

    def forces(self, p: Any) -> np.ndarray:
        """The term's forces per ``v^2`` at reduced frequencies ``p = s b / v``: ``D p / (p + beta)``.

        Parameters
        ----------
        p : array_like
            Reduced frequencies (``i k`` for harmonic motion), shape (K,).

        Returns
        -------
        ndarray, shape (K, m, m)
        """
        pp = np.asarray(p, dtype=complex).reshape(-1, 1, 1)
        return np.asarray(self.D * (pp / (pp + self.beta)))

    def state_labels(self, j: int, dofs: Sequence[str]) -> list[str]:
        """The names of this term's states as the ``j``-th lag of a model with these degrees of freedom:
        ``lag<j>[<dof>]`` for a full ``D`` (the state ``s / (s + a_j) q``), ``lag<j>[<k>]`` for a factored one.

        Parameters
        ----------
        j : int
            The term's index among the model's lags.
        dofs : sequence of str
            The model's degrees of freedom.
        """
        labels = list(dofs) if self.full else [str(k) for k in range(self.states)]
        return [f"lag{j}[{x}]" for x in labels]

    def _key(self) -> tuple[Any, ...]:
        return (self.beta, self.full, self.E.shape, self.E.tobytes(), self.F.shape, self.F.tobytes())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, AeroLag):
            return NotImplemented
        return (self.beta == other.beta and self.full == other.full and np.array_equal(self.E, other.E)
                and np.array_equal(self.F, other.F))

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        return f"AeroLag(beta={self.beta!r}, states={self.states}{', full' if self.full else ''})"


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def full_term(name: str, m: int, beta: Any, D: Any) -> AeroLag:
    """A checked term ``v^2 D s / (s + beta v / b)`` with a full ``D`` (m lag states).

    Parameters
    ----------
    name : str
        The term's name in messages (``lags[0]``).
    m : int
        Degrees of freedom of the model.
    beta, D : float, array_like (m, m)
        The lag coefficient and the coefficient matrix.
    """
    b = as_beta(beta, f"{name}.beta")
    d = as_matrix(D, f"{name}.D")
    if d.shape != (m, m):
        raise InputError(f"`{name}.D` must be {m} x {m} (like A0); got shape {d.shape}")
    return AeroLag(b, _frozen(d), _frozen(np.eye(m)), True)


def factored_term(name: str, m: int, beta: Any, E: Any, F: Any) -> AeroLag:
    """A checked term ``v^2 E F s / (s + beta v / b)`` (``E`` m x r, ``F`` r x m: r lag states, r <= m).

    Parameters
    ----------
    name : str
        The term's name in messages (``lags[0]``).
    m : int
        Degrees of freedom of the model.
    beta, E, F : float, array_like
        The lag coefficient and the factors of ``D = E F``.
    """
    b = as_beta(beta, f"{name}.beta")
    e, f = as_matrix(E, f"{name}.E"), as_matrix(F, f"{name}.F")
    r = e.shape[1]
    if e.shape[0] != m:
        raise InputError(f"`{name}.E` must have m = {m} rows (E is m x r); got shape {e.shape}")
    if f.shape != (r, m):
        raise InputError(f"`{name}.F` must be {r} x {m} (F is r x m, r = the columns of E); got shape {f.shape}")
    if r > m:
        raise InputError(f"`{name}.E` has {r} columns; a factored lag has at most m = {m} states (give D instead)")
    return AeroLag(b, _frozen(e), _frozen(f), False)


def as_beta(x: Any, name: str) -> float:
    """A lag coefficient: finite and > 0.

    Parameters
    ----------
    x : float
        The value given.
    name : str
        Its name in messages.
    """
    if isinstance(x, bool) or not isinstance(x, (numbers.Real, np.ndarray)):
        raise InputError(f"`{name}` must be a number > 0 (the lag root is -beta v / b); got {show(x)}")
    if isinstance(x, np.ndarray) and x.ndim != 0:
        raise InputError(f"`{name}` must be a number > 0; got an array of shape {x.shape}")
    return as_positive(float(x), name)


def as_reference_length(x: Any) -> float | None:
    """A checked ``reference_length`` (None stays None).

    Parameters
    ----------
    x : float or None
        The value given.
    """
    if x is None:
        return None
    if isinstance(x, bool) or not isinstance(x, (numbers.Real, np.ndarray)):
        raise InputError(f"`reference_length` must be a length > 0 (the b of p = s b / v); got {show(x)}")
    return as_positive(float(x), "reference_length")


def lag_to_dict(lag: AeroLag, plain: bool = False) -> dict[str, Any]:
    """The model-file form of a lag: ``{"beta", "D"}`` or ``{"beta", "E", "F"}``.

    Parameters
    ----------
    lag : AeroLag
        The term.
    plain : bool, optional
        Matrices as nested lists instead of arrays (copies).
    """
    conv = (lambda a: a.tolist()) if plain else (lambda a: a.copy())
    if lag.full:
        return {"beta": lag.beta, "D": conv(lag.E)}
    return {"beta": lag.beta, "E": conv(lag.E), "F": conv(lag.F)}
