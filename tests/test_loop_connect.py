"""The loop package's interconnection algebra against python-control's ``interconnect`` and ``feedback``."""

from __future__ import annotations

import control
import numpy as np
import pytest

from wingrs import InputError, StateSpace
from wingrs.loop.connect import Diagram


def random_block(n: int, p: int, q: int, seed: int, feedthrough: bool = True, prefix: str = "x") -> StateSpace:
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(n, n))
    A = M - (np.max(np.linalg.eigvals(M).real) + 1.0) * np.eye(n) if n else np.zeros((0, 0))
    D = 0.3 * rng.normal(size=(q, p)) if feedthrough else np.zeros((q, p))
    return StateSpace(A, rng.normal(size=(n, p)), rng.normal(size=(q, n)), D, inputs=[f"u[{i}]" for i in range(p)],
                      outputs=[f"y[{i}]" for i in range(q)], states=[f"{prefix}[{i}]" for i in range(n)])


def ct(ss: StateSpace, name: str):
    return control.ss(ss.A, ss.B, ss.C, ss.D, inputs=ss.inputs, outputs=ss.outputs, name=name)


def close(a, b, tol=1e-12):
    scale = max(1.0, float(np.max(np.abs(b), initial=0.0)))
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b)), initial=0.0)) <= tol * scale


@pytest.mark.filterwarnings("ignore:multiple connections given:UserWarning")  # "mix" sums P.y[1] twice
@pytest.mark.parametrize("seed", range(5))
def test_a_loop_equals_python_control_interconnect(seed):
    # plant P (2 in, 2 out, strictly proper) and controller K (3 in: r and the two outputs of P; 2 out, D != 0);
    # python-control's interconnect refuses algebraic loops, which the next test checks against feedback
    P = random_block(4, 2, 2, seed, feedthrough=False, prefix="p")
    K = random_block(2, 3, 2, 100 + seed, prefix="k")
    dg = Diagram()
    dg.add("P", P)
    dg.add("K", K)
    for i in range(2):
        dg.connect(("P", f"u[{i}]"), ("K", f"y[{i}]"))
        dg.connect(("K", f"u[{i + 1}]"), ("P", f"y[{i}]"), gain=-1.0)
    dg.input("r", [("K", "u[0]")])
    dg.input("d", [("P", "u[1]")], gain=0.5)
    dg.output("y0", [("out", "P", "y[0]", 1.0)])
    dg.output("mix", [("out", "P", "y[1]", 2.0), ("in", "P", "u[0]", -1.0), ("ext", "", "r", 3.0)])
    got = dg.system()
    sys = control.interconnect(
        [ct(P, "P"), ct(K, "K")],
        connections=[["P.u[0]", "K.y[0]"], ["P.u[1]", "K.y[1]"], ["K.u[1]", "-P.y[0]"], ["K.u[2]", "-P.y[1]"]],
        inplist=[["K.u[0]"], ["P.u[1]"]], outlist=[["P.y[0]"], ["P.y[1]", "P.y[1]", "-P.u[0]"]],
        inputs=["r", "d"], outputs=["y0", "mix"])
    # python-control scales the input d by 1 and the output sums with unit gains: apply ours to its columns/rows
    Dpc = np.asarray(sys.D).copy()
    Bpc = np.asarray(sys.B).copy()
    Bpc[:, 1] *= 0.5
    Dpc[:, 1] *= 0.5
    Cpc = np.asarray(sys.C).copy()
    Dpc[1] += 3.0 * np.array([1.0, 0.0])  # the 3 r feedthrough of "mix"
    assert close(got.A, sys.A) and close(got.B, Bpc) and close(got.C, Cpc) and close(got.D, Dpc)
    assert got.states == [f"p[{i}]" for i in range(4)] + [f"k[{i}]" for i in range(2)]


@pytest.mark.parametrize("seed", range(3))
def test_an_algebraic_loop_equals_control_feedback(seed):
    # both blocks with feedthrough: y = G(r - H y) closes through (I + D_G D_H)^-1, one linear solve
    G = random_block(3, 2, 2, seed)
    H = random_block(2, 2, 2, 50 + seed, prefix="h")
    dg = Diagram()
    dg.add("G", G)
    dg.add("H", H)
    for i in range(2):
        dg.input(f"r[{i}]", [("G", f"u[{i}]")])
        dg.connect(("G", f"u[{i}]"), ("H", f"y[{i}]"), gain=-1.0)
        dg.connect(("H", f"u[{i}]"), ("G", f"y[{i}]"))
    for i in range(2):
        dg.output(f"y[{i}]", [("out", "G", f"y[{i}]", 1.0)])
    got = dg.system()
    ref = control.feedback(ct(G, "G"), ct(H, "H"), sign=-1)
    s = np.array([0.3j, 1.0 + 2.0j, 7.5j])
    assert close(got(s), np.moveaxis(ref(s), -1, 0), 1e-10)
    assert np.allclose(np.sort_complex(got.poles()), np.sort_complex(ref.poles()), rtol=1e-9)


def test_an_ill_posed_algebraic_loop_is_refused():
    one = StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[1.0]], inputs=["u"], outputs=["y"])
    dg = Diagram()
    dg.add("a", one)
    dg.connect(("a", "u"), ("a", "y"))
    dg.input("r", [("a", "u")])
    dg.output("y", [("out", "a", "y", 1.0)])
    with pytest.raises(InputError, match="ill-posed"):
        dg.system()


def test_unknown_blocks_and_signals_are_refused_naming_them():
    dg = Diagram()
    dg.add("P", random_block(1, 1, 1, 0))
    dg.connect(("P", "u[0]"), ("Q", "y[0]"))
    with pytest.raises(InputError, match="no block named 'Q'"):
        dg.system()
    dg = Diagram()
    dg.add("P", random_block(1, 1, 1, 0))
    dg.connect(("P", "u[7]"), ("P", "y[0]"))
    with pytest.raises(InputError, match="no input 'u\\[7\\]'"):
        dg.system()
    with pytest.raises(InputError, match="two blocks"):
        dg.add("P", random_block(1, 1, 1, 0))
