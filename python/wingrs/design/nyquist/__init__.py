"""Rosenbrock's Nyquist array: Gershgorin bands, diagonal dominance, stability and design (chapters 6, 9).

For a square plant ``Q(s)`` (the plant, or the plant times a precompensator)
evaluated on the imaginary axis, the Gershgorin row band of ``q_ii`` is the
union of circles centred on ``q_ii(jw)`` with radius ``sum_{j != i} |q_ij(jw)|``
(the column band uses ``sum_{j != i} |q_ji(jw)|``). ``Q`` is row (column)
diagonally dominant when no row (column) band contains the origin, i.e. the
dominance ratio ``radius / |q_ii|`` stays below 1 at every frequency.

Rosenbrock's theorem for a dominant ``Q`` under diagonal feedback
``K = diag(k_i)``: if no band contains its critical point ``-1/k_i``, the
closed loop is stable exactly when the clockwise encirclements ``N_i`` of
``-1/k_i`` by the bands (equal to those of the centres ``q_ii``) satisfy
``sum_i N_i = -P0``, ``P0`` the number of open-loop right-half-plane poles.
Ostrowski's bands then bound the closed-loop inverse diagonal elements
(:func:`ostrowski_bands`).

Holds (re-exports): ``array`` (the array, bands, dominance), ``theorems`` (encirclements,
Rosenbrock, Ostrowski) and ``design`` (precompensator and proportional loops).
"""

from .array import Dominance, NyquistArray, evaluate, frequency_grid, nyquist_array
from .design import NyquistArrayDesign, nyquist_design
from .theorems import OstrowskiBands, RosenbrockStability, encirclements, ostrowski_bands, rosenbrock_stability

__all__ = [
    "frequency_grid",
    "evaluate",
    "NyquistArray",
    "nyquist_array",
    "Dominance",
    "encirclements",
    "RosenbrockStability",
    "rosenbrock_stability",
    "OstrowskiBands",
    "ostrowski_bands",
    "NyquistArrayDesign",
    "nyquist_design",
]
