"""BLAS threads for work on small matrices.

Holds :func:`one_blas_thread`. The design and report computations solve thousands of small
problems (tens of states): Riccati equations, eigenvalues, triangular solves. A multi-threaded
OpenBLAS hands each of them to its threads and waits for them, which costs more than it saves:
on a 2-core machine a 20 x 20 triangular solve took 0.04 ms on one thread and 0.5 ms on two,
and a 10-state Riccati solve 1.9 ms against 16 ms. The engine's own threads are not affected.
"""

from __future__ import annotations

from typing import Any

__all__ = ["one_blas_thread"]


def one_blas_thread() -> Any:
    """A context manager that runs BLAS (numpy's and scipy's) on one thread, restoring the setting after.

    Returns
    -------
    threadpoolctl.threadpool_limits
    """
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")
