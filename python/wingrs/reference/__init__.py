"""The thesis as reference data: its model, its printed numbers and the errata."""

from .thesis import FRAZER_MATRICES, PRINTED, PrintedValue

__all__ = ["FRAZER_MATRICES", "PRINTED", "PrintedValue"]
