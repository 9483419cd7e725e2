"""The flutter-margin verdict: free from flutter up to 1.15 V_D in equivalent airspeed.

CS 25.629(b)(1) and FAR 25.629(b)(1): the aeroplane must be free from aeroelastic instability at
all speeds within the design envelope enlarged by 15 % in equivalent airspeed at constant Mach
number and altitude, that is up to ``1.15 V_D`` (EAS) at every condition analysed.
:func:`flutter_margin` turns a :class:`wingrs.aero.FlutterSummary` into a :class:`FlutterMargin`:

* ``"fail"``: some mode goes unstable at or below ``1.15 V_D`` (EAS), aerodynamics within the table;
* ``"undetermined"``: the analysis cannot say: a condition's velocities stop below ``1.15 V_D``,
  the p-k iteration did not converge at a point below it, a point below it used reduced
  frequencies outside the table, or a crossing below it was found only there;
* ``"pass"``: none of these.

Holds: :class:`FlutterMargin`, :func:`flutter_margin`, :data:`MARGIN_FACTOR`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import as_positive, check_kwargs
from ..errors import InputError
from .summary import FlutterCrossing, FlutterSummary

__all__ = ["FlutterMargin", "flutter_margin", "MARGIN_FACTOR", "VERDICTS"]

#: The 15 % margin of CS/FAR 25.629(b)(1).
MARGIN_FACTOR = 1.15
#: The verdicts.
VERDICTS = ("pass", "fail", "undetermined")


@dataclass(frozen=True)
class FlutterMargin:
    """The verdict of :func:`flutter_margin`.

    Attributes
    ----------
    verdict : str
        ``"pass"``, ``"fail"`` or ``"undetermined"``.
    dive_speed : float
        ``V_D`` (equivalent airspeed).
    factor : float
        The margin factor (1.15).
    required_speed : float
        ``factor * V_D`` (EAS): flutter-free up to here is required.
    flutter_eas : float or None
        The lowest flutter crossing found (EAS), at any speed analysed.
    crossing : FlutterCrossing or None
        That crossing.
    reason : str
        Why the verdict is what it is, in one sentence.
    rule : str
        The requirement checked.
    """

    verdict: str
    dive_speed: float
    factor: float
    required_speed: float
    flutter_eas: float | None
    crossing: FlutterCrossing | None
    reason: str
    rule: str = "CS/FAR 25.629(b)(1): free from flutter up to 1.15 V_D (EAS)"

    @property
    def passed(self) -> bool:
        """True only for ``"pass"``."""
        return self.verdict == "pass"

    @property
    def margin(self) -> float | None:
        """``flutter_eas / V_D - 1`` (the margin above the dive speed), or None without flutter."""
        return None if self.flutter_eas is None else self.flutter_eas / self.dive_speed - 1.0

    def describe(self) -> str:
        """One line: the verdict, the speeds and the reason."""
        fl = "no flutter found" if self.flutter_eas is None else \
            f"lowest flutter {self.flutter_eas:.6g} EAS ({100 * self.margin:+.1f} % of V_D)"  # type: ignore[operator]
        return (f"flutter margin {self.verdict.upper()}: V_D = {self.dive_speed:g} EAS, required flutter-free up to "
                f"{self.required_speed:.6g} EAS; {fl}; {self.reason}")

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        return {"verdict": self.verdict, "dive_speed": self.dive_speed, "factor": self.factor,
                "required_speed": self.required_speed, "flutter_eas": self.flutter_eas,
                "margin": self.margin, "reason": self.reason, "rule": self.rule,
                "crossing": None if self.crossing is None else self.crossing.to_dict()}


def flutter_margin(summary: Any, dive_speed: float, *, factor: float = MARGIN_FACTOR,
                   **kwargs: Any) -> FlutterMargin:
    """The CS/FAR 25.629 flutter-margin verdict of a p-k analysis (see the module).

    Parameters
    ----------
    summary : FlutterSummary
        The analysis (:func:`wingrs.aero.pk_analysis`), over the conditions to clear.
    dive_speed : float
        The design dive speed ``V_D`` as an equivalent airspeed (the summary's speed unit).
    factor : float, optional
        The margin factor (>= 1); 1.15 by the regulation.
    **kwargs
        None accepted.

    Returns
    -------
    FlutterMargin
    """
    check_kwargs("flutter_margin", kwargs)
    if not isinstance(summary, FlutterSummary):
        raise InputError(f"`summary` must be a wingrs.aero.FlutterSummary (from pk_analysis); got "
                         f"{type(summary).__name__}")
    vd = as_positive(dive_speed, "dive_speed")
    fac = as_positive(factor, "factor")
    if fac < 1.0:
        raise InputError(f"`factor` must be >= 1 (a margin above V_D); got {fac}")
    req = fac * vd
    lowest = summary.flutter
    flutter_eas = None if lowest is None else lowest.eas

    def make(verdict: str, reason: str, crossing: FlutterCrossing | None = lowest) -> FlutterMargin:
        return FlutterMargin(verdict, vd, fac, req, flutter_eas, crossing, reason)

    inside = [c for c in summary.crossings if c.eas <= req * (1 + 1e-12)]
    good = [c for c in inside if not c.extrapolated]
    if good:
        c = min(good, key=lambda x: x.eas)
        return make("fail", f"point {c.mode + 1} goes unstable at {c.eas:.6g} EAS <= {req:.6g} "
                            f"[condition {c.condition + 1}: {summary.conditions[c.condition].label()}]", c)
    for ci, cond in enumerate(summary.conditions):
        top = float(summary.eas[ci].max())
        if top < req * (1 - 1e-12):
            return make("undetermined", f"the velocities of condition {ci + 1} ({cond.label()}) reach only "
                                        f"{top:.6g} EAS, below the required {req:.6g}")
    below = summary.eas[:, :, None] <= req * (1 + 1e-12)
    below = np.broadcast_to(below, summary.converged.shape)
    bad = below & ~summary.converged
    if bad.any():
        ci, vi, mi = (int(x[0]) for x in np.nonzero(bad))
        return make("undetermined", f"the p-k iteration did not converge for point {mi + 1} at "
                                    f"{summary.eas[ci, vi]:.6g} "
                                    f"EAS (condition {ci + 1}); give finer velocities or a larger max_iter")
    if inside:
        c = min(inside, key=lambda x: x.eas)
        return make("undetermined", f"point {c.mode + 1} goes unstable at {c.eas:.6g} EAS, but with a reduced "
                                    f"frequency {c.reduced_frequency:.4g} outside the table: the aerodynamics "
                                    "there are extrapolated", c)
    ext = below & summary.extrapolated
    if ext.any():
        ci, vi, mi = (int(x[0]) for x in np.nonzero(ext))
        return make("undetermined", f"at {summary.eas[ci, vi]:.6g} EAS (condition {ci + 1}) point {mi + 1} has k = "
                                    f"{summary.reduced_frequency[ci, vi, mi]:.4g} outside the tabulated reduced "
                                    "frequencies (extrapolated aerodynamics); widen the table or start the "
                                    "velocities higher")
    return make("pass", f"no mode goes unstable up to {req:.6g} EAS at any of the {len(summary.conditions)} "
                        "condition(s)")
