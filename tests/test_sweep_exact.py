"""Sweep statistics are exact sums, so a sweep's table does not depend on how its runs are chunked.

Expected values come from an independent exact computation: Python's ``fractions.Fraction`` (every
float is a rational), rounded once to the nearest float.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

import wingrs
from wingrs.sweep._exact import ExactMoments

WING = wingrs.thesis.wing()
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    NA = wingrs.design.nyquist_design(model=WING, gains=0.1)


def _reference(x: np.ndarray) -> tuple[float, float]:
    fr = [Fraction(float(v)) for v in x]
    n = len(fr)
    s = sum(fr)
    var = (n * sum(f * f for f in fr) - s * s) / (n * (n - 1))
    return float(s / n), math.sqrt(float(var))


def _awkward(seed: int, n: int = 20000) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.concatenate([rng.lognormal(0, 3, n), -rng.lognormal(0, 30, 64),
                        [5e-324, 1e-310, 0.0, -0.0, 1e150, 1.7e150, -1e150, 2.0**-1022]])
    rng.shuffle(x)
    return x


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mean_and_std_are_the_exact_values_rounded_once(seed):
    x = _awkward(seed)
    m = ExactMoments.of(x, squares=True)
    mean, std = _reference(x)
    assert m.mean() == mean
    assert m.std() == std
    assert m.count == x.size


@pytest.mark.parametrize("seed", [3, 4])
def test_any_split_in_any_order_gives_the_same_moments(seed):
    x = _awkward(seed, 40000)  # more than one internal block
    whole = ExactMoments.of(x, squares=True)
    rng = np.random.default_rng(seed)
    parts = np.split(x, np.sort(rng.choice(x.size, 9, replace=False)))
    order = rng.permutation(len(parts))
    merged = sum((ExactMoments.of(parts[i], squares=True) for i in order), ExactMoments(with_squares=True))
    assert merged == whole


def test_no_overflow_in_the_sum_of_large_values():
    x = np.array([1.7e308, 1.7e308, 1.6e308])
    assert ExactMoments.of(x).mean() == float(sum(map(Fraction, x.tolist())) / 3)
    with np.errstate(over="ignore"):
        assert np.isinf(np.mean(x))  # numpy's float sum overflows on the way


@pytest.mark.parametrize("values, mean", [([1.0, np.inf], np.inf), ([1.0, -np.inf], -np.inf),
                                          ([np.inf, -np.inf], np.nan), ([1.0, np.nan], np.nan)])
def test_non_finite_values_as_numpy(values, mean):
    m = ExactMoments.of(np.array(values), squares=True)
    with np.errstate(invalid="ignore"):
        assert np.array_equal([m.mean()], [np.mean(values)], equal_nan=True)
        assert np.array_equal([m.mean()], [mean], equal_nan=True)
    assert math.isnan(m.std())


def test_empty_and_single_values():
    assert math.isnan(ExactMoments.of(np.zeros(0)).mean())
    assert math.isnan(ExactMoments.of(np.array([2.0]), squares=True).std())
    with pytest.raises(ValueError, match="squares"):
        ExactMoments.of(np.array([1.0, 2.0])).std()


def test_sweep_table_is_identical_for_every_chunking_and_is_the_exact_mean():
    kw = dict(runs=41, t_end=0.3, seed=5)
    base = wingrs.sweep({"na": NA}, [0.0, 30.0], chunk_runs=41, **kw)
    for per in (1, 7, 40, 1000):
        pd.testing.assert_frame_equal(wingrs.sweep({"na": NA}, [0.0, 30.0], chunk_runs=per, **kw), base)
    # independent path: the engine's per-run energies, reduced with Fractions
    cl = NA.closed_loop(30.0)
    res = wingrs.simulate_summary(cl, t_end=0.3, dt=1e-3, runs=41, seed=5,
                                  energy=list(cl.u_labels), stats=list(cl.y_labels),
                                  noise=wingrs.WhiteNoise({d: 1.0 for d in cl.delta_labels}, hold=0.01))
    mean, std = _reference(res.energy)
    row = base.iloc[1]
    assert row["energy_mean"] == mean
    assert row["energy_ci_high"] == mean + 1.959963984540054 * std / math.sqrt(41)
    assert row["rms_y0"] == float(sum(map(Fraction, res.rms[:, 0].tolist())) / 41)


def test_one_run_gives_its_energy_as_mean_and_a_nan_interval_with_a_warning():
    # a single run has a mean (its own energy) but no sample standard deviation
    na = wingrs.thesis.cases.nyquist_array_design(model=wingrs.thesis.wing())
    with pytest.warns(wingrs.SimulationWarning, match="fewer than two runs .* energy_ci_low and energy_ci_high"):
        df = wingrs.sweep({"na": na}, [0.0], runs=1, t_end=0.1, seed=3)
    cl = na.closed_loop(0.0)
    res = wingrs.simulate_summary(cl, t_end=0.1, dt=1e-3, runs=1, seed=3, energy=list(cl.u_labels),
                                  noise=wingrs.WhiteNoise({d: 1.0 for d in cl.delta_labels}, hold=0.01))
    assert df["energy_mean"].iloc[0] == res.energy[0]
    assert math.isnan(df["energy_ci_low"].iloc[0]) and math.isnan(df["energy_ci_high"].iloc[0])


def test_force_columns_are_the_engine_statistics_of_the_forces():
    """rms_f / peak_f: the means over the runs of the engine's RMS and peak of f[i] (simulate_summary directly)."""
    from wingrs import WhiteNoise, simulate_summary

    df = wingrs.sweep({"na": NA}, [10.0], runs=30, t_end=0.4, seed=5)
    cl = NA.closed_loop(10.0)
    res = simulate_summary(cl.system, t_end=0.4, dt=1e-3, runs=30, seed=5, energy=cl.u_labels,
                           noise=WhiteNoise({d: 1.0 for d in cl.delta_labels}, hold=0.01), stats=["f[0]", "f[1]"])
    for i in range(2):
        assert df[f"rms_f{i}"][0] == pytest.approx(res.stat(f"f[{i}]").mean(), rel=1e-12)
        assert df[f"peak_f{i}"][0] == pytest.approx(res.stat(f"f[{i}]", "peak").mean(), rel=1e-12)
