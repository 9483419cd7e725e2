"""Closed-loop state matrices against speed (wingrs.analysis.state_matrices).

Expected values: the closed loop built directly at each speed (the design's own ``closed_loop``).
"""

import warnings

import numpy as np
import pytest

from wingrs.analysis import state_matrices
from wingrs.thesis.cases import thesis_cases


@pytest.fixture(scope="module")
def ch5():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return thesis_cases().ch5


def test_full_plant_loop_is_quadratic_in_speed(ch5):
    build = lambda v: ch5.closed_loop(v, reduced=False)  # noqa: E731
    fast = state_matrices(build, 150.0)
    for v in (3.7, 61.0, 149.9, 180.0):  # inside the nodes and beyond them
        exact = build(v).system.A
        assert np.max(np.abs(fast(v) - exact)) <= 1e-12 * np.max(np.abs(exact))


def test_reduced_plant_loop_is_built_at_every_speed(ch5):
    build = lambda v: ch5.closed_loop(v, reduced=True)  # noqa: E731
    fast = state_matrices(build, 150.0)  # the reduced realisation is not polynomial in v: the check refuses it
    for v in (10.0, 97.0):
        np.testing.assert_array_equal(fast(v), build(v).system.A)
