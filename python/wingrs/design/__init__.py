"""Controller and compensator design: least effort, notch filter and its circuit, Nyquist array, LQG,
static gains.

Holds (re-exports): ``contract`` (:class:`Design`, what every design method returns),
``least_effort`` (package: effort index, minimisation, root locus, gains, the design), ``notch``
(the compensator and the filter-coefficient order), ``circuit`` (the active filter), ``nyquist``
(package: array, theorems, design), ``lqg`` (the LQG baseline), ``static`` (gains a user brings)
and ``stability`` (a design's verdicts on its design plant and on the full plant).
"""

from .circuit import (
    ActiveFilter,
    RoundedFilter,
    filter_response,
    round_filter,
    synthesize_filter,
)
from .contract import Design
from .least_effort import (
    DistributedGains,
    EffortIndex,
    EffortMinimum,
    LeastEffortDesign,
    LocusBranch,
    RootLocus,
    conventional_gains,
    design_wing,
    distribute_gains,
    effort_index,
    effort_value,
    gain_for_damping,
    inner_gains,
    least_effort,
    locus_branches,
    minimise_effort,
    outer_gain,
    q_matrix,
    root_locus,
)
from .lqg import LqgDesign, dc_suppression, lqg_design, lqg_for_suppression
from .notch import FilterCoefficients, NotchDesign, compensated_plant, least_damped_pair, notch_compensator
from .nyquist import (
    Dominance,
    NyquistArray,
    NyquistArrayDesign,
    OstrowskiBands,
    RosenbrockStability,
    encirclements,
    frequency_grid,
    nyquist_array,
    nyquist_design,
    ostrowski_bands,
    rosenbrock_stability,
)
from .stability import DesignStability, LoopStability
from .static import StaticGains, static_gains

__all__ = [
    "Design",
    "StaticGains",
    "static_gains",
    "least_effort",
    "design_wing",
    "LeastEffortDesign",
    "EffortIndex",
    "EffortMinimum",
    "effort_index",
    "effort_value",
    "minimise_effort",
    "q_matrix",
    "inner_gains",
    "RootLocus",
    "root_locus",
    "LocusBranch",
    "locus_branches",
    "gain_for_damping",
    "outer_gain",
    "conventional_gains",
    "DistributedGains",
    "distribute_gains",
    "FilterCoefficients",
    "NotchDesign",
    "notch_compensator",
    "compensated_plant",
    "least_damped_pair",
    "ActiveFilter",
    "RoundedFilter",
    "synthesize_filter",
    "filter_response",
    "round_filter",
    "frequency_grid",
    "nyquist_array",
    "NyquistArray",
    "Dominance",
    "encirclements",
    "rosenbrock_stability",
    "RosenbrockStability",
    "ostrowski_bands",
    "OstrowskiBands",
    "nyquist_design",
    "NyquistArrayDesign",
    "LqgDesign",
    "lqg_design",
    "lqg_for_suppression",
    "dc_suppression",
    "DesignStability",
    "LoopStability",
]
