"""The program value: validation with messages, the plain-data form, and the programs the assembler writes."""

from __future__ import annotations

import pickle

import loop_reference as ref
import numpy as np
import pytest

import wingrs
from wingrs import InputError
from wingrs.loop import Saturation, TransportDelay, assemble
from wingrs.loop import program as P


def test_op_codes_are_the_documented_table():
    # the reference interprets the plain-data form with its own copy of the table
    want = {P.Read: ref.READ, P.Copy: ref.COPY, P.Sub: ref.SUB, P.Saturate: ref.SATURATE, P.RateLimit: ref.RATE_LIMIT,
            P.DeadZone: ref.DEAD_ZONE, P.Backlash: ref.BACKLASH, P.Quantize: ref.QUANTIZE, P.Delay: ref.DELAY,
            P.Discrete: ref.DISCRETE, P.Gain: ref.GAIN}
    assert want == P.OP_CODES


def small(**kw):
    base = {"ops": (P.Read(0, 0), P.Saturate(0, -1.0, 1.0, 0)), "n_regs": 1, "n_mem": 0, "hold_regs": (0,),
            "reads": (P.ReadRow(3, ()),), "records": ("s",)}
    base.update(kw)
    return P.Program(**base)


def test_a_valid_program_and_its_plain_data():
    p = small(ops=(P.Read(0, 0), P.Copy(1, 0), P.RateLimit(1, 0, -0.1, 0.2, 0), P.Delay(1, 1, 3), P.Sub(2, 1, 0),
                   P.Gain(2, 2, 0.5), P.Quantize(2, 0.01), P.Backlash(2, 5, 0.1, 1), P.DeadZone(2, -0.2, 0.3, 2)),
              n_regs=3, n_mem=6, hold_regs=(2,), reads=(P.ReadRow(4, ((0, 0.5),)),), records=("a", "b", "c"),
              memory_init=np.array([0.3, 0, 0, 0, 0, 0]))
    a = p.to_arrays()
    assert a["op_code"].tolist() == [0, 1, 4, 8, 2, 10, 7, 6, 5]
    assert a["op_int"][2].tolist() == [1, 0, 0, -1] and a["op_int"][3].tolist() == [1, 1, 3, -1]
    assert a["op_real"][2].tolist() == [-0.1, 0.2]
    assert np.isnan(a["op_real"][7, 1]) and a["op_real"][7, 0] == 0.1
    assert a["read_row"].tolist() == [4] and a["read_dh_start"].tolist() == [0, 1]
    assert a["read_dh_index"].tolist() == [0] and a["read_dh_value"].tolist() == [0.5]
    assert a["memory_init"].tolist() == [0.3, 0, 0, 0, 0, 0] and a["records"] == ["a", "b", "c"]
    assert pickle.loads(pickle.dumps(p)) == p
    assert "RateLimit(reg=1, mem=0" in p.describe()


@pytest.mark.parametrize("kw, match", [
    ({"ops": (P.Read(0, 1),)}, "op 0 \\(Read\\).i = 1"),
    ({"ops": (P.Read(0, 0), P.Saturate(2, -1.0, 1.0, 0))}, "reg = 2"),
    ({"ops": (P.Read(0, 0), P.Saturate(0, 1.0, -1.0, 0))}, "lo = 1.0 must be below hi"),
    ({"ops": (P.Read(0, 0), P.Saturate(0, -np.inf, 1.0, 0))}, "finite"),
    ({"ops": (P.Read(0, 0),)}, "records \\['s'\\] are written by no op"),
    ({"ops": (P.Read(0, 0), P.Saturate(0, -1.0, 1.0, 0), P.Saturate(0, -2.0, 2.0, 0))}, "more than one op"),
    ({"ops": (P.RateLimit(0, 0, -1.0, 1.0, 0),), "n_mem": 1, "memory_init": np.zeros(1)}, None),
    ({"ops": (P.RateLimit(0, 0, 1.0, 2.0, 0),), "n_mem": 1}, "down < 0 < up"),
    ({"ops": (P.RateLimit(0, 0, -1.0, 1.0, 0), P.Delay(0, 0, 2)), "n_mem": 3}, "share memory"),
    ({"ops": (P.Delay(0, 0, 2), P.Saturate(0, -1.0, 1.0, 0)), "n_mem": 2}, "outside 0..1"),
    ({"hold_regs": (0, 0)}, "share a register"),
    ({"reads": (P.ReadRow(3, ((1, 2.0),)),)}, "dh hold index"),
    ({"reads": (P.ReadRow(3, ((0, 0.0),)),)}, "zero entry"),
    ({"n_regs": -1}, "n_regs = -1"),
    ({"ops": ("Read",)}, "not a program op"),
])
def test_invalid_programs_are_refused_saying_what(kw, match):
    if match is None:
        small(**kw)
        return
    with pytest.raises(InputError, match=match):
        small(**kw)


def test_discrete_blocks_are_checked():
    blk = P.DiscreteBlock(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), 5, 1, 0, 2, (0,), (1,))
    P.Program((P.Discrete(0),), 2, 4, (1,), (), (blk,), (), np.zeros(4))
    with pytest.raises(InputError, match="Bd must have shape \\(2, 1\\)"):
        bad = P.DiscreteBlock(np.eye(2), np.ones((2, 2)), np.ones((1, 2)), np.zeros((1, 1)), 5, 0, 0, -1, (0,), (1,))
        P.Program((P.Discrete(0),), 2, 2, (1,), (), (bad,), (), np.zeros(2))
    with pytest.raises(InputError, match="exactly one Discrete op"):
        P.Program((), 2, 4, (1,), (), (blk,), (), np.zeros(4))
    with pytest.raises(InputError, match="period = 0"):
        bad = P.DiscreteBlock(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), 0, 0, 0, -1, (0,), (1,))
        P.Program((P.Discrete(0),), 2, 2, (1,), (), (bad,), (), np.zeros(2))


def test_an_assembled_program_reads_its_rows_with_their_feedthrough():
    # an accelerometer (feedthrough from the force) read by a correction on the measurement: its row's D_h is listed
    wing = wingrs.WingModel([[2.0]], [[0.3]], [[50.0]])
    from wingrs.loop import Sensor

    K = wingrs.StaticController(np.zeros((1, 0)), [[0.1]], [])
    loop = assemble(wing, 0.0, controller=K, sensors=[Sensor.accelerometer([1.0], name="acc", filter=(2, 30.0))],
                    elements={"f[0]": Saturation(1.0), "acc": TransportDelay(0.002)}, dt=1e-3)
    prog = loop.program
    F = loop.system
    Dh = F.D[:, loop.n_w:]
    for rd in prog.reads:
        assert rd.dh == tuple((int(j), float(Dh[rd.row, j])) for j in np.flatnonzero(Dh[rd.row]))
    # h[0]: the saturation's correction on f[0]; h[1]: the delayed accelerometer into the controller, u = -0.1 h[1]
    f0, u0 = F.outputs.index("f[0]"), F.outputs.index("u[0]")
    assert Dh[f0].tolist() == [1.0, -0.1] and Dh[u0].tolist() == [0.0, -0.1]
    # so the delay runs first, then the saturation reads u[0] with the delay's new output
    names = [type(op).__name__ for op in prog.ops]
    assert names.index("Delay") < names.index("Saturate")
    assert prog.reads[1].dh == ((1, -0.1),)
