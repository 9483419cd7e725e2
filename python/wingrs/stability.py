"""The wing model's stability scans and their results: stability boundaries, pole sweeps
and the open-loop analysis.

Holds :class:`ModelScans` (the scan methods of :class:`wingrs.WingModel`, which run in
the Rust core, ``rust/src/model/scan.rs``) and plain result objects (comparable, picklable,
JSON-ready through ``to_dict``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, cast

import numpy as np

from ._equality import ValueEquality
from ._validation import as_int, as_positive, as_speeds, check_kwargs, check_memory
from .errors import InputError
from .lti import damping
from .poly import poly_to_str


class _Model(Protocol):
    """What the open-loop picture reads of a :class:`wingrs.WingModel` (which derives from the scans
    below, so this module cannot import it)."""

    @property
    def size(self) -> int: ...
    @property
    def lags(self) -> tuple[Any, ...]: ...
    def determinant(self, v: float) -> np.ndarray: ...
    def numerator(self, v: float) -> np.ndarray: ...
    def poles(self, v: float) -> np.ndarray: ...
    def to_dict(self, plain: bool = False) -> dict[str, Any]: ...

__all__ = ["StabilityBoundary", "PoleSweep", "OpenLoopAnalysis", "ModelScans", "AXIS_TOL", "DEFAULT_V_MAX",
           "axis_tolerance", "boundary_from_core"]

#: Default tolerance that separates a pole "on the imaginary axis" from an unstable one:
#: a pole ``p`` counts as unstable when ``Re p > AXIS_TOL * |p|``. Eigenvalues of the
#: ``2m x 2m`` state matrix carry rounding errors of order ``1e-16 * |A|``; an undamped
#: model (the textbook typical section) has its poles exactly on the axis and is reported
#: as marginal, not unstable, below its flutter speed.
AXIS_TOL = 1e-9
#: Upper end of a flutter or divergence search for a model without a ``speed_range``.
DEFAULT_V_MAX = 200.0


@dataclass(frozen=True)
class StabilityBoundary:
    """Where a stability boundary is crossed, or why it is not.

    Attributes
    ----------
    kind : str
        ``"flutter"`` (an oscillatory pole pair crosses the imaginary axis),
        ``"divergence"`` (the stiffness ``A2 + v^2 C`` becomes singular) or a closed-loop kind.
    speed : float or None
        The crossing speed, or None when there is none below ``v_max``.
    frequency : float or None
        Imaginary part of the crossing pole (rad per model time unit; 0 for divergence).
    v_max : float
        Upper end of the searched speed range.
    reason : str
        Why no crossing was found (empty when found).
    pole : complex or None
        The pole that leaves the stable region, at ``speed`` (flutter only).
    mode : int or None
        Which pair flutters: the index, in order of increasing frequency, of the oscillatory
        pole pair at ``v = 0`` from which the unstable pole continues (tracked along the scan).
    mode_frequency : float or None
        That pair's frequency at ``v = 0``.
    marginal_at_zero : bool
        True when some oscillatory pole lies on the imaginary axis at ``v = 0`` (within
        ``axis_tol``): an undamped or marginally stable structure.
    axis_tol : float
        The tolerance used: a pole ``p`` is unstable when ``Re p > axis_tol * |p|``.
    """

    kind: str
    speed: float | None
    frequency: float | None
    v_max: float
    reason: str = ""
    pole: complex | None = None
    mode: int | None = None
    mode_frequency: float | None = None
    marginal_at_zero: bool = False
    axis_tol: float = AXIS_TOL

    @property
    def found(self) -> bool:
        """True when the boundary is crossed below ``v_max``."""
        return self.speed is not None

    def __bool__(self) -> bool:
        return self.found

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (JSON-ready; the pole as ``[real, imag]``)."""
        return {"kind": self.kind, "speed": self.speed, "frequency": self.frequency,
                "v_max": self.v_max, "reason": self.reason,
                "pole": None if self.pole is None else [self.pole.real, self.pole.imag],
                "mode": self.mode, "mode_frequency": self.mode_frequency,
                "marginal_at_zero": self.marginal_at_zero, "axis_tol": self.axis_tol}

    def describe(self) -> str:
        """One line of text: the speed and frequency, or the reason there is none."""
        if not self.found:
            return f"{self.kind} speed: none below {self.v_max:g} ({self.reason})"
        text = f"{self.kind} speed: {self.speed:.8g}"
        if self.kind != "divergence" and self.frequency is not None:
            text += f", frequency {self.frequency:.6g}"
            if self.mode is not None and self.mode_frequency is not None:
                text += f" (pair {self.mode}, frequency {self.mode_frequency:.6g} at v = 0)"
        if self.marginal_at_zero:
            text += "; marginally stable (undamped) at v = 0"
        return text


@dataclass(frozen=True, eq=False)
class PoleSweep(ValueEquality):
    """Open-loop poles against air speed.

    Attributes
    ----------
    velocities : ndarray, shape (K,)
        Speeds.
    poles : ndarray, shape (K, n)
        Poles at each speed (order within a row: by modulus, positive imaginary part first).
    """

    velocities: np.ndarray
    poles: np.ndarray

    @property
    def max_real(self) -> np.ndarray:
        """Largest real part at each speed."""
        return self.poles.real.max(axis=1)

    def plot(self, ax: Any = None, kind: str = "locus", **kwargs: Any) -> Any:
        """Plot the poles.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Axes to draw on (a new figure if None).
        kind : {"locus", "real"}
            ``"locus"`` draws the poles in the complex plane coloured by speed;
            ``"real"`` draws each pole's real part against speed.
        **kwargs
            Passed to the matplotlib scatter/plot call.

        Returns
        -------
        matplotlib Axes
        """
        from .plotting import plot_pole_sweep

        return plot_pole_sweep(self, ax=ax, kind=kind, **kwargs)


@dataclass(frozen=True, eq=False)
class OpenLoopAnalysis(ValueEquality):
    """The open-loop picture of a wing model at several speeds (see :meth:`WingModel.analyze`)."""

    model: _Model
    velocities: np.ndarray
    flutter: StabilityBoundary
    divergence: StabilityBoundary

    def speed_report(self, v: float) -> dict[str, Any]:
        """Determinant, numerators, poles and damping at one speed, as plain data.

        Parameters
        ----------
        v : float
            Air speed.
        """
        d = self.model.determinant(v)
        full = self.model.numerator(v)
        keep = min(2, full.shape[2])  # the reduced numerator: powers 0 and 1 of the full one
        cut = np.zeros(full.shape[:2] + (2,))
        cut[:, :, 2 - keep:] = full[:, :, full.shape[2] - keep:]
        # undefined at v = 0 with lags (see wingrs.modelforms)
        red: np.ndarray | None = None if self.model.lags and v == 0 else cut
        p = self.model.poles(v)
        wn, zeta = damping(p)
        m = self.model.size
        red_str = ([[poly_to_str(red[i, j]) for j in range(m)] for i in range(m)] if red is not None
                   else None)
        return {
            "v": float(v),
            "determinant": d.tolist(),
            "determinant_str": poly_to_str(d),
            "numerator": full.tolist(),
            "numerator_str": [[poly_to_str(full[i, j]) for j in range(m)] for i in range(m)],
            "numerator_reduced": None if red is None else red.tolist(),
            "numerator_reduced_str": red_str,
            "poles": [{"real": float(z.real), "imag": float(z.imag), "wn": float(w), "zeta": float(c)}
                      for z, w, c in zip(p, wn, zeta, strict=True)],
        }

    def to_dict(self) -> dict[str, Any]:
        """Everything as plain data (JSON-ready)."""
        return {
            "model": self.model.to_dict(plain=True),
            "speeds": [self.speed_report(v) for v in self.velocities],
            "flutter": self.flutter.to_dict(),
            "divergence": self.divergence.to_dict(),
        }

    def to_text(self) -> str:
        """A readable report."""
        lines: list[str] = []
        m = self.model.size
        for rep in (self.speed_report(v) for v in self.velocities):
            lines.append(f"== v = {rep['v']:g}")
            lines.append(f"Delta(s) = {rep['determinant_str']}")
            lines.append("adj M(s) (full numerator):")
            for i in range(m):
                lines.append("  [" + " | ".join(rep["numerator_str"][i]) + "]")
            if rep["numerator_reduced_str"] is None:
                lines.append("reduced numerator: undefined at v = 0 for a model with lags")
            else:
                lines.append("reduced numerator (s^2 and higher terms dropped):")
                for i in range(m):
                    lines.append("  [" + " | ".join(rep["numerator_reduced_str"][i]) + "]")
            lines.append("poles:")
            for pole in rep["poles"]:
                lines.append(f"  {pole['real']:+.6f} {pole['imag']:+.6f}j   wn = {pole['wn']:.5f}"
                             f"   zeta = {pole['zeta']:.5f}")
        lines.extend(b.describe() for b in (self.flutter, self.divergence))
        return "\n".join(lines)


def axis_tolerance(x: Any) -> float:
    """A checked ``axis_tol``.

    Parameters
    ----------
    x : float
        The value given; must satisfy 0 <= axis_tol < 1e-2.
    """
    tol = as_positive(x, "axis_tol", allow_zero=True)
    if tol >= 1e-2:
        raise InputError(f"`axis_tol` must be < 1e-2 (a relative distance from the axis); got {tol}")
    return tol


def boundary_from_core(kind: str, v_max: float, tol: float, res: Any) -> StabilityBoundary:
    """A :class:`StabilityBoundary` from the core's crossing record.

    Parameters
    ----------
    kind : str
        ``"flutter"`` or ``"divergence"``.
    v_max : float
        Upper end of the search.
    tol : float
        The ``axis_tol`` used.
    res : _core.CoreCrossing
        The core's record.
    """
    marginal = bool(res.marginal_at_zero)
    if not res.found:
        return StabilityBoundary(kind, None, None, v_max, res.reason, marginal_at_zero=marginal, axis_tol=tol)
    if kind == "divergence":
        return StabilityBoundary(kind, float(res.speed), 0.0, v_max, "", marginal_at_zero=marginal, axis_tol=tol)
    return StabilityBoundary(kind, float(res.speed), float(res.frequency), v_max, "",
                             pole=complex(res.pole_re, res.pole_im), mode=res.mode,
                             mode_frequency=res.mode_frequency, marginal_at_zero=marginal, axis_tol=tol)


class ModelScans:
    """The stability scans of :class:`wingrs.WingModel` (a base class: it needs the model's
    ``_core``, ``size`` and ``speed_range``)."""

    _core: Any

    @property
    def size(self) -> int:
        """Degrees of freedom m (defined by the model)."""
        raise NotImplementedError

    @property
    def speed_range(self) -> tuple[float, float] | None:
        """Speeds of interest (defined by the model)."""
        raise NotImplementedError

    def pole_sweep(self, velocities: Any) -> PoleSweep:
        """Poles at many speeds (computed in parallel in Rust, interruptible with Ctrl-C).

        Parameters
        ----------
        velocities : array_like
            Non-empty 1-D array of speeds (>= 0).

        Returns
        -------
        PoleSweep
        """
        vs = as_speeds(velocities)
        check_memory(vs.size * float(self._core.n_states) * 16.0, f"a pole sweep at {vs.size} speeds")
        return PoleSweep(vs, self._core.pole_sweep(vs))

    def _v_max(self, v_max: Any) -> float:
        if v_max is None:
            return self.speed_range[1] if self.speed_range is not None else DEFAULT_V_MAX
        return as_positive(v_max, "v_max")

    def flutter_speed(self, v_max: float | None = None, *, scan: int = 2000, rtol: float = 1e-10,
                      axis_tol: float = AXIS_TOL, certify: bool = True) -> StabilityBoundary:
        """The lowest speed at which an oscillatory pole pair enters the right half plane.

        A pole ``p`` with ``Im p > 0`` is unstable when ``Re p > axis_tol * |p|``; below that
        it counts as on the axis (an undamped structure's poles are exactly on it, up to
        rounding). The largest ``Re p - axis_tol |p|`` is scanned at ``scan`` equal steps of
        ``[0, v_max]`` (in parallel in Rust, interruptible with Ctrl-C, stopping at the first
        unstable step); the bracket is then refined by Brent's method on ``max Re p`` when the
        lower end is clearly damped, else on ``max (Re p - axis_tol |p|)`` (a marginal model:
        for a coalescence of two undamped modes, ``Re p`` grows like the square root of the
        distance to the flutter speed, so the offset moves the root by ``O(axis_tol^2)``).

        With ``certify`` (the default) most scan speeds need no eigenvalues: at an anchor speed
        the state matrix is taken to an eigenbasis, where Gershgorin discs (widened for
        rounding) prove in closed form how far above the anchor no oscillatory pole can be
        unstable; the scan jumps to the end of that stretch. Near a crossing, or on a marginal
        model, certificates reach less than a few steps and every speed is evaluated. The first
        unstable scan step, and so the result, is the one found with ``certify=False``.
        With aerodynamic lags the state matrix is still ``A(v) = A(0) + v L + v^2 Q`` (the lag
        roots ``-beta v / b`` are linear in ``v``), so the certificate carries over unchanged;
        the lag poles are real and never count as flutter.

        Parameters
        ----------
        v_max : float, optional
            Upper end of the search (> 0); default the top of :attr:`speed_range`, else 200.
        scan : int, optional
            Number of scan intervals (2 .. 10,000,000).
        rtol : float, optional
            Relative tolerance on the speed.
        axis_tol : float, optional
            Relative distance from the imaginary axis below which a pole counts as on it
            (0 <= axis_tol < 1e-2).
        certify : bool, optional
            Skip scan stretches proven stable (same result, far fewer eigenvalue problems);
            False evaluates the poles at every scan speed.

        Returns
        -------
        StabilityBoundary
            ``speed`` is None (with ``reason``) when there is no crossing below ``v_max``;
            ``pole``, ``mode``, ``mode_frequency`` and ``marginal_at_zero`` say which pair
            flutters and whether the structure was marginal at ``v = 0``.
        """
        vm = self._v_max(v_max)
        sc = as_int(scan, "scan", minimum=2, maximum=10_000_000)
        rt = as_positive(rtol, "rtol")
        tol = axis_tolerance(axis_tol)
        if not isinstance(certify, bool):
            raise InputError(f"`certify` must be True or False; got {certify!r}")
        res = self._core.flutter_speed(vm, sc, rt, tol, certify)
        return boundary_from_core("flutter", vm, tol, res)

    def divergence_speed(self, v_max: float | None = None) -> StabilityBoundary:
        """The lowest speed at which the stiffness ``A2 + v^2 C`` becomes singular.

        Lag terms ``v^2 D s / (s + beta v / b)`` vanish at ``s = 0`` for ``v > 0``, so they do
        not move the divergence speed.

        Parameters
        ----------
        v_max : float, optional
            Upper end of the search (> 0); default the top of :attr:`speed_range`, else 200.

        Returns
        -------
        StabilityBoundary
            ``speed`` is None (with ``reason``) when there is none below ``v_max``;
            ``marginal_at_zero`` is True when ``A2`` itself is singular (rigid-body modes).
        """
        vm = self._v_max(v_max)
        res = self._core.divergence_speed(vm)
        return boundary_from_core("divergence", vm, AXIS_TOL, res)

    def analyze(self, velocities: Any = None, v_max: float | None = None,
                **kwargs: Any) -> OpenLoopAnalysis:
        """The open-loop picture: Delta, numerators, poles and damping per speed, and
        the flutter and divergence speeds.

        Parameters
        ----------
        velocities : array_like, optional
            Speeds to report; default five equal steps over :attr:`speed_range`, else
            ``0, 5, 10, 15, 20``.
        v_max : float, optional
            Upper end of the flutter and divergence searches (default as in :meth:`flutter_speed`).
        **kwargs
            None accepted (unknown keywords raise ``TypeError``).

        Returns
        -------
        OpenLoopAnalysis
        """
        check_kwargs("analyze", kwargs)
        if velocities is None:
            rng = self.speed_range
            velocities = np.linspace(rng[0], rng[1], 5) if rng else (0.0, 5.0, 10.0, 15.0, 20.0)
        vs = as_speeds(velocities)
        return OpenLoopAnalysis(cast(_Model, self), vs, self.flutter_speed(v_max), self.divergence_speed(v_max))
