"""ForkedCall: a function computed in a forked process returns its value, raises its exception and
re-raises its warnings into the caller's record, in order, as if it had run in the caller."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from wingrs.errors import DesignError, SimulationWarning
from wingrs.report.thesis._forked import ForkedCall, can_fork

BOTH = [True, False] if can_fork() else [False]


def _warns_and_returns(n):
    warnings.warn("first", SimulationWarning, stacklevel=1)
    np.log(np.zeros(1))  # a numpy RuntimeWarning
    warnings.warn(f"third {n}", UserWarning, stacklevel=1)
    return {"n": n, "array": np.arange(n, dtype=float)}


def _raises():
    warnings.warn("before the error", UserWarning, stacklevel=1)
    raise DesignError("no design for `x` = 3")


def _unpicklable():
    return lambda: None


@pytest.mark.parametrize("fork", BOTH)
def test_value_and_warnings_in_order(fork):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        call = ForkedCall(_warns_and_returns, 5, fork=fork)
        value = call.get()
    assert value["n"] == 5 and np.array_equal(value["array"], np.arange(5.0))
    assert [(w.category, str(w.message).split(" ")[0]) for w in caught] == [
        (SimulationWarning, "first"), (RuntimeWarning, "divide"), (UserWarning, "third")]
    assert str(caught[2].message) == "third 5"


@pytest.mark.parametrize("fork", BOTH)
def test_exception_is_raised_by_get_with_the_warnings_before_it(fork):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        call = ForkedCall(_raises, fork=fork)
        with pytest.raises(DesignError, match="`x` = 3"):
            call.get()
    assert [str(w.message) for w in caught] == ["before the error"]


@pytest.mark.skipif(not can_fork(), reason="needs fork")
def test_a_result_that_cannot_be_sent_back_is_an_error_not_a_hang():
    with pytest.raises(RuntimeError, match="cannot be sent back"):
        ForkedCall(_unpicklable).get()


@pytest.mark.skipif(not can_fork(), reason="needs fork")
def test_the_forked_process_sees_the_callers_memory_at_the_call():
    state = {"x": 1}
    call = ForkedCall(lambda: state["x"])
    state["x"] = 2  # changed after the fork: the child does not see it
    assert call.get() == 1


def _dies():
    import os

    os._exit(3)


@pytest.mark.skipif(not can_fork(), reason="needs fork")
def test_a_process_that_dies_is_reported_with_its_exit_code():
    with pytest.raises(RuntimeError, match=r"_dies ended without a result \(exit code 3\)"):
        ForkedCall(_dies).get()


def _slow():
    import time

    time.sleep(60)


@pytest.mark.skipif(not can_fork(), reason="needs fork")
def test_close_stops_a_computation_still_running():
    import time

    call = ForkedCall(_slow)
    proc = call._proc
    t = time.perf_counter()
    call.close()
    assert time.perf_counter() - t < 10 and not proc.is_alive()
    call.close()  # twice is harmless


@pytest.mark.skipif(not can_fork(), reason="needs fork")
def test_reproduce_leaves_no_process_behind_when_a_part_fails(tmp_path, monkeypatch):
    import multiprocessing as mp

    import wingrs.report.thesis.build as build

    def fail(*args, **kwargs):
        raise KeyboardInterrupt  # what Ctrl-C raises in the middle of the run

    monkeypatch.setattr(build, "compute_beyond", fail)
    with pytest.raises(KeyboardInterrupt):
        build.reproduce(tmp_path / "r", runs=8, progress=False, workers=2)
    assert mp.active_children() == []
