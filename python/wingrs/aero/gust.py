"""Atmospheric turbulence: vertical-gust shaping filters and their coupling to a system.

The vertical gust velocity ``w_g`` seen by an aircraft at air speed ``V`` flying through
frozen turbulence of intensity ``sigma_w`` and scale length ``L_w`` has the one-sided
spectrum (``int_0^inf Phi(omega) d omega = sigma_w^2``, ``omega`` in rad per time unit):

* Dryden: ``Phi(omega) = sigma_w^2 L / (pi V) (1 + 3 (L omega / V)^2) / (1 + (L omega / V)^2)^2``;
* von Karman: ``Phi(omega) = sigma_w^2 L / (pi V) (1 + 8/3 (1.339 L omega / V)^2)
  / (1 + (1.339 L omega / V)^2)^(11/6)``;

with ``L = 2 L_w`` in MIL-HDBK-1797's notation (the default, ``form="MIL-HDBK-1797"``, where
e.g. ``L_w = h / 2`` near the ground) and ``L = L_w`` in MIL-F-8785C's (``form="MIL-F-8785C"``).
The filters are driven by unit-intensity white noise ``n`` (``E[n(t) n(t + tau)] = delta(tau)``),
so ``|H(i omega)|^2 = pi Phi(omega)`` with ``T = L / V``:

* Dryden (exact): ``H(s) = sigma_w sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2``;
* von Karman (the rational approximation of MIL-HDBK-1797 / the MathWorks Aerospace
  Blockset): ``H(s) = sigma_w sqrt(T) (1 + 2.7478 T s + 0.3398 (T s)^2) / (1 + 2.9958 T s +
  1.9754 (T s)^2 + 0.1539 (T s)^3)``, within 1 % of the exact spectrum for ``L omega / V <= 1``,
  4.6 % up to 10 (largest near 5.6), falling as ``omega^-2`` instead of ``omega^-5/3`` beyond
  (so its output variance is ``0.962 sigma_w^2``).
  (The constant 1.339 is ``Gamma(1/3) / (sqrt(pi) Gamma(5/6)) = 1.33899`` rounded; the exact
  spectrum with it integrates to ``sigma_w^2`` within 1e-5.)

In a simulation the engine's white noise held for one step ``dt`` approximates unit
intensity with the standard deviation :func:`white_noise_std` ``= 1 / sqrt(dt)``.
:func:`with_gust` appends the filter (and optional gust loads, e.g.
:func:`wingrs.models.section_gust`) to a plant or closed loop, so the engine's noise on one
new input drives the turbulence (bit-reproducible like any other noise input).

The gust loads of any model, ``f = v force Psi(s b / v) w_g`` (:func:`gust_loads`; ``Psi`` is 1 or
Kussner's approximation, :data:`wingrs.aero.KUSSNER`), are the state space of a model's
:class:`wingrs.GustInput` (the ``[gust]`` table of a model file).

Holds: :func:`dryden`, :func:`von_karman`, :func:`gust_psd`, :func:`gust_loads`, :func:`with_gust`,
:func:`white_noise_std`, :data:`GUST_SPECTRA`, :data:`GUST_FORMS` (defined in ``wingrs.gustinput``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._validation import as_positive, as_real_array, as_vector
from ..errors import InputError
from ..gustinput import GUST_FORMS
from ..lti import StateSpace
from .functions import KUSSNER

__all__ = ["dryden", "von_karman", "gust_psd", "gust_loads", "with_gust", "white_noise_std", "GUST_SPECTRA",
           "GUST_FORMS"]

#: The spectra of :func:`gust_psd`.
GUST_SPECTRA = ("dryden", "von-karman")
#: The von Karman approximation: numerator and denominator coefficients in ``T s``, ascending.
_VK_NUM = (1.0, 2.7478, 0.3398)
_VK_DEN = (1.0, 2.9958, 1.9754, 0.1539)


def _time_scale(sigma_w: Any, L_w: Any, V: Any, form: Any) -> tuple[float, float]:
    sig = as_positive(sigma_w, "sigma_w", allow_zero=True)
    L = as_positive(L_w, "L_w")
    v = as_positive(V, "V")
    if form not in GUST_FORMS:
        raise InputError(f"`form` must be one of {list(GUST_FORMS)}; got {form!r}")
    T = GUST_FORMS[form] * L / v
    if not (math.isfinite(T) and T > 0):
        raise InputError(f"L_w / V = {L / v} is not a usable time scale (overflow or underflow)")
    return sig, T


def white_noise_std(dt: float) -> float:
    """The standard deviation ``1 / sqrt(dt)`` of noise held for ``dt`` that approximates
    unit-intensity white noise (its spectrum is ``sinc^2(f dt)`` times that of white noise).

    Parameters
    ----------
    dt : float
        The hold time (the simulation step), > 0.
    """
    return 1.0 / math.sqrt(as_positive(dt, "dt"))


def dryden(sigma_w: float, L_w: float, V: float, *, form: str = "MIL-HDBK-1797") -> StateSpace:
    """The Dryden vertical-gust shaping filter, from unit-intensity white noise to ``w_g``.

    ``H(s) = sigma_w sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2``, ``T = L / V`` (see the module),
    realised as two first-order lags in cascade: ``z1 = n / (1 + T s)``, ``z2 = z1 / (1 + T s)``,
    ``w_g = sigma_w sqrt(T) (sqrt(3) z1 + (1 - sqrt(3)) z2)``.

    Parameters
    ----------
    sigma_w : float
        Intensity (RMS of ``w_g``), >= 0, in the model's speed unit.
    L_w : float
        Scale length (> 0) in the model's length unit.
    V : float
        Air speed (> 0).
    form : {"MIL-HDBK-1797", "MIL-F-8785C"}, optional
        The scale-length convention (``L = 2 L_w`` or ``L = L_w``).

    Returns
    -------
    StateSpace
        Input ``"gust noise"``, output ``"w_g"``, states ``"dryden[0]"``, ``"dryden[1]"``.

    Examples
    --------
    >>> from wingrs.aero import dryden
    >>> g = dryden(1.0, 100.0, 50.0)
    >>> g.poles().real.round(6).tolist()
    [-0.25, -0.25]
    """
    sig, T = _time_scale(sigma_w, L_w, V, form)
    r3 = math.sqrt(3.0)
    A = np.array([[-1.0 / T, 0.0], [1.0 / T, -1.0 / T]])
    B = np.array([[1.0 / T], [0.0]])
    C = sig * math.sqrt(T) * np.array([[r3, 1.0 - r3]])
    return StateSpace(A, B, C, np.zeros((1, 1)), inputs=["gust noise"], outputs=["w_g"],
                      states=["dryden[0]", "dryden[1]"])


def von_karman(sigma_w: float, L_w: float, V: float, *, form: str = "MIL-HDBK-1797") -> StateSpace:
    """The von Karman vertical-gust shaping filter (third-order rational approximation).

    ``H(s) = sigma_w sqrt(T) (1 + 2.7478 T s + 0.3398 (T s)^2) / (1 + 2.9958 T s + 1.9754 (T s)^2
    + 0.1539 (T s)^3)``, ``T = L / V`` (see the module for its accuracy), realised in controller
    form in the scaled time ``t / T``.

    Parameters
    ----------
    sigma_w : float
        Intensity (RMS of ``w_g`` for the exact spectrum), >= 0.
    L_w : float
        Scale length (> 0).
    V : float
        Air speed (> 0).
    form : {"MIL-HDBK-1797", "MIL-F-8785C"}, optional
        The scale-length convention.

    Returns
    -------
    StateSpace
        Input ``"gust noise"``, output ``"w_g"``, states ``"von_karman[0..2]"``.
    """
    sig, T = _time_scale(sigma_w, L_w, V, form)
    den = np.array(_VK_DEN) / _VK_DEN[3]  # monic in w = T s
    num = np.array(_VK_NUM + (0.0,)) / _VK_DEN[3]
    # controller form of num(w) / den(w): x' = A x + B n in the time t / T
    Aw = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-den[0], -den[1], -den[2]]])
    Bw = np.array([[0.0], [0.0], [1.0]])
    Cw = num[:3].reshape(1, 3)
    A, B = Aw / T, Bw / T
    C = sig * math.sqrt(T) * Cw
    return StateSpace(A, B, C, np.zeros((1, 1)), inputs=["gust noise"], outputs=["w_g"],
                      states=[f"von_karman[{i}]" for i in range(3)])


def gust_psd(kind: str, omega: Any, sigma_w: float, L_w: float, V: float, *, form: str = "MIL-HDBK-1797",
             exact: bool = True) -> np.ndarray:
    """The one-sided vertical-gust spectrum ``Phi(omega)`` (``int_0^inf Phi = sigma_w^2``).

    Parameters
    ----------
    kind : {"dryden", "von-karman"}
        The spectrum.
    omega : array_like
        Frequencies (rad per time unit, >= 0).
    sigma_w : float
        Intensity (>= 0).
    L_w : float
        Scale length (> 0).
    V : float
        Air speed (> 0).
    form : {"MIL-HDBK-1797", "MIL-F-8785C"}, optional
        The scale-length convention.
    exact : bool, optional
        For von Karman: the exact spectrum (True) or that of the rational filter
        ``|H|^2 / pi`` (False). Dryden's filter is exact either way.

    Returns
    -------
    ndarray
        ``Phi`` at ``omega`` (speed^2 per rad per time unit).
    """
    if kind not in GUST_SPECTRA:
        raise InputError(f"`kind` must be one of {list(GUST_SPECTRA)}; got {kind!r}")
    sig, T = _time_scale(sigma_w, L_w, V, form)
    w = as_real_array(omega, "omega")
    if np.any(w < 0):
        raise InputError("`omega` must be >= 0 (a one-sided spectrum)")
    x = T * w
    if kind == "dryden":
        return sig**2 * T / math.pi * (1 + 3 * x**2) / (1 + x**2) ** 2
    if exact:
        y = (1.339 * x) ** 2
        return sig**2 * T / math.pi * (1 + 8.0 / 3.0 * y) / (1 + y) ** (11.0 / 6.0)
    p = 1j * x
    num = sum(c * p**i for i, c in enumerate(_VK_NUM))
    den = sum(c * p**i for i, c in enumerate(_VK_DEN))
    return sig**2 * T / math.pi * np.abs(num / den) ** 2


def gust_loads(force: Any, v: float, b: float | None = None, *, kussner: bool = True,
               outputs: Sequence[str] | None = None) -> StateSpace:
    """The gust loads ``f = v force Psi(s b / v) w_g`` as a state space from ``w_g`` to the m forces.

    ``Psi = 1`` (quasi-steady) or Kussner's approximation ``Psi(p) = (1 - sum A_j) + sum A_j beta_j
    / (p + beta_j)`` (:data:`wingrs.aero.KUSSNER`: ``A = (0.5, 0.5)``, ``beta = (0.13, 1)``),
    realised with one state per term, ``z_j' = -a_j z_j + a_j w_g``, ``a_j = beta_j v / b``.

    Parameters
    ----------
    force : array_like, shape (m,)
        Force per unit gust velocity per unit speed on each force input (finite).
    v : float
        Air speed (> 0).
    b : float, optional
        Reference length of ``p = s b / v`` (> 0); required with ``kussner``.
    kussner : bool, optional
        Kussner's build-up (True) or quasi-steady loads (False).
    outputs : sequence of str, optional
        Names of the m forces (default ``f[i]``).

    Returns
    -------
    StateSpace
        Input ``"w_g"``, m outputs; states ``kussner[0]``, ``kussner[1]`` (none when quasi-steady).

    Examples
    --------
    >>> from wingrs.aero import gust_loads
    >>> gust_loads([-0.1, 0.03], 2.0, kussner=False).D.ravel().tolist()
    [-0.2, 0.06]
    """
    if not isinstance(kussner, bool):
        raise InputError(f"`kussner` must be True or False; got {kussner!r}")
    vec = as_vector(force, "force")
    u = as_positive(v, "v")
    m = vec.size
    names = [f"f[{i}]" for i in range(m)] if outputs is None else list(outputs)
    if len(names) != m:
        raise InputError(f"`outputs` must name the {m} forces; got {len(names)} names")
    col = u * vec.reshape(m, 1)
    if not kussner:
        return StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((m, 0)), col, inputs=["w_g"], outputs=names)
    if b is None:
        raise InputError("`b` (the reference length of Kussner's Psi(s b / v)) is required with kussner=True")
    bb = as_positive(b, "b")
    amps, roots = np.array(KUSSNER.amplitudes), np.array(KUSSNER.betas) * u / bb
    C = col @ amps.reshape(1, -1)
    D = col * (1.0 - amps.sum())
    return StateSpace(np.diag(-roots), roots.reshape(-1, 1), C, D, inputs=["w_g"], outputs=names,
                      states=[f"kussner[{j}]" for j in range(amps.size)])


def _system_of(sys: Any) -> StateSpace:
    inner = getattr(sys, "system", sys)
    if not isinstance(inner, StateSpace):
        raise InputError(f"`sys` must be a wingrs.StateSpace or ClosedLoop; got {type(sys).__name__}")
    return inner


def _series(first: StateSpace, second: StateSpace) -> StateSpace:
    """``second`` driven by all outputs of ``first``; outputs: first's, then second's."""
    if second.ninputs != first.noutputs:
        raise InputError(f"`loads` takes {second.ninputs} inputs; the turbulence filter gives {first.noutputs}")
    n1, n2 = first.nstates, second.nstates
    A = np.block([[first.A, np.zeros((n1, n2))], [second.B @ first.C, second.A]])
    B = np.vstack([first.B, second.B @ first.D])
    C = np.vstack([np.hstack([first.C, np.zeros((first.noutputs, n2))]),
                   np.hstack([second.D @ first.C, second.C])])
    D = np.vstack([first.D, second.D @ first.D])
    return StateSpace(A, B, C, D, inputs=first.inputs, outputs=first.outputs + second.outputs,
                      states=first.states + second.states)


def with_gust(sys: Any, turbulence: StateSpace, loads: StateSpace | None = None, *,
              into: Sequence[str | int]) -> StateSpace:
    """Append a turbulence filter (and gust loads) to a plant or a closed loop.

    The chain ``noise -> turbulence -> loads`` adds its states after those of ``sys``; the
    last stage's outputs (the loads, or ``w_g`` without loads) add to the inputs ``into`` of
    ``sys`` (e.g. a closed loop's force disturbances ``delta[i]``, or a plant's forces).

    Parameters
    ----------
    sys : StateSpace or ClosedLoop
        The system (a closed loop's ``.system`` is used).
    turbulence : StateSpace
        The shaping filter from white noise (e.g. :func:`dryden`, :func:`von_karman`).
    loads : StateSpace, optional
        From the turbulence outputs to forces (e.g. :func:`wingrs.models.section_gust`).
    into : sequence of str or int
        The inputs of ``sys`` the last stage drives, one per output of that stage.

    Returns
    -------
    StateSpace
        Inputs: those of ``sys``, then the turbulence inputs (``"gust noise"``); outputs:
        those of ``sys``, then the turbulence outputs (``"w_g"``) and the loads' outputs;
        states: those of ``sys``, then the chain's.
    """
    base = _system_of(sys)
    for name, part in (("turbulence", turbulence), ("loads", loads)):
        if part is not None and not isinstance(part, StateSpace):
            raise InputError(f"`{name}` must be a wingrs.StateSpace; got {type(part).__name__}")
    chain = turbulence if loads is None else _series(turbulence, loads)
    last = turbulence.noutputs if loads is None else loads.noutputs
    drive = list(range(chain.noutputs - last, chain.noutputs))
    if isinstance(into, (str, bytes)) or len(into) != last:
        raise InputError(f"`into` must name {last} inputs of `sys` (one per output of the last stage); got {into!r}")
    cols = [base.input_index(i) if isinstance(i, str) else _index(i, base.ninputs) for i in into]
    clash = set(chain.inputs) & set(base.inputs)
    if clash:
        raise InputError(f"`sys` already has an input named {sorted(clash)[0]!r}")
    G = np.zeros((base.ninputs, chain.noutputs))
    for c, d in zip(cols, drive, strict=True):
        G[c, d] = 1.0
    n, ng = base.nstates, chain.nstates
    A = np.block([[base.A, base.B @ G @ chain.C], [np.zeros((ng, n)), chain.A]])
    B = np.block([[base.B, base.B @ G @ chain.D], [np.zeros((ng, base.ninputs)), chain.B]])
    C = np.block([[base.C, base.D @ G @ chain.C], [np.zeros((chain.noutputs, n)), chain.C]])
    D = np.block([[base.D, base.D @ G @ chain.D], [np.zeros((chain.noutputs, base.ninputs)), chain.D]])
    return StateSpace(A, B, C, D, inputs=base.inputs + chain.inputs, outputs=base.outputs + chain.outputs,
                      states=base.states + chain.states)


def _index(i: Any, count: int) -> int:
    if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= int(i) < count:
        raise InputError(f"`into` entry {i!r} is not an input index 0 .. {count - 1}")
    return int(i)
