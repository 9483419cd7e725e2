"""Reports: compute a report value first (a model study, the thesis chapters), then write it (HTML, Markdown,
JSON, PNG).

Holds (re-exports), one subpackage per thing written over a shared document layer: ``document`` (the
document value, figures, writers, the output directory), ``study`` (any wing model and its designs),
``unsteady`` (its unsteady aerodynamics and turbulence), ``model`` (:func:`model_report`: the study and
its unsteady part for any model) and ``thesis`` (:func:`reproduce`: the thesis chapter by chapter).
"""

from ..thesis.cases import ThesisCases, thesis_cases
from .document.output import ReproductionReport, check_output
from .model import model_report
from .study import DisturbanceModel, ModelStudy, StudySettings, Units, default_designs, default_settings, study_model
from .thesis import THESIS_UNITS, Claim, ReproductionData, check_claims, compute_all, reproduce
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
    "default_designs",
    "default_settings",
    "THESIS_UNITS",
    "Turbulence",
    "UnsteadyStudy",
    "study_unsteady",
]
