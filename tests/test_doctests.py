"""The examples in the docstrings run and print what they say."""

from __future__ import annotations

import doctest
import importlib

import numpy as np
import pytest


@pytest.mark.parametrize("name", ["wingrs.model", "wingrs.poly", "wingrs.lti", "wingrs.simulate.engine",
                                  "wingrs.models.section", "wingrs.models.nlevp", "wingrs.aero.functions",
                                  "wingrs.aero.rfa", "wingrs.aero.pk", "wingrs.aero.gust", "wingrs.verdict",
                                  "wingrs.loop.system", "wingrs.loop.actuator", "wingrs.loop.sensor",
                                  "wingrs.loop.digital",
                                  "wingrs.aero.atmosphere", "wingrs.models.goland"])
def test_docstring_examples(name):
    mod = importlib.import_module(name)
    with np.printoptions(legacy=False):
        res = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 0 and res.failed == 0
