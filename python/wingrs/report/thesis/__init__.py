"""The thesis reproduction: every chapter's data, the claims, the chapter beyond the thesis, and its document.

Holds (re-exports): ``data`` (:func:`compute_all`), ``claims`` (:func:`check_claims`), ``beyond`` (the
chapter beyond the thesis), ``plots`` and ``doc`` (its figures and document), ``_forked`` (a part computed
in a forked process) and ``build`` (:func:`reproduce`). The thesis's designs and printed numbers are
:mod:`wingrs.thesis`; this package writes them.
"""

from .build import THESIS_UNITS, reproduce
from .claims import Claim, check_claims
from .data import ReproductionData, compute_all

__all__ = ["THESIS_UNITS", "reproduce", "Claim", "check_claims", "ReproductionData", "compute_all"]
