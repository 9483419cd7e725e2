"""How a sweep tells its progress: a tqdm bar on a terminal, otherwise one log line per stage.

The log goes through :mod:`logging` (logger ``wingrs.sweep``, INFO: the plan, a resume, each
finished cell, the end; the per-cell lines drop to DEBUG while a bar shows them). The library
never prints.

Holds: :data:`log`, :class:`Progress` (the bar rule is :mod:`wingrs._progress`'s).
"""

from __future__ import annotations

import logging
import time
from typing import Any

from .._progress import bar, wants_bar
from ._cells import Cell

log = logging.getLogger("wingrs.sweep")


class Progress:
    """A run-counting bar (when ``show``, or when ``show`` is None and stderr is a terminal) and the log.

    Parameters
    ----------
    show : bool or None
        Bar or not; None: a bar only if ``sys.stderr`` is a terminal.
    total_runs : int
        Runs still to simulate.
    ncells : int
        Cells in the sweep.
    desc : str
        Bar label.
    """

    def __init__(self, show: bool | None, total_runs: int, ncells: int, desc: str) -> None:
        self.bar: Any = None
        if wants_bar(show):
            self.bar = bar(total_runs, desc, "run", unit_scale=True)
        self.ncells = ncells
        self.t0 = time.perf_counter()
        self.cell_t0 = self.t0

    def advance(self, runs: int) -> None:
        """``runs`` more runs simulated."""
        if self.bar is not None:
            self.bar.update(runs)

    def cell_done(self, index: int, cell: Cell, done: int) -> None:
        """Cell ``index`` finished; ``done`` cells of the sweep are now in the table."""
        now = time.perf_counter()
        log.log(logging.DEBUG if self.bar is not None else logging.INFO,
                "sweep: cell %d (%d/%d done): design %r at v = %g in %.3g s", index, done, self.ncells,
                cell.design, cell.v, now - self.cell_t0)
        self.cell_t0 = now

    def elapsed(self) -> float:
        """Seconds since the start."""
        return time.perf_counter() - self.t0

    def close(self) -> None:
        """Close the bar."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
