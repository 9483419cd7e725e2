"""NASTRAN OUTPUT4 (``.op4``) matrix files: reading (ASCII and binary, dense, sparse and BIGMAT) and
writing (ASCII dense or sparse, binary dense).

The format (MSC/NX NASTRAN DMAP module ``OUTPUT4``): per matrix a header ``NCOL, NROW, NF, NTYPE,
NAME`` (ASCII: ``4I8, A8`` and the Fortran format of the values, e.g. ``1P,3E23.16``; binary: one
record of four 32-bit integers and 8 characters) with ``NTYPE`` 1 real single, 2 real double, 3
complex single, 4 complex double and ``NROW < 0`` (or above 65535) meaning BIGMAT; then one record
per non-null column, ``ICOL, IROW, NW`` followed by ``NW`` words (a double or a single complex value
takes 2 words, a double complex 4). ``IROW > 0``: a dense column from row ``IROW``; ``IROW = 0``: a
sparse column of strings, each led by ``IS = IROW + 65536 (L + 1)`` (``L`` words follow) or, for
BIGMAT, by the two words ``L + 1, IROW``. A last record with ``ICOL = NCOL + 1`` closes the matrix.
Binary files are Fortran sequential records (a 4-byte length before and after each), in either
byte order.

Why a reader of its own and not pyNastran's ``read_op4``: its result changed between releases
(``(form, matrix)`` tuples in 1.3, ``Matrix`` objects in 1.4), it brings a large package for a
format of two hundred lines, and wingrs must refuse a damaged file with the file and the field
named rather than with an ``AssertionError``; the files written here read back in it unchanged.

Holds: :func:`read_op4`, :func:`write_op4`, :class:`Op4Matrix`, :data:`MAX_OP4_BYTES`.
"""

from __future__ import annotations

import os
import re
import struct
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._validation import check_memory, checked_file
from ..errors import InputError

__all__ = ["read_op4", "write_op4", "Op4Matrix", "MAX_OP4_BYTES"]

#: Largest OP4 file read (bytes).
MAX_OP4_BYTES = 1 << 30
_WORDS = {1: 1, 2: 2, 3: 2, 4: 4}  # words per value
_NUMBERS = {1: 1, 2: 1, 3: 2, 4: 2}  # numbers per value (complex: real and imaginary)


@dataclass(frozen=True, eq=False)
class Op4Matrix:
    """One matrix of an OP4 file.

    Attributes
    ----------
    name : str
        Its name (up to 8 characters).
    data : ndarray
        The matrix (dense; complex for ``NTYPE`` 3 and 4).
    form : int
        NASTRAN's form (1 square, 2 rectangular, 6 symmetric, ...).
    ntype : int
        1 .. 4 (real/complex, single/double).
    """

    name: str
    data: np.ndarray
    form: int
    ntype: int


class _Bad(Exception):
    """A format error (the reader adds the file and the matrix)."""


def read_op4(path: str | os.PathLike[str], names: Any = None) -> dict[str, Op4Matrix]:
    """Read the matrices of an OP4 file (ASCII or binary, detected).

    Parameters
    ----------
    path : str or path-like
        The file.
    names : str or sequence of str, optional
        Only these matrices (all by default); a name that is missing is refused.

    Returns
    -------
    dict of str to Op4Matrix
        In file order.

    Raises
    ------
    InputError
        Naming the file, the matrix and what is wrong.
    """
    p = Path(path)
    checked_file(p, "OP4 file", MAX_OP4_BYTES)
    blob = p.read_bytes()
    want = [names] if isinstance(names, str) else None if names is None else list(names)
    current = ["(header)"]
    try:
        found = _read_binary(blob, current) if _is_binary(blob) else _read_ascii(blob, current)
    except _Bad as exc:
        raise InputError(f"{p}: matrix {current[0]}: {exc}") from None
    if not found:
        raise InputError(f"{p}: no matrix found (an OP4 file starts with NCOL, NROW, NF, NTYPE, NAME)")
    if want is None:
        return found
    missing = [n for n in want if n not in found]
    if missing:
        raise InputError(f"{p}: no matrix {missing[0]!r}; the file holds {list(found)}")
    return {n: found[n] for n in want}


def _is_binary(blob: bytes) -> bool:
    head = blob[:4]
    return len(head) == 4 and (struct.unpack("<i", head)[0] == 24 or struct.unpack(">i", head)[0] == 24)


def _new(nrow: int, ncol: int, ntype: int, name: str) -> np.ndarray:
    if ntype not in _WORDS:
        raise _Bad(f"NTYPE = {ntype}; it must be 1 (real single), 2 (real double), 3 or 4 (complex)")
    if nrow <= 0 or ncol <= 0:
        raise _Bad(f"NROW = {nrow}, NCOL = {ncol}; both must be > 0")
    check_memory(16.0 * nrow * ncol, f"OP4 matrix {name} ({nrow} x {ncol})")
    return np.zeros((nrow, ncol), dtype=complex if ntype > 2 else float)


def _store(A: np.ndarray, icol: int, row0: int, numbers: np.ndarray, ntype: int) -> None:
    vals = numbers[0::2] + 1j * numbers[1::2] if ntype > 2 else numbers
    if row0 < 1 or row0 - 1 + vals.size > A.shape[0]:
        raise _Bad(f"column {icol}: rows {row0} .. {row0 + vals.size - 1} outside 1 .. {A.shape[0]}")
    if not np.all(np.isfinite(vals)):
        raise _Bad(f"column {icol}: a non-finite value")
    A[row0 - 1:row0 - 1 + vals.size, icol - 1] = vals


# -- ASCII -------------------------------------------------------------------------------------------


def _read_ascii(blob: bytes, current: list[str]) -> dict[str, Op4Matrix]:
    try:
        text = blob.decode("ascii")
    except UnicodeDecodeError as exc:
        raise _Bad(f"not an ASCII OP4 file (byte {exc.start} is not ASCII) and not a binary one") from None
    lines = iter(text.splitlines())
    out: dict[str, Op4Matrix] = {}
    for line in lines:
        if not line.strip():
            continue
        try:
            ncol, nrow, form, ntype = (int(line[i:i + 8]) for i in (0, 8, 16, 24))
        except ValueError:
            raise _Bad(f"a header NCOL, NROW, NF, NTYPE (4I8) was expected; got {line[:40]!r}") from None
        name = line[32:40].strip() or "(unnamed)"
        current[0] = name
        m = re.search(r"(\d*)E(\d+)\.\d+", line[40:].upper())
        if m is None:
            raise _Bad(f"the header has no value format such as 1P,3E23.16; got {line[40:].strip()!r}")
        per_line = int(m.group(1) or 1)
        big = nrow < 0 or abs(nrow) > 65535
        A = _new(abs(nrow), ncol, ntype, name)
        _ascii_columns(lines, A, ncol, ntype, big, per_line)
        out[name] = Op4Matrix(name, A, form, ntype)
    return out


def _ints(lines: Iterator[str], what: str) -> list[int]:
    try:
        line = next(lines)
    except StopIteration:
        raise _Bad(f"the file ends where {what} was expected") from None
    try:
        return [int(x) for x in line.split()]
    except ValueError:
        raise _Bad(f"{what} (integers) was expected; got {line.strip()[:40]!r}") from None


_FLOAT = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+)(?:[EeDd][-+]?\d+)?")


def _numbers(lines: Iterator[str], count: int, per_line: int) -> np.ndarray:
    """``count`` numbers from the next lines (Fortran E fields, possibly touching: ``1.0E+00-2.0E+00``)."""
    out: list[float] = []
    while len(out) < count:
        try:
            line = next(lines)
        except StopIteration:
            raise _Bad(f"the file ends inside a column ({count - len(out)} values missing)") from None
        fields = _FLOAT.findall(line)
        rest = _FLOAT.sub("", line).strip()
        if not fields or len(fields) > per_line or rest:
            raise _Bad(f"a line of at most {per_line} values was expected; got {line.strip()[:40]!r}")
        out += [float(f.replace("D", "E").replace("d", "e")) for f in fields]
    if len(out) != count:
        raise _Bad(f"{len(out)} values where {count} were declared")
    return np.array(out)


def _ascii_columns(lines: Iterator[str], A: np.ndarray, ncol: int, ntype: int, big: bool, per_line: int) -> None:
    wpn = 2 if ntype in (2, 4) else 1  # words per number
    while True:
        rec = _ints(lines, "a column record ICOL, IROW, NW")
        if len(rec) != 3:
            raise _Bad(f"a column record ICOL, IROW, NW was expected; got {rec}")
        icol, irow, nw = rec
        if icol > ncol:  # the closing record and its one value (written in any width)
            next(lines, None)
            return
        if icol < 1 or nw < 0:
            raise _Bad(f"column record {rec}: ICOL must be 1 .. {ncol} and NW >= 0")
        if irow > 0:
            if nw % (wpn * _NUMBERS[ntype]):
                raise _Bad(f"column {icol}: NW = {nw} is not a whole number of values")
            _store(A, icol, irow, _numbers(lines, nw // wpn, per_line), ntype)
            continue
        left = nw
        while left > 0:
            head = _ints(lines, "a string header")
            if big:
                if len(head) != 2:
                    raise _Bad(f"column {icol}: a BIGMAT string header L + 1, IROW was expected; got {head}")
                L, row0 = head[0] - 1, head[1]
                left -= L + 2
            else:
                if len(head) != 1:
                    raise _Bad(f"column {icol}: a string header IS was expected; got {head}")
                L = head[0] // 65536 - 1
                row0 = head[0] - 65536 * (L + 1)
                left -= L + 1
            if L <= 0 or L % (wpn * _NUMBERS[ntype]) or left < 0:
                raise _Bad(f"column {icol}: a string of {L} words does not fit NW = {nw}")
            _store(A, icol, row0, _numbers(lines, L // wpn, per_line), ntype)


# -- binary ------------------------------------------------------------------------------------------


def _records(blob: bytes, endian: str) -> Iterator[bytes]:
    pos = 0
    while pos < len(blob):
        if pos + 4 > len(blob):
            raise _Bad("the file ends inside a record marker")
        (n,) = struct.unpack(endian + "i", blob[pos:pos + 4])
        end = pos + 4 + n
        if n < 0 or end + 4 > len(blob) or struct.unpack(endian + "i", blob[end:end + 4])[0] != n:
            raise _Bad(f"a damaged record at byte {pos} (its length markers disagree)")
        yield blob[pos + 4:end]
        pos = end + 4


def _read_binary(blob: bytes, current: list[str]) -> dict[str, Op4Matrix]:
    endian = "<" if struct.unpack("<i", blob[:4])[0] == 24 else ">"
    recs = _records(blob, endian)
    out: dict[str, Op4Matrix] = {}
    for rec in recs:
        if len(rec) != 24:
            raise _Bad(f"a header record of 24 bytes was expected; got {len(rec)} bytes")
        ncol, nrow, form, ntype = struct.unpack(endian + "4i", rec[:16])
        name = rec[16:24].decode("ascii", "replace").strip() or "(unnamed)"
        current[0] = name
        A = _new(abs(nrow), ncol, ntype, name)
        fmt = {1: "f", 2: "d", 3: "f", 4: "d"}[ntype]
        wpn = 2 if ntype in (2, 4) else 1
        big = nrow < 0 or abs(nrow) > 65535
        for col in recs:
            if len(col) < 12:
                raise _Bad("a column record shorter than ICOL, IROW, NW")
            icol, irow, nw = struct.unpack(endian + "3i", col[:12])
            body = col[12:]
            if icol > ncol:
                break
            if len(body) != 4 * nw:
                raise _Bad(f"column {icol}: NW = {nw} words, but the record holds {len(body) // 4}")
            if irow > 0:
                _store(A, icol, irow, np.frombuffer(body, dtype=endian + fmt).astype(float), ntype)
                continue
            pos = 0
            while pos < len(body):
                if big:
                    L1, row0 = struct.unpack(endian + "2i", body[pos:pos + 8])
                    L, pos = L1 - 1, pos + 8
                else:
                    (IS,) = struct.unpack(endian + "i", body[pos:pos + 4])
                    L = IS // 65536 - 1
                    row0, pos = IS - 65536 * (L + 1), pos + 4
                if L <= 0 or pos + 4 * L > len(body) or L % wpn:
                    raise _Bad(f"column {icol}: a string of {L} words does not fit the record")
                _store(A, icol, row0, np.frombuffer(body[pos:pos + 4 * L], dtype=endian + fmt).astype(float), ntype)
                pos += 4 * L
        else:
            raise _Bad("the file ends before the closing record (ICOL = NCOL + 1)")
        out[name] = Op4Matrix(name, A, form, ntype)
    return out


# -- writing -----------------------------------------------------------------------------------------


def _runs(col: np.ndarray) -> list[tuple[int, int]]:
    """(first row, last row + 1) of every run of non-zero entries."""
    nz = np.flatnonzero(col != 0)
    if nz.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(nz) > 1)
    starts = np.concatenate([[nz[0]], nz[breaks + 1]])
    ends = np.concatenate([nz[breaks], [nz[-1]]]) + 1
    return list(zip(starts.tolist(), ends.tolist(), strict=True))


def _fmt_values(vals: np.ndarray) -> list[str]:
    nums = np.column_stack([vals.real, vals.imag]).ravel() if np.iscomplexobj(vals) else vals
    text = [f"{x:23.16E}" for x in nums]
    return ["".join(text[i:i + 3]) for i in range(0, len(text), 3)]


def write_op4(path: str | os.PathLike[str], matrices: Mapping[str, Any], *, sparse: bool = False,
              bigmat: bool = False, binary: bool = False) -> None:
    """Write matrices to an OP4 file in double precision (``NTYPE`` 2 or 4).

    Parameters
    ----------
    path : str or path-like
        The file (replaced if it exists).
    matrices : mapping of str to array_like
        Names (at most 8 characters) to 2-D real or complex matrices, written in this order.
    sparse : bool, optional
        Sparse columns (strings of non-zero runs) instead of dense ones (ASCII only).
    bigmat : bool, optional
        BIGMAT string headers (``L + 1, IROW``; implies ``sparse``; ASCII only).
    binary : bool, optional
        Binary little-endian Fortran records (dense) instead of ASCII.
    """
    if binary and (sparse or bigmat):
        raise InputError("`binary=True` writes dense columns only; drop `sparse` and `bigmat`")
    sparse = sparse or bigmat
    if binary:
        chunks = []
        for name, a in matrices.items():
            A, ntype = _checked(name, a)
            chunks.append(_rec(struct.pack("<4i", A.shape[1], A.shape[0], 2, ntype) + name.ljust(8).encode()))
            for j in range(A.shape[1]):
                runs = _runs(A[:, j])
                if not runs:
                    continue
                vals = A[runs[0][0]:runs[-1][1], j]
                nums = np.column_stack([vals.real, vals.imag]).ravel() if ntype == 4 else vals
                head = struct.pack("<3i", j + 1, runs[0][0] + 1, 2 * nums.size)
                chunks.append(_rec(head + nums.astype("<f8").tobytes()))
            chunks.append(_rec(struct.pack("<3i", A.shape[1] + 1, 1, 2) + struct.pack("<d", 1.0)))
        Path(path).write_bytes(b"".join(chunks))
        return
    lines: list[str] = []
    for name, a in matrices.items():
        A, ntype = _checked(name, a)
        if sparse and not bigmat and A.shape[0] > 65535:
            raise InputError(f"matrix {name!r} has {A.shape[0]} rows; sparse strings above row 65535 need bigmat=True")
        nrow = -A.shape[0] if bigmat else A.shape[0]
        lines.append(f"{A.shape[1]:8d}{nrow:8d}{2:8d}{ntype:8d}{name:<8s}1P,3E23.16")
        per = _WORDS[ntype]
        for j in range(A.shape[1]):
            runs = _runs(A[:, j])
            if not runs:
                continue
            if not sparse:
                r0, r1 = runs[0][0], runs[-1][1]
                lines.append(f"{j + 1:8d}{r0 + 1:8d}{per * (r1 - r0):8d}")
                lines += _fmt_values(A[r0:r1, j])
                continue
            nw = sum(per * (r1 - r0) + (2 if bigmat else 1) for r0, r1 in runs)
            lines.append(f"{j + 1:8d}{0:8d}{nw:8d}")
            for r0, r1 in runs:
                L = per * (r1 - r0)
                lines.append(f"{L + 1:8d}{r0 + 1:8d}" if bigmat else f"{r0 + 1 + 65536 * (L + 1):8d}")
                lines += _fmt_values(A[r0:r1, j])
        lines += [f"{A.shape[1] + 1:8d}{1:8d}{1:8d}", f"{1.0:23.16E}"]
    Path(path).write_text("\n".join(lines) + "\n", encoding="ascii")


def _rec(payload: bytes) -> bytes:
    return struct.pack("<i", len(payload)) + payload + struct.pack("<i", len(payload))


def _checked(name: str, a: Any) -> tuple[np.ndarray, int]:
    if not isinstance(name, str) or not 0 < len(name) <= 8 or not name.isascii() or " " in name:
        raise InputError(f"an OP4 matrix name must be 1 to 8 ASCII characters without spaces; got {name!r}")
    A = np.asarray(a)
    if A.ndim != 2 or A.size == 0 or A.dtype.kind not in "fiuc":
        raise InputError(f"matrix {name!r} must be a non-empty 2-D numeric array; got shape {A.shape}")
    if not np.all(np.isfinite(A)):
        raise InputError(f"matrix {name!r} has a non-finite entry")
    return (A.astype(complex), 4) if A.dtype.kind == "c" else (A.astype(float), 2)
