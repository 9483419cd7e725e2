"""Closed-loop stability against speed: the flutter speed of a design and its closed-loop poles.

A design is fixed at its design speed while the plant varies with the air
speed ``v`` (or, for gain scheduling, is redesigned at every ``v``). The
closed-loop flutter speed is the lowest ``v`` at which the closed loop's verdict
(:func:`wingrs.verdict.stability_verdict`, the model layer's axis tolerance) turns
unstable; it is found by scanning ``max (Re p - axis_tol |p|)`` over the closed-loop poles
and refining the first sign change by Brent's method. Designs are closed around the full
model unless ``reduced=True``.

Holds: :func:`loop_builder` (a design or a callable as ``v -> closed loop``),
:func:`closed_loop_flutter` and :func:`closed_loop_poles`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .._validation import as_int, as_positive, check_kwargs, check_memory
from ..closedloop import ClosedLoop, axis_distances, stability_verdict
from ..design.contract import Design
from ..errors import DesignError, InputError, NumericOverflowError
from ..lti import StateSpace
from ..model import PoleSweep, StabilityBoundary
from ..stability import AXIS_TOL, axis_tolerance

__all__ = ["loop_builder", "closed_loop_flutter", "closed_loop_poles"]


def loop_builder(design: Any, reduced: bool | None = None, disturbance: str | None = None) -> Callable[[float], Any]:
    """``v -> closed loop`` for a design object (full plant unless ``reduced``) or a callable.

    Parameters
    ----------
    design : Design or callable
        A :class:`~wingrs.design.Design` (every wingrs design), or a callable
        ``v -> ClosedLoop | StateSpace | state matrix`` that builds its own loop.
    reduced : bool, optional
        Close designs around the reduced model instead of the full one (default False);
        not accepted with a callable.
    disturbance : {"output", "force"}, optional
        Where disturbances enter (designs only; default "output").

    Returns
    -------
    callable
    """
    if isinstance(design, Design):
        red = False if reduced is None else reduced
        if not isinstance(red, bool):
            raise InputError(f"`reduced` must be True or False; got {reduced!r}")
        dist = "output" if disturbance is None else disturbance
        return lambda v: design.closed_loop(v, reduced=red, disturbance=dist)
    if callable(design):
        if reduced is not None or disturbance is not None:
            raise InputError("`reduced` and `disturbance` apply to design objects; a callable builds its own "
                             "closed loop")
        return design
    raise InputError(f"a design must be a wingrs.design.Design or a callable v -> closed loop; got "
                     f"{type(design).__name__}")


def _matrix(build: Callable[[float], Any], v: float) -> np.ndarray:
    sys = build(v)
    if isinstance(sys, ClosedLoop):
        A = sys.system.A
    elif isinstance(sys, StateSpace):
        A = sys.A
    elif isinstance(sys, np.ndarray):
        A = sys
    else:
        raise InputError(f"`build(v)` must return a ClosedLoop, StateSpace or state matrix; got {type(sys).__name__}")
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise InputError(f"`build(v)` must give a square state matrix; got shape {A.shape} at v = {v:g}")
    if not np.all(np.isfinite(A)):
        raise InputError(f"`build(v)` gave a state matrix with NaN or infinite entries at v = {v:g}")
    return A


def _poles(build: Callable[[float], Any], v: float) -> np.ndarray | None:
    """The closed-loop poles at ``v``, or None where the design does not exist (DesignError)."""
    try:
        return np.linalg.eigvals(_matrix(build, v))
    except DesignError:
        return None


def _margin(build: Callable[[float], Any], v: float, tol: float) -> tuple[float, float]:
    """:func:`axis_margin` of the poles at ``v`` (> 0: unstable; inf where the design does not exist)
    and ``|Im|`` of the pole that attains it."""
    p = _poles(build, v)
    if p is None:
        return np.inf, 0.0
    g = axis_distances(p, tol)  # -inf at the origin: on the axis
    if not p.size or not np.isfinite(g.max()):
        return -np.finfo(float).max, 0.0
    k = int(np.argmax(g))
    return float(g[k]), float(abs(p.imag[k]))


def _margin_function(build: Callable[[float], Any], tol: float, marginal: bool,
                     lo: float) -> Callable[[float], float]:
    """What Brent's method refines: ``max Re p`` (the classical crossing ``Re p = 0``) when the loop was
    clearly stable at the start and is still left of the axis at ``lo``, else ``max (Re p - tol |p|)``
    (a marginal loop, as the model layer's flutter search does)."""
    def max_re(x: float) -> float:
        p = _poles(build, x)
        if p is None:
            return np.inf
        keep = np.isfinite(axis_distances(p, tol))  # not at the origin
        return float(p.real[keep].max()) if np.any(keep) else -np.finfo(float).max

    if not marginal and max_re(lo) < 0:
        return max_re
    return lambda x: _margin(build, x, tol)[0]


def _bisect_breakdown(build: Callable[[float], Any], lo: float, hi: float, rtol: float,
                      tol: float) -> tuple[float, float]:
    """Where a scheduled design stops existing (or becomes unstable) between ``lo`` and ``hi``."""
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if _margin(build, mid, tol)[0] > 0:
            hi = mid
        else:
            lo = mid
        if hi - lo <= rtol * hi:
            break
    return lo, hi


def closed_loop_flutter(design: Any, v_max: float, *, reduced: bool | None = None, v_min: float = 0.0,
                        scan: int = 400, rtol: float = 1e-9, kind: str = "closed-loop flutter",
                        axis_tol: float = AXIS_TOL, **kwargs: Any) -> StabilityBoundary:
    """The lowest speed in ``[v_min, v_max]`` at which a closed loop becomes unstable.

    The verdict is :func:`wingrs.verdict.stability_verdict`, the model layer's rule: a pole
    ``p`` is unstable when ``Re p > axis_tol |p|``. A loop that is marginal at ``v_min`` (an
    undamped structure, lag states at ``v = 0``) is not unstable: the scan goes on, and the
    result says so (``marginal_at_zero``).

    Parameters
    ----------
    design : Design or callable
        A design (:class:`~wingrs.design.Design`: least effort, Nyquist array, LQG, static gains, ...),
        fixed at its design speed while the plant speed varies; or a callable ``build(v)`` returning the closed
        loop (:class:`ClosedLoop`, :class:`StateSpace` or a state matrix) at speed ``v``, which may
        raise :class:`DesignError` where no design exists (gain scheduling).
    v_max : float
        Upper end of the search (> 0).
    reduced : bool, optional
        Close a design around the reduced model instead of the full one (default False).
    v_min : float, optional
        Lower end (the loop must be stable or marginal there).
    scan : int, optional
        Scan intervals before root finding (>= 2).
    rtol : float, optional
        Relative tolerance on the speed.
    kind : str, optional
        Label of the result.
    axis_tol : float, optional
        Relative distance from the imaginary axis below which a pole counts as on it
        (default :data:`wingrs.stability.AXIS_TOL`; 0 <= axis_tol < 1e-2).
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    StabilityBoundary
        ``speed`` is where the verdict turns unstable (the root of ``max (Re p - axis_tol |p|)``,
        refined by Brent's method); ``frequency`` and ``pole`` are the crossing pole's (0 for a
        real pole); ``marginal_at_zero`` is True when the loop is marginal at ``v_min``. ``speed``
        is None (with ``reason``) when the loop stays stable up to ``v_max`` or is unstable at ``v_min``.

    Notes
    -----
    The scan runs in Python steps of one eigenvalue problem each, so Ctrl-C stops it at once.
    """
    from scipy.optimize import brentq

    check_kwargs("closed_loop_flutter", kwargs)
    build = loop_builder(design, reduced)
    vmax = as_positive(v_max, "v_max")
    vmin = as_positive(v_min, "v_min", allow_zero=True)
    if vmin >= vmax:
        raise InputError(f"`v_min` must be below `v_max`; got v_min = {vmin:g}, v_max = {vmax:g}")
    n = as_int(scan, "scan", minimum=2, maximum=10_000_000)
    rt = as_positive(rtol, "rtol")
    if rt >= 1:
        raise InputError(f"`rtol` must be < 1 (a relative tolerance on the speed); got {rt:g}")
    tol = axis_tolerance(axis_tol)
    if not isinstance(kind, str):
        raise InputError(f"`kind` must be a string; got {type(kind).__name__}")
    try:
        _poles(build, vmax)
    except NumericOverflowError as exc:
        raise NumericOverflowError(f"`v_max` = {vmax:g} is too large for this plant: {exc}") from None
    p0 = _poles(build, vmin)
    if p0 is None:
        return StabilityBoundary(kind, None, None, vmax, f"the design does not exist at v = {vmin:g}", axis_tol=tol)
    verdict0 = stability_verdict(p0, tol)
    marginal = verdict0 == "marginal"
    if verdict0 == "unstable":
        worst = complex(p0[int(np.argmax(p0.real))])
        return StabilityBoundary(kind, None, None, vmax, f"the closed loop is already unstable at v = {vmin:g} "
                                 f"(worst pole {worst:.6g})", marginal_at_zero=False, axis_tol=tol)

    def at(x: float) -> complex | None:
        p = _poles(build, x)
        if p is None or not p.size:
            return None
        return complex(p[int(np.argmax(axis_distances(p, tol)))])

    vs = np.linspace(vmin, vmax, n + 1)
    prev = vmin
    for v in vs[1:]:
        g, _ = _margin(build, v, tol)
        if g > 0:
            if not np.isfinite(g):  # design breaks down: bisect on existence/stability
                lo, hi = _bisect_breakdown(build, prev, v, rt, tol)
                return StabilityBoundary(kind, float(hi), float(_margin(build, lo, tol)[1]), vmax, pole=at(lo),
                                         marginal_at_zero=marginal, axis_tol=tol)
            f = _margin_function(build, tol, marginal, prev)
            root = float(brentq(f, prev, v, xtol=rt * v, rtol=4 * np.finfo(float).eps))
            return StabilityBoundary(kind, root, _margin(build, root, tol)[1], vmax, pole=at(root),
                                     marginal_at_zero=marginal, axis_tol=tol)
        prev = v
    reason = (f"no closed-loop pole becomes unstable for {vmin:g} <= v <= {vmax:g} (the loop is marginal at "
              f"v = {vmin:g})" if marginal else
              f"every closed-loop pole stays in the left half plane for {vmin:g} <= v <= {vmax:g}")
    return StabilityBoundary(kind, None, None, vmax, reason, marginal_at_zero=marginal, axis_tol=tol)


def closed_loop_poles(design: Any, velocities: Any, *, reduced: bool | None = None) -> PoleSweep:
    """Closed-loop poles at several speeds (rows padded with NaN if the state count changes).

    Parameters
    ----------
    design : design object or callable
        As :func:`closed_loop_flutter`.
    velocities : array_like
        Speeds.
    reduced : bool, optional
        Close a design around the reduced model instead of the full one (default False).

    Returns
    -------
    PoleSweep
    """
    from .._validation import as_speeds

    build = loop_builder(design, reduced)
    vs = as_speeds(velocities)
    try:
        check_memory(16.0 * vs.size * float(_matrix(build, float(vs[0])).shape[0]),
                     f"`velocities` ({vs.size} speeds)")
        rows = [np.sort_complex(np.linalg.eigvals(_matrix(build, v))) for v in vs]
    except NumericOverflowError as exc:
        raise NumericOverflowError(f"`velocities` reach a speed too large for this plant: {exc}") from None
    width = max(r.size for r in rows)
    out = np.full((vs.size, width), np.nan + 0j)
    for i, r in enumerate(rows):
        out[i, : r.size] = r
    return PoleSweep(vs, out)
