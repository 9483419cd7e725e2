"""The ``roger`` lag form: ``v^2 D s / (s + beta v / b)`` with a full ``D`` (one lag state per degree of freedom).

Holds: :data:`ROGER`, fields ``beta`` and ``D``: K. L. Roger's rational approximation of generalised
aerodynamic forces, one term per lag root (Roger, "Airplane math modeling methods for active control
design", AGARD-CP-228, 1977). ``WingModel(lags=[(D, beta), ...])`` and a ``[[lags]]`` table with ``D`` are
this form.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .forms import LagForm
from .term import AeroLag, full_term

__all__ = ["ROGER"]


def _build(fields: Mapping[str, Any], name: str, m: int) -> tuple[AeroLag, ...]:
    return (full_term(name, m, fields["beta"], fields["D"]),)


#: The form's entry in :data:`wingrs.lags.LAG_FORMS`.
ROGER = LagForm("roger", ("beta", "D"), ("D",), _build, "v^2 D s / (s + beta v / b), D m x m")
