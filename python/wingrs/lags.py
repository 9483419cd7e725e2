"""Aerodynamic lag terms of a wing model (Roger's form) and their checks.

A wing model with lags is

``[A0 s^2 + (A1 + v B) s + (A2 + v^2 C) + sum_j v^2 D_j s / (s + beta_j v / b)] q = f + delta``

where ``b`` is the model's ``reference_length`` (the semichord of a section) and the lag
roots ``-beta_j v / b`` scale with the air speed ``v``. With the reduced frequency
variable ``p = s b / v`` a lag term is ``v^2 D_j p / (p + beta_j)``: Roger's form of a
rational-function approximation of the generalised aerodynamic forces, and the form of
R. T. Jones' approximation of Theodorsen's function.

``D_j`` may be given in full (``m x m``: ``m`` lag states, ``x_j = s / (s + a_j) q``) or
factored, ``D_j = E_j F_j`` with ``E_j`` ``m x r`` and ``F_j`` ``r x m`` (``r`` lag states
``x_j' = F_j q' - a_j x_j``, force ``v^2 E_j x_j``): a rank-one term, as from a
minimum-state fit or a typical section, then costs one state instead of ``m``.

Holds: :class:`AeroLag`, :func:`as_lags` (the one validation site of ``lags`` and
``reference_length``), :func:`lag_to_dict` and :func:`lag_from_fields` (the model-file form).
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validation import as_matrix, as_positive
from .errors import InputError

__all__ = ["AeroLag", "as_lags", "as_reference_length", "lag_to_dict", "MAX_LAG_STATES"]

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


def _one_lag(item: Any, j: int, m: int) -> AeroLag:
    name = f"lags[{j}]"
    if isinstance(item, AeroLag):
        if item.E.shape[0] != m:
            raise InputError(f"`{name}` is a lag of a {item.E.shape[0]}-DOF model; this model has m = {m}")
        return item
    if isinstance(item, Mapping):
        return lag_from_fields(item, name, m)
    if isinstance(item, (str, bytes)) or not isinstance(item, Sequence) or len(item) not in (2, 3):
        raise InputError(f"`{name}` must be (D, beta) or (E, F, beta); got {_show(item)}")
    if len(item) == 2:
        return _make(name, m, beta=item[1], D=item[0])
    return _make(name, m, beta=item[2], E=item[0], F=item[1])


def _make(name: str, m: int, *, beta: Any, D: Any = None, E: Any = None, F: Any = None) -> AeroLag:
    b = as_beta(beta, f"{name}.beta")
    if D is not None:
        d = as_matrix(D, f"{name}.D")
        if d.shape != (m, m):
            raise InputError(f"`{name}.D` must be {m} x {m} (like A0); got shape {d.shape}")
        return AeroLag(b, _frozen(d), _frozen(np.eye(m)), True)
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
        raise InputError(f"`{name}` must be a number > 0 (the lag root is -beta v / b); got {_show(x)}")
    if isinstance(x, np.ndarray) and x.ndim != 0:
        raise InputError(f"`{name}` must be a number > 0; got an array of shape {x.shape}")
    return as_positive(float(x), name)


def lag_from_fields(fields: Mapping[str, Any], name: str, m: int) -> AeroLag:
    """A lag from ``{"beta": ..., "D": ...}`` or ``{"beta": ..., "E": ..., "F": ...}``.

    Parameters
    ----------
    fields : mapping
        The table of one lag.
    name : str
        Its name in messages (``lags[0]``).
    m : int
        Degrees of freedom of the model.
    """
    keys = set(fields)
    unknown = keys - {"beta", "D", "E", "F"}
    if unknown:
        raise InputError(f"unknown field `{name}.{sorted(unknown)[0]}`; a lag has beta and D (or E and F)")
    if "beta" not in keys:
        raise InputError(f"missing field `{name}.beta` (the lag root is -beta v / b)")
    if "D" in keys and keys & {"E", "F"}:
        raise InputError(f"`{name}` gives D and E/F; give either D or both E and F")
    if "D" in keys:
        return _make(name, m, beta=fields["beta"], D=fields["D"])
    if not {"E", "F"} <= keys:
        missing = "D" if not keys & {"E", "F"} else ("F" if "E" in keys else "E")
        raise InputError(f"missing field `{name}.{missing}` (a lag has D, or E and F with D = E F)")
    return _make(name, m, beta=fields["beta"], E=fields["E"], F=fields["F"])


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
        raise InputError(f"`reference_length` must be a length > 0 (the b of p = s b / v); got {_show(x)}")
    return as_positive(float(x), "reference_length")


def as_lags(lags: Any, m: int, reference_length: Any) -> tuple[tuple[AeroLag, ...], float | None]:
    """Checked lag terms and reference length of an ``m``-DOF model.

    Parameters
    ----------
    lags : sequence or None
        Items ``(D, beta)``, ``(E, F, beta)``, mappings with those keys, or :class:`AeroLag`.
    m : int
        Degrees of freedom.
    reference_length : float or None
        Required (> 0) when there are lags.

    Returns
    -------
    lags : tuple of AeroLag
    reference_length : float or None
    """
    ref = as_reference_length(reference_length)
    if lags is None:
        return (), ref
    if isinstance(lags, (str, bytes, Mapping, np.ndarray)) or not isinstance(lags, Sequence):
        raise InputError(f"`lags` must be a list of (D, beta) or (E, F, beta) terms; got {_show(lags)}")
    out = tuple(_one_lag(item, j, m) for j, item in enumerate(lags))
    total = sum(lag.states for lag in out)
    if total > MAX_LAG_STATES:
        raise InputError(f"`lags` add {total} lag states; at most {MAX_LAG_STATES} are supported")
    if out and ref is None:
        raise InputError("missing `reference_length`: a model with lags needs the b of its lag roots "
                         "-beta v / b (the semichord for a section; 1 for a nondimensional model)")
    return out, ref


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


def _show(x: Any) -> str:
    text = repr(x)
    return text if len(text) <= 60 else text[:57] + "..."
