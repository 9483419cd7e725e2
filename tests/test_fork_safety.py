"""The core works in processes forked after it ran in parallel (``multiprocessing`` with ``fork``).

rayon's global pool does not survive ``fork``: its threads stay behind in the parent, and work a
child sends to it waits forever. A forked process therefore gets a pool of its own. Each check runs
the parallel paths (engine batch, noise, pole sweep, flutter scan) in the parent first, so that the
global pool exists when the child is forked, then in a child and a grandchild, and compares the
results with the parent's bit for bit.
"""

from __future__ import annotations

import multiprocessing as mp
import sys

import numpy as np
import pytest

import wingrs
from wingrs.simulate import generate_noise

pytestmark = pytest.mark.skipif(
    sys.platform == "win32" or "fork" not in mp.get_all_start_methods(), reason="needs the fork start method")

TIMEOUT = 120.0  # seconds; a hang is the failure this guards against


def _work(_: object = None) -> dict[str, np.ndarray]:
    wing = wingrs.thesis.wing()
    ss = wing.state_space(30.0)
    summary = wingrs.simulate_summary(ss, t_end=1.0, dt=1e-3, runs=64,
                                      noise=wingrs.WhiteNoise(std=[1.0, 0.5], hold=0.01), seed=7)
    return {
        "energy": summary.energy,
        "noise": generate_noise([1.0, 2.0], t_end=0.5, dt=1e-3, runs=32, seed=3),
        "poles": wing.pole_sweep(np.linspace(0.0, 80.0, 257)).poles,
        "flutter": np.array([wing.flutter_speed().speed]),
    }


def _grandchild(queue: mp.Queue) -> None:
    ctx = mp.get_context("fork")
    inner: mp.Queue = ctx.Queue()
    p = ctx.Process(target=lambda: inner.put(_work()))
    p.start()
    try:
        queue.put(("ok", _work(), inner.get(timeout=TIMEOUT)))
    except Exception as exc:  # reported to the test in the parent
        queue.put(("error", repr(exc), None))
    p.join(TIMEOUT)


def _same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert a.keys() == b.keys()
    for key in a:
        assert np.array_equal(a[key], b[key]), key


def test_forked_pool_worker_runs_and_matches_the_parent():
    parent = _work()
    with mp.get_context("fork").Pool(2) as pool:
        children = pool.map_async(_work, range(2)).get(timeout=TIMEOUT)
    for child in children:
        _same(child, parent)


def test_a_process_forked_from_a_forked_process_runs_too():
    parent = _work()
    ctx = mp.get_context("fork")
    queue: mp.Queue = ctx.Queue()
    p = ctx.Process(target=_grandchild, args=(queue,))
    p.start()
    status, child, grandchild = queue.get(timeout=2 * TIMEOUT)
    p.join(TIMEOUT)
    assert status == "ok", child
    _same(child, parent)
    _same(grandchild, parent)
