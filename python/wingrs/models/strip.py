"""Strip theory: Theodorsen's loads on one spanwise strip, per unit span, in SI units, and the
loads of a trailing-edge flap on it (Theodorsen's flap functions).

Source: T. Theodorsen, "General theory of aerodynamic instability and the mechanism of flutter",
NACA Report 496, 1935 (the loads of a section with a trailing-edge flap, the functions T1 ... T14);
the steady flap lift and moment agree with thin-airfoil theory (H. Glauert, 1927; Abbott & von
Doenhoff, *Theory of Wing Sections*, section 8.2).

A strip of semichord ``b`` with its elastic axis ``a b`` aft of mid-chord moves in plunge ``h``
(m, positive down) and pitch ``theta`` (rad, nose up) at air speed ``V``; a flap hinged ``c b``
aft of mid-chord deflects by ``beta`` (rad, trailing edge down). The aerodynamic force on the
strip (plunge force N/m positive down, moment about the elastic axis N m/m nose up) is

``f = -(M_nc s^2 + V B_nc s + V^2 K_nc) x - C(k) (V^2 K_c + V s D_c) x``,   ``x = [h, theta]`` or ``beta``,

with ``C(k)`` Theodorsen's function (1 for quasi-steady aerodynamics) and ``k = omega b / V``.
:func:`strip_loads` gives these matrices for the plunge and pitch columns, :func:`flap_loads`
for a flap column, both per unit air density (multiply by ``rho``). The circulatory parts of
both act along one direction ``[1, -b (1/2 + a)]`` (the lift at the quarter chord).

The plunge and pitch columns reuse the nondimensional matrices ``X`` of
:func:`wingrs.models.section_loads` (Hodges & Pierce's rows, ``mu = 1``): a term of power ``n``
of ``p = s b / V`` is ``pi b^n T X T`` per unit density, with ``T = diag(1, b)``.

Holds: :func:`strip_loads`, :func:`flap_loads`, :func:`theodorsen_flap_functions`.
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import as_positive, as_real
from ..errors import InputError
from .section import section_loads

__all__ = ["strip_loads", "flap_loads", "theodorsen_flap_functions", "LOAD_TERMS"]

#: The load matrices of a strip: ``M_nc`` (times ``s^2``), ``B_nc`` (``V s``), ``K_nc`` (``V^2``),
#: ``K_c`` and ``D_c`` (circulatory, ``C(k) (V^2 K_c + V s D_c)``).
LOAD_TERMS = ("Mnc", "Bnc", "Knc", "Kc", "Dc")
#: Powers of ``p = s b / V`` of each term (they set the powers of ``b`` in the dimensional form).
_POWER = {"Mnc": 2, "Bnc": 1, "Knc": 0, "Kc": 0, "Dc": 1}


def strip_loads(b: float, a: float) -> dict[str, np.ndarray]:
    """Theodorsen's loads on a strip per unit density, columns ``[h, theta]`` (2 x 2 each).

    From ``L = pi rho b^2 (h'' + V theta' - b a theta'') + 2 pi rho V b C(k) (h' + V theta + b (1/2 - a) theta')``
    and ``M = pi rho b^2 (b a h'' - V b (1/2 - a) theta' - b^2 (1/8 + a^2) theta'')
    + 2 pi rho V b^2 (1/2 + a) C(k) (...)``
    (Theodorsen, NACA Report 496), the force being ``[-L, M]``: the nondimensional matrices
    ``X`` of :func:`wingrs.models.section_loads` (``mu = 1``) scaled as ``pi b^n T X T``,
    ``T = diag(1, b)``, ``n`` the power of ``p = s b / V`` of the term.

    Parameters
    ----------
    b : float
        Semichord (m, > 0).
    a : float
        Elastic axis aft of mid-chord, in semichords.

    Returns
    -------
    dict of ndarray (2, 2)
        ``Mnc``, ``Bnc``, ``Knc`` (zero: no steady non-circulatory moment), ``Kc``, ``Dc``.
    """
    bb, aa = as_positive(b, "b"), as_real(a, "a")
    nd = section_loads(aa, 1.0)
    T = np.diag([1.0, bb])
    out = {key: math.pi * bb ** _POWER[key] * (T @ nd[key] @ T) for key in ("Mnc", "Bnc", "Kc", "Dc")}
    out["Knc"] = np.zeros((2, 2))
    return out


def theodorsen_flap_functions(c: float, a: float) -> dict[str, float]:
    """Theodorsen's flap functions ``T1`` ... ``T14`` for a hinge ``c`` semichords aft of mid-chord.

    Parameters
    ----------
    c : float
        Hinge position aft of mid-chord, in semichords (-1 < c < 1).
    a : float
        Elastic axis aft of mid-chord, in semichords (``T9`` and ``T13`` depend on it).

    Returns
    -------
    dict
        ``{"T1": ..., ..., "T14": ...}`` (NACA Report 496, with ``arccos c`` in [0, pi]).
    """
    cc, aa = as_real(c, "c"), as_real(a, "a")
    if not -1.0 < cc < 1.0:
        raise InputError(f"`c` (flap hinge aft of mid-chord, semichords) must lie in (-1, 1); got {cc}")
    r = math.sqrt(1.0 - cc * cc)
    f = math.acos(cc)
    T: dict[str, float] = {}
    T["T1"] = -r * (2.0 + cc * cc) / 3.0 + cc * f
    T["T2"] = cc * (1.0 - cc * cc) - r * (1.0 + cc * cc) * f + cc * f * f
    T["T3"] = (-(0.125 + cc * cc) * f * f + 0.25 * cc * r * f * (7.0 + 2.0 * cc * cc)
               - 0.125 * (1.0 - cc * cc) * (5.0 * cc * cc + 4.0))
    T["T4"] = -f + cc * r
    T["T5"] = -(1.0 - cc * cc) - f * f + 2.0 * cc * r * f
    T["T6"] = T["T2"]
    T["T7"] = -(0.125 + cc * cc) * f + 0.125 * cc * r * (7.0 + 2.0 * cc * cc)
    T["T8"] = -r * (2.0 * cc * cc + 1.0) / 3.0 + cc * f
    T["T9"] = 0.5 * (r**3 / 3.0 + aa * T["T4"])
    T["T10"] = r + f
    T["T11"] = f * (1.0 - 2.0 * cc) + r * (2.0 - cc)
    T["T12"] = r * (2.0 + cc) - f * (2.0 * cc + 1.0)
    T["T13"] = 0.5 * (-T["T7"] - (cc - aa) * T["T1"])
    T["T14"] = 0.0625 + 0.5 * aa * cc
    return T


def flap_loads(b: float, a: float, c: float) -> dict[str, np.ndarray]:
    """The loads of a trailing-edge flap on a strip per unit density, one column (2 x 1 each).

    Theodorsen's flap terms (NACA Report 496; ``beta`` trailing edge down, hinge ``c b`` aft of
    mid-chord), in the form and sign of :func:`strip_loads`:

    * ``M_nc = -rho b^3 [T1, (T7 + (c - a) T1) b]`` (times ``s^2``),
    * ``B_nc = rho b^2 [-T4, b (T1 - T8 - (c - a) T4 + T11 / 2)]`` (times ``V s``),
    * ``K_nc = rho b^2 [0, T4 + T10]`` (times ``V^2``),
    * ``K_c = 2 rho b T10 [1, -b (a + 1/2)]`` and ``D_c = rho b^2 T11 [1, -b (a + 1/2)]`` (times
      ``C(k) V^2`` and ``C(k) V s``).

    Steadily (``C = 1``, ``s = 0``) the lift is ``2 rho V^2 b T10 beta`` (lift slope
    ``2 (sqrt(1 - c^2) + arccos c)`` per radian of flap, thin-airfoil theory) and the moment about
    the quarter chord ``-rho V^2 b^2 sqrt(1 - c^2) (1 + c) beta``; with the hinge at the leading
    edge (``c -> -1``) the flap is a rotation of the whole strip about its leading edge.

    Parameters
    ----------
    b : float
        Semichord (m, > 0).
    a : float
        Elastic axis aft of mid-chord, in semichords.
    c : float
        Hinge aft of mid-chord, in semichords (-1 < c < 1).

    Returns
    -------
    dict of ndarray (2, 1)
        ``Mnc``, ``Bnc``, ``Knc``, ``Kc``, ``Dc``.
    """
    bb, aa = as_positive(b, "b"), as_real(a, "a")
    T = theodorsen_flap_functions(c, aa)
    cc = float(c)
    lift = np.array([[1.0], [-bb * (aa + 0.5)]])
    return {
        "Mnc": -bb**3 * np.array([[T["T1"]], [(T["T7"] + (cc - aa) * T["T1"]) * bb]]),
        "Bnc": bb**2 * np.array([[-T["T4"]], [bb * (T["T1"] - T["T8"] - (cc - aa) * T["T4"] + 0.5 * T["T11"])]]),
        "Knc": bb**2 * np.array([[0.0], [T["T4"] + T["T10"]]]),
        "Kc": 2.0 * bb * T["T10"] * lift,
        "Dc": bb**2 * T["T11"] * lift,
    }

