"""The two ways to run a sweep's chunks: in this process, or as tasks on a ``dask.distributed`` cluster.

Both call ``on_chunk(runs)`` after every chunk and ``on_cell(index, stats)`` when the last chunk of
a cell is in; a cell's chunks may finish in any order (their exact moments add up the same).
Locally every chunk runs on all engine threads and Ctrl-C stops the engine within its polling
interval. On Dask at most ``window`` tasks are in flight (more are submitted as they finish), each
with ``retries``; a worker that dies has its tasks rerun elsewhere by the scheduler; on any
exception or Ctrl-C the tasks not yet finished are cancelled before it propagates.

Holds: :func:`run_local`, :func:`run_dask`, :func:`dask_client`.
"""

from __future__ import annotations

import contextlib
import uuid
from collections.abc import Callable
from typing import Any

from ..errors import InputError
from ._cells import Cell, ChunkStats, SweepSpec, chunks, run_chunk

OnChunk = Callable[[int], None]
OnCell = Callable[[int, ChunkStats], None]


def run_local(cells: list[Cell], todo: list[int], spec: SweepSpec, per: int, threads: int | None,
              on_chunk: OnChunk, on_cell: OnCell) -> None:
    """Every chunk of every cell in ``todo``, one after another, in this process."""
    for ci in todo:
        acc: ChunkStats | None = None
        for first, n in chunks(spec.runs, per):
            st = run_chunk(cells[ci].task, spec, first, n, threads)
            acc = st if acc is None else acc + st
            on_chunk(n)
        assert acc is not None
        on_cell(ci, acc)


def dask_client(client: Any) -> Any:
    """The client to use: ``client`` checked, or the current one."""
    try:
        from distributed import Client, get_client
    except ImportError:  # pragma: no cover - exercised only without dask installed
        raise InputError("backend='dask' needs dask.distributed: pip install 'wingrs[dask]'") from None
    if client is None:
        try:
            return get_client()
        except ValueError:
            raise InputError("backend='dask' needs a cluster: pass `client=` (a dask.distributed.Client) or "
                             "create a Client first") from None
    if not isinstance(client, Client):
        raise InputError(f"`client` must be a dask.distributed.Client; got {type(client).__name__}")
    return client


def run_dask(cells: list[Cell], todo: list[int], spec: SweepSpec, per: int, threads: int | None, client: Any,
             retries: int, on_chunk: OnChunk, on_cell: OnCell) -> None:
    """Every chunk of every cell in ``todo`` as a task on ``client``'s cluster."""
    from distributed import as_completed

    tag = uuid.uuid4().hex[:8]
    jobs = iter([(ci, first, n) for ci in todo for first, n in chunks(spec.runs, per)])
    left = {ci: sum(1 for _ in chunks(spec.runs, per)) for ci in todo}
    window = max(256, 4 * sum(client.nthreads().values()))
    acc: dict[int, ChunkStats] = {}
    pending: dict[str, tuple[Any, int, int]] = {}
    done = as_completed()

    def submit() -> None:
        job = next(jobs, None)
        if job is not None:
            ci, first, n = job
            fut = client.submit(run_chunk, cells[ci].task, spec, first, n, threads, pure=False, retries=retries,
                                key=f"wingrs-sweep-{tag}-{ci}-{first}")
            pending[fut.key] = (fut, ci, n)
            done.add(fut)

    try:
        for _ in range(window):
            submit()
        for fut in done:
            _, ci, n = pending.pop(fut.key)
            st = fut.result()
            fut.release()
            acc[ci] = st if ci not in acc else acc[ci] + st
            on_chunk(n)
            left[ci] -= 1
            if left[ci] == 0:
                on_cell(ci, acc.pop(ci))
            submit()
    finally:
        if pending:
            with contextlib.suppress(Exception):  # a broken connection must not hide the exception that got here
                client.cancel([f for f, _, _ in pending.values()])
