"""The unsteady-aerodynamics and turbulence part of a model report: computed, then written.

Holds (re-exports): ``compute`` (:class:`Turbulence`, :class:`UnsteadyStudy`, :func:`study_unsteady`) and
``doc`` (its figure, section and summary).
"""

from .compute import GustRow, Turbulence, UnsteadyStudy, study_unsteady

__all__ = ["GustRow", "Turbulence", "UnsteadyStudy", "study_unsteady"]
