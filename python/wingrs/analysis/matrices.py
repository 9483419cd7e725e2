"""Closed-loop state matrices against speed, from three builds where the loop is quadratic in the speed.

Holds: :func:`state_matrices`, ``v -> A_cl(v)`` for a design fixed at its design speed (hand it to
:func:`~wingrs.analysis.closed_loop_flutter` or :func:`~wingrs.analysis.closed_loop_poles` in place of the
design: a scan of hundreds of speeds then builds the loop five times). With the
plant ``M(s, v) = A0 s^2 + (A1 + vB) s + (A2 + v^2 C)`` in the states (q, q') (and lag states whose
poles scale with v), and a controller that does not depend on the plant speed, the closed-loop state
matrix is a quadratic polynomial in v. Three builds then give every speed of a flutter scan or a V-g
sweep; the polynomial is checked against two more builds and used only when it reproduces them to
rounding (a reduced plant, whose realisation is not polynomial in v, fails the check and every speed is
built).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..closedloop import ClosedLoop
from ..errors import DesignError
from ..lti import StateSpace

__all__ = ["state_matrices"]

#: Relative agreement (to the largest entry) the quadratic must show at the check speeds.
_CHECK_RTOL = 1e-12


def state_matrices(build: Callable[[float], Any], v_max: float) -> Callable[[float], np.ndarray]:
    """``v -> closed-loop state matrix``, from three builds when the loop is quadratic in v, else ``build``.

    Parameters
    ----------
    build : callable
        ``v -> ClosedLoop`` (or a state space, or a state matrix) of a design fixed at its design speed
        (e.g. ``lambda v: design.closed_loop(v)``).
    v_max : float
        Largest speed of the scans (> 0); the nodes are 0, ``v_max / 2`` and ``v_max``.

    Returns
    -------
    callable
        ``v -> ndarray``, the state matrix at ``v``.
    """
    def direct(v: float) -> np.ndarray:
        sys = build(v)
        if isinstance(sys, ClosedLoop):
            return sys.system.A
        return sys.A if isinstance(sys, StateSpace) else np.asarray(sys)

    try:
        nodes = (0.0, 0.5 * v_max, v_max)
        mats = [direct(v) for v in nodes]
        if len({m.shape for m in mats}) != 1:
            return direct
        coef = _quadratic(nodes, mats)
        for v in (v_max / 3.0, 0.83 * v_max):
            exact = direct(v)
            if exact.shape != mats[0].shape:
                return direct
            scale = max(float(np.max(np.abs(exact))), 1.0)
            if np.max(np.abs(_eval(coef, v) - exact)) > _CHECK_RTOL * scale:
                return direct
    except DesignError:
        return direct
    return lambda v: _eval(coef, float(v))


def _quadratic(nodes: tuple[float, float, float], mats: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients ``(C0, C1, C2)`` of ``C0 + v C1 + v^2 C2`` through three (speed, matrix) nodes."""
    V = np.vander(np.asarray(nodes), 3, increasing=True)
    stack = np.stack(mats).reshape(3, -1)
    c = np.linalg.solve(V, stack).reshape((3, *mats[0].shape))
    return c[0], c[1], c[2]


def _eval(coef: tuple[np.ndarray, np.ndarray, np.ndarray], v: float) -> np.ndarray:
    return coef[0] + v * coef[1] + (v * v) * coef[2]
