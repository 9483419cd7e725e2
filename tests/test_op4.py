"""NASTRAN OUTPUT4 files: a file written here by hand from the format's description (dense, sparse and
BIGMAT columns, real and complex, single and double precision, ASCII and big-endian binary) reads back
as the matrices it was written from; files written by wingrs round-trip exactly; damaged files are
refused naming the file and the matrix.
"""

from __future__ import annotations

import struct

import numpy as np
import pytest

from wingrs.errors import InputError
from wingrs.modal import read_op4, write_op4

# Written by hand: header 4I8 + A8 + format; column records ICOL IROW NW; values in the header's format.
# KD: 3 x 2 real double, dense, column 1 rows 1..3, column 2 from row 2 (NW counts 2 words a value).
# SP: 4 x 2 real single, sparse: column 1 strings at rows 1 (2 values) and 4 (1 value): IS = IROW + 65536 (L + 1).
# CX: 2 x 1 complex double, dense: NW = 4 words a value.
# BG: 3 x 1 real double, BIGMAT (NROW < 0): string header L + 1, IROW.
HAND = """\
       2       3       2       2KD      1P,3E23.16
       1       1       6
 1.0000000000000000E+00 2.5000000000000000E+00-3.0000000000000000E+00
       2       2       4
 4.0000000000000000E+00-5.0000000000000000E-01
       3       1       1
 1.0000000000000000E+00
       2       4       2       1SP      1P,5E16.9
       1       0       5
  196609
 1.000000000E+00 2.000000000E+00
  131076
 7.000000000E+00
       3       1       1
 1.000000000E+00
       1       2       1       4CX      1P,3E23.16
       1       1       8
 1.0000000000000000E+00-2.0000000000000000E+00 3.0000000000000000E+00
 4.0000000000000000E+00
       2       1       1
 1.0000000000000000E+00
       1      -3       2       2BG      1P,3E23.16
       1       0       4
       3       3
 9.0000000000000000E+00
       2       1       1
 1.0000000000000000E+00
"""
EXPECTED = {
    "KD": np.array([[1.0, 0.0], [2.5, 4.0], [-3.0, -0.5]]),
    "SP": np.array([[1.0, 0.0], [2.0, 0.0], [0.0, 0.0], [7.0, 0.0]]),
    "CX": np.array([[1 - 2j], [3 + 4j]]),
    "BG": np.array([[0.0], [0.0], [9.0]]),
}


def test_a_hand_written_ascii_file(tmp_path):
    p = tmp_path / "hand.op4"
    p.write_text(HAND, encoding="ascii")
    got = read_op4(p)
    assert list(got) == list(EXPECTED)
    for name, want in EXPECTED.items():
        assert np.array_equal(got[name].data, want), name
    assert got["KD"].ntype == 2 and got["CX"].ntype == 4 and got["SP"].form == 2
    assert list(read_op4(p, ["CX"])) == ["CX"]
    with pytest.raises(InputError, match="no matrix 'QHH'"):
        read_op4(p, "QHH")


def _rec(payload: bytes) -> bytes:
    return struct.pack(">i", len(payload)) + payload + struct.pack(">i", len(payload))


def test_a_hand_written_big_endian_binary_file(tmp_path):
    # KD dense (double) and SP sparse (single), as Fortran records in big-endian byte order
    blob = _rec(struct.pack(">4i", 2, 3, 2, 2) + b"KD      ")
    blob += _rec(struct.pack(">3i", 1, 1, 6) + struct.pack(">3d", 1.0, 2.5, -3.0))
    blob += _rec(struct.pack(">3i", 2, 2, 4) + struct.pack(">2d", 4.0, -0.5))
    blob += _rec(struct.pack(">3i", 3, 1, 2) + struct.pack(">d", 1.0))
    blob += _rec(struct.pack(">4i", 2, 4, 2, 1) + b"SP      ")
    body = struct.pack(">i", 1 + 65536 * 3) + struct.pack(">2f", 1.0, 2.0) + struct.pack(">i", 4 + 65536 * 2) + \
        struct.pack(">f", 7.0)
    blob += _rec(struct.pack(">3i", 1, 0, 5) + body)
    blob += _rec(struct.pack(">3i", 3, 1, 1) + struct.pack(">f", 1.0))
    p = tmp_path / "hand.bin.op4"
    p.write_bytes(blob)
    got = read_op4(p)
    assert np.array_equal(got["KD"].data, EXPECTED["KD"]) and np.array_equal(got["SP"].data, EXPECTED["SP"])


@pytest.mark.parametrize("kw", [{}, {"sparse": True}, {"bigmat": True}, {"binary": True}])
def test_written_files_read_back_exactly(tmp_path, kw):
    rng = np.random.default_rng(7)
    A = rng.normal(size=(9, 6))
    A[2:5, 1] = 0.0
    A[:, 3] = 0.0
    A[0, 4] = A[-1, 4] = 0.0
    B = A + 1j * rng.normal(size=A.shape) * (A != 0)
    p = tmp_path / "w.op4"
    write_op4(p, {"A": A, "BB": B}, **kw)
    got = read_op4(p)
    assert np.array_equal(got["A"].data, A) and np.array_equal(got["BB"].data, B)


@pytest.mark.parametrize("text, match", [
    (HAND.replace("       2       2       4\n", "       2       2       5\n"), "KD: .*whole number of values"),
    (HAND[: HAND.index("       3       1       1")], "KD: the file ends"),
    ("garbage header\n", "header NCOL, NROW, NF, NTYPE"),
    (HAND.replace("1P,3E23.16", "FORMAT", 1), "value format"),
    (HAND.replace("  131076", "  131079"), "SP: column 1: rows 7 .. 7 outside 1 .. 4"),
    (HAND.replace("       2       3       2       2KD", "       2       3       2       7KD"), "NTYPE = 7"),
    (HAND.replace("-3.0000000000000000E+00", "NaN                    ", 1), "value"),
])
def test_damaged_files_are_refused_naming_the_file_and_the_matrix(tmp_path, text, match):
    p = tmp_path / "bad.op4"
    p.write_text(text, encoding="ascii")
    with pytest.raises(InputError, match=match) as info:
        read_op4(p)
    assert str(p) in str(info.value)


def test_missing_and_unwritable_inputs(tmp_path):
    with pytest.raises(InputError, match="no such OP4 file"):
        read_op4(tmp_path / "none.op4")
    with pytest.raises(InputError, match="1 to 8 ASCII characters"):
        write_op4(tmp_path / "x.op4", {"TOO_LONG_NAME": np.eye(2)})
    with pytest.raises(InputError, match="non-finite"):
        write_op4(tmp_path / "x.op4", {"A": np.array([[np.nan]])})
    with pytest.raises(InputError, match="dense columns only"):
        write_op4(tmp_path / "x.op4", {"A": np.eye(2)}, binary=True, sparse=True)
