"""Modal model files: ``.npz`` archives, TOML with CSV force tables, and NASTRAN OP4 matrices.

``.npz`` (opened member by member, never pickles): ``mass``, ``stiffness``, optional ``damping``
(m x m, real), ``k`` (K), optional ``machs`` (L), ``gaf`` (complex, (K, m, m) or (L, K, m, m)) and
``meta``, a JSON object with ``reference_length`` and optionally ``name``, ``notes``, ``dofs``,
``units``, ``interpolation``.

TOML: the descriptive fields of a model file at the top (``name``, ``notes``, ``units``, ...) and a
``[modal]`` table::

    [modal]
    reference_length = 0.9144   # b of k = omega b / V (half NASTRAN's REFC)
    mass = [[...]]              # m x m, or the name of a matrix of `op4` ("MHH")
    stiffness = [[...]]         # or "KHH"
    damping = 0                 # optional; or "BHH"
    gaf = "gaf.csv"             # a CSV file beside this one, or the name of a matrix of `op4` ("QHHL")
    op4 = "model.op4"           # optional: the OP4 file that named matrices come from
    k = [0.0, 0.1, ...]         # with an OP4 gaf (a CSV file carries its own k)
    machs = [0.5, 0.8]          # optional, likewise
    interpolation = "cubic"     # or "linear" (in k)
    # the wing model of `WingModel.from_file`: an RFA fit of the table at one density and Mach
    density = 1.225
    lags = 4
    fit = "roger"               # or "minimum-state"
    fit_mach = 0.5              # needed when the table has several Mach numbers

The CSV force table has a header line and one row per entry: ``mach, k, row, col, real, imag``
(``mach`` may be left out for a Mach-independent table; ``row`` and ``col`` count from 1); every
entry at every ``(mach, k)`` exactly once. An OP4 ``gaf`` is NASTRAN's ``QHHL`` layout: ``m`` rows and
``L K m`` columns, the ``m`` columns of ``(Mach l, k j)`` at ``(l K + j) m`` (Mach-major), so the
``k`` and ``machs`` lists are given in the TOML file.

Holds: :func:`read_modal`, :func:`read_modal_parts`, :func:`write_modal`, :func:`modal_from_table` (the
``[modal]`` table, also
read by :func:`wingrs.WingModel.from_file`), :data:`MODAL_SUFFIXES`, :data:`FIT_FIELDS`.
"""

from __future__ import annotations

import csv
import io
import json
import os
import sys
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .._validation import as_matrix, as_square_or_zero, checked_file
from ..errors import InputError
from ..modeltoml import toml_float, toml_matrix, toml_str
from .model import ModalModel
from .op4 import read_op4
from .table import INTERPOLATIONS, GafTable, check_increasing

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["read_modal", "read_modal_parts", "write_modal", "modal_from_table", "MODAL_SUFFIXES", "FIT_FIELDS",
           "MAX_MODAL_BYTES"]

#: File types of a modal model.
MODAL_SUFFIXES = (".npz", ".toml")
#: Largest modal file (and CSV table) read, in bytes.
MAX_MODAL_BYTES = 1 << 30
#: Fields of ``[modal]`` that describe the wing model's fit (not the modal model itself).
FIT_FIELDS = ("density", "lags", "fit", "fit_mach")
_TABLE_FIELDS = {"reference_length", "mass", "stiffness", "damping", "gaf", "op4", "k", "machs", "interpolation",
                 *FIT_FIELDS}
_META = ("name", "notes", "dofs", "units")
_MEMBERS = {"mass", "stiffness", "damping", "k", "machs", "gaf", "meta"}


def _size_ok(p: Path, what: str) -> None:
    checked_file(p, what, MAX_MODAL_BYTES)


def read_modal(path: str | os.PathLike[str]) -> ModalModel:
    """Read a modal model file (``.npz`` or ``.toml`` with its CSV or OP4 tables; see the module).

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    ModalModel

    Raises
    ------
    InputError
        Naming the file, the field (or member) and what is wrong.
    """
    return read_modal_parts(path)[0]


def read_modal_parts(path: str | os.PathLike[str]) -> tuple[ModalModel, dict[str, Any]]:
    """A modal model file's model and its wing-model fit fields (:data:`FIT_FIELDS` present in it).

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    model : ModalModel
    fit : dict
        ``density``, ``lags``, ``fit``, ``fit_mach`` as the file gives them.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in MODAL_SUFFIXES:
        raise InputError(f"{p}: unknown modal model file type {p.suffix!r}; use .npz or .toml")
    _size_ok(p, "modal model file")
    try:
        if suffix == ".npz":
            return _read_npz(p)
        data = _read_toml(p)
        if "modal" not in data:
            raise InputError("missing table `[modal]` (mass, stiffness, gaf, reference_length, ...)")
        meta = {k: data[k] for k in _META if k in data}
        fit = {k: data["modal"][k] for k in FIT_FIELDS if isinstance(data["modal"], Mapping) and k in data["modal"]}
        return modal_from_table(data["modal"], p.parent, meta), fit
    except InputError as exc:
        msg = str(exc)
        raise InputError(msg if msg.startswith(f"{p}:") or ".csv:" in msg or ".op4:" in msg else f"{p}: {msg}") \
            from None


def _read_toml(p: Path) -> dict[str, Any]:
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise InputError("not a text file (not UTF-8); a modal model file is TOML text") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML: {exc}") from None


def _matrix(value: Any, field: str, op4: dict[str, Any] | None, m: int | None, zero_ok: bool = False) -> np.ndarray:
    if isinstance(value, str):
        if op4 is None:
            raise InputError(f"`{field}` = {value!r} names an OP4 matrix, but `modal.op4` (the file) is not given")
        if value not in op4:
            raise InputError(f"`{field}` = {value!r}: no such matrix in the OP4 file (it holds {list(op4)})")
        arr = op4[value].data
        if np.iscomplexobj(arr):
            if np.any(arr.imag != 0):
                raise InputError(f"`{field}` (OP4 matrix {value}) must be real")
            arr = arr.real
        value = arr
    if zero_ok and m is not None:
        return as_square_or_zero(value, field, m)
    a = as_matrix(value, field)
    if a.shape[0] != a.shape[1]:
        raise InputError(f"`{field}` must be square; got shape {a.shape}")
    if m is not None and a.shape[0] != m:
        raise InputError(f"`{field}` is {a.shape[0]} x {a.shape[0]}; `modal.mass` is {m} x {m}")
    return a


def modal_from_table(table: Any, base: Path | None, meta: Mapping[str, Any] | None = None) -> ModalModel:
    """A modal model from a ``[modal]`` table (see the module); relative file names are read from ``base``.

    Parameters
    ----------
    table : mapping
        The ``[modal]`` table.
    base : Path or None
        The folder of the model file (None: the working folder).
    meta : mapping, optional
        ``name``, ``notes``, ``dofs``, ``units`` for the model.

    Returns
    -------
    ModalModel
    """
    if not isinstance(table, Mapping):
        raise InputError(f"`modal` must be a table ([modal] in TOML); got {table!r}")
    unknown = set(table) - _TABLE_FIELDS
    if unknown:
        raise InputError(f"unknown field `modal.{sorted(unknown)[0]}`; known fields are {sorted(_TABLE_FIELDS)}")
    for key in ("mass", "stiffness", "gaf", "reference_length"):
        if key not in table:
            raise InputError(f"missing field `modal.{key}`")
    folder = Path(".") if base is None else base
    op4 = None
    if "op4" in table:
        if not isinstance(table["op4"], str):
            raise InputError(f"`modal.op4` must be a file name; got {table['op4']!r}")
        op4 = read_op4(folder / table["op4"])
    M = _matrix(table["mass"], "modal.mass", op4, None)
    m = M.shape[0]
    K = _matrix(table["stiffness"], "modal.stiffness", op4, m)
    C = _matrix(table.get("damping", 0), "modal.damping", op4, m, zero_ok=True)
    interp = table.get("interpolation", "cubic")
    if interp not in INTERPOLATIONS:
        raise InputError(f"`modal.interpolation` must be one of {list(INTERPOLATIONS)}; got {interp!r}")
    gaf = table["gaf"]
    if not isinstance(gaf, str):
        raise InputError(f"`modal.gaf` must name a CSV file or an OP4 matrix; got {gaf!r}")
    if gaf.lower().endswith(".csv"):
        for key in ("k", "machs"):
            if key in table:
                raise InputError(f"`modal.{key}` is given, but the CSV table `{gaf}` carries its own {key}")
        k, machs, Q = _read_csv(folder / gaf, m)
    else:
        if op4 is None:
            raise InputError(f"`modal.gaf` = {gaf!r} names an OP4 matrix, but `modal.op4` is not given")
        if "k" not in table:
            raise InputError("missing field `modal.k` (the reduced frequencies of the OP4 force matrix)")
        k = check_increasing(table["k"], "modal.k")
        machs = None if "machs" not in table else check_increasing(table["machs"], "modal.machs")
        Q = _unstack(op4, gaf, m, k.size, 1 if machs is None else machs.size)
    try:
        tab = GafTable(k, Q, machs, interpolation=interp)
    except InputError as exc:
        raise InputError(str(exc).replace("`Q`", "`modal.gaf`").replace("`k`", "`modal.k`")
                         .replace("`machs`", "`modal.machs`")) from None
    return ModalModel(M, K, tab, damping=C, reference_length=_ref(table["reference_length"]), **dict(meta or {}))


def _ref(x: Any) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not np.isfinite(x) or x <= 0:
        raise InputError(f"`modal.reference_length` must be a length > 0 (the b of k = omega b / V); got {x!r}")
    return float(x)


def _unstack(op4: dict[str, Any], name: str, m: int, K: int, L: int) -> np.ndarray:
    if name not in op4:
        raise InputError(f"`modal.gaf` = {name!r}: no such matrix in the OP4 file (it holds {list(op4)})")
    A = op4[name].data
    if A.shape != (m, L * K * m):
        raise InputError(f"`modal.gaf` (OP4 matrix {name}) is {A.shape[0]} x {A.shape[1]}; with m = {m}, "
                         f"{K} reduced frequencies and {L} Mach number(s) it must be {m} x {L * K * m}")
    Q = A.reshape(m, L, K, m).transpose(1, 2, 0, 3)
    return Q if L > 1 else Q[0]


def _read_csv(p: Path, m: int) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    _size_ok(p, "CSV force table")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError(f"{p}: not a text file (not UTF-8)") from None
    rows = list(csv.reader(io.StringIO(text)))
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        raise InputError(f"{p}: empty; a force table has a header mach,k,row,col,real,imag and one row per entry")
    head = [c.strip().lower() for c in rows[0]]
    want = ["mach", "k", "row", "col", "real", "imag"]
    if head not in (want, want[1:]):
        raise InputError(f"{p}: line 1: the header must be {','.join(want)} (or without mach); got {','.join(head)}")
    has_mach = head[0] == "mach"
    recs = []
    for n, r in enumerate(rows[1:], start=2):
        if len(r) != len(head):
            raise InputError(f"{p}: line {n}: {len(r)} fields where the header has {len(head)}")
        try:
            vals = [float(x) for x in r]
        except ValueError:
            raise InputError(f"{p}: line {n}: a field is not a number: {r}") from None
        if not all(np.isfinite(vals)):
            bad = head[next(i for i, v in enumerate(vals) if not np.isfinite(v))]
            raise InputError(f"{p}: line {n}: `{bad}` is not finite")
        recs.append(vals if has_mach else [0.0, *vals])
    if not recs:
        raise InputError(f"{p}: the header has no rows under it")
    arr = np.array(recs)
    machs, k = np.unique(arr[:, 0]), np.unique(arr[:, 1])
    if np.any(k < 0) or np.any(machs < 0):
        raise InputError(f"{p}: `k` and `mach` must be >= 0")
    Q = np.full((machs.size, k.size, m, m), np.nan + 0j)
    for n, (mc, kk, i, j, re, im) in enumerate(arr, start=2):
        if not (i.is_integer() and j.is_integer() and 1 <= i <= m and 1 <= j <= m):
            raise InputError(f"{p}: line {n}: `row` and `col` must be whole numbers 1 .. {m} (m = {m}); "
                             f"got {i:g}, {j:g}")
        a, b = int(np.searchsorted(machs, mc)), int(np.searchsorted(k, kk))
        if np.isfinite(Q[a, b, int(i) - 1, int(j) - 1]):
            raise InputError(f"{p}: line {n}: entry ({int(i)}, {int(j)}) at k = {kk:g}" +
                             (f", mach = {mc:g}" if has_mach else "") + " is given twice")
        Q[a, b, int(i) - 1, int(j) - 1] = re + 1j * im
    if not np.all(np.isfinite(Q)):
        a, b, i, j = (int(x) for x in np.argwhere(~np.isfinite(Q))[0])
        raise InputError(f"{p}: entry ({i + 1}, {j + 1}) at k = {k[b]:g}" + (f", mach = {machs[a]:g}" if has_mach
                                                                             else "") + " is missing")
    return k, (machs if has_mach else None), (Q if has_mach else Q[0])


def _read_npz(p: Path) -> tuple[ModalModel, dict[str, Any]]:
    arrays: dict[str, np.ndarray] = {}
    try:
        archive = zipfile.ZipFile(p)
    except (zipfile.BadZipFile, OSError):
        raise InputError("not an .npz archive (not a zip file)") from None
    with archive:
        for info in archive.infolist():
            key = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
            if key not in _MEMBERS:
                raise InputError(f"unknown member `{info.filename}`; a modal .npz holds {sorted(_MEMBERS)}")
            try:
                with archive.open(info) as fh:
                    arrays[key] = np.lib.format.read_array(io.BytesIO(fh.read()), allow_pickle=False)
            except ValueError as exc:
                raise InputError(f"member `{key}` is not a plain numeric .npy array: {exc}") from None
    for key in ("mass", "stiffness", "k", "gaf", "meta"):
        if key not in arrays:
            raise InputError(f"missing member `{key}`")
    meta_arr = arrays.pop("meta")
    try:
        meta = json.loads(str(meta_arr[()])) if meta_arr.dtype.kind == "U" and meta_arr.ndim == 0 else None
    except ValueError:
        meta = None
    if not isinstance(meta, dict):
        raise InputError("member `meta` must be a 0-d text array holding a JSON object")
    for key, arr in arrays.items():
        if arr.dtype.kind not in ("fiuc" if key == "gaf" else "fiu"):
            kind = "" if key == "gaf" else " (real)"
            raise InputError(f"member `{key}` must be numeric{kind}; got dtype {arr.dtype}")
    table = {"mass": arrays["mass"], "stiffness": arrays["stiffness"], "damping": arrays.get("damping", 0),
             "reference_length": meta.get("reference_length"), "interpolation": meta.get("interpolation", "cubic")}
    M = as_matrix(table["mass"], "mass")
    m = M.shape[0]
    for key in ("stiffness", "damping"):
        if key in arrays and arrays[key].shape != (m, m):
            raise InputError(f"member `{key}` is {arrays[key].shape}; `mass` is {m} x {m}")
    k = check_increasing(arrays["k"], "k")
    machs = None if "machs" not in arrays else check_increasing(arrays["machs"], "machs")
    if table["reference_length"] is None:
        raise InputError("missing `reference_length` in member `meta`")
    unknown = set(meta) - {"reference_length", "interpolation", *_META, *FIT_FIELDS}
    if unknown:
        raise InputError(f"unknown field `meta.{sorted(unknown)[0]}`")
    try:
        tab = GafTable(k, arrays["gaf"], machs, interpolation=str(table["interpolation"]))
    except InputError as exc:
        raise InputError(str(exc).replace("`Q`", "member `gaf`")) from None
    model = ModalModel(M, arrays["stiffness"], tab, damping=table["damping"],
                       reference_length=_ref(table["reference_length"]),
                       **{key: meta[key] for key in _META if key in meta})
    return model, {key: meta[key] for key in FIT_FIELDS if key in meta}


def write_modal(model: ModalModel, path: str | os.PathLike[str], *, fit: Mapping[str, Any] | None = None) -> None:
    """Write a modal model with tabulated forces to ``.npz`` or ``.toml`` (with ``<stem>.gaf.csv`` beside it).

    Floats are written exactly (``repr`` in text), so reading gives back the same model.

    Parameters
    ----------
    model : ModalModel
        A model whose forces are a :class:`GafTable`.
    path : str or path-like
        The file; its suffix chooses the format.
    fit : mapping, optional
        The wing model's fit fields (:data:`FIT_FIELDS`: ``density``, ``lags``, ``fit``, ``fit_mach``).
    """
    tab = model.gaf
    if not isinstance(tab, GafTable):
        raise InputError("only tabulated forces can be written: build a GafTable(k, model.forces(k)) first")
    p = Path(path)
    extra = dict(fit or {})
    if set(extra) - set(FIT_FIELDS):
        raise InputError(f"`fit` may hold {list(FIT_FIELDS)}; got {sorted(set(extra) - set(FIT_FIELDS))}")
    meta = {"name": model.name, "notes": model.notes, "dofs": model.dofs, "units": model.units}
    if p.suffix.lower() == ".npz":
        members: dict[str, Any] = {"mass": model.mass, "stiffness": model.stiffness, "damping": model.damping,
                                   "k": tab.k, "gaf": tab.Q if tab.machs is not None else tab.Q[0]}
        if tab.machs is not None:
            members["machs"] = tab.machs
        members["meta"] = np.array(json.dumps({**meta, "reference_length": model.reference_length,
                                               "interpolation": tab.interpolation, **extra}))
        with open(p, "wb") as fh:
            np.savez(fh, **members)
        return
    if p.suffix.lower() != ".toml":
        raise InputError(f"{p}: unknown modal model file type {p.suffix!r}; use .npz or .toml")
    csv_path = p.with_name(p.stem + ".gaf.csv")
    lines = [f"name = {toml_str(model.name)}", f"notes = {toml_str(model.notes)}",
             "dofs = [" + ", ".join(toml_str(d) for d in model.dofs) + "]"]
    if model.units:
        lines += ["", "[units]"] + [f"{k} = {toml_str(v)}" for k, v in model.units.items()]
    lines += ["", "# generalised mass, damping, stiffness; forces per unit dynamic pressure in the CSV table",
              "[modal]", f"reference_length = {toml_float(model.reference_length)}",
              f"mass = {toml_matrix(model.mass, zero=False)}",
              f"stiffness = {toml_matrix(model.stiffness, zero=False)}",
              f"damping = {toml_matrix(model.damping)}", f"gaf = {toml_str(csv_path.name)}",
              f"interpolation = {toml_str(tab.interpolation)}"]
    for key, val in extra.items():
        text = toml_str(val) if isinstance(val, str) else str(int(val)) if key == "lags" else toml_float(val)
        lines.append(f"{key} = {text}")
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    out = ["mach,k,row,col,real,imag" if tab.machs is not None else "k,row,col,real,imag"]
    m = tab.size
    for li in range(tab.Q.shape[0]):
        for j, kk in enumerate(tab.k):
            for r in range(m):
                for c in range(m):
                    q = tab.Q[li, j, r, c]
                    head = f"{float(tab.machs[li])!r}," if tab.machs is not None else ""
                    out.append(f"{head}{float(kk)!r},{r + 1},{c + 1},{float(q.real)!r},{float(q.imag)!r}")
    csv_path.write_text("\n".join(out) + "\n", encoding="utf-8")
