"""The ``factored`` lag form: ``v^2 E F s / (s + beta v / b)`` with ``D = E F`` of rank ``r`` (``r`` lag states).

Holds: :data:`FACTORED`, fields ``beta``, ``E`` (m x r) and ``F`` (r x m): a term whose forces lie in ``r``
directions (a typical section's lift, a minimum-state fit's columns) costs ``r`` states instead of ``m``.
``WingModel(lags=[(E, F, beta), ...])`` and a ``[[lags]]`` table with ``E`` and ``F`` are this form.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .forms import LagForm
from .term import AeroLag, factored_term

__all__ = ["FACTORED"]


def _build(fields: Mapping[str, Any], name: str, m: int) -> tuple[AeroLag, ...]:
    return (factored_term(name, m, fields["beta"], fields["E"], fields["F"]),)


#: The form's entry in :data:`wingrs.lags.LAG_FORMS`.
FACTORED = LagForm("factored", ("beta", "E", "F"), ("E", "F"), _build,
                   "v^2 E F s / (s + beta v / b), E m x r and F r x m, r <= m")
