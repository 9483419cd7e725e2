"""Flutter in the frequency domain: the p-k method, the k (V-g) method, and the same
diagram from the state-space poles of a lag model, for comparison side by side.

* :func:`pk_flutter` -- at every speed ``v`` each mode's root ``p`` of
  ``det[A0 p^2 + A1 p + A2 - c v^2 Q(k)] = 0`` is iterated with ``k = Im(p) b / v`` until
  ``k`` is consistent (H. J. Hassig, J. Aircraft 8(11), 1971; Hodges & Pierce,
  *Introduction to Structural Dynamics and Aeroelasticity*, section 5.5). The damping
  away from ``Re p = 0`` is approximate; at ``Re p = 0`` the motion is harmonic and the
  flutter speed is exact for the given ``Q``.
* :func:`k_method` -- harmonic motion with artificial structural damping ``g``:
  ``(A0 + c b^2 Q(k) / k^2) x = lambda A2 x``, ``lambda = (1 + i g) / omega^2``,
  ``v = omega b / k`` (Theodorsen & Garrick; Bisplinghoff, Ashley & Halfman, 1955); flutter
  where the required ``g`` rises through 0. Structural damping must be given as ``g``, so
  ``A1`` must be 0.
* :func:`state_space_diagram` -- the poles of a :class:`wingrs.WingModel` (with lags) per
  mode, in the same layout.

Holds those and :class:`FlutterDiagram` (data with ``.plot()``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._equality import ValueEquality
from .._validation import as_int, as_positive, as_real_array, as_speeds, check_kwargs
from ..errors import ConvergenceError, InputError
from ..model import WingModel
from ..stability import AXIS_TOL, StabilityBoundary, axis_tolerance
from .frequency import FrequencyModel

__all__ = ["FlutterDiagram", "pk_flutter", "k_method", "state_space_diagram"]


@dataclass(frozen=True, eq=False)
class FlutterDiagram(ValueEquality):
    """V-g and V-omega data per mode.

    Attributes
    ----------
    method : str
        ``"p-k"``, ``"k"`` or ``"state-space"``.
    speed : ndarray, shape (K, n)
        Speed of each point (the same in every column except for the k method).
    frequency : ndarray, shape (K, n)
        ``Im p`` (rad per model time unit).
    damping : ndarray, shape (K, n)
        ``Re p`` (p-k, state space); ``g omega / 2`` for the k method (its equivalent).
    g : ndarray, shape (K, n)
        ``2 Re p / Im p`` (p-k, state space) or the required structural damping (k method).
    reduced_frequency : ndarray, shape (K, n)
        ``k = omega b / v``.
    converged : ndarray of bool, shape (K, n)
        False where the p-k iteration did not settle (those points are NaN).
    flutter : StabilityBoundary
        The lowest crossing (``kind`` names the method), or why there is none.
    """

    method: str
    speed: np.ndarray
    frequency: np.ndarray
    damping: np.ndarray
    g: np.ndarray
    reduced_frequency: np.ndarray
    converged: np.ndarray
    flutter: StabilityBoundary

    @property
    def n_modes(self) -> int:
        """Number of modes (columns)."""
        return int(self.speed.shape[1])

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready; NaN as None)."""
        def clean(a: np.ndarray) -> Any:
            return np.where(np.isfinite(a), a, np.nan).tolist()
        return {"method": self.method, "speed": clean(self.speed), "frequency": clean(self.frequency),
                "damping": clean(self.damping), "g": clean(self.g),
                "reduced_frequency": clean(self.reduced_frequency), "converged": self.converged.tolist(),
                "flutter": self.flutter.to_dict()}

    def plot(self, ax: Any = None, damping: str = "g", **kwargs: Any) -> Any:
        """Damping and frequency against speed, one line per mode.

        Parameters
        ----------
        ax : pair of matplotlib Axes, optional
            ``(damping axes, frequency axes)``; a new figure with two panels if None.
        damping : {"g", "real"}, optional
            Plot ``g`` or ``Re p``.
        **kwargs
            Passed to ``Axes.plot``.

        Returns
        -------
        tuple of Axes
        """
        if damping not in ("g", "real"):
            raise InputError(f"`damping` must be 'g' or 'real'; got {damping!r}")
        import matplotlib.pyplot as plt

        if ax is None:
            _, axes = plt.subplots(2, 1, sharex=True, figsize=(6, 6))
        else:
            axes = tuple(ax)
            if len(axes) != 2:
                raise InputError("`ax` must be a pair of Axes (damping, frequency)")
        y = self.g if damping == "g" else self.damping
        for j in range(self.n_modes):
            line = axes[0].plot(self.speed[:, j], y[:, j], label=f"mode {j}", **kwargs)[0]
            axes[1].plot(self.speed[:, j], self.frequency[:, j], **{"color": line.get_color(), **kwargs})
        axes[0].axhline(0.0, color="0.6", lw=0.8)
        if self.flutter.found:
            for a in axes:
                a.axvline(self.flutter.speed, color="0.3", ls="--", lw=0.8)
        axes[0].set_ylabel("g" if damping == "g" else "Re p")
        axes[1].set_ylabel("frequency")
        axes[1].set_xlabel("speed")
        axes[0].set_title(f"{self.method}: {self.flutter.describe()}", fontsize=9)
        axes[0].legend(fontsize=8)
        return tuple(axes)


def _system(system: Any) -> FrequencyModel:
    if isinstance(system, WingModel):
        return FrequencyModel.from_wing_model(system)
    if not isinstance(system, FrequencyModel):
        raise InputError(f"`system` must be a wingrs.aero.FrequencyModel or a wingrs.WingModel; got "
                         f"{type(system).__name__}")
    return system


def _structural_roots(fm: FrequencyModel) -> np.ndarray:
    """The oscillatory roots (Im > 0) of ``A0 p^2 + A1 p + A2``, by increasing frequency."""
    m = fm.size
    a0i = np.linalg.inv(fm.A0)
    comp = np.block([[np.zeros((m, m)), np.eye(m)], [-a0i @ fm.A2, -a0i @ fm.A1]])
    ev = np.linalg.eigvals(comp)
    osc = ev[ev.imag > 1e-9 * max(1.0, np.abs(ev).max())]
    if osc.size == 0:
        raise InputError("the structure A0 p^2 + A1 p + A2 has no oscillatory mode to track")
    return osc[np.argsort(osc.imag)]


class _PK:
    """The p-k iteration at one speed for one mode."""

    def __init__(self, fm: FrequencyModel, tol: float, max_iter: int) -> None:
        self.fm, self.tol, self.max_iter = fm, tol, max_iter
        m = fm.size
        self.a0i = np.linalg.inv(fm.A0)
        self.top = np.hstack([np.zeros((m, m)), np.eye(m)])
        self.damp = -self.a0i @ fm.A1

    def roots(self, v: float, k: float) -> np.ndarray:
        E = self.fm.A2 - v * v * self.fm.forces([k])[0]
        return np.linalg.eigvals(np.vstack([self.top, np.hstack([-self.a0i @ E, self.damp])]))

    def solve(self, v: float, guess: complex) -> tuple[complex, bool]:
        b = self.fm.reference_length
        p = complex(guess.real, abs(guess.imag))
        for it in range(self.max_iter):
            k = abs(p.imag) * b / v
            ev = self.roots(v, k)
            ev = ev[ev.imag >= -1e-12 * max(1.0, abs(p))]
            new = complex(ev[np.argmin(np.abs(ev - p))])
            k_new = abs(new.imag) * b / v
            if abs(k_new - k) <= self.tol * (1.0 + k):
                return new, True
            p = new if it < self.max_iter // 2 else 0.5 * (p + new)  # relax a slow fixed point
        return p, False


def _crossing(real: np.ndarray, freq: np.ndarray, tol: float) -> int | None:
    """First index where ``Re p > tol |p|`` after a stable point."""
    unstable = real > tol * np.hypot(real, freq)
    idx = np.flatnonzero(unstable[1:] & ~unstable[:-1])
    return int(idx[0]) + 1 if idx.size else None


def pk_flutter(system: Any, velocities: Any = None, *, v_max: float | None = None, n: int = 200,
               tol: float = 1e-11, axis_tol: float = AXIS_TOL, max_iter: int = 200,
               **kwargs: Any) -> FlutterDiagram:
    """The p-k method: damping and frequency per mode against speed, and the flutter speed.

    Each mode is followed from its structural root ``A0 p^2 + A1 p + A2 = 0`` through the
    speeds in order (the converged root at one speed starts the next); the first speed at
    which a mode's ``Re p`` exceeds ``axis_tol |p|`` brackets the flutter speed, which is then
    refined by Brent's method on that mode's converged ``Re p``.

    Parameters
    ----------
    system : FrequencyModel or WingModel
        The model (a wing model is used through :meth:`FrequencyModel.from_wing_model`).
    velocities : array_like, optional
        Increasing speeds > 0; default ``n`` equal steps up to ``v_max``.
    v_max : float, optional
        Top of the default speeds; default the top of the model's ``speed_range``.
    n : int, optional
        Number of default speeds (2 .. 100000).
    tol : float, optional
        Convergence of the reduced frequency: ``|k_new - k| <= tol (1 + k)``.
    axis_tol : float, optional
        A root is unstable when ``Re p > axis_tol |p|``.
    max_iter : int, optional
        Iterations per speed and mode.
    **kwargs
        None accepted (unknown keywords raise ``TypeError``).

    Returns
    -------
    FlutterDiagram
        ``method = "p-k"``; ``flutter.kind = "flutter (p-k)"``.

    Examples
    --------
    >>> from wingrs.aero import pk_flutter
    >>> from wingrs.models import theodorsen_section, HODGES_PIERCE_EXAMPLE
    >>> d = pk_flutter(theodorsen_section(**HODGES_PIERCE_EXAMPLE), v_max=3.0, n=60)
    >>> round(d.flutter.speed, 3)
    2.184
    """
    check_kwargs("pk_flutter", kwargs)
    fm = _system(system)
    vs = _speeds(fm, velocities, v_max, n)
    tl, atol = as_positive(tol, "tol"), axis_tolerance(axis_tol)
    it = as_int(max_iter, "max_iter", minimum=1, maximum=100_000)
    pk = _PK(fm, tl, it)
    starts = _structural_roots(fm)
    P = np.full((vs.size, starts.size), np.nan + 0j)
    ok = np.zeros(P.shape, dtype=bool)
    for j, p0 in enumerate(starts):
        guess = p0
        for i, v in enumerate(vs):
            p, conv = pk.solve(float(v), guess)
            P[i, j], ok[i, j] = (p, True) if conv else (np.nan, False)
            guess = p if i == 0 or not np.isfinite(P[i - 1, j]) else p + (p - P[i - 1, j])
    flutter = _pk_boundary(pk, fm, vs, P, atol)
    kred = np.abs(P.imag) * fm.reference_length / vs[:, None]
    return FlutterDiagram("p-k", np.repeat(vs[:, None], starts.size, axis=1), P.imag, P.real,
                          2.0 * P.real / np.abs(P.imag), kred, ok, flutter)


def _speeds(fm: FrequencyModel, velocities: Any, v_max: Any, n: Any) -> np.ndarray:
    if velocities is not None:
        vs = as_speeds(velocities)
        if np.any(vs <= 0) or np.any(np.diff(vs) <= 0):
            raise InputError("`velocities` must be increasing and > 0 (the p-k method divides by v)")
        return vs
    count = as_int(n, "n", minimum=2, maximum=100_000)
    if v_max is None:
        if fm.speed_range is None:
            raise InputError("give `velocities` or `v_max` (the model has no speed_range)")
        top = fm.speed_range[1]
    else:
        top = as_positive(v_max, "v_max")
    return np.linspace(top / count, top, count)


def _refine(pk: _PK, lo: float, hi: float, plo: complex, phi: complex, tol: float) -> tuple[float, complex]:
    """The speed in ``[lo, hi]`` where the mode through ``plo`` (stable) and ``phi`` (unstable)
    has ``Re p = 0``: Brent's method on the root continued from the nearer end."""
    from scipy.optimize import brentq

    def root(v: float) -> complex:
        p, ok = pk.solve(v, plo + (phi - plo) * (v - lo) / (hi - lo))
        if not ok:
            raise ConvergenceError(f"the p-k iteration did not converge at v = {v:.10g} while refining the "
                                   "flutter speed; give finer `velocities` or a larger `max_iter`")
        return p

    p_lo = root(lo)
    if not (p_lo.real <= tol * abs(plo) < root(hi).real):
        raise ConvergenceError(f"the p-k root between v = {lo:.10g} and {hi:.10g} does not cross the axis "
                               "continuously (modes too close); give finer `velocities`")
    # a root on the axis within the tolerance (Re p in (0, tol |p|]) is stable: Brent then finds Re p = tol |p|
    shift = 0.0 if p_lo.real <= 0.0 else tol
    vf = float(brentq(lambda v: (lambda p: p.real - shift * abs(p))(root(v)), lo, hi, xtol=1e-13 * hi, rtol=1e-15,
                      maxiter=200))
    return vf, root(vf)


def _pk_boundary(pk: _PK, fm: FrequencyModel, vs: np.ndarray, P: np.ndarray, tol: float) -> StabilityBoundary:
    kind, vmax = "flutter (p-k)", float(vs[-1])
    best: tuple[float, complex, int] | None = None
    for j in range(P.shape[1]):
        col = P[:, j]
        if np.isfinite(col[0]) and col[0].real > tol * abs(col[0]):
            return StabilityBoundary(kind, None, None, vmax, f"mode {j} is already unstable at v = {vs[0]:g}")
        i = _crossing(np.nan_to_num(col.real, nan=-np.inf), np.nan_to_num(col.imag), tol)
        if i is None or not (np.isfinite(col[i]) and np.isfinite(col[i - 1])):
            continue
        lo, hi, plo, phi = float(vs[i - 1]), float(vs[i]), col[i - 1], col[i]

        vf, pf = _refine(pk, lo, hi, plo, phi, tol)
        if best is None or vf < best[0]:
            best = (vf, pf, j)
    if best is None:
        return StabilityBoundary(kind, None, None, vmax, f"no mode's damping changes sign for {vs[0]:g} <= v <= "
                                 f"{vmax:g}")
    vf, pf, j = best
    starts = _structural_roots(fm)
    return StabilityBoundary(kind, vf, float(pf.imag), vmax, pole=complex(0.0, pf.imag), mode=j,
                             mode_frequency=float(starts[j].imag),
                             marginal_at_zero=bool(np.any(np.abs(starts.real) <= AXIS_TOL * np.abs(starts))))


def k_method(system: Any, k: Any = None, *, n: int = 300, k_range: tuple[float, float] = (0.02, 4.0),
             **kwargs: Any) -> FlutterDiagram:
    """The k (V-g) method: the structural damping ``g`` harmonic motion needs, per mode.

    Parameters
    ----------
    system : FrequencyModel or WingModel
        The model; ``A1`` must be 0 (structural damping enters the k method as ``g``).
    k : array_like, optional
        Decreasing reduced frequencies > 0 (speed rises as ``k`` falls); default ``n``
        geometrically spaced values from ``k_range[1]`` down to ``k_range[0]``.
    n : int, optional
        Number of default reduced frequencies.
    k_range : (float, float), optional
        Range of the default reduced frequencies.
    **kwargs
        None accepted.

    Returns
    -------
    FlutterDiagram
        ``method = "k"``; points where ``Re lambda <= 0`` (no real frequency) are NaN.
    """
    check_kwargs("k_method", kwargs)
    fm = _system(system)
    if np.any(fm.A1 != 0):
        raise InputError("the k method needs A1 = 0 (structural damping enters as the artificial g); use "
                         "pk_flutter for viscous structural damping")
    if np.linalg.cond(fm.A2) > 1e14:
        raise InputError("the k method needs an invertible stiffness A2 (rigid-body modes: use pk_flutter)")
    ks = _k_values(k, n, k_range)
    lam = np.stack([_k_eigs(fm, float(kk)) for kk in ks])
    lam = _track(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        good = lam.real > 0
        w = np.where(good, 1.0 / np.sqrt(np.where(good, lam.real, 1.0)), np.nan)
        g = np.where(good, lam.imag / np.where(good, lam.real, 1.0), np.nan)
    speed = w * fm.reference_length / ks[:, None]
    flutter = _k_boundary(fm, ks, lam, speed)
    return FlutterDiagram("k", speed, w, g * w / 2.0, g, np.repeat(ks[:, None], lam.shape[1], axis=1), good,
                          flutter)


def _k_values(k: Any, n: Any, k_range: Any) -> np.ndarray:
    if k is not None:
        ks = as_real_array(k, "k", ndim=1)
        if np.any(ks <= 0) or np.any(np.diff(ks) >= 0):
            raise InputError("`k` must be decreasing and > 0 (the k method divides by k)")
        return ks
    count = as_int(n, "n", minimum=2, maximum=100_000)
    lo, hi = (as_positive(x, "k_range") for x in k_range)
    if not hi > lo:
        raise InputError(f"`k_range` must be (low, high) with low < high; got {tuple(k_range)}")
    return np.geomspace(hi, lo, count)


def _k_eigs(fm: FrequencyModel, k: float) -> np.ndarray:
    b = fm.reference_length
    Z = fm.A0 + b * b * fm.forces([k])[0] / (k * k)
    return np.linalg.eigvals(np.linalg.solve(fm.A2, Z))


def _track(lam: np.ndarray) -> np.ndarray:
    """Order the eigenvalues of each row to continue those of the row before (nearest, relative)."""
    out = lam.copy()
    out[0] = out[0][np.argsort(-out[0].real)]
    for i in range(1, lam.shape[0]):
        prev, cur = out[i - 1], list(lam[i])
        row = np.empty_like(prev)
        for j in np.argsort(-np.abs(prev)):
            d = [abs(c - prev[j]) / max(abs(prev[j]), 1e-300) for c in cur]
            row[j] = cur.pop(int(np.argmin(d)))
        out[i] = row
    return out


def _k_boundary(fm: FrequencyModel, ks: np.ndarray, lam: np.ndarray, speed: np.ndarray) -> StabilityBoundary:
    from scipy.optimize import brentq

    kind = "flutter (k)"
    vmax = float(np.nanmax(speed)) if np.any(np.isfinite(speed)) else 0.0
    best: tuple[float, float, int] | None = None
    for j in range(lam.shape[1]):
        g = lam[:, j].imag / lam[:, j].real
        ok = lam[:, j].real > 0
        idx = np.flatnonzero(ok[1:] & ok[:-1] & (g[:-1] <= 0) & (g[1:] > 0))
        if idx.size == 0:
            continue
        i = int(idx[0])
        ref = lam[i, j]

        def gk(kk: float, ref: complex = ref) -> float:
            ev = _k_eigs(fm, kk)
            z = ev[np.argmin(np.abs(ev - ref))]
            return float(z.imag / z.real)

        kf = float(brentq(gk, float(ks[i + 1]), float(ks[i]), xtol=1e-14, rtol=1e-15))
        ev = _k_eigs(fm, kf)
        z = ev[np.argmin(np.abs(ev - ref))]
        w = 1.0 / np.sqrt(z.real)
        vf = float(w * fm.reference_length / kf)
        if best is None or vf < best[0]:
            best = (vf, float(w), j)
    if best is None:
        return StabilityBoundary(kind, None, None, vmax, f"g does not rise through 0 for {ks[-1]:g} <= k <= {ks[0]:g}")
    vf, w, j = best
    return StabilityBoundary(kind, vf, w, vmax, pole=complex(0.0, w), mode=j)


def state_space_diagram(model: WingModel, velocities: Any) -> FlutterDiagram:
    """The poles of a wing model against speed, as a :class:`FlutterDiagram` per mode.

    The oscillatory poles (``Im p > 0``) at the first speed start the modes, by increasing
    frequency; each is continued to the nearest pole at the next speed. The flutter speed is
    :meth:`WingModel.flutter_speed` up to the last speed.

    Parameters
    ----------
    model : WingModel
        Any wing model (with or without lags).
    velocities : array_like
        Increasing speeds >= 0 (at least 2).

    Returns
    -------
    FlutterDiagram
        ``method = "state-space"``.
    """
    if not isinstance(model, WingModel):
        raise InputError(f"`model` must be a wingrs.WingModel; got {type(model).__name__}")
    vs = as_speeds(velocities)
    if vs.size < 2 or np.any(np.diff(vs) <= 0) or vs[-1] <= 0:
        raise InputError("`velocities` must be at least 2 increasing speeds, the last > 0")
    poles = model.pole_sweep(vs).poles
    first = poles[0][poles[0].imag > 1e-9 * max(1.0, np.abs(poles[0]).max())]
    if first.size == 0:
        raise InputError(f"the model has no oscillatory pole at v = {vs[0]:g} to follow")
    cur = first[np.argsort(first.imag)]
    P = np.empty((vs.size, cur.size), dtype=complex)
    P[0] = cur
    for i in range(1, vs.size):
        cand = list(poles[i][poles[i].imag >= 0])
        for j in range(cur.size):
            c = int(np.argmin([abs(z - P[i - 1, j]) for z in cand]))
            P[i, j] = cand.pop(c) if len(cand) > 1 else cand[c]
    flutter = model.flutter_speed(float(vs[-1]))
    b = model.reference_length or 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        g = 2.0 * P.real / P.imag
        kred = P.imag * b / vs[:, None]
    return FlutterDiagram("state-space", np.repeat(vs[:, None], cur.size, axis=1), P.imag, P.real, g, kred,
                          np.ones(P.shape, dtype=bool), flutter)
