"""Monte Carlo sweeps over designs x speeds x seeds, on this machine or on a Dask cluster.

Each (design, speed) cell runs ``runs`` random-disturbance simulations of the closed loop
(design fixed at its design speed, plant at the cell's speed: the full model unless
``reduced=True``) and is summarised in one row of a tidy :class:`pandas.DataFrame`. The energy
is that of every actuator channel of the design; for every channel there are RMS and peak columns
of the deflection and of the actuator force, and a suppression column.

The runs of a cell are split into chunks (``chunk_runs``); run ``i`` always draws from noise
stream ``i`` of the seed and each chunk is reduced to exact sums, so the table is bit-for-bit the
same whatever the chunking, the backend (``"local"`` or ``"dask"``), the number of workers, or a
worker lost and its tasks rerun. With ``results=`` every finished cell's row is appended to a
file, and a sweep interrupted (Ctrl-C, an exception, a lost machine) resumes from it.

Holds: :func:`sweep` (and :func:`sweep_rows`, the same without pandas), and re-exports
:func:`sweep_columns`, :class:`SweepSpec`, the column lists.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from typing import Any

from .._validation import as_int, as_positive, as_speeds, check_kwargs
from .._warnings import warn_user
from ..errors import InputError, SimulationWarning
from ..simulate import WhiteNoise
from ._cells import (
    BASE_COLUMNS,
    CHANNEL_COLUMNS,
    DEFAULT_HOLD,
    Cell,
    ChunkStats,
    SweepSpec,
    build_cells,
    cell_row,
    sweep_columns,
)
from ._progress import Progress, log
from ._results import ResultsFile, check_path, spec_hash
from ._run import dask_client, run_dask, run_local

__all__ = ["SweepSpec", "sweep", "sweep_rows", "sweep_columns", "BASE_COLUMNS", "CHANNEL_COLUMNS", "DEFAULT_CHUNK"]

#: Largest default chunk (runs per engine call or Dask task): about 10 MB of per-run summaries.
DEFAULT_CHUNK = 1 << 16


def sweep(designs: Mapping[str, Any], velocities: Any, runs: int = 1000, t_end: float = 10.0, dt: float = 1e-3,
          disturbance: WhiteNoise | None = None, seed: int = 0, *, backend: str = "local", client: Any = None,
          chunk_runs: int | None = None, retries: int = 2, threads: int | None = None, results: Any = None,
          reduced: bool = False, placement: str = "output", progress: bool | None = None, **kwargs: Any) -> Any:
    """Energy, deflection, force and suppression statistics for every design at every speed.

    Parameters
    ----------
    designs : mapping of str to Design or callable
        :class:`~wingrs.design.Design` objects (least effort, Nyquist array, LQG, static gains, ...)
        or callables ``v -> ClosedLoop`` (their rows say ``plant = disturbance = "custom"``: they build
        their own loops).
    velocities : array_like
        Plant speeds.
    runs : int, optional
        Monte Carlo runs per cell.
    t_end, dt : float, optional
        Horizon and step (seconds).
    disturbance : WhiteNoise, optional
        Random disturbance (default: standard deviation 1 on every ``delta`` input of each
        design, held 10 ms).
    seed : int, optional
        Seed of the noise streams.
    backend : {"local", "dask"}, optional
        Run on this machine's cores, or as tasks on a ``dask.distributed`` cluster.
    client : dask.distributed.Client, optional
        The cluster to use with ``backend="dask"`` (default: ``dask.distributed.get_client()``).
    chunk_runs : int, optional
        Runs per engine call (local) or per Dask task (default: at most 65536; on Dask also
        at most an eighth of ``runs``, so even one cell spreads over the workers). The table
        does not depend on it.
    retries : int, optional
        Dask only: times a task that raised is retried. A worker process that dies is not a
        task error: the scheduler reruns its tasks on the other workers (up to its
        ``distributed.scheduler.allowed-failures``).
    threads : int, optional
        Engine threads per chunk (default: all cores locally; 1 per task on Dask, whose
        workers give the parallelism: one worker thread per core).
    results : str or path, optional
        Partial results file: each finished cell's row is appended to it, and a sweep started
        again with the same file (and the same designs, speeds, runs, horizon, step, noise and
        seed) runs only the cells it lacks. A file of another sweep, or not a sweep file, is
        refused; a half-written last line is dropped.
    reduced : bool, optional
        Close the designs around the reduced model instead of the full one.
    placement : {"output", "force"}, optional
        Where the disturbances enter.
    progress : bool, optional
        A tqdm bar over runs (default: only when stderr is a terminal). Without a bar the
        progress is logged, one line per stage, to the ``logging`` logger ``wingrs.sweep``.
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    pandas.DataFrame
        One row per design x speed with the columns of :func:`sweep_columns` for the largest
        number of channels among the designs (NaN where a design has fewer). The energy is
        the integral of ``sum_i u_i^2`` over every channel of the design; the means and the
        95 % interval are over the runs that did not diverge (a ``SimulationWarning`` names
        the cells that had any). ``verdict`` is the loop's stability verdict
        (:func:`wingrs.verdict.stability_verdict`); a ``SimulationWarning`` names the cells
        whose loop is unstable or marginal but had no diverged run.
    """
    import pandas as pd

    rows, columns = sweep_rows(designs, velocities, runs, t_end, dt, disturbance, seed, backend=backend,
                               client=client, chunk_runs=chunk_runs, retries=retries, threads=threads,
                               results=results, reduced=reduced, placement=placement, progress=progress, **kwargs)
    return pd.DataFrame(rows, columns=columns)


def sweep_rows(designs: Mapping[str, Any], velocities: Any, runs: int = 1000, t_end: float = 10.0, dt: float = 1e-3,
               disturbance: WhiteNoise | None = None, seed: int = 0, *, backend: str = "local", client: Any = None,
               chunk_runs: int | None = None, retries: int = 2, threads: int | None = None, results: Any = None,
               reduced: bool = False, placement: str = "output", progress: bool | None = None,
               **kwargs: Any) -> tuple[list[dict[str, Any]], list[str]]:
    """:func:`sweep` without pandas: its rows as dicts, and its columns.

    Parameters
    ----------
    designs, velocities, runs, t_end, dt, disturbance, seed, backend, client, chunk_runs, retries, threads, \
results, reduced, placement, progress
        As :func:`sweep`.
    **kwargs
        Unknown keywords raise ``TypeError``.

    Returns
    -------
    rows : list of dict
        One per design x speed, in :func:`sweep`'s order, with the keys ``columns``.
    columns : list of str
        :func:`sweep_columns` for the largest number of channels among the designs.
    """
    check_kwargs("sweep", kwargs)
    spec, per, path = _checked(designs, velocities, runs, t_end, dt, disturbance, seed, backend, client, chunk_runs,
                               retries, threads, results, reduced, placement, progress)
    if backend == "dask":
        client = dask_client(client)  # checked (or found) before any work
    cells = build_cells(designs, as_speeds(velocities), reduced, placement, disturbance)
    columns = sweep_columns(max(len(c.loop.y_labels) for c in cells))
    store = None if path is None else ResultsFile(path, spec_hash(cells, spec, columns), cells, columns)
    rows: dict[int, dict[str, Any]] = {} if store is None else dict(store.open())
    try:
        _simulate_cells(cells, rows, spec, columns, store, backend, client, per, retries, threads, progress)
    finally:
        if store is not None:
            store.close()
    _warn_diverged(cells, rows)
    _warn_unstable(cells, rows)
    _warn_no_interval(cells, rows)
    return [rows[i] for i in range(len(cells))], columns


def _checked(designs: Any, velocities: Any, runs: Any, t_end: Any, dt: Any, disturbance: Any, seed: Any,
             backend: Any, client: Any, chunk_runs: Any, retries: Any, threads: Any, results: Any, reduced: Any,
             placement: Any, progress: Any) -> tuple[SweepSpec, int | None, Any]:
    """Every argument checked before any work; the spec, the chunk size (None: default) and the results path."""
    if not isinstance(designs, Mapping) or not designs:
        raise InputError("`designs` must be a non-empty mapping of names to designs")
    as_speeds(velocities)
    spec = SweepSpec(as_int(runs, "runs", minimum=1), as_positive(t_end, "t_end"), as_positive(dt, "dt"),
                     disturbance, as_int(seed, "seed", minimum=0))
    if disturbance is not None and not isinstance(disturbance, WhiteNoise):
        raise InputError(f"`disturbance` must be a WhiteNoise; got {type(disturbance).__name__}")
    if backend not in ("local", "dask"):
        raise InputError(f"`backend` must be 'local' or 'dask'; got {backend!r}")
    if client is not None and backend != "dask":
        raise InputError("`client` is used only with backend='dask'; pass backend='dask' too")
    if placement not in ("output", "force"):
        raise InputError(f"`placement` must be 'output' or 'force'; got {placement!r}")
    if not isinstance(reduced, bool):
        raise InputError(f"`reduced` must be True or False; got {reduced!r}")
    if progress is not None and not isinstance(progress, bool):
        raise InputError(f"`progress` must be True, False or None; got {progress!r}")
    per = None if chunk_runs is None else as_int(chunk_runs, "chunk_runs", minimum=1)
    as_int(retries, "retries", minimum=0)
    if threads is not None:
        as_int(threads, "threads", minimum=1)
    steps = DEFAULT_HOLD / spec.dt
    if disturbance is None and abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
        raise InputError(f"the default disturbance holds each value {DEFAULT_HOLD:g} s, which is not a whole multiple "
                         f"of `dt` = {spec.dt:g}; pass `disturbance=WhiteNoise(..., hold=...)`")
    return spec, per, None if results is None else check_path(results)


def _simulate_cells(cells: list[Cell], rows: dict[int, dict[str, Any]], spec: SweepSpec, columns: list[str],
         store: ResultsFile | None, backend: str, client: Any, per: int | None, retries: int,
         threads: int | None, progress: bool | None) -> None:
    """Simulate the cells not in ``rows`` and add their rows (and append them to ``store``)."""
    todo = [i for i in range(len(cells)) if i not in rows]
    if store is not None and rows:
        log.info("sweep: resuming from %s: %d of %d cells already done", store.path, len(rows), len(cells))
    if not todo:
        return
    if per is None:
        per = min(DEFAULT_CHUNK, spec.runs if backend == "local" else max(1, math.ceil(spec.runs / 8)))
    log.info("sweep: %d cells x %d runs (%d to run), backend %s, chunks of %d runs", len(cells), spec.runs,
             len(todo), backend, per)
    bar = Progress(progress, len(todo) * spec.runs, len(cells), "sweep" if backend == "local" else "sweep (dask)")

    def on_cell(ci: int, stats: ChunkStats) -> None:
        row = cell_row(cells[ci], stats, columns)
        if store is not None:
            store.append(ci, row)
        rows[ci] = row
        bar.cell_done(ci, cells[ci], len(rows))

    try:
        if backend == "local":
            run_local(cells, todo, spec, per, threads, bar.advance, on_cell)
        else:
            run_dask(cells, todo, spec, per, 1 if threads is None else threads, client, retries, bar.advance,
                     on_cell)
    except BaseException as exc:
        bar.close()
        where = f"; its {len(rows)} finished cells are in {store.path}" if store is not None else ""
        log.log(logging.WARNING, "sweep: stopped by %s after %d of %d cells%s", type(exc).__name__, len(rows),
                len(cells), where)
        raise
    bar.close()
    log.info("sweep: done, %d cells (%d runs) in %.3g s", len(todo), len(todo) * spec.runs, bar.elapsed())


def _warn_diverged(cells: list[Cell], rows: dict[int, dict[str, Any]]) -> None:
    bad = [i for i in range(len(cells)) if rows[i]["diverged"]]
    if bad:
        names = ", ".join(f"{cells[i].design!r} at v = {cells[i].v:g} ({rows[i]['diverged']} of {rows[i]['runs']})"
                          for i in bad[:5])
        more = f" and {len(bad) - 5} more" if len(bad) > 5 else ""
        warn_user(f"runs diverged in {len(bad)} of {len(cells)} sweep cells: {names}{more}; their statistics "
                      "exclude those runs (NaN where fewer than two are left; see the `diverged` column)",
                      SimulationWarning)


def _warn_no_interval(cells: list[Cell], rows: dict[int, dict[str, Any]]) -> None:
    """One warning naming the cells of fewer than two runs, none diverged (the diverged-runs warning names
    the others): NaN in the interval."""
    bad = [i for i in range(len(cells)) if rows[i]["runs"] < 2 and not rows[i]["diverged"]]
    if bad:
        names = ", ".join(f"{cells[i].design!r} at v = {cells[i].v:g}" for i in bad[:5])
        more = f" and {len(bad) - 5} more" if len(bad) > 5 else ""
        warn_user(f"fewer than two runs that did not diverge in {len(bad)} of {len(cells)} sweep cells: "
                      f"{names}{more}; energy_ci_low and energy_ci_high are NaN there (and energy_mean where no "
                      "run is left); use runs >= 2", SimulationWarning)


def _warn_unstable(cells: list[Cell], rows: dict[int, dict[str, Any]]) -> None:
    """One warning naming the cells whose loop is unstable or marginal (the ``verdict`` column) and whose
    runs did not diverge (those the diverged-runs warning names already)."""
    bad = [i for i in range(len(cells)) if rows[i]["verdict"] != "stable" and not rows[i]["diverged"]]
    if bad:
        names = ", ".join(f"{cells[i].design!r} at v = {cells[i].v:g} ({rows[i]['verdict']})" for i in bad[:5])
        more = f" and {len(bad) - 5} more" if len(bad) > 5 else ""
        warn_user(f"the closed loop is not stable in {len(bad)} of {len(cells)} sweep cells: {names}{more} "
                      "(see the `verdict` column)", SimulationWarning)
