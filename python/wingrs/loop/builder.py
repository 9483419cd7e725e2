"""The builder of a loop's program: allocates registers, memory and records while ops are written.

Holds: :class:`Builder`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import InputError
from .program import Discrete, DiscreteBlock, Program, ReadRow

__all__ = ["Builder"]


class Builder:
    """Collects ops while allocating registers, memory and records (used by the loop assembler).

    Parameters
    ----------
    dt : float or None
        The engine step the program is built for (None when no op needs it).
    """

    def __init__(self, dt: float | None) -> None:
        self.dt = dt
        self.ops: list[Any] = []
        self.n_regs = 0
        self.memory: list[float] = []
        self.records: list[str] = []
        self.reads: list[ReadRow] = []
        self.blocks: list[DiscreteBlock] = []

    def reg(self) -> int:
        """A new register.

        Returns
        -------
        int
        """
        self.n_regs += 1
        return self.n_regs - 1

    def mem(self, count: int, init: float = 0.0) -> int:
        """``count`` new memory slots (the first starts at ``init``, the others at 0).

        Parameters
        ----------
        count : int
            Slots.
        init : float, optional
            Initial value of the first slot.

        Returns
        -------
        int
            The first slot.
        """
        start = len(self.memory)
        self.memory += [float(init)] + [0.0] * (count - 1)
        return start

    def record(self, name: str) -> int:
        """A new record named ``name``.

        Parameters
        ----------
        name : str
            Its name (unique within the program).

        Returns
        -------
        int
        """
        if name in self.records:
            raise InputError(f"two loop elements would have the same record name {name!r}")
        self.records.append(name)
        return len(self.records) - 1

    def read(self, row: ReadRow) -> int:
        """The index of a read row (added once).

        Parameters
        ----------
        row : ReadRow
            The row.

        Returns
        -------
        int
        """
        for i, r in enumerate(self.reads):
            if r.row == row.row:
                return i
        self.reads.append(row)
        return len(self.reads) - 1

    def emit(self, op: Any) -> None:
        """Append an op.

        Parameters
        ----------
        op : op
            One of the op classes.
        """
        self.ops.append(op)

    def block(self, blk: DiscreteBlock) -> int:
        """Add a discrete block and the op that runs it.

        Parameters
        ----------
        blk : DiscreteBlock
            The block.

        Returns
        -------
        int
            The block index.
        """
        self.blocks.append(blk)
        self.emit(Discrete(len(self.blocks) - 1))
        return len(self.blocks) - 1

    def program(self, hold_regs: Sequence[int]) -> Program:
        """The validated program.

        Parameters
        ----------
        hold_regs : sequence of int
            The register of each held input.

        Returns
        -------
        Program
        """
        return Program(tuple(self.ops), self.n_regs, len(self.memory), tuple(hold_regs), tuple(self.reads),
                       tuple(self.blocks), tuple(self.records), np.asarray(self.memory, dtype=float))
