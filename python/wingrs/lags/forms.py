"""Lag forms: the ways a lag term can be stated, one registry read by the model, its files and their readers.

Holds: :class:`LagForm` (a form's name, its fields and how they become :class:`~wingrs.lags.term.AeroLag`
terms), :data:`LAG_FORMS` (the registry), :func:`register_lag_form`, :func:`lag_form`, :func:`terms_of`
(one item of a model's ``lags``: a tuple, a mapping with its fields, or a term) and :func:`as_lags`
(the one validation site of ``lags`` and ``reference_length``), and :func:`array_fields`.

A form is how a user or a model file states aerodynamic lags; whatever the form, the model holds them
realised as Roger terms ``v^2 E F s / (s + beta v / b)``, the form the Rust core integrates, from which
its state space, poles, flutter scans, frequency form (the p-k method) and files all follow. A new form
(a minimum-state approximation with its lag matrix, a Padé form of another aerodynamic function) is one
module that builds those terms from its fields, plus one :func:`register_lag_form`: ``WingModel(lags=...)``
takes ``{"form": NAME, ...}``, and a model file's ``[[lags]]`` table ``form = NAME`` with its fields (in
``.npz`` archives its array fields are members ``lag<j>_<field>``). A table without ``form`` is ``roger``
(``beta`` and ``D``) or ``factored`` (``beta``, ``E`` and ``F``), as model files have always been.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._registry import Registry
from .._validation import show
from ..errors import InputError
from .term import MAX_LAG_STATES, AeroLag, as_reference_length

__all__ = ["LagForm", "LAG_FORMS", "register_lag_form", "lag_form", "terms_of", "as_lags", "array_fields"]


@dataclass(frozen=True)
class LagForm:
    """One way to state lag terms.

    Attributes
    ----------
    name : str
        The form's name (``form = NAME`` in a model file).
    fields : tuple of str
        The fields of its table, in order (all required but ``optional``).
    arrays : tuple of str
        The fields that hold arrays (a model file checks their nesting; an ``.npz`` archive keeps them as
        members).
    build : callable
        ``build(fields, name, m) -> tuple of AeroLag``: the checked terms of one table of an ``m``-DOF model,
        ``name`` the table's name in messages (``lags[0]``), each error naming ``name.<field>``.
    summary : str
        What the form is, in one line.
    optional : tuple of str
        Fields that may be left out.
    """

    name: str
    fields: tuple[str, ...]
    arrays: tuple[str, ...]
    build: Callable[[Mapping[str, Any], str, int], tuple[AeroLag, ...]]
    summary: str
    optional: tuple[str, ...] = ()

    def terms(self, fields: Mapping[str, Any], name: str, m: int) -> tuple[AeroLag, ...]:
        """The terms of one table of this form, its fields checked first.

        Parameters
        ----------
        fields : mapping
            The table (``form`` may be among its keys).
        name : str
            Its name in messages (``lags[0]``).
        m : int
            Degrees of freedom of the model.
        """
        keys = set(fields) - {"form"}
        unknown = sorted(keys - set(self.fields))
        if unknown:
            raise InputError(f"unknown field `{name}.{unknown[0]}`; a {self.name} lag has "
                             f"{', '.join(self.fields)}")
        missing = [f for f in self.fields if f not in keys and f not in self.optional]
        if missing:
            raise InputError(f"missing field `{name}.{missing[0]}` (a {self.name} lag has {', '.join(self.fields)}; "
                             f"{self.summary})")
        out = self.build(fields, name, m)
        if not out or not all(isinstance(t, AeroLag) for t in out):
            raise InputError(f"the {self.name} lag form built no lag terms from `{name}`")
        return tuple(out)


def _fits(form: LagForm, forms: Mapping[str, LagForm]) -> None:
    if not set(form.arrays) <= set(form.fields) or "form" in form.fields:
        raise InputError(f"lag form {form.name!r}: its arrays must be among its fields, and no field is `form`")


_REGISTRY = Registry("lag form", LagForm, _fits)
#: The registered lag forms, by name (read-only: see :func:`register_lag_form`).
LAG_FORMS: Mapping[str, LagForm] = _REGISTRY.entries


def register_lag_form(form: LagForm) -> LagForm:
    """Add a lag form to the registry (model construction and model files then accept it).

    Parameters
    ----------
    form : LagForm
        The form; its name must be new.

    Returns
    -------
    LagForm
        ``form``.
    """
    return _REGISTRY.add(form)


def unregister_lag_form(name: str) -> LagForm:
    """Remove a lag form from the registry.

    Parameters
    ----------
    name : str
        Its name.

    Returns
    -------
    LagForm
        The form removed.
    """
    return _REGISTRY.remove(name)


def lag_form(name: Any, where: str = "form") -> LagForm:
    """The registered form of that name.

    Parameters
    ----------
    name : str
        A name of :data:`LAG_FORMS`.
    where : str, optional
        The field that named it, for the message.

    Returns
    -------
    LagForm
    """
    return _REGISTRY.get(name, where)


def array_fields() -> tuple[str, ...]:
    """Every field that some registered form holds as an array (the ``.npz`` member names ``lag<j>_<field>``)."""
    return tuple(dict.fromkeys(f for form in LAG_FORMS.values() for f in form.arrays))


def _inferred(fields: Mapping[str, Any], name: str) -> LagForm:
    """The form of a table without ``form``: ``roger`` with ``D``, ``factored`` with ``E`` or ``F``."""
    if "D" in fields and ({"E", "F"} & set(fields)):
        raise InputError(f"`{name}` gives D and E/F; give either D or both E and F")
    return LAG_FORMS["factored" if {"E", "F"} & set(fields) else "roger"]


def terms_of(item: Any, j: int, m: int) -> tuple[AeroLag, ...]:
    """The terms of item ``j`` of a model's ``lags``.

    Parameters
    ----------
    item : tuple, mapping or AeroLag
        ``(D, beta)`` (Roger's full form), ``(E, F, beta)`` (factored), a mapping with a form's fields
        (``form`` naming it, or ``D`` / ``E`` and ``F`` with ``beta``), or a term.
    j : int
        Its index (messages name ``lags[j]``).
    m : int
        Degrees of freedom of the model.
    """
    name = f"lags[{j}]"
    if isinstance(item, AeroLag):
        if item.E.shape[0] != m:
            raise InputError(f"`{name}` is a lag of a {item.E.shape[0]}-DOF model; this model has m = {m}")
        return (item,)
    if isinstance(item, Mapping):
        form = lag_form(item["form"], f"{name}.form") if "form" in item else _inferred(item, name)
        return form.terms(item, name, m)
    if isinstance(item, (str, bytes)) or not isinstance(item, Sequence) or len(item) not in (2, 3):
        raise InputError(f"`{name}` must be (D, beta) or (E, F, beta); got {show(item)}")
    if len(item) == 2:
        return LAG_FORMS["roger"].terms({"D": item[0], "beta": item[1]}, name, m)
    return LAG_FORMS["factored"].terms({"E": item[0], "F": item[1], "beta": item[2]}, name, m)


def as_lags(lags: Any, m: int, reference_length: Any) -> tuple[tuple[AeroLag, ...], float | None]:
    """Checked lag terms and reference length of an ``m``-DOF model.

    Parameters
    ----------
    lags : sequence or None
        Items ``(D, beta)``, ``(E, F, beta)``, mappings with a form's fields, or :class:`AeroLag` terms.
    m : int
        Degrees of freedom.
    reference_length : float or None
        Required (> 0) when there are lags.

    Returns
    -------
    lags : tuple of AeroLag
        The terms every item realises, in order.
    reference_length : float or None
    """
    ref = as_reference_length(reference_length)
    if lags is None:
        return (), ref
    if isinstance(lags, (str, bytes, Mapping, np.ndarray)) or not isinstance(lags, Sequence):
        raise InputError(f"`lags` must be a list of (D, beta) or (E, F, beta) terms; got {show(lags)}")
    out = tuple(t for j, item in enumerate(lags) for t in terms_of(item, j, m))
    total = sum(lag.states for lag in out)
    if total > MAX_LAG_STATES:
        raise InputError(f"`lags` add {total} lag states; at most {MAX_LAG_STATES} are supported")
    if out and ref is None:
        raise InputError("missing `reference_length`: a model with lags needs the b of its lag roots "
                         "-beta v / b (the semichord for a section; 1 for a nondimensional model)")
    return out, ref
