"""The root locus computes every gain's roots in one eigenvalue call: the same bits as np.roots per gain."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

rl = importlib.import_module("wingrs.design.least_effort.root_locus")


def _cases():
    rng = np.random.default_rng(7)
    for deg in (1, 2, 4, 6, 9):
        yield rng.normal(size=deg + 1), float(rng.normal() * 4)
    yield np.array([1.0, 0.4, 4.0]), 0.0          # the zero at the origin: b0 s, no trailing constant
    yield np.array([1.0, 2.0, 0.0]), 0.0          # a trailing zero for every gain: np.roots' own path
    yield np.poly([-1.0, -2.0, -3.0]), 2.5        # real roots only (np.roots returns a real array)


@pytest.mark.parametrize("den, x", list(_cases()))
def test_batched_roots_equal_np_roots_per_gain(den, x):
    gains = np.concatenate([[0.0], np.logspace(-4, 3, 57)])
    got = rl._roots_of_all(den, x, gains)
    for g, r in zip(gains, got, strict=True):
        ref = np.roots(rl.char_poly(den, x, g))
        assert r.dtype == ref.dtype
        assert np.array_equal(r, ref), g


def test_track_rows_are_the_roots_starting_at_the_open_loop_poles():
    den = np.array([1.0, 0.4, 4.0])
    gains = np.logspace(-3, 1, 400)
    roots = rl._track(den, 1.0, gains)
    for g, row in zip(gains, roots, strict=True):
        assert np.allclose(np.sort_complex(row), np.sort_complex(np.roots(rl.char_poly(den, 1.0, g))), atol=1e-12)
    # the branch that starts at the upper open-loop pole stays in the upper half plane until it meets the axis
    assert np.allclose(roots[0], np.roots(den), atol=1e-2)
    assert roots[0, 0].imag > 0 and np.all(roots[:100, 0].imag > 0)
