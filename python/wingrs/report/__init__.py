"""Reports: compute a report value first (thesis chapters, a model study), then write it (HTML, Markdown, JSON, PNG).

Holds: :func:`reproduce` (the thesis reproduction), :func:`model_report` (any wing model),
the computed values (:class:`ReproductionData`, :class:`ModelStudy`) and the document and
writers.
"""

from ..thesis.cases import ThesisCases, thesis_cases
from .build import THESIS_UNITS, ReproductionReport, check_output, model_report, reproduce
from .claims import Claim, check_claims
from .data import ReproductionData, compute_all
from .runs import DisturbanceModel
from .study import ModelStudy, StudySettings, Units, study_model
from .unsteady import Turbulence, UnsteadyStudy, study_unsteady

__all__ = [
    "reproduce",
    "model_report",
    "check_output",
    "ReproductionReport",
    "thesis_cases",
    "ThesisCases",
    "check_claims",
    "Claim",
    "compute_all",
    "ReproductionData",
    "DisturbanceModel",
    "ModelStudy",
    "StudySettings",
    "Units",
    "study_model",
    "THESIS_UNITS",
    "Turbulence",
    "UnsteadyStudy",
    "study_unsteady",
]
