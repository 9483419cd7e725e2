"""The study of any wing model and its designs: computed, then written as sections and figures.

Holds (re-exports): ``compute`` (:class:`StudySettings`, :class:`ModelStudy`, :func:`study_model`),
``runs`` (the report's engine calls and its random disturbance), ``doc`` and ``plots`` (its sections and
figures) and ``defaults`` (the choices ``wingrs report`` makes for a user's wing).
"""

from .compute import DesignStudy, ModelStudy, StudySettings, SweepCell, Units, study_model
from .defaults import default_designs, default_settings, report_choices
from .runs import DisturbanceModel

__all__ = ["DesignStudy", "ModelStudy", "StudySettings", "SweepCell", "Units", "study_model", "default_designs",
           "default_settings", "report_choices", "DisturbanceModel"]
