"""The 3 x 3 wing of the NLEVP collection (problem ``wing``).

Source: T. Betcke, N. J. Higham, V. Mehrmann, C. Schroeder and F. Tisseur, "NLEVP: a
collection of nonlinear eigenvalue problems", ACM Trans. Math. Softw. 39(2), 2013, problem
``wing``, a quadratic eigenvalue problem ``(lambda^2 A2 + lambda A1 + A0) x = 0`` from
R. A. Frazer, W. J. Duncan and A. R. Collar, *Elementary Matrices*, Cambridge University
Press, 1938 (the oscillations of a wing in an airstream); also in P. Lancaster,
*Lambda-Matrices and Vibrating Systems*, 1966. Its eigenvalues are
``-0.918 +- 1.761i``, ``-0.885 +- 8.442i`` and ``0.0947 +- 2.523i`` (one pair unstable).

Holds: :func:`nlevp_wing`.
"""

from __future__ import annotations

import numpy as np

from ..model import WingModel

__all__ = ["nlevp_wing", "NLEVP_WING_EIGENVALUES"]

#: The eigenvalues as the NLEVP collection prints them (three significant figures).
NLEVP_WING_EIGENVALUES = (-0.918 + 1.761j, -0.918 - 1.761j, -0.885 + 8.442j, -0.885 - 8.442j,
                          0.0947 + 2.523j, 0.0947 - 2.523j)

# NLEVP's coefficients: Q(lambda) = lambda^2 * A2 + lambda * A1 + A0 (their names).
_LAMBDA2 = [[17.6, 1.28, 2.89], [1.28, 0.824, 0.413], [2.89, 0.413, 0.725]]
_LAMBDA1 = [[7.66, 2.45, 2.1], [0.23, 1.04, 0.223], [0.6, 0.756, 0.658]]
_LAMBDA0 = [[121.0, 18.9, 15.9], [0.0, 2.7, 0.145], [11.9, 3.64, 15.5]]


def nlevp_wing() -> WingModel:
    """The NLEVP ``wing`` problem (Frazer, Duncan & Collar) as a fixed-speed wing model.

    NLEVP gives one quadratic matrix polynomial: Frazer, Duncan & Collar's structural and
    aerodynamic terms already summed at one air speed, with no law for how they change
    with speed. It is therefore mapped onto ``M(s, v)`` as a structural model: ``A0`` is
    NLEVP's ``lambda^2`` coefficient, ``A1`` its ``lambda`` coefficient, ``A2`` its constant
    term, and ``B = C = 0``. The model's poles are the problem's eigenvalues at every ``v``;
    one pair (``0.0947 +- 2.523i``) is unstable, so the wing as given is past its flutter
    speed (``flutter_speed`` reports it as unstable at ``v = 0``).

    Returns
    -------
    WingModel

    Examples
    --------
    >>> from wingrs.models import nlevp_wing
    >>> nlevp_wing().poles(0.0).round(3)[:2]
    array([-0.918+1.761j, -0.918-1.761j])
    """
    return WingModel(np.array(_LAMBDA2), np.array(_LAMBDA1), np.array(_LAMBDA0), 0, 0,
                     name="NLEVP wing (Frazer, Duncan & Collar)",
                     notes="NLEVP problem 'wing' (Betcke et al., ACM TOMS 39(2), 2013) from Frazer, Duncan & "
                           "Collar, Elementary Matrices (1938): one air speed, aerodynamic terms included in "
                           "A1 and A2; B = C = 0.")
