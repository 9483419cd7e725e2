"""Unsteady aerodynamics and turbulence in a model report, computed (no plotting, no text).

Holds: :class:`Turbulence` (a gust input: loads per speed, intensity, scale length), :class:`GustRow`
(the response RMS of one system to one spectrum at one speed), :class:`UnsteadyStudy` and
:func:`study_unsteady`: for a model with aerodynamic lag states, the V-g / V-omega diagram of its
state space (q, q', lag states) beside the p-k method on the same aerodynamics (and on a
user-supplied frequency-domain model, e.g. the exact Theodorsen function); with a gust input (of any
model, with lags or not; :meth:`Turbulence.from_model` reads a model's own), the RMS response of the
open loop and of each design under Dryden and von Karman turbulence, from the Lyapunov equation of
the loop with the shaping filter appended (exact for the linear model; no sampling).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...aero import FlutterDiagram, dryden, gust_loads, pk_flutter, state_space_diagram, von_karman, with_gust
from ...errors import InputError
from ...lti import StateSpace
from ...model import WingModel
from ...verdict import stability_verdict
from ..study.compute import StudySettings

__all__ = ["Turbulence", "GustRow", "UnsteadyStudy", "study_unsteady", "SPECTRA"]

#: The turbulence spectra compared, by name.
SPECTRA: dict[str, Callable[..., StateSpace]] = {"Dryden": dryden, "von Karman": von_karman}


@dataclass(frozen=True)
class Turbulence:
    """A vertical-gust input of the model, for the report's turbulence section.

    Attributes
    ----------
    loads : callable
        ``v -> StateSpace`` from ``w_g`` to the model's force inputs at speed ``v`` (for the typical
        section ``lambda v: wingrs.models.section_gust(a=..., mu=..., V=v)``).
    sigma_w : float
        Gust intensity (RMS of ``w_g``), in the model's speed unit.
    L_w : float
        Scale length, in the model's length unit.
    speeds : tuple of float, optional
        Speeds compared (default: the study's speeds above zero).
    form : str, optional
        Scale-length convention of :func:`wingrs.aero.dryden` and :func:`wingrs.aero.von_karman`.
    """

    loads: Callable[[float], StateSpace]
    sigma_w: float
    L_w: float
    speeds: tuple[float, ...] | None = None
    form: str = "MIL-HDBK-1797"

    @classmethod
    def from_model(cls, model: WingModel) -> Turbulence | None:
        """The turbulence of a model's gust input (:attr:`wingrs.WingModel.gust`, a model file's
        ``[gust]`` table), loads by :func:`wingrs.aero.gust_loads`; None for a model without one.

        Parameters
        ----------
        model : WingModel
            The wing.
        """
        g = getattr(model, "gust", None)
        if g is None:
            return None
        return cls(functools.partial(_model_gust_loads, model), g.sigma_w, g.L_w, g.speeds, g.form)


def _model_gust_loads(model: WingModel, v: float) -> StateSpace:
    g = model.gust
    assert g is not None  # from_model checked it
    return gust_loads(g.force, v, model.reference_length, kussner=g.kussner, outputs=model.inputs)


@dataclass(frozen=True)
class GustRow:
    """The stationary response of one system to one turbulence spectrum at one speed.

    Attributes
    ----------
    system : str
        ``"open loop"`` or a design's label.
    v : float
    spectrum : str
    stable : bool
        False: no stationary response (RMS NaN): the loop is unstable or marginal (poles on the
        imaginary axis by the rule of :mod:`wingrs.verdict`).
    outputs : list of str
    rms : ndarray
        RMS of each output (deflections, then the actuator forces of a closed loop).
    w_g_rms : float
        RMS of the gust itself from the same equation (equals ``sigma_w``: a check of the filter's scaling).
    """

    system: str
    v: float
    spectrum: str
    stable: bool
    outputs: list[str]
    rms: np.ndarray
    w_g_rms: float


@dataclass
class UnsteadyStudy:
    """What a model report adds for unsteady aerodynamics.

    Attributes
    ----------
    state_space : FlutterDiagram or None
        Poles of the model with its lag states against speed (None: a model without lags studied
        for turbulence only).
    pk : FlutterDiagram or None
        The p-k method on the model's own aerodynamic terms at ``s = i k v / b`` (None likewise).
    exact : FlutterDiagram or None
        The p-k method on a frequency-domain model given by the user (e.g. the exact Theodorsen function).
    exact_label : str
    lags : int
        Lag terms of the model.
    turbulence : Turbulence or None
    gust : list of GustRow
    """

    state_space: FlutterDiagram | None
    pk: FlutterDiagram | None
    exact: FlutterDiagram | None
    exact_label: str
    lags: int
    turbulence: Turbulence | None = None
    gust: list[GustRow] = field(default_factory=list)


def _rms(sys: StateSpace, outputs: list[str], noise: str) -> np.ndarray:
    """RMS of ``outputs`` for unit-intensity white noise on input ``noise`` (Lyapunov; the loop is stable)."""
    from scipy.linalg import solve_continuous_lyapunov

    j = sys.input_index(noise)
    rows = [sys.output_index(o) for o in outputs]
    if np.any(sys.D[rows, j] != 0.0):
        raise InputError(f"the gust chain passes white noise straight to {outputs!r}: infinite variance")
    b = sys.B[:, [j]]
    X = solve_continuous_lyapunov(sys.A, -b @ b.T)
    C = sys.C[rows]
    return np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", C, X, C), 0.0))


def _gust_row(name: str, sys: StateSpace, into: list[str], outputs: list[str], v: float, spectrum: str,
              t: Turbulence) -> GustRow:
    filt = SPECTRA[spectrum](t.sigma_w, t.L_w, v, form=t.form)
    chain = with_gust(sys, filt, t.loads(v), into=into)
    # the one stability rule: a marginal loop (an undamped structure below flutter, whose axis poles
    # may round to either side) has no stationary response, and its Lyapunov solve would be garbage
    if sys.nstates and stability_verdict(np.linalg.eigvals(sys.A)) != "stable":
        return GustRow(name, v, spectrum, False, outputs, np.full(len(outputs), np.nan), np.nan)
    rms = _rms(chain, [*outputs, "w_g"], "gust noise")
    return GustRow(name, v, spectrum, True, outputs, rms[:-1], float(rms[-1]))


def _gust(model: WingModel, designs: Mapping[str, Any], s: StudySettings, t: Turbulence) -> list[GustRow]:
    speeds = t.speeds if t.speeds is not None else tuple(v for v in s.speeds if v > 0)
    rows = []
    for v in speeds:
        plant = model.state_space(float(v))
        for spectrum in SPECTRA:
            rows.append(_gust_row("open loop", plant, list(plant.inputs), list(plant.outputs), float(v), spectrum, t))
            for label, d in designs.items():
                cl = d.closed_loop(float(v), reduced=s.reduced, disturbance="force")
                outs = cl.y_labels + [f"f[{i}]" for i in range(len(cl.delta_labels))]
                rows.append(_gust_row(label, cl.system, cl.delta_labels, outs, float(v), spectrum, t))
    return rows


def study_unsteady(model: WingModel, designs: Mapping[str, Any], settings: StudySettings,
                   frequency_model: Any = None, turbulence: Turbulence | None = None,
                   points: int = 80) -> UnsteadyStudy | None:
    """The unsteady-aerodynamics and turbulence part of a model report.

    None for a model without lags, frequency model or turbulence; without lags and frequency model
    only the turbulence part is computed (``state_space`` and ``pk`` are None).

    Parameters
    ----------
    model : WingModel
        The wing.
    designs : mapping
        Label -> :class:`~wingrs.design.Design` (closed with force disturbances).
    settings : StudySettings
        The study's speeds (``v_max``), plant choice and units.
    frequency_model : FrequencyModel, optional
        A frequency-domain model of the same wing for a second p-k diagram (e.g.
        :func:`wingrs.models.theodorsen_section` with the exact Theodorsen function).
    turbulence : Turbulence, optional
        The model's gust input; without it there is no turbulence part.
    points : int, optional
        Speeds of the diagrams (>= 2), equally spaced up to ``settings.v_max``.

    Returns
    -------
    UnsteadyStudy or None
    """
    if turbulence is not None and not isinstance(turbulence, Turbulence):
        raise InputError(f"`turbulence` must be a wingrs.report.Turbulence; got {type(turbulence).__name__}")
    diagrams = bool(model.lags) or frequency_model is not None
    if not diagrams and turbulence is None:
        return None
    label = getattr(frequency_model, "name", "") or "a frequency-domain model"
    gust = _gust(model, designs, settings, turbulence) if turbulence is not None else []
    if not diagrams:
        return UnsteadyStudy(None, None, None, label, 0, turbulence, gust)
    vs = np.linspace(settings.v_max / points, settings.v_max, points)
    ss = state_space_diagram(model, np.concatenate([[0.0], vs]))
    pk = pk_flutter(model, vs)
    exact = pk_flutter(frequency_model, vs) if frequency_model is not None else None
    return UnsteadyStudy(ss, pk, exact, label, len(model.lags), turbulence, gust)
