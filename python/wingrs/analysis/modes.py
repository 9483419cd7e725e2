"""Closed-loop modes and how visible they are: controllability from each input group, observability from y.

Holds: :func:`modal_analysis` and :func:`hidden_modes`; each mode is a :class:`wingrs.verdict.Mode`
(re-exported) with its controllability and observability.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_positive
from ..closedloop import ClosedLoop
from ..errors import DesignError, InputError
from ..verdict import Mode

__all__ = ["Mode", "modal_analysis", "hidden_modes"]


def modal_analysis(output_loop: ClosedLoop, force_loop: ClosedLoop | None = None) -> list[Mode]:
    """Controllability of every closed-loop mode from the references and disturbances, observability from y.

    Parameters
    ----------
    output_loop : ClosedLoop
        The loop with output disturbances.
    force_loop : ClosedLoop, optional
        The same loop with force disturbances (same state matrix), to measure how force
        disturbances excite each mode.

    Returns
    -------
    list of Mode
        Sorted by damping ratio (least damped first).

    Raises
    ------
    DesignError
        If the loop's state matrix is defective (no basis of eigenvectors).
    """
    for name, loop in (("output_loop", output_loop), ("force_loop", force_loop)):
        if loop is not None and not isinstance(loop, ClosedLoop):
            raise InputError(f"`{name}` must be a ClosedLoop; got {type(loop).__name__}")
    sysm = output_loop.system
    A = sysm.A
    lam, V = np.linalg.eig(A)
    if A.size and (not np.all(np.isfinite(V)) or np.linalg.cond(V) > 1e12):
        raise DesignError("`output_loop` has a defective state matrix (a repeated pole without a full set of "
                          "eigenvectors, e.g. a rigid-body mode): its modes, and their controllability and "
                          "observability, are not defined")
    W = np.linalg.inv(V)  # rows: left eigenvectors (w_i^H V = e_i)
    groups = {"references": [sysm.input_index(r) for r in output_loop.controller.references],
              "output disturbances": [sysm.input_index(d) for d in output_loop.delta_labels]}
    Bs = {g: sysm.B[:, idx] for g, idx in groups.items()}
    if force_loop is not None:
        if force_loop.system.A.shape != A.shape or not np.allclose(force_loop.system.A, A):
            raise InputError("`force_loop` must be the same loop with force disturbances")
        fs = force_loop.system
        Bs["force disturbances"] = fs.B[:, [fs.input_index(d) for d in force_loop.delta_labels]]
    Cy = sysm.C[[sysm.output_index(o) for o in output_loop.y_labels]]
    modes = []
    for i in range(lam.size):
        w = W[i]
        v = V[:, i]
        ctr = {g: float(np.linalg.norm(w @ B) / (np.linalg.norm(w) * max(np.linalg.norm(B), 1e-300)))
               for g, B in Bs.items()}
        obs = float(np.linalg.norm(Cy @ v) / (np.linalg.norm(Cy) * np.linalg.norm(v)))
        modes.append(Mode(complex(lam[i]), controllability=ctr, observability=obs))
    return sorted(modes, key=lambda md: (md.zeta, -md.pole.imag))


def hidden_modes(output_loop: ClosedLoop, force_loop: ClosedLoop | None = None, tol: float = 1e-6) -> list[Mode]:
    """The modes of :func:`modal_analysis` hidden from some input group or from y (upper half plane).

    Parameters
    ----------
    output_loop : ClosedLoop
        The loop with output disturbances.
    force_loop : ClosedLoop, optional
        The same loop with force disturbances.
    tol : float, optional
        Threshold below which a measure counts as zero.
    """
    t = as_positive(tol, "tol", allow_zero=True)
    return [md for md in modal_analysis(output_loop, force_loop) if md.hidden(t) and md.pole.imag >= 0]
