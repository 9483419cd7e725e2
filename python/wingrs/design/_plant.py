"""The plant a design is closed around: its own wing model and speed unless given."""

from __future__ import annotations

from .._validation import as_speed
from ..errors import InputError
from ..lti import StateSpace
from ..model import WingModel


def design_plant(own_model: WingModel | None, own_v: float | None, model: WingModel | None, v: float | None,
                 reduced: bool) -> StateSpace:
    """``model`` (default ``own_model``) at speed ``v`` (default ``own_v``, else 0), reduced or full."""
    mdl = model or own_model
    if mdl is None:
        raise InputError("this design has no wing model; pass `model=`")
    vv = own_v if v is None else as_speed(v)
    return mdl.state_space(0.0 if vv is None else vv, reduced=reduced)
