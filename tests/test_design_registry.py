"""The registry of design methods: one entry per method, checked when it is registered."""

from __future__ import annotations

import pytest

import wingrs
from wingrs.cli._args import KIND_TYPES
from wingrs.design.registry import (
    METHODS,
    OPTION_KINDS,
    DesignMethod,
    MethodOption,
    design_method,
    register_method,
    unregister_method,
)


def _build(model, v, choices, built):
    raise AssertionError("not built here")


def test_the_methods_of_wingrs_are_registered_in_order():
    assert list(METHODS) == ["least-effort", "nyquist-array", "lqg", "static"]
    assert [m.label for m in METHODS.values()] == ["least effort", "Nyquist array", "LQG", "static gains"]
    assert [m.name for m in METHODS.values() if m.report is not None] == ["least-effort", "nyquist-array", "lqg"]
    assert design_method("lqg").option("q").flag == "--lqg-q"


def test_every_option_kind_has_a_command_line_type():
    assert set(KIND_TYPES) == set(OPTION_KINDS)


def test_a_registration_is_checked():
    with pytest.raises(wingrs.InputError, match="registered already"):
        register_method(DesignMethod("lqg", "LQG again", "", _build))
    clash = DesignMethod("clash", "clash", "", _build, (MethodOption("--x", "y", "number", "another x"),))
    with pytest.raises(wingrs.InputError, match="--x is declared by another method with another meaning"):
        register_method(clash)
    twice = DesignMethod("twice", "twice", "", _build, (MethodOption("--other-x", "x", "number", "x again"),))
    with pytest.raises(wingrs.InputError, match="keyword 'x' is set by --x elsewhere"):
        register_method(twice)
    with pytest.raises(wingrs.InputError, match="`kind` must be one of"):
        MethodOption("--y", "y", "text", "a string")
    with pytest.raises(wingrs.InputError, match="`values` must be"):
        MethodOption("--y", "y", "number", "y", values="n")
    with pytest.raises(wingrs.InputError, match="a flag '--name'"):
        MethodOption("y", "y", "number", "y")
    with pytest.raises(wingrs.InputError,
                       match="unknown design method 'pid' \\(one of least-effort, nyquist-array, lqg, static\\)"):
        design_method("pid")
    assert list(METHODS) == ["least-effort", "nyquist-array", "lqg", "static"]


def test_a_method_comes_and_goes():
    m = register_method(DesignMethod("later", "later", "one line", _build, (MethodOption("--later-k", "k",
                                                                                         "count", "k"),)))
    try:
        assert METHODS["later"] is m
    finally:
        assert unregister_method("later") is m
    assert "later" not in METHODS
    with pytest.raises(TypeError):
        METHODS["x"] = m  # read-only: register_method is the way in
