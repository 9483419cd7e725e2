"""Plain data for strict JSON: what every JSON a command or a report writes goes through.

Holds: :func:`plain`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["plain"]


def plain(obj: Any) -> Any:
    """``obj`` with non-finite floats as None (strict JSON has no NaN) and numpy scalars as Python numbers.

    Parameters
    ----------
    obj : object
        Dicts, lists and tuples are converted item by item.

    Returns
    -------
    object
    """
    if isinstance(obj, dict):
        return {k: plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
