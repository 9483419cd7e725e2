"""Modal models: generalised mass, damping and stiffness with generalised aerodynamic forces.

``[M p^2 + C p + K - q_inf Q(ik, Mach)] u = 0``,   ``q_inf = rho V^2 / 2``,   ``k = omega b / V``,

the form of NASTRAN's SOL 145 (``MHH``, ``BHH``, ``KHH``, ``QHH``) and ZAERO. The forces come from a
:class:`wingrs.modal.GafTable` (a doublet-lattice or CFD code's output) or from any callable
``Q(k, mach)`` (e.g. :meth:`wingrs.models.BeamWing.forces`). A modal model is a
:class:`wingrs.aero.FlutterSystem`: :func:`wingrs.aero.pk_analysis` runs p-k on the table itself;
:meth:`ModalModel.fit` fits a rational function (Roger or minimum-state) to it and builds the
:class:`wingrs.WingModel` with lag states, with the fit's error per entry and its flutter speed
beside the table's (:class:`wingrs.modal.ModalFit`).

Nothing here assumes a small model: the matrices may be of any size m; the fit's
:class:`wingrs.WingModel` is bounded by what the model class supports.

Holds: :class:`ModalModel`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .._validation import as_positive, as_square, as_square_or_zero, check_kwargs
from ..aero.flutter import FlutterSystem
from ..aero.frequency import FrequencyModel
from ..errors import InputError
from ..modelmeta import describe
from .table import GafTable

__all__ = ["ModalModel"]


class ModalModel(FlutterSystem):
    """A modal model with generalised aerodynamic forces (see the module).

    Parameters
    ----------
    mass : array_like (m, m)
        Generalised mass (invertible).
    stiffness : array_like (m, m)
        Generalised stiffness.
    gaf : GafTable or callable
        The forces per unit dynamic pressure: a table, or ``Q(k, mach) -> (len(k), m, m)``.
    damping : array_like (m, m) or 0, optional
        Generalised viscous damping (structural damping ``g`` is given to the p-k analysis).
    reference_length : float
        The ``b`` of ``k = omega b / V`` (half NASTRAN's reference chord ``REFC``), > 0.
    mach_range : (float, float), optional
        For a callable ``gaf``: the Mach numbers it holds for (None: independent of Mach).
    name : str, optional
        A label.
    dofs : list of str, optional
        Names of the generalised coordinates (default ``q[i]``).
    units : dict, optional
        Free-text units (``speed``, ``length``, ``time``).
    notes : str, optional
        Where the numbers come from.
    """

    def __init__(self, mass: Any, stiffness: Any, gaf: Any, *, damping: Any = 0, reference_length: Any,
                 mach_range: Any = None, name: str = "modal model", dofs: Any = None, units: Any = None,
                 notes: str = "") -> None:
        M = as_square(mass, "mass")
        m = M.shape[0]
        K = as_square(stiffness, "stiffness", m)
        C = as_square_or_zero(damping, "damping", m)
        if np.linalg.cond(M) > 1e14:
            raise InputError("`mass` is singular (condition number above 1e14); the generalised mass must be "
                             "invertible")
        if isinstance(gaf, GafTable):
            if gaf.size != m:
                raise InputError(f"`gaf` is a table of {gaf.size} x {gaf.size} forces; `mass` is {m} x {m}")
            if mach_range is not None:
                raise InputError("`mach_range` is for a callable `gaf`; a table has its own Mach numbers")
        elif not callable(gaf):
            raise InputError("`gaf` must be a wingrs.modal.GafTable or a callable Q(k, mach); got "
                             f"{type(gaf).__name__}")
        for arr in (M, K, C):
            arr.setflags(write=False)
        self._M, self._K, self._C, self.gaf = M, K, C, gaf
        self._ref = as_positive(reference_length, "reference_length")
        self._mach = None if mach_range is None else tuple(float(x) for x in mach_range)
        self._meta = describe(m, name=name, notes=notes, dofs=dofs, inputs=None, outputs=None, units=units,
                              design_speed=None, speed_range=None)

    # -- the FlutterSystem contract -------------------------------------------------------------------

    @property
    def size(self) -> int:
        """Degrees of freedom m."""
        return int(self._M.shape[0])

    @property
    def reference_length(self) -> float:
        """The ``b`` of ``k = omega b / V``."""
        return self._ref

    @property
    def name(self) -> str:
        """A label."""
        return str(self._meta["name"])

    @property
    def notes(self) -> str:
        """Where the numbers come from."""
        return str(self._meta["notes"])

    @property
    def dofs(self) -> list[str]:
        """Names of the generalised coordinates."""
        return list(self._meta["dofs"])

    @property
    def units(self) -> dict[str, str]:
        """Free-text units."""
        return dict(self._meta["units"])

    @property
    def mass(self) -> np.ndarray:
        """Generalised mass (read-only)."""
        return self._M

    @property
    def damping(self) -> np.ndarray:
        """Generalised viscous damping (read-only)."""
        return self._C

    @property
    def stiffness(self) -> np.ndarray:
        """Generalised stiffness (read-only)."""
        return self._K

    def structure(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(mass, damping, stiffness)`` (copies)."""
        return self._M.copy(), self._C.copy(), self._K.copy()

    def forces(self, k: Any, mach: float | None = None) -> np.ndarray:
        """``Q(ik, Mach)`` per unit dynamic pressure, shape (len(k), m, m).

        Parameters
        ----------
        k : array_like
            Reduced frequencies (>= 0).
        mach : float, optional
            Mach number (required when the forces depend on it).
        """
        kk = np.atleast_1d(np.asarray(k, dtype=float)).ravel()
        if np.any(~np.isfinite(kk)) or np.any(kk < 0):
            raise InputError("`k` (reduced frequencies) must be finite and >= 0")
        if isinstance(self.gaf, GafTable):
            return self.gaf(kk, mach)
        fn: Callable[..., Any] = self.gaf
        q = np.asarray(fn(kk, mach), dtype=complex)
        m = self.size
        if q.shape != (kk.size, m, m):
            raise InputError(f"`gaf(k, mach)` must return shape (len(k), m, m) = ({kk.size}, {m}, {m}); got {q.shape}")
        if not np.all(np.isfinite(q)):
            raise InputError(f"`gaf(k, mach)` is not finite at k = {kk[np.argwhere(~np.isfinite(q))[0][0]]:g}")
        return q

    def mach_range(self) -> tuple[float, float] | None:
        """The Mach numbers of the forces (None: independent of Mach)."""
        if isinstance(self.gaf, GafTable):
            return self.gaf.mach_range()
        return self._mach  # type: ignore[return-value]

    def k_range(self) -> tuple[float, float] | None:
        """The tabulated reduced frequencies (None for a callable)."""
        return self.gaf.k_range() if isinstance(self.gaf, GafTable) else None

    # -- conveniences ----------------------------------------------------------------------------------

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies (rad per time unit), ascending."""
        ev = np.linalg.eigvals(np.linalg.solve(self._M, self._K))
        return np.sort(np.sqrt(np.abs(ev.real)))

    def frequency_model(self, density: float, mach: float | None = None) -> FrequencyModel:
        """The model at one density and Mach number, for :func:`wingrs.aero.pk_flutter` and ``k_method``.

        Parameters
        ----------
        density : float
            Air density (> 0).
        mach : float, optional
            Mach number (required when the forces depend on it).

        Returns
        -------
        FrequencyModel
            ``dynamic_pressure = density / 2``.
        """
        rho = as_positive(density, "density")
        if self.mach_range() is not None and mach is None:
            raise InputError("the forces depend on Mach: give `mach`")
        return FrequencyModel(self._M, self._C, self._K, _AtMach(self, mach), reference_length=self._ref,
                              dynamic_pressure=rho / 2.0, name=self.name, dofs=self.dofs, units=self.units,
                              notes=self.notes)

    def fit(self, lags: Any = 4, *, density: Any, mach: Any = None, method: str = "roger",
            terms: Any = (0, 1, 2), velocities: Any = None, **kwargs: Any) -> Any:
        """Fit a rational function to the table and build the wing model with lag states.

        See :func:`wingrs.modal.fit_modal` (this is ``fit_modal(self, ...)``).

        Parameters
        ----------
        lags : int or sequence of float, optional
            Number of lags, or their ``beta_j``.
        density : float
            Air density of the wing model (> 0).
        mach : float, optional
            Mach number of the fit (a tabulated one, or required when the table has several).
        method : {"roger", "minimum-state"}, optional
            The form fitted.
        terms : sequence of int, optional
            Powers of ``p`` in the polynomial part.
        velocities : array_like, optional
            True airspeeds of the two flutter analyses (default: 200 up to where ``k`` reaches the
            table's lowest positive value for the lowest mode, at most 2000).
        **kwargs
            None accepted.

        Returns
        -------
        ModalFit
        """
        check_kwargs("fit", kwargs)
        from .fit import fit_modal

        return fit_modal(self, lags, density=density, mach=mach, method=method, terms=terms, velocities=velocities)

    def __repr__(self) -> str:
        src = repr(self.gaf) if isinstance(self.gaf, GafTable) else "callable forces"
        return f"ModalModel(m={self.size}, {src}, name={self.name!r})"


class _AtMach:
    """``Q(k)`` of a modal model at one Mach number (picklable)."""

    def __init__(self, model: ModalModel, mach: float | None) -> None:
        self.model, self.mach = model, mach

    def __call__(self, k: np.ndarray) -> np.ndarray:
        return self.model.forces(k, self.mach)
