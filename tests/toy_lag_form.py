"""A toy lag form, written the way docs/extending.md says a new form is written: one module (this one)
building Roger terms from its fields, and one registration (FORM, registered by tests/test_toy_lag_form.py).

The form: Karpel's minimum-state approximation ``D (p I - R)^-1 E p`` with a diagonal lag matrix
``R = -diag(beta)``: ``beta`` holds the r lag coefficients, ``D`` is m x r and ``E`` r x m, and it is the sum
of r rank-one Roger terms ``v^2 D[:, j] E[j, :] s / (s + beta_j v / b)``.
"""

from __future__ import annotations

import numpy as np

from wingrs._validation import as_matrix, as_real_array
from wingrs.errors import InputError
from wingrs.lags import LagForm, factored_term


def _build(fields, name, m):
    betas = as_real_array(np.atleast_1d(fields["beta"]), f"{name}.beta", ndim=1)
    D, E = as_matrix(fields["D"], f"{name}.D"), as_matrix(fields["E"], f"{name}.E")
    r = betas.size
    if D.shape != (m, r) or E.shape != (r, m):
        raise InputError(f"`{name}`: D must be {m} x {r} and E {r} x {m} for {r} lag coefficients; got "
                         f"{D.shape} and {E.shape}")
    return tuple(factored_term(f"{name}[{j}]", m, float(betas[j]), D[:, [j]], E[[j], :]) for j in range(r))


FORM = LagForm("toy-minimum-state", ("beta", "D", "E"), ("beta", "D", "E"), _build,
               "D (p I - R)^-1 E p with R = -diag(beta): beta r values, D m x r, E r x m")
