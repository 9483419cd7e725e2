"""Describing functions, harmonic-balance limit cycles, and the disturbance level at which a loop first saturates.

The describing function ``N(A, w)`` of an element is the complex gain of the first harmonic of
its output for the input ``A sin(w t)`` (after transients). A loop ``e = -L(s) N(e)`` has a limit
cycle of amplitude ``A`` (of ``e``) and frequency ``w`` where ``1 + N(A, w) L(jw) = 0``. Its
stability follows Loeb's criterion: with ``U + jV = 1 + N(A, w) L(jw)``, the cycle is stable
when ``dU/dA dV/dw - dU/dw dV/dA > 0`` (an amplitude increase then makes the loop decay).

Describing functions (unit slope, symmetric):

* saturation at ``+-L``: ``N = (2/pi) (asin(r) + r sqrt(1 - r^2))``, ``r = L / A`` (1 for ``A <= L``);
* dead zone of half-width ``d``: ``1 - N_sat(A; d)`` (0 for ``A <= d``);
* relay of output ``+-M`` with hysteresis ``h``: ``(4 M / (pi A)) exp(-j asin(h / A))``;
* backlash of total width ``2 b``: ``Re = (1/pi) (pi/2 + asin(1 - 2b/A) + 2 (1 - 2b/A) sqrt(b/A (1 - b/A)))``,
  ``Im = -(4 b / (pi A)) (1 - b/A)``;
* rate limit ``R``: a function of ``rho = R / (A w)`` only: 1 for ``rho >= 1``; the triangle wave
  ``(4 rho / pi) exp(-j acos(pi rho / 2))`` for ``rho <= 1 / sqrt(1 + pi^2 / 4)`` (the output never
  catches the input); in between the exact periodic output (tracking near the peaks, ramps
  between them) integrated per segment.

Holds: :class:`Relay`, :func:`describing_function` and the per-element functions,
:class:`LimitCycle`, :func:`limit_cycles`, :func:`saturation_onset`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..lti import StateSpace
from .elements import Backlash, DeadZone, RateLimit, Saturation, limit_value

__all__ = ["Relay", "saturation_df", "dead_zone_df", "relay_df", "backlash_df", "rate_limit_df", "describing_function",
           "LimitCycle", "limit_cycles", "saturation_onset"]

#: The ``rho = R / (A w)`` below which a rate-limited sine gives a pure triangle wave.
RHO_TRIANGLE = 1.0 / math.sqrt(1.0 + math.pi**2 / 4.0)
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(48)


@dataclass(frozen=True)
class Relay:
    """An ideal relay ``+-level`` with hysteresis ``hysteresis`` (for describing functions).

    Parameters
    ----------
    level : float
        Output magnitude (> 0).
    hysteresis : float, optional
        Half-width of the hysteresis band (>= 0).
    """

    level: float
    hysteresis: float = 0.0

    def __post_init__(self) -> None:
        limit_value(self.level, "level", positive=True)
        if limit_value(self.hysteresis, "hysteresis") < 0:
            raise InputError(f"`hysteresis` must be >= 0; got {self.hysteresis}")


def _amp(amplitude: Any) -> np.ndarray:
    a = np.asarray(amplitude, dtype=float)
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise InputError(f"`amplitude` must be finite and > 0; got {amplitude!r}")
    return a


def saturation_df(amplitude: Any, limit: float) -> Any:
    """Describing function of a saturation at ``+-limit`` (unit slope).

    Parameters
    ----------
    amplitude : float or array_like
        Input amplitudes ``A`` (> 0).
    limit : float
        The limit ``L`` (> 0).

    Returns
    -------
    float or ndarray
        ``N(A)``, real in (0, 1].
    """
    a, lim = _amp(amplitude), limit_value(limit, "limit", positive=True)
    r = np.minimum(lim / a, 1.0)
    out = (2 / np.pi) * (np.arcsin(r) + r * np.sqrt(1 - r * r))
    return float(out) if out.ndim == 0 else out


def dead_zone_df(amplitude: Any, half_width: float) -> Any:
    """Describing function of a dead zone ``[-d, d]`` (unit slope outside).

    Parameters
    ----------
    amplitude : float or array_like
        Input amplitudes (> 0).
    half_width : float
        ``d`` (> 0).

    Returns
    -------
    float or ndarray
        ``1 - N_sat(A; d)``, real in [0, 1).
    """
    out = 1.0 - np.asarray(saturation_df(amplitude, half_width))
    return float(out) if out.ndim == 0 else out


def relay_df(amplitude: Any, level: float, hysteresis: float = 0.0) -> Any:
    """Describing function of a relay ``+-level`` with hysteresis half-width ``hysteresis``.

    Parameters
    ----------
    amplitude : float or array_like
        Input amplitudes (> ``hysteresis``).
    level : float
        Output magnitude (> 0).
    hysteresis : float, optional
        Half-width of the band (>= 0).

    Returns
    -------
    complex or ndarray
        ``(4 level / (pi A)) exp(-j asin(hysteresis / A))``.
    """
    a = _amp(amplitude)
    rl = Relay(level, hysteresis)
    if np.any(a <= rl.hysteresis):
        raise InputError(f"a relay with hysteresis {rl.hysteresis} does not switch for amplitudes <= it")
    out = 4 * rl.level / (np.pi * a) * np.exp(-1j * np.arcsin(rl.hysteresis / a))
    return complex(out) if out.ndim == 0 else out


def backlash_df(amplitude: Any, width: float) -> Any:
    """Describing function of backlash of total width ``width`` (unit slope; 0 for ``A <= width / 2``).

    Parameters
    ----------
    amplitude : float or array_like
        Input amplitudes (> 0).
    width : float
        Total play ``2 b`` (> 0).

    Returns
    -------
    complex or ndarray
    """
    a = _amp(amplitude)
    b = limit_value(width, "width", positive=True) / 2
    q = np.minimum(b / a, 1.0)
    re = (np.pi / 2 + np.arcsin(1 - 2 * q) + 2 * (1 - 2 * q) * np.sqrt(q * (1 - q))) / np.pi
    out = re - 1j * (4 * q / np.pi) * (1 - q)
    return complex(out) if out.ndim == 0 else out


def _rate_df_rho(rho: float) -> complex:
    """``N`` of a rate limiter as a function of ``rho = R / (A w)`` (unit amplitude)."""
    if rho >= 1.0:
        return 1.0 + 0j
    if rho <= RHO_TRIANGLE:
        return complex(4 * rho / math.pi * np.exp(-1j * math.acos(math.pi * rho / 2)))
    from scipy.optimize import brentq

    td = math.pi - math.acos(rho)  # leaves the sine where its slope reaches -rho
    sd = math.sin(td)

    def gap(t: float) -> float:
        return sd - rho * (t - td) - math.sin(t)

    tm = brentq(gap, math.pi + math.acos(rho), td + math.pi, xtol=1e-15, rtol=4 * np.finfo(float).eps)

    def integrate(f: Callable[[np.ndarray], np.ndarray], lo: float, hi: float) -> float:
        t = 0.5 * (hi - lo) * _NODES + 0.5 * (hi + lo)
        return float(0.5 * (hi - lo) * np.sum(_WEIGHTS * f(t)))

    # half a period [tm - pi, tm]: tracking up to td, then the ramp down; half-wave symmetry doubles it
    b1 = integrate(lambda t: np.sin(t) ** 2, tm - math.pi, td) + integrate(
        lambda t: (sd - rho * (t - td)) * np.sin(t), td, tm)
    a1 = integrate(lambda t: np.sin(t) * np.cos(t), tm - math.pi, td) + integrate(
        lambda t: (sd - rho * (t - td)) * np.cos(t), td, tm)
    return complex(2 * b1 / math.pi, 2 * a1 / math.pi)


def rate_limit_df(amplitude: Any, frequency: Any, rate: float) -> Any:
    """Describing function of a symmetric rate limiter ``|dy/dt| <= rate``.

    Parameters
    ----------
    amplitude : float or array_like
        Input amplitudes (> 0).
    frequency : float or array_like
        Input frequencies in rad/s (> 0), broadcast with ``amplitude``.
    rate : float
        The rate limit (> 0), per second.

    Returns
    -------
    complex or ndarray
    """
    a = _amp(amplitude)
    w = np.asarray(frequency, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InputError(f"`frequency` must be finite and > 0; got {frequency!r}")
    rho = limit_value(rate, "rate", positive=True) / (a * w)
    out = np.vectorize(_rate_df_rho, otypes=[complex])(rho)
    return complex(out) if out.ndim == 0 else out


def _symmetric(e: Saturation | DeadZone | RateLimit) -> None:
    lo, hi = (e.falling, e.rising) if isinstance(e, RateLimit) else (e.lower, e.upper)
    if lo != -hi:
        raise InputError(f"describing functions are given for symmetric elements; got {type(e).__name__} with "
                         f"limits {lo}, {hi}")


def describing_function(element: Any, amplitude: Any, frequency: Any = None) -> Any:
    """``N(A, w)`` of a loop element (Saturation, DeadZone, Backlash, RateLimit) or a :class:`Relay`.

    Parameters
    ----------
    element : Saturation, DeadZone, Backlash, RateLimit or Relay
        A symmetric element.
    amplitude : float or array_like
        Input amplitudes (> 0).
    frequency : float or array_like, optional
        Input frequencies in rad/s (a rate limiter's depends on it).

    Returns
    -------
    complex or ndarray
    """
    if isinstance(element, Saturation):
        _symmetric(element)
        return saturation_df(amplitude, element.upper)
    if isinstance(element, DeadZone):
        _symmetric(element)
        return dead_zone_df(amplitude, element.upper)
    if isinstance(element, Backlash):
        return backlash_df(amplitude, element.width)
    if isinstance(element, Relay):
        return relay_df(amplitude, element.level, element.hysteresis)
    if isinstance(element, RateLimit):
        _symmetric(element)
        if frequency is None:
            raise InputError("a rate limiter's describing function depends on the frequency: give `frequency`")
        return rate_limit_df(amplitude, frequency, element.rising)
    raise InputError(f"no describing function for {type(element).__name__}; elements with one are Saturation, "
                     "DeadZone, Backlash, RateLimit and Relay")


@dataclass(frozen=True)
class LimitCycle:
    """A harmonic-balance solution ``1 + N(A, w) L(jw) = 0``.

    Attributes
    ----------
    amplitude : float
        Amplitude ``A`` of the element's input.
    frequency : float
        Frequency ``w`` in rad/s.
    stable : bool
        Loeb's criterion: a perturbation of the amplitude dies out.
    gain : complex
        ``N(A, w)`` at the solution.
    """

    amplitude: float
    frequency: float
    stable: bool
    gain: complex

    @property
    def frequency_hz(self) -> float:
        """Frequency in Hz."""
        return self.frequency / (2 * math.pi)


def _transfer(loop_transfer: Any) -> Callable[[np.ndarray], np.ndarray]:
    if isinstance(loop_transfer, StateSpace):
        if loop_transfer.ninputs != 1 or loop_transfer.noutputs != 1:
            raise InputError("`loop_transfer` must be SISO")
        return lambda s: np.asarray(loop_transfer(np.atleast_1d(s)))[:, 0, 0]
    if callable(loop_transfer):
        return lambda s: np.asarray(loop_transfer(np.atleast_1d(s)), dtype=complex).reshape(-1)
    raise InputError(f"`loop_transfer` must be a SISO StateSpace or a callable s -> L(s); got "
                     f"{type(loop_transfer).__name__}")


def _model(element: Any) -> tuple[str, Callable[[float, float], complex], Any]:
    """(kind, N(A, w), parametrisation): kind 'real' (N(A) real) or 'complex' (phase monotone in one parameter)."""
    describing_function(element, 1.0, 1.0)  # validates (symmetry)
    if isinstance(element, Saturation | DeadZone) or (isinstance(element, Relay) and element.hysteresis == 0):
        return "real", lambda a, w: complex(describing_function(element, a)), None
    if isinstance(element, RateLimit):
        R = element.rising
        # parameter rho = R / (A w) in (0, 1): N depends on rho only
        return "complex", lambda a, w: _rate_df_rho(R / (a * w)), (1e-6, 1.0 - 1e-12, _rate_df_rho,
                                                                    lambda q, w: R / (q * w))
    lo = element.width / 2 if isinstance(element, Backlash) else element.hysteresis
    # parameter: the amplitude itself, above the play or the band
    return "complex", lambda a, w: complex(describing_function(element, a)), (
        lo * (1 + 1e-9), lo * 1e6, lambda q: complex(describing_function(element, q)), lambda q, w: q)


def _stable(N: Callable[[float, float], complex], L: Callable[[np.ndarray], np.ndarray], a: float, w: float) -> bool:
    def F(aa: float, ww: float) -> complex:
        return 1 + N(aa, ww) * complex(L(np.array([1j * ww]))[0])

    da, dw = 1e-6 * a, 1e-6 * w
    FA = (F(a + da, w) - F(a - da, w)) / (2 * da)
    FW = (F(a, w + dw) - F(a, w - dw)) / (2 * dw)
    return bool(FA.real * FW.imag - FW.real * FA.imag > 0)


def _roots(f: Callable[[float], float], grid: np.ndarray) -> list[float]:
    """Zeros of ``f`` on ``grid`` (NaN where undefined): sign changes refined by Brent's method, kept only where
    ``f`` really vanishes (a jump through a pole or a branch changes sign too)."""
    from scipy.optimize import brentq

    vals = np.array([f(x) for x in grid])
    out: list[float] = []
    for k in range(grid.size - 1):
        a, b = vals[k], vals[k + 1]
        if a == 0.0:
            if not out or out[-1] != grid[k]:
                out.append(float(grid[k]))
            continue
        if not (np.isfinite(a) and np.isfinite(b) and a * b < 0):
            continue
        x = float(brentq(f, grid[k], grid[k + 1], xtol=1e-14 * grid[k], rtol=1e-13))
        if abs(f(x)) <= 1e-6 * min(abs(a), abs(b)):
            out.append(x)
    return out


def limit_cycles(element: Any, loop_transfer: Any, *, omega: Any = None) -> list[LimitCycle]:
    """Limit cycles of ``e = -L(s) N(e)`` predicted by harmonic balance.

    Parameters
    ----------
    element : Saturation, DeadZone, Backlash, RateLimit or Relay
        The nonlinearity (symmetric).
    loop_transfer : StateSpace or callable
        ``L(s)`` seen by the element (e.g. :meth:`wingrs.loop.LoopSystem.loop_transfer`).
    omega : array_like, optional
        Frequencies (rad/s, increasing) to search; default 2000 points over the decades around
        the poles of ``L`` (required for a callable).

    Returns
    -------
    list of LimitCycle
        By increasing amplitude (empty when harmonic balance has no solution).
    """
    from scipy.optimize import brentq

    L = _transfer(loop_transfer)
    if omega is None:
        if not isinstance(loop_transfer, StateSpace) or loop_transfer.nstates == 0:
            raise InputError("give `omega` (the frequencies to search) with a callable loop transfer")
        mags = np.abs(loop_transfer.poles())
        mags = mags[mags > 0]
        lo, hi = (0.01 * mags.min(), 100 * mags.max()) if mags.size else (1e-2, 1e2)
        grid = np.logspace(np.log10(lo), np.log10(hi), 2000)
    else:
        grid = np.asarray(omega, dtype=float)
        if grid.ndim != 1 or grid.size < 2 or np.any(grid <= 0) or np.any(np.diff(grid) <= 0):
            raise InputError("`omega` must be increasing positive frequencies (at least two)")
    kind, N, par = _model(element)
    cycles = []
    if kind == "real":
        for w in _roots(lambda w: float(L(np.array([1j * w]))[0].imag), grid):
            Lw = complex(L(np.array([1j * w]))[0])
            if Lw.real >= 0:
                continue
            target = -1.0 / Lw.real

            def gap(la: float, target: float = target, w: float = w) -> float:
                return N(10.0**la, w).real - target

            la = np.linspace(-12, 12, 2401)
            for x in _roots(gap, la):
                cycles.append(LimitCycle(10.0**x, w, _stable(N, L, 10.0**x, w), N(10.0**x, w)))
    else:
        q_lo, q_hi, Nq, amp = par
        qs = np.logspace(np.log10(q_lo), np.log10(q_hi), 400)
        phases = np.array([np.angle(Nq(q)) for q in qs])

        def q_of(w: float) -> float:
            psi = float(np.angle(-1.0 / complex(L(np.array([1j * w]))[0])))
            d = phases - psi
            k = np.flatnonzero(d[:-1] * d[1:] <= 0)
            if not k.size:
                return math.nan
            i = int(k[0])
            return float(brentq(lambda q: np.angle(Nq(q)) - psi, qs[i], qs[i + 1], xtol=1e-14 * qs[i]))

        def g(w: float) -> float:
            q = q_of(w)
            if math.isnan(q):
                return math.nan
            return math.log(abs(Nq(q))) + math.log(abs(complex(L(np.array([1j * w]))[0])))

        for w in _roots(g, grid):
            a = float(amp(q_of(w), w))
            cycles.append(LimitCycle(a, w, _stable(N, L, a, w), N(a, w)))
    return sorted(cycles, key=lambda c: c.amplitude)


def saturation_onset(peaks: Any, limits: Any, *, level: float = 1.0) -> float:
    """The largest disturbance level at which no run of a linear loop reaches an element's limit.

    By linearity (zero initial state, the runs driven only by the disturbance), a run at level
    ``level`` whose element input peaks at ``p`` reaches the limit ``L`` at level ``level L / p``;
    the answer is the smallest of these over runs and elements.

    Parameters
    ----------
    peaks : array_like, (runs,) or (runs, elements)
        Per-run peak ``|e|`` of each element's input in a linear run at ``level`` (e.g.
        ``SummaryResult.stat(name, "peak")`` for :meth:`wingrs.loop.LoopSystem.element_input`).
    limits : float or array_like, (elements,)
        The smallest input magnitude at which each element acts (``Saturation.threshold``).
    level : float, optional
        The disturbance level of the runs (> 0).

    Returns
    -------
    float
        ``inf`` when no element input moved.
    """
    lev = limit_value(level, "level", positive=True)
    p = np.asarray(peaks, dtype=float)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2 or p.size == 0 or not np.all(np.isfinite(p)) or np.any(p < 0):
        raise InputError(f"`peaks` must be finite, >= 0, of shape (runs,) or (runs, elements); got shape {p.shape}")
    lim = np.broadcast_to(np.asarray(limits, dtype=float), (p.shape[1],)) if np.ndim(limits) <= 1 else None
    if lim is None or not np.all(np.isfinite(lim)) or np.any(lim <= 0):
        raise InputError(f"`limits` must be one finite value > 0 per element ({p.shape[1]}); got {limits!r}")
    with np.errstate(divide="ignore"):
        ratio = np.where(p > 0, lim[None, :] / np.where(p > 0, p, 1.0), np.inf)
    return float(lev * np.min(ratio))
