"""The plant a design is closed around, and the speed a design is made at.

Holds: :func:`design_plant` (a design's wing model at a speed, full or reduced) and
:func:`design_speed` (the speed argument of a design function, defaulting to the model's).
"""

from __future__ import annotations

from typing import Any

from .._validation import as_speed
from ..errors import InputError
from ..lti import StateSpace
from ..model import WingModel


def design_plant(own_model: WingModel | None, own_v: float | None, model: WingModel | None, v: float | None,
                 reduced: bool) -> StateSpace:
    """``model`` (default ``own_model``) at speed ``v`` (default ``own_v``, else 0), reduced or full."""
    if not isinstance(reduced, (bool,)):
        raise InputError(f"`reduced` must be True or False; got {reduced!r}")
    if model is not None and not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    mdl = model or own_model
    if mdl is None:
        raise InputError("this design has no wing model; pass `model=`")
    vv = own_v if v is None else as_speed(v)
    return mdl.state_space(0.0 if vv is None else vv, reduced=reduced)


def design_speed(model: Any, v: Any) -> float:
    """``v`` checked, or when None the model's own design speed (``model.design_speed``) if it has one, else 0.

    A model with aerodynamic lags has no design at ``v = 0``: its lag roots ``-beta v / b`` are
    then at ``s = 0``, the lag states are unobservable and every closed loop is marginal (and the
    reduced plant is undefined); such a speed is refused naming ``v`` (or the model's
    ``design_speed`` when ``v`` was not given).
    """
    given = v is not None
    if v is None:
        v = getattr(model, "design_speed", None)
    vv = 0.0 if v is None else as_speed(v)
    if vv == 0.0 and isinstance(model, WingModel) and model.lags:
        what = "`v` = 0" if given else "the default design speed 0 (`v` not given" + (
            ", model design_speed = 0)" if model.design_speed is not None else ", the model has no design_speed)")
        raise InputError(f"{what} is not a design speed for a model with aerodynamic lags (the lag roots "
                         "-beta v / b are at s = 0 there: the lag states are unobservable and every closed loop "
                         "is marginal); give `v` > 0")
    return vv
