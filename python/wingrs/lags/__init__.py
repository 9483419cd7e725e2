"""Aerodynamic lag terms of a wing model: the term the model is built from, and the forms it is stated in.

Holds (re-exports): ``term`` (:class:`AeroLag`: Roger's term ``v^2 E F s / (s + beta v / b)``, the one the
Rust core realises as states, with its forces at harmonic motion and its state names), ``forms`` (the
registry of :class:`LagForm`: how a term is stated in ``WingModel(lags=...)`` and in model files) and one
module per form: ``roger`` (a full ``D``) and ``factored`` (``D = E F``), registered here in that order.
A new form is one module and one :func:`register_lag_form` (see the architecture notes, "How to add an
aerodynamic model"). The aerodynamics that make and use lag terms (Theodorsen's function and its
approximations, fits of tabulated forces, the p-k method) are :mod:`wingrs.aero`, above the model.
"""

from .factored import FACTORED
from .forms import LAG_FORMS, LagForm, array_fields, as_lags, lag_form, register_lag_form, terms_of, unregister_lag_form
from .roger import ROGER
from .term import MAX_LAG_STATES, AeroLag, as_beta, as_reference_length, factored_term, full_term, lag_to_dict

register_lag_form(ROGER)
register_lag_form(FACTORED)

__all__ = ["AeroLag", "as_lags", "as_reference_length", "lag_to_dict", "MAX_LAG_STATES", "as_beta", "full_term",
           "factored_term", "LagForm", "LAG_FORMS", "register_lag_form", "unregister_lag_form", "lag_form",
           "terms_of", "array_fields", "ROGER", "FACTORED"]
