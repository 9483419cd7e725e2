"""Frequency-domain aeroelastic models: the structure plus aerodynamic forces known only at
harmonic motion, ``Q(ik)``, for the p-k and k methods (no rational approximation needed).

``[A0 s^2 + A1 s + A2 - c v^2 Q(k)] q = f``,   ``k = omega b / v``,

with ``c`` the ``dynamic_pressure`` factor (``q_inf = c v^2``: ``rho / 2`` in SI units, 1
when ``Q`` holds it) and ``b`` the ``reference_length``. ``Q`` is a function of the reduced
frequency (Theodorsen's loads for a section, :func:`wingrs.models.theodorsen_section`), or
the frequency form of a :class:`wingrs.WingModel`, whose aerodynamic terms are
``Q(p) = -(B p / b + C + sum_j D_j p / (p + beta_j))`` at ``p = i k``.

Holds: :class:`FrequencyModel`, :class:`WingModelForces`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .._validation import MAX_DOF, as_positive, as_real_array, as_square, as_square_or_zero
from ..errors import InputError
from ..model import WingModel
from ..modelmeta import describe

__all__ = ["FrequencyModel", "WingModelForces"]


class WingModelForces:
    """``Q(ik) = -(B ik / b + C + sum_j D_j ik / (ik + beta_j))`` of a wing model (picklable).

    Parameters
    ----------
    model : WingModel
        The model.
    """

    def __init__(self, model: WingModel) -> None:
        self.B, self.C = model.B, model.C
        self.b = model.reference_length or 1.0
        self.lags = model.lags

    def __call__(self, k: np.ndarray) -> np.ndarray:
        """The forces at reduced frequencies ``k``, shape (K, m, m).

        Parameters
        ----------
        k : ndarray
            Reduced frequencies (>= 0).
        """
        ik = 1j * np.asarray(k, dtype=float)
        p = ik[:, None, None]
        out = -(self.B * p / self.b + self.C)
        for lag in self.lags:
            out = out - lag.forces(ik)
        return np.asarray(out)


class FrequencyModel:
    """A structure with aerodynamic forces given at harmonic motion (see the module).

    Parameters
    ----------
    A0 : array_like (m, m)
        Inertia (invertible).
    A1 : array_like (m, m) or 0
        Structural damping.
    A2 : array_like (m, m)
        Structural stiffness.
    Q : callable
        ``Q(k)`` for a 1-D array of reduced frequencies ``k >= 0`` returns the complex forces,
        shape ``(len(k), m, m)``.
    reference_length : float, optional
        ``b`` in ``k = omega b / v`` (> 0); default 1.
    dynamic_pressure : float, optional
        ``c`` in ``q_inf = c v^2`` (> 0); default 1.
    name : str, optional
        A label.
    dofs : list of str, optional
        Names of the degrees of freedom.
    speed_range : (float, float), optional
        Speeds of interest; the p-k method's default speeds end at the top.
    units : dict, optional
        Free-text units (``speed``, ``length``, ``time``).
    notes : str, optional
        Where the numbers come from.
    """

    def __init__(self, A0: Any, A1: Any, A2: Any, Q: Callable[[np.ndarray], Any], *,
                 reference_length: float = 1.0, dynamic_pressure: float = 1.0, name: str = "wing",
                 dofs: Any = None, speed_range: Any = None, units: Any = None, notes: str = "") -> None:
        a0 = as_square(A0, "A0")
        m = a0.shape[0]
        if m > MAX_DOF:
            raise InputError(f"`A0` is {m} x {m}; at most {MAX_DOF} degrees of freedom are supported")
        if np.linalg.cond(a0) > 1e14:
            raise InputError("`A0` is singular (condition number above 1e14); the inertia must be invertible")
        if not callable(Q):
            raise InputError(f"`Q` must be a callable k -> (len(k), m, m) complex forces; got {type(Q).__name__}")
        self.A0, self.A1, self.A2 = a0, as_square_or_zero(A1, "A1", m), as_square(A2, "A2", m)
        for arr in (self.A0, self.A1, self.A2):
            arr.setflags(write=False)
        self.Q = Q
        self.reference_length = as_positive(reference_length, "reference_length")
        self.dynamic_pressure = as_positive(dynamic_pressure, "dynamic_pressure")
        self._meta = describe(m, name=name, notes=notes, dofs=dofs, inputs=None, outputs=None, units=units,
                              design_speed=None, speed_range=speed_range)

    @classmethod
    def from_wing_model(cls, model: WingModel) -> FrequencyModel:
        """The frequency form of a wing model: ``A0``, ``A1``, ``A2`` are its structure (with
        any apparent mass), ``Q`` its aerodynamic terms (:class:`WingModelForces`).

        Parameters
        ----------
        model : WingModel
            Any model, with or without lags.

        Returns
        -------
        FrequencyModel
        """
        if not isinstance(model, WingModel):
            raise InputError(f"`model` must be a wingrs.WingModel; got {type(model).__name__}")
        return cls(model.A0, model.A1, model.A2, WingModelForces(model),
                   reference_length=model.reference_length or 1.0, name=model.name, dofs=model.dofs,
                   speed_range=model.speed_range, units=model.units, notes=model.notes)

    @property
    def size(self) -> int:
        """Degrees of freedom m."""
        return int(self.A0.shape[0])

    @property
    def name(self) -> str:
        """A label."""
        return str(self._meta["name"])

    @property
    def dofs(self) -> list[str]:
        """Names of the degrees of freedom."""
        return list(self._meta["dofs"])

    @property
    def speed_range(self) -> tuple[float, float] | None:
        """Speeds of interest, or None."""
        return self._meta["speed_range"]

    @property
    def units(self) -> dict[str, str]:
        """Free-text units."""
        return dict(self._meta["units"])

    def __repr__(self) -> str:
        return f"FrequencyModel(m={self.size}, name={self.name!r})"

    def forces(self, k: Any) -> np.ndarray:
        """``c Q(k)`` checked: shape (K, m, m), complex, finite.

        Parameters
        ----------
        k : array_like
            Reduced frequencies (>= 0), 1-D.
        """
        kk = as_real_array(np.atleast_1d(k), "k", ndim=1)
        if np.any(kk < 0):
            raise InputError(f"`k` (reduced frequency) must be >= 0; got {kk[kk < 0][0]}")
        try:
            q = np.asarray(self.Q(kk), dtype=complex)
        except (TypeError, ValueError) as exc:
            raise InputError(f"`Q` failed at k = {kk.tolist()[:3]}...: {exc}") from None
        m = self.size
        if q.shape != (kk.size, m, m):
            raise InputError(f"`Q(k)` must return shape (len(k), m, m) = ({kk.size}, {m}, {m}); got {q.shape}")
        if not np.all(np.isfinite(q)):
            bad = int(np.argwhere(~np.isfinite(q))[0][0])
            raise InputError(f"`Q(k)` is not finite at k = {kk[bad]}")
        return self.dynamic_pressure * q

    def determinant(self, s: complex, v: float) -> complex:
        """``det[A0 s^2 + A1 s + A2 - c v^2 Q(Im(s) b / v)]``: zero at an exact flutter point ``s = i omega``.

        Parameters
        ----------
        s : complex
            The Laplace variable.
        v : float
            Air speed (> 0).
        """
        k = abs(complex(s).imag) * self.reference_length / v
        M = self.A0 * s * s + self.A1 * s + self.A2 - v * v * self.forces([k])[0]
        return complex(np.linalg.det(M))
