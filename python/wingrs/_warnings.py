"""Warnings that point at the user's line.

Holds: :func:`warn_user`, which issues a warning attributed to the first stack frame outside
the wingrs package (so the warning names the user's call however deep in wingrs it arose).
"""

from __future__ import annotations

import os
import sys
import warnings
from types import FrameType

__all__ = ["warn_user"]

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__)) + os.sep


def warn_user(message: str, category: type[Warning]) -> None:
    """``warnings.warn(message, category)`` with the stack level of the first caller outside wingrs.

    Parameters
    ----------
    message : str
        The warning text.
    category : type
        The warning class.
    """
    level = 2
    frame: FrameType | None = sys._getframe(1)
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(_PACKAGE_DIR):
        frame = frame.f_back
        level += 1
    warnings.warn(message, category, stacklevel=level)
