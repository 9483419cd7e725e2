"""Modal models with tabulated generalised aerodynamic forces: what finite-element and doublet-lattice
codes produce (NASTRAN SOL 145's ``MHH``, ``BHH``, ``KHH`` and ``QHH``, ZAERO), read, interpolated,
analysed by p-k and fitted into wing models with lag states.

* :class:`GafTable` (:mod:`wingrs.modal.table`): ``Q(ik_j, M_l)`` and its interpolation in k and Mach;
* :class:`ModalModel` (:mod:`wingrs.modal.model`): the structure with its forces, a
  :class:`wingrs.aero.FlutterSystem` for :func:`wingrs.aero.pk_analysis`;
* :func:`fit_modal`, :class:`ModalFit` (:mod:`wingrs.modal.fit`): the RFA fit as a
  :class:`wingrs.WingModel` with lags, its error per entry, its flutter speed beside the table's;
* :func:`read_modal`, :func:`write_modal` (:mod:`wingrs.modal.files`): ``.npz``, TOML with CSV tables,
  and NASTRAN OP4 matrices (:func:`read_op4`, :func:`write_op4`, :mod:`wingrs.modal.op4`).
"""

from __future__ import annotations

from .files import MODAL_SUFFIXES, read_modal, write_modal
from .fit import ModalFit, fit_modal
from .model import ModalModel
from .op4 import Op4Matrix, read_op4, write_op4
from .table import INTERPOLATIONS, GafTable

__all__ = ["GafTable", "INTERPOLATIONS", "ModalModel", "ModalFit", "fit_modal", "read_modal", "write_modal",
           "MODAL_SUFFIXES", "read_op4", "write_op4", "Op4Matrix"]
