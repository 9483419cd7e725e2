"""Closed loops of a wing plant and static (constant-gain) controllers.

Every controller here is a constant law ``u = Kr r - Ky y`` on the measured
deflections ``y``; the builders below give the thesis's structures:

* :func:`open_loop` -- ``u = r``;
* :func:`inner_loop` -- ``u = k (rbar - h y)`` (figure 4.1);
* :func:`dual_loop` -- ``u = k (rbar - h y) + P (r - F y)`` (equation 4.1, figure 4.2);
* :func:`conventional` -- ``u = K (r - H y)`` (equation 4.4, figure 4.3);
* :func:`multi_loop` -- ``u = Kp diag(k_i) (kr r - y)`` (the Nyquist-array loop, figure 6.3).

An optional series compensator ``C(s)`` sits on every actuator channel,
``f = C(s) u``, as its own states (no pole-zero cancellation is assumed).
Disturbances enter at the outputs, ``y = G f + delta`` (chapter 4, figures
8.1), or as forces, ``M q = f + delta`` (equation 3.2).

The closed loop's inputs are the references and ``delta[i]``; its outputs are
``y[i]`` (deflections), ``u[i]`` (controller outputs), ``f[i]`` (actuator
forces) and any extra linear combinations of ``y`` requested.

A loop's stability verdict (:meth:`ClosedLoop.verdict`) is :func:`wingrs.verdict.stability_verdict`
(re-exported here with :func:`axis_distances`, :func:`axis_margin` and :data:`VERDICTS`).

Holds: :class:`Compensator`,
:class:`StaticController`, :class:`DynamicController`, :class:`ClosedLoop`, the structure
builders and :func:`close_loop`. Every object here compares equal by value (arrays included)
and pickles.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._equality import ValueEquality
from ._validation import as_int, as_matrix, as_real, as_real_array, as_square, as_vector
from .errors import DesignError, InputError, NumericOverflowError
from .lti import StateSpace
from .poly import trim_leading
from .stability import AXIS_TOL
from .verdict import VERDICTS, axis_distances, axis_margin, stability_verdict

__all__ = [
    "VERDICTS",
    "stability_verdict",
    "axis_margin",
    "axis_distances",
    "Compensator",
    "StaticController",
    "DynamicController",
    "ClosedLoop",
    "open_loop",
    "inner_loop",
    "dual_loop",
    "conventional",
    "multi_loop",
    "close_loop",
]



@dataclass(frozen=True, eq=False)
class Compensator(ValueEquality):
    """A proper SISO transfer function ``C(s) = num(s) / den(s)`` applied to every actuator channel.

    Parameters
    ----------
    num, den : array_like
        Coefficients, highest power first; ``deg num <= deg den``.
    """

    num: np.ndarray
    den: np.ndarray

    def __post_init__(self) -> None:
        num = trim_leading(as_real_array(self.num, "num", ndim=1))
        den = trim_leading(as_real_array(self.den, "den", ndim=1))
        if np.all(den == 0):
            raise InputError("the compensator denominator `den` is zero")
        if num.size > den.size:
            raise InputError(f"the compensator must be proper (degree of `num` <= degree of `den`); got degrees "
                             f"{num.size - 1} and {den.size - 1}")
        object.__setattr__(self, "num", num)
        object.__setattr__(self, "den", den)

    @property
    def order(self) -> int:
        """Number of states of one channel."""
        return int(self.den.size - 1)

    def __call__(self, s: Any) -> Any:
        """Evaluate ``C(s)``."""
        s = np.asarray(s, dtype=complex)
        return np.polyval(self.num, s) / np.polyval(self.den, s)

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Controllable canonical realisation (A, B, C, D) of one channel."""
        a = self.den / self.den[0]
        b = np.concatenate([np.zeros(self.den.size - self.num.size), self.num]) / self.den[0]
        n = self.order
        D = np.array([[b[0]]])
        if n == 0:
            return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), D
        A = np.zeros((n, n))
        A[0, :] = -a[1:]
        A[1:, :-1] = np.eye(n - 1)
        B = np.zeros((n, 1))
        B[0, 0] = 1.0
        C = (b[1:] - b[0] * a[1:]).reshape(1, n)
        return A, B, C, D

    def poles(self) -> np.ndarray:
        """Roots of the denominator."""
        return np.roots(self.den)

    def zeros(self) -> np.ndarray:
        """Roots of the numerator."""
        return np.roots(self.num) if self.num.size > 1 else np.zeros(0, dtype=complex)


@dataclass(frozen=True, eq=False)
class StaticController(ValueEquality):
    """A constant control law ``u = Kr r - Ky y``.

    Attributes
    ----------
    Kr : ndarray, (m, n_ref)
        Gain from the references to ``u``.
    Ky : ndarray, (m, m)
        Feedback gain on the deflections.
    references : list of str
        Names of the reference inputs.
    structure : str
        Which structure built it (for reports).
    params : dict
        The gains it was built from.
    """

    Kr: np.ndarray
    Ky: np.ndarray
    references: list[str]
    structure: str = "static"
    params: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        refs = _references(self.references)
        Ky = as_real_array(self.Ky, "Ky", ndim=2)
        m = Ky.shape[0]
        if Ky.shape != (m, m):
            raise InputError(f"StaticController `Ky` must be square (m x m); got shape {Ky.shape}")
        Kr = as_real_array(self.Kr, "Kr", ndim=2, allow_empty=True)
        if Kr.shape != (m, len(refs)):
            raise InputError(f"StaticController `Kr` must have shape {(m, len(refs))} (m x references); got "
                             f"{Kr.shape}")
        object.__setattr__(self, "Kr", Kr)
        object.__setattr__(self, "Ky", Ky)
        object.__setattr__(self, "references", refs)


def _references(x: Any) -> list[str]:
    """The reference names: a sequence of strings (not one string)."""
    if isinstance(x, (str, bytes)) or not isinstance(x, Sequence) or not all(isinstance(r, str) for r in x):
        raise InputError(f"`references` must be a list of names (strings); got {x!r}")
    return list(x)


def _gain(x: Any, name: str, shape: tuple[int, int] | None = None) -> np.ndarray:
    return as_matrix(x, name, shape)


def open_loop(m: int) -> StaticController:
    """``u = r``: no feedback.

    Parameters
    ----------
    m : int
        Number of actuator channels (the plant's m).

    Returns
    -------
    StaticController
    """
    m = as_int(m, "m", minimum=1, maximum=100_000)
    return StaticController(np.eye(m), np.zeros((m, m)), [f"r[{i}]" for i in range(m)], "open loop", {})


def inner_loop(k: Any, h: Any) -> StaticController:
    """The inner loop ``u = k (rbar - h y)`` (figure 4.1).

    Parameters
    ----------
    k : array_like, (m,)
        Input direction, ``k = [1, n]`` in the thesis.
    h : array_like, (m,)
        Feedback row.

    Returns
    -------
    StaticController
        Reference ``rbar`` (scalar).
    """
    kv = as_vector(k, "k")
    hv = as_vector(h, "h", length=kv.size)
    return StaticController(kv.reshape(-1, 1), np.outer(kv, hv), ["rbar"], "inner loop",
                            {"k": kv, "h": hv})


def dual_loop(k: Any, h: Any, P: Any, F: Any, rbar: bool = False) -> StaticController:
    """The dual loop ``u = k (rbar - h y) + P (r - F y)`` (equation 4.1, figure 4.2).

    Parameters
    ----------
    k, h : array_like, (m,)
        Inner-loop gains.
    P : array_like, (m, m)
        Outer-loop forward gain.
    F : float, array_like (m,) or (m, m)
        Outer-loop feedback gain (``f I`` for a scalar, ``diag(F)`` for a vector).
    rbar : bool, optional
        Also expose the inner-loop reference ``rbar`` as an input (it is 0 in the thesis).

    Returns
    -------
    StaticController
        References ``r[i]`` (and ``rbar``).
    """
    kv = as_vector(k, "k")
    m = kv.size
    hv = as_vector(h, "h", length=m)
    Pm = _gain(P, "P", (m, m))
    if not isinstance(rbar, (bool, np.bool_)):
        raise InputError(f"`rbar` must be True or False; got {rbar!r}")
    if np.ndim(F) == 0:
        Fm = as_real(F, "F") * np.eye(m)
    elif np.ndim(F) == 1:
        Fm = np.diag(as_vector(F, "F", length=m))
    else:
        Fm = _gain(F, "F", (m, m))
    Kr = np.hstack([Pm, kv.reshape(-1, 1)]) if rbar else Pm
    refs = [f"r[{i}]" for i in range(m)] + (["rbar"] if rbar else [])
    return StaticController(Kr, np.outer(kv, hv) + Pm @ Fm, refs, "dual loop",
                            {"k": kv, "h": hv, "P": Pm, "F": Fm})


def conventional(K: Any, H: Any) -> StaticController:
    """The conventional structure ``u = K (r - H y)`` (equation 4.4, figure 4.3).

    Parameters
    ----------
    K : array_like, (m, m)
        Forward (pre-compensator) gain.
    H : array_like, (m, m)
        Feedback gain.

    Returns
    -------
    StaticController
    """
    Km = as_square(K, "K")
    m = Km.shape[0]
    Hm = _gain(H, "H", (m, m))
    return StaticController(Km, Km @ Hm, [f"r[{i}]" for i in range(m)], "conventional", {"K": Km, "H": Hm})


def multi_loop(Kp: Any, k: Any, kr: float | Any = 1.0) -> StaticController:
    """The precompensated multi-loop ``u = Kp diag(k_i) (kr r - y)`` (figure 6.3).

    Parameters
    ----------
    Kp : array_like, (m, m)
        Precompensator (``G(0)^-1`` in the thesis).
    k : array_like, (m,)
        Loop gains ``k_i``.
    kr : float or array_like (m,), optional
        Reference prefilter gain(s).

    Returns
    -------
    StaticController
    """
    Km = _gain(Kp, "Kp")
    m = Km.shape[0]
    kv = as_vector(k, "k", length=m)
    krv = np.full(m, as_real(kr, "kr")) if np.ndim(kr) == 0 else as_vector(kr, "kr", length=m)
    Kd = Km @ np.diag(kv)
    if not (np.all(np.isfinite(Kd)) and np.all(np.isfinite(Kd @ np.diag(krv)))):
        raise NumericOverflowError("`Kp` diag(`k`) diag(`kr`) overflows the float64 range; use smaller gains")
    return StaticController(Kd @ np.diag(krv), Kd, [f"r[{i}]" for i in range(m)], "multi-loop",
                            {"Kp": Km, "k": kv, "kr": krv})


@dataclass(frozen=True, eq=False)
class ClosedLoop(ValueEquality):
    """A plant, a static controller and an optional compensator, closed.

    Attributes
    ----------
    system : StateSpace
        The closed loop: inputs references + ``delta[i]``; outputs ``y``, ``u``,
        ``f`` and extras. States: plant states, then compensator states.
    plant : StateSpace
        The open-loop plant (inputs forces, outputs deflections).
    controller : StaticController or DynamicController
        The control law.
    compensator : Compensator or None
        Series compensator on every channel.
    disturbance : str
        ``"output"`` or ``"force"``.
    """

    system: StateSpace
    plant: StateSpace
    controller: StaticController | DynamicController
    compensator: Compensator | None
    disturbance: str

    def poles(self) -> np.ndarray:
        """Closed-loop eigenvalues."""
        return self.system.poles()

    def verdict(self, axis_tol: float = AXIS_TOL) -> str:
        """``"stable"``, ``"marginal"`` or ``"unstable"`` (:func:`stability_verdict` of the poles).

        Parameters
        ----------
        axis_tol : float, optional
            Relative distance from the imaginary axis below which a pole counts as on it.
        """
        return stability_verdict(self.poles(), axis_tol)

    def is_stable(self) -> bool:
        """Every closed-loop pole clearly in the left half plane (verdict ``"stable"``; a marginal loop is not)."""
        return self.verdict() == "stable"

    def dcgain(self, outputs: Sequence[str] | None = None, inputs: Sequence[str] | None = None) -> np.ndarray:
        """Steady-state gain between chosen inputs and outputs (default: y from references).

        Parameters
        ----------
        outputs : sequence of str, optional
            Output names (default: the deflections).
        inputs : sequence of str, optional
            Input names (default: the references).
        """
        G = self.system.dcgain()
        outs = [self.system.output_index(o) for o in (outputs or self.y_labels)]
        ins = [self.system.input_index(i) for i in (inputs or self.controller.references)]
        return G[np.ix_(outs, ins)]

    def suppression(self) -> np.ndarray:
        """Steady-state suppression of each disturbance channel, ``100 (1 - S_ii(0))`` in percent.

        ``S(0)`` is the loop's DC gain from ``delta[i]`` to ``y[i]`` (the output sensitivity at
        ``s = 0`` for output disturbances): 100 % removes a constant disturbance, 0 % leaves it
        as it is, below 0 amplifies it.

        Returns
        -------
        ndarray
            One value per disturbance channel.

        Raises
        ------
        DesignError
            If the loop is not stable (:meth:`verdict`): it has no steady state.
        """
        verdict = self.verdict()
        if verdict != "stable":
            raise DesignError(f"the loop is {verdict}: a loop that is not stable has no steady-state suppression")
        return 100.0 * (1.0 - np.diag(self.dcgain(self.y_labels, self.delta_labels)))

    @property
    def y_labels(self) -> list[str]:
        """Names of the deflection outputs."""
        return [o for o in self.system.outputs if o.startswith("y[")]

    @property
    def u_labels(self) -> list[str]:
        """Names of the controller outputs."""
        return [o for o in self.system.outputs if o.startswith("u[")]

    @property
    def delta_labels(self) -> list[str]:
        """Names of the disturbance inputs."""
        return [i for i in self.system.inputs if i.startswith("delta[")]

    def to_control(self) -> Any:
        """The closed loop as a python-control ``StateSpace``."""
        return self.system.to_control()


@dataclass(frozen=True, eq=False)
class DynamicController(ValueEquality):
    """A linear dynamic control law ``xk' = A xk + Br r + By y``, ``u = C xk + Dr r + Dy y``.

    Attributes
    ----------
    A, Br, By, C, Dr, Dy : ndarray
        Controller matrices (``nk`` states, ``n_ref`` references, m measurements and m outputs).
    references : list of str
        Names of the reference inputs.
    structure : str
        Which design built it.
    params : dict
        What it was built from.
    """

    A: np.ndarray
    Br: np.ndarray
    By: np.ndarray
    C: np.ndarray
    Dr: np.ndarray
    Dy: np.ndarray
    references: list[str]
    structure: str = "dynamic"
    params: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        refs = _references(self.references)
        object.__setattr__(self, "references", refs)
        A = as_real_array(self.A, "A", ndim=2, allow_empty=True)
        Dy = as_real_array(self.Dy, "Dy", ndim=2)
        nk, m = A.shape[0], Dy.shape[0]
        nr = len(refs)
        shapes = {"A": (nk, nk), "Br": (nk, nr), "By": (nk, m), "C": (m, nk), "Dr": (m, nr), "Dy": (m, m)}
        for name, shape in shapes.items():
            arr = as_real_array(getattr(self, name), name, ndim=2, allow_empty=True)
            if arr.shape != shape:
                raise InputError(f"DynamicController `{name}` must have shape {shape}; got {arr.shape}")
            object.__setattr__(self, name, arr)

    @classmethod
    def from_static(cls, ctrl: StaticController) -> DynamicController:
        """The static law ``u = Kr r - Ky y`` as a controller without states."""
        m, nr = ctrl.Kr.shape
        return cls(np.zeros((0, 0)), np.zeros((0, nr)), np.zeros((0, m)), np.zeros((m, 0)), ctrl.Kr, -ctrl.Ky,
                   list(ctrl.references), ctrl.structure, dict(ctrl.params))


def close_loop(plant: StateSpace, controller: StaticController | DynamicController, *,
               compensator: Compensator | None = None, disturbance: str = "output",
               extra_outputs: Mapping[str, Any] | None = None) -> ClosedLoop:
    """Close a plant with a controller (and a series compensator).

    Parameters
    ----------
    plant : StateSpace
        Plant from forces ``f`` to deflections ``y`` (m inputs, m outputs), e.g.
        :meth:`wingrs.WingModel.state_space` (full or reduced, any speed).
    controller : StaticController or DynamicController
        ``u = Kr r - Ky y``, or a dynamic law on ``r`` and ``y``.
    compensator : Compensator, optional
        ``f = C(s) u`` on every channel.
    disturbance : {"output", "force"}, optional
        ``y = G f + delta`` or ``M q = f + delta``.
    extra_outputs : mapping of str to array_like (m,), optional
        Extra outputs ``name = row @ y`` (e.g. weighted deflections).

    Returns
    -------
    ClosedLoop
        States: plant, compensator, then controller states.

    Raises
    ------
    DesignError
        If the loop is algebraically ill-posed (``I - Dp Dc Dy`` singular).
    """
    if not isinstance(plant, StateSpace):
        raise InputError(f"`plant` must be a wingrs.StateSpace; got {type(plant).__name__}")
    if isinstance(controller, StaticController):
        K = DynamicController.from_static(controller)
    elif isinstance(controller, DynamicController):
        K = controller
    else:
        raise InputError(f"`controller` must be a StaticController or DynamicController; got "
                         f"{type(controller).__name__}")
    if disturbance not in ("output", "force"):
        raise InputError(f"`disturbance` must be 'output' or 'force'; got {disturbance!r}")
    if compensator is not None and not isinstance(compensator, Compensator):
        raise InputError(f"`compensator` must be a wingrs.Compensator; got {type(compensator).__name__}")
    if extra_outputs is not None and not isinstance(extra_outputs, Mapping):
        raise InputError(f"`extra_outputs` must be a mapping of names to rows; got {type(extra_outputs).__name__}")
    m = plant.ninputs
    if plant.noutputs != m:
        raise InputError(f"`plant` must be square (m inputs, m outputs); got {plant.noutputs} x {m}")
    if K.C.shape[0] != m or K.Dy.shape != (m, m) or K.By.shape[1] != m:
        raise InputError(f"`controller` does not fit the {m}-channel plant: it has {K.Dy.shape[0]} outputs and "
                         f"{K.Dy.shape[1]} measurements")
    Ap, Bp, Cp, Dp = plant.A, plant.B, plant.C, plant.D
    npl = Ap.shape[0]
    if compensator is not None:
        a, b, c, d = compensator.state_space()
        Ac, Bc, Cc, Dc = (np.kron(np.eye(m), a), np.kron(np.eye(m), b), np.kron(np.eye(m), c),
                          float(d[0, 0]) * np.eye(m))
    else:
        Ac, Bc, Cc, Dc = np.zeros((0, 0)), np.zeros((0, m)), np.zeros((m, 0)), np.eye(m)
    nc, nk = Ac.shape[0], K.A.shape[0]
    n = npl + nc + nk
    Ef = np.eye(m) if disturbance == "force" else np.zeros((m, m))
    Eo = np.eye(m) - Ef
    Lmat = np.eye(m) - Dp @ Dc @ K.Dy
    if np.linalg.cond(Lmat) > 1e12:
        raise DesignError("the loop is algebraically ill-posed: I - Dp Dc Dy (I + Dp Dc Ky) is singular")
    L = np.linalg.inv(Lmat)
    eye = np.eye(n)
    Px, Xc, Xk = eye[:npl], eye[npl:npl + nc], eye[npl + nc:]
    Yx = L @ (Cp @ Px + Dp @ Cc @ Xc + Dp @ Dc @ K.C @ Xk)
    Yr = L @ (Dp @ Dc @ K.Dr)
    Yd = L @ (Dp @ Ef + Eo)
    Ux, Ur, Ud = K.C @ Xk + K.Dy @ Yx, K.Dr + K.Dy @ Yr, K.Dy @ Yd
    Fx, Fr, Fd = Cc @ Xc + Dc @ Ux, Dc @ Ur, Dc @ Ud
    A = np.vstack([Ap @ Px + Bp @ Fx, Ac @ Xc + Bc @ Ux, K.A @ Xk + K.By @ Yx])
    B = np.vstack([np.hstack([Bp @ Fr, Bp @ (Fd + Ef)]), np.hstack([Bc @ Ur, Bc @ Ud]),
                   np.hstack([K.Br + K.By @ Yr, K.By @ Yd])])
    rows_C = [Yx, Ux, Fx]
    rows_D = [np.hstack([Yr, Yd]), np.hstack([Ur, Ud]), np.hstack([Fr, Fd])]
    outputs = [f"y[{i}]" for i in range(m)] + [f"u[{i}]" for i in range(m)] + [f"f[{i}]" for i in range(m)]
    for name, row in (extra_outputs or {}).items():
        r = as_vector(row, f"extra_outputs[{name!r}]", length=m).reshape(1, m)
        rows_C.append(r @ Yx)
        rows_D.append(r @ np.hstack([Yr, Yd]))
        outputs.append(name)
    C = np.vstack(rows_C)
    D = np.vstack(rows_D)
    inputs = list(K.references) + [f"delta[{i}]" for i in range(m)]
    per = nc // m if m else 0
    states = (list(plant.states) + [f"c{i}[{k}]" for i in range(m) for k in range(per)]
              + [f"k[{j}]" for j in range(nk)])
    sysm = StateSpace(A, B, C, D, inputs=inputs, outputs=outputs, states=states)
    return ClosedLoop(sysm, plant, controller, compensator, disturbance)
