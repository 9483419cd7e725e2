"""Least-effort dual-loop design (thesis chapters 4 and 5), one module per concept.

Inner loop ``u = k (rbar - h y)`` with ``k = [1, n_2, ..., n_m]``: for a plant
``G(s) = (N_1 s + N_0) / Delta(s)`` with a first-degree numerator, the return difference is
``1 + h G k = 1 + b_0 (s + x) / Delta(s)`` when ``Q(n) h = b_0 [x; 1]`` with
``Q(n) = [N_0 k; N_1 k]^T`` (equations 4.7-4.13). The gain ratios minimise the effort index
``J = |k|^2 |h|^2`` (equation 4.11). Outer loop (equation 4.3):
``P = [G^-1(0) + k h] Ss [I - F Ss]^-1``; conventional structure ``K = P``,
``H = P^-1 k h + F`` (equations 4.5, 4.6).

Holds (re-exports): ``effort`` (``Q``, ``h``, the effort index ``J`` and its exact m = 2
form), ``minimise`` (the minimum of ``J`` for any m), ``root_locus`` (the inner-loop locus,
its branches, the gain for a damping ratio), ``gains`` (outer, conventional and distributed
gains) and ``design`` (the design object, :func:`least_effort` and :func:`design_wing`).
"""

from .design import LeastEffortDesign, design_wing, least_effort
from .effort import EffortIndex, effort_index, effort_value, first_degree_numerator, inner_gains, q_matrix
from .gains import DistributedGains, conventional_gains, distribute_gains, outer_gain
from .minimise import EffortMinimum, minimise_effort
from .root_locus import LocusBranch, RootLocus, gain_for_damping, locus_branches, root_locus

__all__ = [
    "first_degree_numerator",
    "q_matrix",
    "inner_gains",
    "effort_value",
    "EffortIndex",
    "effort_index",
    "EffortMinimum",
    "minimise_effort",
    "RootLocus",
    "root_locus",
    "LocusBranch",
    "locus_branches",
    "gain_for_damping",
    "outer_gain",
    "conventional_gains",
    "DistributedGains",
    "distribute_gains",
    "LeastEffortDesign",
    "least_effort",
    "design_wing",
]
