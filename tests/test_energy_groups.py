"""Several energies from one batch (``energy_groups``): each equals, bit for bit, the energy and energy
trace of a batch that integrates that group alone, from the same runs."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import wingrs
from wingrs import InputError, Step, WhiteNoise, simulate_summary


def _random_system(seed: int, n: int, p: int, q: int, feedthrough: bool) -> wingrs.StateSpace:
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n)) / np.sqrt(n) - 1.5 * np.eye(n)
    D = rng.normal(size=(q, p)) if feedthrough else np.zeros((q, p))
    return wingrs.StateSpace(A, rng.normal(size=(n, p)), rng.normal(size=(q, n)), D)


CASES = [
    ("thesis loop", lambda: wingrs.thesis.cases.chapter5_design(model=wingrs.thesis.wing()).closed_loop(
        0.0, reduced=True), None),
    ("16 states, D = 0", lambda: _random_system(1, 16, 2, 5, False), None),
    ("6 states, D != 0, rectangle", lambda: _random_system(2, 6, 3, 4, True), "rectangle"),
]


@pytest.mark.parametrize("name, make, rule", CASES, ids=[c[0] for c in CASES])
def test_each_group_equals_a_batch_of_that_group_alone(name, make, rule):
    sys = make()
    ss = sys.system if hasattr(sys, "system") else sys
    outs = ss.outputs
    p = len(ss.inputs)
    kw = dict(t_end=2.0, dt=1e-3, runs=37, noise=WhiteNoise(std=[0.5] * p, hold=0.004), seed=11,
              energy_interval=0.1, rule=rule or "trapezoid", steps=[Step(0, 0.3)], unstable="allow")
    main, extra = [outs[0]], {"second": outs[1:3], "overlap": [outs[0], outs[-1]], "all": list(outs)}
    res = simulate_summary(sys, energy=main, stats=outs[:2], energy_groups=extra, **kw)
    alone = simulate_summary(sys, energy=main, stats=outs[:2], **kw)
    assert np.array_equal(res.energy, alone.energy)
    assert np.array_equal(res.energy_trace, alone.energy_trace)
    assert np.array_equal(res.rms, alone.rms) and np.array_equal(res.peak, alone.peak)
    for gname, gouts in extra.items():
        ref = simulate_summary(sys, energy=gouts, stats=outs[:2], **kw)
        got = res.group(gname)
        assert np.array_equal(got.energy, ref.energy), gname
        assert np.array_equal(got.energy_trace, ref.energy_trace), gname
        assert got.energy_labels == list(gouts)
        assert got == ref  # the same result in every field
        assert got.energy.flags.c_contiguous and got.energy_trace.flags.c_contiguous


def test_groups_survive_pickling_and_compare():
    sys = _random_system(3, 4, 1, 3, False)
    kw = dict(t_end=0.5, dt=1e-3, runs=9, noise=WhiteNoise(std=[1.0], hold=0.01), seed=2,
              energy=[0], energy_groups={"b": [1, 2]})
    a = simulate_summary(sys, **kw)
    assert pickle.loads(pickle.dumps(a)) == a
    assert a == simulate_summary(sys, **kw)
    assert a != simulate_summary(sys, **{**kw, "energy_groups": {"b": [2]}})
    assert a.group("b").energy_time.shape == (0,)


@pytest.mark.parametrize("groups, match", [
    ([("a", [0])], "`energy_groups` must be a mapping"),
    ({"": [0]}, "names must be non-empty strings"),
    ({3: [0]}, "names must be non-empty strings"),
    ({"a": []}, r"`energy_groups\['a'\]` names no output"),
    ({"a": ["nope"]}, r"energy_groups\['a'\]"),
    ({"a": [7]}, r"energy_groups\['a'\]"),
    ({"a": [float("nan")]}, r"`energy_groups\['a'\]`: an output is an index or a name; got nan"),
])
def test_bad_groups_are_refused_naming_the_argument(groups, match):
    sys = _random_system(4, 3, 1, 2, False)
    with pytest.raises(InputError, match=match):
        simulate_summary(sys, t_end=0.1, dt=1e-3, runs=2, energy=[0], energy_groups=groups)


def test_unknown_group_name():
    sys = _random_system(5, 3, 1, 2, False)
    res = simulate_summary(sys, t_end=0.1, dt=1e-3, runs=2, energy=[0], energy_groups={"b": [1]})
    with pytest.raises(InputError, match="no energy group named 'c'; available: \\['b'\\]"):
        res.group("c")
