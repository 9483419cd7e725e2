"""The notch compensator of chapter 5 and the compensated plant (equation 5.5).

Holds: :class:`FilterCoefficients` (the one order of a second-order filter's coefficients
used everywhere: numerator first, ``(b1, b2, a1, a2)`` for
``C(s) = (s^2 + b1 s + b2) / (s^2 + a1 s + a2)``), :class:`NotchDesign`,
:func:`notch_compensator`, :func:`compensated_plant` and :func:`least_damped_pair`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .._equality import ValueEquality
from ..closedloop import Compensator
from ..errors import DesignError, InputError
from ..lti import TransferMatrix, damping
from ..model import WingModel
from ._plant import design_speed

__all__ = ["FilterCoefficients", "NotchDesign", "notch_compensator", "compensated_plant", "least_damped_pair"]


class FilterCoefficients(NamedTuple):
    """Coefficients of ``C(s) = (s^2 + b1 s + b2) / (s^2 + a1 s + a2)``, numerator first (equation 5.2)."""

    b1: float
    b2: float
    a1: float
    a2: float


def least_damped_pair(poles: Any) -> complex:
    """The pole with positive imaginary part and the smallest damping ratio.

    Parameters
    ----------
    poles : array_like of complex
        Poles.

    Returns
    -------
    complex
    """
    try:
        p = np.asarray(poles, dtype=complex).ravel()
    except (TypeError, ValueError):
        raise InputError(f"`poles` must be complex numbers; got {poles!r}") from None
    if p.size == 0 or not np.all(np.isfinite(p)):
        raise InputError(f"`poles` must be a non-empty array of finite numbers; got {poles!r}")
    upper = p[p.imag > 1e-9 * max(1.0, np.abs(p).max())]
    if upper.size == 0:
        raise DesignError("there is no oscillatory pole pair to notch (all poles are real)")
    _, zeta = damping(upper)
    return complex(upper[np.argmin(zeta)])


@dataclass(frozen=True, eq=False)
class NotchDesign(ValueEquality):
    """A second-order compensator ``C(s) = (s^2 + b1 s + b2) / (s^2 + a1 s + a2)``.

    Attributes
    ----------
    compensator : Compensator
        The transfer function.
    b1, b2, a1, a2 : float
        Coefficients (equation 5.2 notation).
    zero : complex
        The notched pole (upper half plane).
    poles : ndarray
        Compensator poles.
    v : float
        Speed at which the zeros sit on the plant poles.
    """

    compensator: Compensator
    b1: float
    b2: float
    a1: float
    a2: float
    zero: complex
    poles: np.ndarray
    v: float

    def __call__(self, s: Any) -> Any:
        """Evaluate ``C(s)``."""
        return self.compensator(s)

    def coefficients(self) -> FilterCoefficients:
        """``(b1, b2, a1, a2)``: pass them on with ``synthesize_filter(**notch.coefficients()._asdict(), ...)``."""
        return FilterCoefficients(self.b1, self.b2, self.a1, self.a2)


def _two_poles(poles: Any) -> np.ndarray:
    try:
        p = np.asarray(poles, dtype=complex).ravel()
    except (TypeError, ValueError):
        raise InputError(f"`poles` needs two finite numbers; got {poles!r}") from None
    if p.size != 2 or not np.all(np.isfinite(p)):
        raise InputError(f"`poles` needs two finite values; got {poles!r}")
    if np.any(p.real >= 0):
        raise DesignError(f"compensator `poles` must be in the left half plane; got {p}")
    if np.any(p.imag != 0) and not np.isclose(p[0], np.conj(p[1])):
        raise InputError(f"complex compensator `poles` must be a conjugate pair; got {p}")
    return p


def notch_compensator(model: WingModel, v: float | None = None, *, poles: Any,
                      zero: complex | None = None) -> NotchDesign:
    """Zeros on the least damped open-loop pole pair, poles chosen by the user.

    Parameters
    ----------
    model : WingModel
        The wing.
    v : float, optional
        Speed at which the zeros are placed (default: the model's ``design_speed`` if it has
        one, else 0).
    poles : sequence of two numbers
        Compensator poles: two real values or a complex-conjugate pair in the left half plane
        (the thesis's choice, -12.5 and -13, is ``wingrs.thesis.cases.NOTCH_POLES``).
    zero : complex, optional
        Place the zeros here instead of on the least damped pair.

    Returns
    -------
    NotchDesign
    """
    if not isinstance(model, WingModel):
        raise InputError(f"`model` must be a WingModel; got {type(model).__name__}")
    v = design_speed(model, v)
    p = _two_poles(poles)
    den = np.real(np.poly(p))
    if zero is None:
        z = least_damped_pair(model.poles(v))
    else:
        try:
            z = complex(zero)
        except (TypeError, ValueError):
            raise InputError(f"`zero` must be a complex number; got {zero!r}") from None
        if not (np.isfinite(z.real) and np.isfinite(z.imag)):
            raise InputError(f"`zero` must be finite; got {zero!r}")
    b1, b2 = -2.0 * z.real, abs(z) ** 2
    num = np.array([1.0, b1, b2])
    return NotchDesign(Compensator(num, den), float(b1), float(b2), float(den[1]), float(den[2]), z, p, v)


def compensated_plant(plant: TransferMatrix, notch: NotchDesign | Compensator, rtol: float = 1e-9) -> TransferMatrix:
    """``C(s) G(s)`` with the notch zeros cancelled against ``Delta`` (equation 5.5).

    The numerator keeps its degree (first degree for the reduced plant) and
    the denominator becomes ``den_C(s) Delta(s) / num_C(s)``; both are divided
    by the leading coefficient so the denominator is monic, as equation 5.5
    writes it (``0.057587 = 1 / det A0``).

    Parameters
    ----------
    plant : TransferMatrix
        The (reduced) plant ``N(s) / Delta(s)``.
    notch : NotchDesign or Compensator
        The compensator; its numerator must divide ``Delta``.
    rtol : float, optional
        Largest remainder of ``Delta / num_C``, relative to ``Delta``, treated as exact.

    Returns
    -------
    TransferMatrix

    Raises
    ------
    DesignError
        If the compensator zeros are not roots of ``Delta`` (the product would
        have a numerator of higher degree).
    """
    if not isinstance(plant, TransferMatrix):
        raise InputError(f"`plant` must be a wingrs.TransferMatrix; got {type(plant).__name__}")
    comp = notch.compensator if isinstance(notch, NotchDesign) else notch
    if not isinstance(comp, Compensator):
        raise InputError(f"`notch` must be a NotchDesign or a Compensator; got {type(notch).__name__}")
    q, r = np.polydiv(plant.den, comp.num)
    if np.max(np.abs(r)) > rtol * np.max(np.abs(plant.den)):
        raise DesignError(
            "the compensator zeros are not poles of the plant (remainder "
            f"{np.max(np.abs(r)) / np.max(np.abs(plant.den)):.2e} relative); C(s) G(s) would not keep a "
            "first-degree numerator. Place the notch at this plant's speed, or design on the uncompensated plant."
        )
    den = np.polymul(comp.den, q)
    lead = den[0]
    return TransferMatrix(plant.num / lead, den / lead, inputs=plant.inputs, outputs=plant.outputs)
