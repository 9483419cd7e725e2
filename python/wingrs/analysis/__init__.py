"""Closed-loop analysis against speed: flutter of a design, fixed or scheduled, its modes and its disk margins.

A design is fixed at its design speed while the plant varies with the air speed ``v`` (or, for gain
scheduling, is redesigned at every ``v``); loops are closed around the full model unless
``reduced=True``.

Holds (re-exports): ``flutter`` (:func:`closed_loop_flutter`, :func:`closed_loop_poles`,
:func:`loop_builder`), ``scheduled`` (:func:`scheduled_flutter`), ``matrices`` (:func:`state_matrices`,
the closed-loop state matrix against speed from three builds), ``modes`` (:class:`Mode`,
:func:`modal_analysis`, :func:`hidden_modes`) and ``margins`` (:class:`DiskMargin`, :func:`disk_margins`,
:func:`sensitivity_disk_margin`, :func:`margin_grid`).
"""

from .flutter import closed_loop_flutter, closed_loop_poles, loop_builder
from .margins import DiskMargin, disk_margins, margin_grid, sensitivity_disk_margin
from .matrices import state_matrices
from .modes import Mode, hidden_modes, modal_analysis
from .scheduled import scheduled_flutter

__all__ = [
    "loop_builder",
    "closed_loop_flutter",
    "closed_loop_poles",
    "scheduled_flutter",
    "state_matrices",
    "Mode",
    "modal_analysis",
    "hidden_modes",
    "DiskMargin",
    "disk_margins",
    "sensitivity_disk_margin",
    "margin_grid",
]
