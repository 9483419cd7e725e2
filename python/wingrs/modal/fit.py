"""A rational-function fit of a modal model's tabulated forces, as a wing model with lag states, with
the fit's error per entry and its flutter speed beside the table's.

:func:`fit_modal` fits ``Q(p) ~ Q0 + Q1 p + Q2 p^2 + sum_j D_j p / (p + beta_j)`` (``p = ik``) to the
table at one Mach number with :func:`wingrs.aero.fit_rfa` (Roger's or Karpel's minimum-state form),
builds the :class:`wingrs.WingModel` at one density (``q_inf = rho V^2 / 2``; reference length the
table's ``b``) and runs the p-k method twice at that density and Mach: on the table itself
(:func:`wingrs.aero.pk_analysis`) and on the fitted model's own rational forces
(:func:`wingrs.aero.pk_flutter`, whose crossing at ``Re p = 0`` is the fitted model's exact flutter
point, the speed at which its state-space poles cross the axis). Their difference is the fit's
error in the flutter speed.

Holds: :class:`ModalFit`, :func:`fit_modal`, :func:`fit_wing`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_positive
from ..aero.flutter import pk_analysis
from ..aero.pk import FlutterDiagram, pk_flutter
from ..aero.rfa import RationalAero, fit_rfa
from ..aero.summary import FlutterCrossing, FlutterSummary
from ..errors import InputError
from ..model import WingModel
from .table import GafTable

if TYPE_CHECKING:
    from .model import ModalModel

__all__ = ["ModalFit", "fit_modal", "fit_wing"]


@dataclass(frozen=True, eq=False)
class ModalFit(ValueEquality):
    """A fitted modal model (see :func:`fit_modal`).

    Attributes
    ----------
    rfa : RationalAero
        The fit, with ``rms_error`` (relative) and ``max_error`` (absolute) per entry.
    wing : WingModel
        The wing model with the fit's lag states, at :attr:`density`.
    density : float
        Air density of the wing model and of both flutter analyses.
    mach : float or None
        Mach number of the fit.
    table : FlutterSummary
        p-k on the table itself.
    fitted : FlutterDiagram
        p-k on the fitted model's rational forces.
    """

    rfa: RationalAero
    wing: WingModel
    density: float
    mach: float | None
    table: FlutterSummary
    fitted: FlutterDiagram

    @property
    def table_flutter(self) -> FlutterCrossing | None:
        """The table's lowest flutter crossing."""
        return self.table.flutter

    @property
    def fit_flutter_speed(self) -> float | None:
        """The fitted model's flutter speed (true airspeed), or None."""
        return self.fitted.flutter.speed

    @property
    def speed_error(self) -> float | None:
        """``(fit - table) / table`` of the flutter speed, or None when either has none."""
        t, f = self.table_flutter, self.fit_flutter_speed
        return None if t is None or f is None else (f - t.speed) / t.speed

    def describe(self) -> str:
        """Lines: the fit's form and error, and the two flutter speeds side by side."""
        t, f = self.table_flutter, self.fitted.flutter
        lag = f"{len(self.rfa.lags)} lags ({self.rfa.method}, {self.rfa.n_lag_states} lag states)"
        lines = [f"RFA fit: {lag}; error per entry: RMS (relative) max {self.rfa.rms_error.max():.3e}, "
                 f"largest absolute {self.rfa.max_error.max():.3e}",
                 "table p-k:  " + ("no flutter" if t is None else f"{t.speed:.8g} at {t.frequency:.8g} rad/s"),
                 "fitted RFA: " + ("no flutter" if not f.found else f"{f.speed:.8g} at {f.frequency:.8g} rad/s")]
        if self.speed_error is not None:
            lines.append(f"flutter speed of the fit against the table: {100 * self.speed_error:+.4f} %")
        return "\n".join(lines)


def _default_velocities(model: ModalModel, table: GafTable) -> np.ndarray:
    w = model.natural_frequencies()
    w = w[w > 0]
    if w.size == 0:
        raise InputError("the structure has no oscillatory mode; give `velocities`")
    lo = float(w[0] * model.reference_length / table.k[-1])
    return np.linspace(lo, 10.0 * lo, 200)


def fit_wing(model: ModalModel, lags: Any = 4, *, density: Any, mach: Any = None, method: str = "roger",
             terms: Any = (0, 1, 2)) -> tuple[RationalAero, WingModel]:
    """The RFA fit of a modal model's table and its wing model (no flutter analysis; see :func:`fit_modal`).

    Parameters
    ----------
    model : ModalModel
        A modal model whose forces are a :class:`wingrs.modal.GafTable`.
    lags : int or sequence of float, optional
        The number of lags or their ``beta_j``.
    density : float
        Air density (> 0) of the wing model.
    mach : float, optional
        Mach number (required when the table has several).
    method : {"roger", "minimum-state"}, optional
        The form fitted.
    terms : sequence of int, optional
        Powers of ``p`` in the polynomial part.

    Returns
    -------
    rfa : RationalAero
    wing : WingModel
    """
    table = model.gaf
    if not isinstance(table, GafTable):
        raise InputError("fitting needs tabulated forces: build a wingrs.modal.GafTable(k, model.forces(k)) first")
    rho = as_positive(density, "density")
    if table.machs is not None and table.machs.size > 1 and mach is None:
        raise InputError(f"the table has {table.machs.size} Mach numbers: give `mach`")
    mm = None if mach is None else float(mach)
    rfa = fit_rfa(table.k, table.at_mach(mm), lags, method=method, terms=terms)
    M, C, K = model.structure()
    wing = rfa.wing_model(M, C, K, dynamic_pressure=rho / 2.0, reference_length=model.reference_length,
                          name=f"{model.name} (RFA, {len(rfa.lags)} lags)", dofs=model.dofs, units=model.units,
                          notes=(model.notes + "; " if model.notes else "") + f"{method} fit with {len(rfa.lags)} "
                                f"lags at density {rho:g}" + ("" if mm is None else f", Mach {mm:g}"))
    return rfa, wing


def fit_modal(model: ModalModel, lags: Any = 4, *, density: Any, mach: Any = None, method: str = "roger",
              terms: Any = (0, 1, 2), velocities: Any = None) -> ModalFit:
    """Fit the table of a modal model, build the wing model with lags and compare flutter speeds.

    Parameters
    ----------
    model : ModalModel
        A modal model whose forces are a :class:`wingrs.modal.GafTable`.
    lags : int or sequence of float, optional
        The number of lags (their ``beta_j`` optimised) or the ``beta_j``.
    density : float
        Air density (> 0) of the wing model and the flutter analyses.
    mach : float, optional
        Mach number (required when the table has several; a value between them is interpolated).
    method : {"roger", "minimum-state"}, optional
        The form fitted.
    terms : sequence of int, optional
        Powers of ``p`` in the polynomial part (a subset of 0, 1, 2).
    velocities : array_like, optional
        Increasing true airspeeds of both flutter analyses (default: 200 from where the lowest
        mode's ``k`` is the table's largest, to ten times that).

    Returns
    -------
    ModalFit
    """
    rfa, wing = fit_wing(model, lags, density=density, mach=mach, method=method, terms=terms)
    table = model.gaf
    assert isinstance(table, GafTable)
    rho = float(density)
    mm = None if mach is None else float(mach)
    vs = _default_velocities(model, table) if velocities is None else velocities
    machs = None if table.machs is None else [mm if mm is not None else float(table.machs[0])]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # points beyond the table are flagged in the summary itself
        summary = pk_analysis(model, vs, densities=[rho], machs=machs)
    fitted = pk_flutter(wing, summary.speed[0])
    return ModalFit(rfa, wing, rho, mm, summary, fitted)
