"""The partial results file of a sweep: one row per design x speed, appended as each cell completes.

The file is CSV under a three-line header that names the format and the sweep's specification
hash (SHA-256 of everything that decides the numbers: every cell's closed-loop matrices and
labels, noise, runs, horizon, step, seed, columns, engine version; not the backend or the
chunking, which do not change them). Rows are written whole, one ``write`` each, with floats
in their shortest round-trip form, so a row read back is bit-for-bit the row computed.

Reading it back: a half-written last line (a crash or Ctrl-C mid-write) is dropped and cut off;
a file of another sweep, a file that is not a sweep file, or a damaged row before the last is
refused with a message naming the file. An open file is locked (POSIX ``flock``) so two sweeps
cannot append to it at once.

Holds: :func:`spec_hash`, :func:`check_path`, :class:`ResultsFile`.
"""

from __future__ import annotations

import csv
import hashlib
import io
import logging
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core
from ..errors import InputError
from ._cells import Cell, SweepSpec

log = logging.getLogger("wingrs.sweep")

MAGIC = "# wingrs sweep results, format 1"
_STR = ("design", "plant", "disturbance", "verdict")
_INT = ("runs", "diverged")


def _noise_key(std: Mapping[Any, float] | Any, hold: float | None) -> str:
    if isinstance(std, Mapping):
        items = sorted((repr(k), repr(float(v))) for k, v in std.items())
    else:
        items = [(repr(i), repr(float(v))) for i, v in enumerate(std)]
    return repr((items, None if hold is None else repr(float(hold))))


def spec_hash(cells: list[Cell], spec: SweepSpec, columns: list[str]) -> str:
    """SHA-256 (hex) of everything that decides a sweep's rows, in table order."""
    h = hashlib.sha256()

    def put(*parts: Any) -> None:
        for p in parts:
            b = p if isinstance(p, bytes) else repr(p).encode()
            h.update(len(b).to_bytes(8, "little"))
            h.update(b)

    put(MAGIC, _core.__version__, spec.runs, repr(spec.t_end), repr(spec.dt), spec.seed, columns, len(cells))
    for c in cells:
        ss = c.task.system
        put(c.design, repr(c.v), c.plant, c.placement, c.task.energy, c.task.stats,
            _noise_key(c.task.noise.std, c.task.noise.hold), list(ss.inputs), list(ss.outputs))
        for m in (ss.A, ss.B, ss.C, ss.D):
            a = np.ascontiguousarray(m, dtype=np.float64)
            put(a.shape, a.tobytes())
    return h.hexdigest()


def check_path(results: Any) -> Path:
    """The results path, refused before any work if it cannot be a results file."""
    if not isinstance(results, (str, os.PathLike)):
        raise InputError(f"`results` must be a file path; got {type(results).__name__}")
    path = Path(results)
    if path.is_dir():
        raise InputError(f"`results` is a directory, not a file: {str(path)!r}")
    parent = path.parent
    if not parent.exists():
        raise InputError(f"`results`: the directory {str(parent)!r} does not exist (for {str(path)!r})")
    if not parent.is_dir():
        raise InputError(f"`results`: {str(parent)!r} is a file, not a directory (for {str(path)!r})")
    if path.exists() and not path.is_file():
        raise InputError(f"`results` is not a regular file: {str(path)!r}")
    if path.exists() and not os.access(path, os.R_OK | os.W_OK):
        raise InputError(f"`results` file {str(path)!r} cannot be read and written (permissions)")
    if not path.exists() and not os.access(parent, os.W_OK):
        raise InputError(f"`results`: cannot create {str(path)!r}, the directory is not writable")
    return path


def _format(value: Any) -> str:
    if isinstance(value, float):
        return repr(value)
    return str(value)


class ResultsFile:
    """An open partial results file: the rows already in it, and an append of each new row.

    Parameters
    ----------
    path : Path
        The file (created with its header if it does not exist).
    digest : str
        The sweep's :func:`spec_hash`.
    cells : list of Cell
        The sweep's cells, in table order (a row names its cell by index).
    columns : list of str
        The table's columns.
    """

    def __init__(self, path: Path, digest: str, cells: list[Cell], columns: list[str]) -> None:
        self.path = path
        self.cells = cells
        self.columns = columns
        self.header = (f"{MAGIC}\n# spec sha256 {digest}\n# cells {len(cells)}\n"
                       + ",".join(["cell", *columns]) + "\n").encode()
        self.rows: dict[int, dict[str, Any]] = {}
        self._fd: int | None = None
        for c in cells:
            if "\n" in c.design or "\r" in c.design:
                raise InputError(f"`designs`: the name {c.design!r} has a line break; a results file holds one "
                                 "line per row")

    def _where(self) -> str:
        return f"`results` file {str(self.path)!r}"

    def open(self) -> dict[int, dict[str, Any]]:
        """Validate the file, cut a half-written last line, lock it; the rows it holds by cell index."""
        try:
            data = self.path.read_bytes() if self.path.exists() else b""
        except OSError as exc:
            raise InputError(f"{self._where()} cannot be read: {exc.strerror}") from None
        keep = self._read(data)
        try:
            fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o666)
        except OSError as exc:
            raise InputError(f"{self._where()} cannot be written: {exc.strerror}") from None
        try:
            _lock(fd, self._where())
            if keep < len(data):
                log.warning("%s: dropping a half-written last line (%d bytes)", self.path, len(data) - keep)
                os.ftruncate(fd, keep)
            if keep == 0:
                os.ftruncate(fd, 0)
                os.write(fd, self.header)
        except BaseException:
            os.close(fd)
            raise
        self._fd = fd
        return self.rows

    def _read(self, data: bytes) -> int:
        """Parse ``data``; the length of the part to keep (0: write a new header)."""
        if self.header.startswith(data):
            return 0  # empty, or a header cut while it was written: no results in it
        first = data.split(b"\n", 1)[0]
        if first.decode("utf-8", "replace") != MAGIC:
            raise InputError(f"{self._where()} is not a wingrs sweep results file (its first line is "
                             f"{first[:60].decode('utf-8', 'replace')!r}); pass another path or remove it")
        head = self.header.decode()
        lines = data.split(b"\n")
        got = b"\n".join(lines[:4]).decode("utf-8", "replace")
        if len(lines) < 5 or got + "\n" != head:
            theirs = lines[1].decode("utf-8", "replace") if len(lines) > 1 else ""
            raise InputError(f"{self._where()} holds results of a different sweep specification ({theirs.lstrip('# ')}"
                             f"; this sweep has {head.splitlines()[1].lstrip('# ')}): the designs, speeds, runs, "
                             "horizon, step, noise, seed or engine version differ; pass another path or remove it")
        offset = len(self.header)
        body = lines[4:]
        for k, raw in enumerate(body):
            last = k == len(body) - 1
            if last:  # text after the final newline: a half-written line, or b"" for a whole file
                return offset
            try:
                ci, row = self._parse(raw.decode("utf-8"))
            except (ValueError, UnicodeDecodeError) as exc:
                raise InputError(f"{self._where()} is damaged at line {k + 5}: {exc}; remove that line or the "
                                 "file") from None
            if ci in self.rows and not _same(self.rows[ci], row):
                raise InputError(f"{self._where()} has two different rows for cell {ci} (line {k + 5})")
            self.rows[ci] = row
            offset += len(raw) + 1
        return offset  # pragma: no cover - the split always leaves a last element

    def _parse(self, line: str) -> tuple[int, dict[str, Any]]:
        fields = next(csv.reader([line]))
        if len(fields) != len(self.columns) + 1:
            raise ValueError(f"{len(fields)} fields where a row has {len(self.columns) + 1}")
        ci = int(fields[0])
        if not 0 <= ci < len(self.cells):
            raise ValueError(f"cell index {ci} outside 0 .. {len(self.cells) - 1}")
        row: dict[str, Any] = {}
        for col, text in zip(self.columns, fields[1:], strict=True):
            if col in _STR:
                row[col] = text
            elif col in _INT:
                row[col] = int(text)
            elif col == "stable":
                if text not in ("True", "False"):
                    raise ValueError(f"`stable` is {text!r}")
                row[col] = text == "True"
            else:
                row[col] = float(text)
        cell = self.cells[ci]
        if row["design"] != cell.design or row["v"] != cell.v:
            raise ValueError(f"row for cell {ci} is design {row['design']!r} at v = {row['v']!r}; that cell is "
                             f"{cell.design!r} at v = {cell.v!r}")
        return ci, row

    def append(self, ci: int, row: dict[str, Any]) -> None:
        """Write one finished cell's row (one ``write`` call)."""
        assert self._fd is not None
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow([ci, *(_format(row[c]) for c in self.columns)])
        data = buf.getvalue().encode()
        while data:
            n = os.write(self._fd, data)
            data = data[n:]
        self.rows[ci] = row

    def close(self) -> None:
        """Release the lock and close the file."""
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None


def _same(a: dict[str, Any], b: dict[str, Any]) -> bool:
    return all(x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y))
               for x, y in zip(a.values(), b.values(), strict=True))


def _lock(fd: int, where: str) -> None:
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX: no lock
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise InputError(f"{where} is in use by another sweep") from None
