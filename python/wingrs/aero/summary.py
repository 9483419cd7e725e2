"""The result of a p-k flutter analysis in the shape of a NASTRAN SOL 145 flutter summary.

Holds: :class:`FlutterCondition` (a density with a Mach number, or an altitude with the matched
Mach), :class:`FlutterCrossing` (where a mode's damping changes sign) and :class:`FlutterSummary`
(the V-g/V-f table of every condition, mode and speed: ``.to_text()`` in the layout of the F06
``FLUTTER SUMMARY``, ``.to_frame()`` a pandas DataFrame, ``.plot()`` the V-g and V-f diagrams).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from ..errors import InputError
from .atmosphere import RHO0

__all__ = ["FlutterCondition", "FlutterCrossing", "FlutterSummary"]


@dataclass(frozen=True)
class FlutterCondition:
    """One flight condition of a p-k analysis.

    Attributes
    ----------
    density : float
        Air density (kg/m^3).
    mach : float or None
        Mach number of the aerodynamics; None for the matched point (``V / speed_of_sound``).
    altitude : float or None
        Geopotential altitude (m) when the condition was given by altitude.
    speed_of_sound : float or None
        The speed of sound there (m/s).
    """

    density: float
    mach: float | None
    altitude: float | None = None
    speed_of_sound: float | None = None

    @property
    def density_ratio(self) -> float:
        """``rho / rho0`` (``rho0 = 1.225 kg/m^3``)."""
        return self.density / RHO0

    def mach_at(self, v: float) -> float | None:
        """The Mach number at true airspeed ``v``: fixed, or ``v / a`` when matched.

        Parameters
        ----------
        v : float
            True airspeed.
        """
        if self.mach is not None:
            return self.mach
        return None if self.speed_of_sound is None else v / self.speed_of_sound

    def label(self) -> str:
        """A one-line description."""
        alt = "" if self.altitude is None else f"altitude {self.altitude:g} m, "
        mach = "matched Mach (V / a)" if self.mach is None else f"Mach {self.mach:g}"
        return f"{alt}density {self.density:.6g} kg/m^3 (ratio {self.density_ratio:.4f}), {mach}"


@dataclass(frozen=True)
class FlutterCrossing:
    """Where one mode of one condition goes unstable.

    Attributes
    ----------
    condition : int
        Index into :attr:`FlutterSummary.conditions`.
    mode : int
        The mode (point), by increasing structural frequency.
    speed : float
        True airspeed of the crossing.
    eas : float
        Its equivalent airspeed.
    frequency : float
        Frequency (rad per time unit).
    mach : float or None
        Mach number of the aerodynamics there.
    density : float
        Air density.
    altitude : float or None
        Altitude of the condition.
    reduced_frequency : float
        ``k = omega b / V``.
    extrapolated : bool
        True when ``k`` lies outside the tabulated reduced frequencies.
    unstable_at_start : bool
        True when the mode is unstable at the first speed already (``speed`` is that speed).
    refined : bool
        False when Brent's refinement failed (modes too close): ``speed`` is the first unstable speed.
    """

    condition: int
    mode: int
    speed: float
    eas: float
    frequency: float
    mach: float | None
    density: float
    altitude: float | None
    reduced_frequency: float
    extrapolated: bool
    unstable_at_start: bool = False
    refined: bool = True

    @classmethod
    def at(cls, cond: FlutterCondition, ci: int, mode: int, v: float, p: complex, b: float,
           k_range: tuple[float, float] | None, unstable_at_start: bool = False,
           refined: bool = True) -> FlutterCrossing:
        """A crossing at true airspeed ``v`` with root ``p``.

        Parameters
        ----------
        cond : FlutterCondition
            The condition.
        ci : int
            Its index.
        mode : int
            The mode.
        v : float
            True airspeed.
        p : complex
            The root there.
        b : float
            Reference length of ``k``.
        k_range : (float, float) or None
            Tabulated reduced frequencies.
        unstable_at_start : bool, optional
            The mode was unstable at the first speed.
        refined : bool, optional
            The crossing was refined.
        """
        k = abs(p.imag) * b / v
        ext = k_range is not None and not (k_range[0] - 1e-12 <= k <= k_range[1] * (1 + 1e-12))
        return cls(ci, mode, float(v), float(v * math.sqrt(cond.density / RHO0)), float(abs(p.imag)),
                   cond.mach_at(v), cond.density, cond.altitude, float(k), bool(ext), unstable_at_start, refined)

    def describe(self) -> str:
        """One line: speeds, frequency and where."""
        what = "unstable from the first speed" if self.unstable_at_start else "flutter"
        mach = "" if self.mach is None else f", Mach {self.mach:.4g}"
        flags = (" [k outside the tabulated reduced frequencies]" if self.extrapolated else "") + \
                ("" if self.refined else " [not refined: the first unstable speed]")
        return (f"point {self.mode + 1} {what} at {self.speed:.6g} TAS ({self.eas:.6g} EAS), "
                f"{self.frequency:.6g} rad/s "
                f"({self.frequency / (2 * math.pi):.5g} Hz), k = {self.reduced_frequency:.4g}{mach}{flags}")

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        return dict(self.__dict__)


@dataclass(frozen=True, eq=False)
class FlutterSummary(ValueEquality):
    """The V-g/V-f table of a p-k analysis (see :func:`wingrs.aero.pk_analysis`).

    Arrays are indexed ``(condition, velocity)`` or ``(condition, velocity, mode)``; modes (NASTRAN's
    "points") are numbered by increasing structural frequency.

    Attributes
    ----------
    conditions : tuple of FlutterCondition
        The density/Mach (or altitude) conditions.
    speed : ndarray (C, V)
        True airspeeds.
    eas : ndarray (C, V)
        Equivalent airspeeds.
    mach : ndarray (C, V)
        Mach number of the aerodynamics at each point (NaN when the system ignores Mach).
    eigenvalue : ndarray (C, V, N), complex
        The p-k roots ``p`` (NaN where the iteration did not converge).
    reduced_frequency, damping, frequency : ndarray (C, V, N)
        ``k = Im(p) b / V``, ``g = 2 Re p / Im p`` and ``Im p`` (rad per time unit).
    converged, extrapolated : ndarray of bool (C, V, N)
        Whether the iteration settled; whether ``k`` lies outside the tabulated reduced frequencies.
    crossings : tuple of FlutterCrossing
        Every sign change of a mode's damping, by condition and mode.
    g : ndarray (m,)
        The structural damping used per generalised coordinate.
    damping_kind : str
        ``"viscous"`` or ``"structural"``.
    airspeed : str
        How the velocities were given (``"true"`` or ``"equivalent"``).
    dofs : tuple of str
        Names of the generalised coordinates.
    mode_frequencies : ndarray (N,)
        Structural frequencies of the modes (rad per time unit).
    reference_length : float
        The ``b`` of ``k``.
    k_range : (float, float) or None
        The tabulated reduced frequencies.
    """

    conditions: tuple[FlutterCondition, ...]
    speed: np.ndarray
    eas: np.ndarray
    mach: np.ndarray
    eigenvalue: np.ndarray
    reduced_frequency: np.ndarray
    damping: np.ndarray
    frequency: np.ndarray
    converged: np.ndarray
    extrapolated: np.ndarray
    crossings: tuple[FlutterCrossing, ...]
    g: np.ndarray
    damping_kind: str
    airspeed: str
    dofs: tuple[str, ...]
    mode_frequencies: np.ndarray
    reference_length: float
    k_range: tuple[float, float] | None

    @classmethod
    def build(cls, conds: list[FlutterCondition], tas: np.ndarray, P: np.ndarray, b: float,
              crossings: list[FlutterCrossing], g: np.ndarray, damping_kind: str, airspeed: str,
              dofs: list[str], starts: np.ndarray, k_range: tuple[float, float] | None) -> FlutterSummary:
        """Assemble the table from the roots ``P`` (C, V, N) at true airspeeds ``tas`` (C, V).

        Parameters
        ----------
        conds : list of FlutterCondition
            The conditions.
        tas : ndarray
            True airspeeds.
        P : ndarray
            Roots.
        b : float
            Reference length.
        crossings : list of FlutterCrossing
            The crossings found.
        g : ndarray
            Structural damping.
        damping_kind : str
            How it entered.
        airspeed : str
            How velocities were given.
        dofs : list of str
            Coordinate names.
        starts : ndarray
            Structural roots.
        k_range : tuple or None
            Tabulated reduced frequencies.
        """
        sigma = np.array([c.density / RHO0 for c in conds])[:, None]
        mach = np.array([[np.nan if c.mach_at(v) is None else c.mach_at(v) for v in row]
                         for c, row in zip(conds, tas, strict=True)], dtype=float)
        ok = np.isfinite(P)
        with np.errstate(divide="ignore", invalid="ignore"):
            k = np.abs(P.imag) * b / tas[:, :, None]
            gd = 2.0 * P.real / np.abs(P.imag)
        if k_range is None:
            ext = np.zeros(P.shape, dtype=bool)
        else:
            ext = ok & ((k < k_range[0] - 1e-12) | (k > k_range[1] * (1 + 1e-12)))
        return cls(tuple(conds), tas, tas * np.sqrt(sigma), mach, P, k, gd, np.abs(P.imag), ok, ext,
                   tuple(crossings), np.asarray(g, dtype=float), damping_kind, airspeed, tuple(dofs),
                   np.abs(starts.imag), float(b), k_range)

    @property
    def n_modes(self) -> int:
        """Number of modes (points)."""
        return int(self.eigenvalue.shape[2])

    @property
    def flutter(self) -> FlutterCrossing | None:
        """The crossing at the lowest equivalent airspeed over all conditions, or None."""
        return min(self.crossings, key=lambda c: c.eas) if self.crossings else None

    def flutter_at(self, condition: int) -> FlutterCrossing | None:
        """The lowest crossing of one condition, or None.

        Parameters
        ----------
        condition : int
            Index into :attr:`conditions`.
        """
        own = [c for c in self.crossings if c.condition == condition]
        return min(own, key=lambda c: c.speed) if own else None

    def extrapolation_note(self) -> str:
        """Which points used reduced frequencies outside the table (empty when none)."""
        if not self.extrapolated.any() or self.k_range is None:
            return ""
        ci, vi, mi = np.nonzero(self.extrapolated)
        lo, hi = self.k_range
        return (f"{ci.size} p-k points have a reduced frequency outside the tabulated k = [{lo:g}, {hi:g}] "
                f"(aerodynamics extrapolated), at true airspeeds {self.speed[ci, vi].min():g} to "
                f"{self.speed[ci, vi].max():g} (points {sorted({int(x) + 1 for x in mi})}); tabulate a wider k "
                "range or "
                "choose other velocities")

    def describe(self) -> str:
        """A few lines: the conditions and the lowest flutter point."""
        f = self.flutter
        head = f"p-k flutter analysis: {len(self.conditions)} condition(s), {self.speed.shape[1]} speeds, " \
               f"{self.n_modes} modes, structural damping g = {_gtext(self.g)} ({self.damping_kind})"
        return head + "\n" + ("no mode goes unstable over the velocities" if f is None else
                              f"lowest flutter: {f.describe()} [{self.conditions[f.condition].label()}]")

    def to_frame(self) -> Any:
        """The table as a pandas DataFrame, one row per condition, mode and speed.

        Returns
        -------
        pandas.DataFrame
            Columns ``condition``, ``altitude``, ``density``, ``density_ratio``, ``mach``, ``point``,
            ``kfreq``, ``inv_kfreq``, ``velocity`` (TAS), ``eas``, ``damping`` (g), ``frequency``
            (rad per time unit), ``frequency_hz``, ``real``, ``imag``, ``converged``, ``extrapolated``.
        """
        import pandas as pd

        C, V, N = self.eigenvalue.shape
        ci, vi, mi = np.meshgrid(np.arange(C), np.arange(V), np.arange(N), indexing="ij")
        ci, vi, mi = ci.transpose(0, 2, 1).ravel(), vi.transpose(0, 2, 1).ravel(), mi.transpose(0, 2, 1).ravel()
        conds = self.conditions
        with np.errstate(divide="ignore"):
            inv = 1.0 / self.reduced_frequency[ci, vi, mi]
        return pd.DataFrame({
            "condition": ci, "altitude": [np.nan if conds[c].altitude is None else conds[c].altitude for c in ci],
            "density": [conds[c].density for c in ci], "density_ratio": [conds[c].density_ratio for c in ci],
            "mach": self.mach[ci, vi], "point": mi, "kfreq": self.reduced_frequency[ci, vi, mi], "inv_kfreq": inv,
            "velocity": self.speed[ci, vi], "eas": self.eas[ci, vi], "damping": self.damping[ci, vi, mi],
            "frequency": self.frequency[ci, vi, mi], "frequency_hz": self.frequency[ci, vi, mi] / (2 * np.pi),
            "real": self.eigenvalue[ci, vi, mi].real, "imag": self.eigenvalue[ci, vi, mi].imag,
            "converged": self.converged[ci, vi, mi], "extrapolated": self.extrapolated[ci, vi, mi]})

    def to_text(self) -> str:
        """The table in the layout of NASTRAN's F06 ``FLUTTER SUMMARY`` (one block per condition and point).

        Columns ``KFREQ``, ``1./KFREQ``, ``VELOCITY`` (true), ``EAS``, ``DAMPING`` (g),
        ``FREQUENCY`` (cycles per time unit) and the complex eigenvalue (rad per time unit);
        ``*`` marks a point whose ``k`` lies outside the tabulated reduced frequencies, and a row
        of ``NaN`` one where the iteration did not converge.
        """
        out = []
        for c, cond in enumerate(self.conditions):
            for j in range(self.n_modes):
                mach = "MATCHED" if cond.mach is None else f"{cond.mach:.4f}"
                alt = "" if cond.altitude is None else f"    ALTITUDE = {cond.altitude:.1f}"
                out += ["", "                                  FLUTTER  SUMMARY",
                        f"     CONDITION = {c + 1:3d}    POINT = {j + 1:3d}    MACH NUMBER = {mach}    DENSITY RATIO = "
                        f"{cond.density_ratio:.4E}{alt}    METHOD = PK", "",
                        "       KFREQ       1./KFREQ     VELOCITY          EAS        DAMPING      FREQUENCY"
                        "         COMPLEX   EIGENVALUE"]
                for i in range(self.speed.shape[1]):
                    p = self.eigenvalue[c, i, j]
                    k = self.reduced_frequency[c, i, j]
                    inv = 1.0 / k if k > 0 else math.inf
                    mark = "*" if self.extrapolated[c, i, j] else " "
                    out.append(f"{mark}{k:12.4E} {inv:12.4E} {self.speed[c, i]:12.4E} {self.eas[c, i]:12.4E} "
                               f"{self.damping[c, i, j]:12.4E} {self.frequency[c, i, j] / (2 * math.pi):12.4E} "
                               f"{p.real:14.6E} {p.imag:14.6E}")
        out.append("")
        out += [("FLUTTER: " + x.describe() + f" [condition {x.condition + 1}]") for x in self.crossings] or \
            ["FLUTTER: none over the velocities"]
        note = self.extrapolation_note()
        if note:
            out.append("* " + note)
        return "\n".join(out) + "\n"

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready; NaN as None)."""
        def clean(a: np.ndarray) -> Any:
            return [None if not np.isfinite(x) else float(x) for x in np.asarray(a, dtype=float).ravel()]
        return {"conditions": [c.__dict__ for c in self.conditions], "shape": list(self.eigenvalue.shape),
                "speed": clean(self.speed), "eas": clean(self.eas), "damping": clean(self.damping),
                "frequency": clean(self.frequency), "reduced_frequency": clean(self.reduced_frequency),
                "crossings": [c.to_dict() for c in self.crossings], "g": self.g.tolist(),
                "damping_kind": self.damping_kind, "airspeed": self.airspeed}

    def plot(self, ax: Any = None, condition: int = 0, x: str = "eas", **kwargs: Any) -> Any:
        """V-g and V-f diagrams of one condition, one line per mode.

        Parameters
        ----------
        ax : pair of matplotlib Axes, optional
            ``(damping axes, frequency axes)``; a new figure with two panels if None.
        condition : int, optional
            Index into :attr:`conditions`.
        x : {"eas", "tas"}, optional
            The speed on the horizontal axis.
        **kwargs
            Passed to ``Axes.plot``.

        Returns
        -------
        tuple of Axes
        """
        if x not in ("eas", "tas"):
            raise InputError(f"`x` must be 'eas' or 'tas'; got {x!r}")
        if not isinstance(condition, int) or not 0 <= condition < len(self.conditions):
            raise InputError(f"`condition` must be an index 0 .. {len(self.conditions) - 1}; got {condition!r}")
        import matplotlib.pyplot as plt

        axes = plt.subplots(2, 1, sharex=True, figsize=(6, 6))[1] if ax is None else tuple(ax)
        if len(axes) != 2:
            raise InputError("`ax` must be a pair of Axes (damping, frequency)")
        v = (self.eas if x == "eas" else self.speed)[condition]
        for j in range(self.n_modes):
            line = axes[0].plot(v, self.damping[condition, :, j], label=f"point {j + 1}", **kwargs)[0]
            axes[1].plot(v, self.frequency[condition, :, j] / (2 * np.pi), **{"color": line.get_color(), **kwargs})
        axes[0].axhline(0.0, color="0.6", lw=0.8)
        f = self.flutter_at(condition)
        if f is not None:
            for a in axes:
                a.axvline(f.eas if x == "eas" else f.speed, color="0.3", ls="--", lw=0.8)
        axes[0].set_ylabel("damping g")
        axes[1].set_ylabel("frequency (Hz)")
        axes[1].set_xlabel("equivalent airspeed" if x == "eas" else "true airspeed")
        axes[0].set_title(self.conditions[condition].label(), fontsize=9)
        axes[0].legend(fontsize=7)
        return tuple(axes)


def _gtext(g: np.ndarray) -> str:
    return f"{g[0]:g}" if g.size and np.all(g == g[0]) else "[" + ", ".join(f"{x:g}" for x in g) + "]"
