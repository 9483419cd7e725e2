"""Model files: the TOML and ``.npz`` forms of a wing model, and its plain-dict form.

Holds: reading (every size, type and value checked before use, errors naming the file
and the field as the user wrote it), writing (an exact round trip) and the schema both
share. Model files are data, never code: TOML is parsed by ``tomllib`` (``tomli`` before
Python 3.11), ``.npz`` archives are opened member by member with ``allow_pickle=False``
after their declared sizes are checked, and nothing read is ever evaluated.

The schema (TOML shown; the dict and the ``.npz`` metadata use the same names)::

    version = 1                      # optional; the format version
    name = "my wing"                 # optional
    notes = "where the numbers come from"
    dofs = ["plunge", "pitch"]       # names of the m degrees of freedom q
    inputs = ["lift", "moment"]      # names of the m force inputs f
    outputs = ["plunge", "pitch"]    # names of the m outputs (the q), default: dofs
    design_speed = 1.5               # default design speed
    speed_range = [0.0, 3.0]         # speeds of interest (flutter searches end at the top)

    [units]                          # free text, all optional
    speed = "m/s"
    length = "m"
    time = "s"

    [matrices]                       # m x m; aliases in brackets
    A0 = [[...], [...]]              # inertia (mass), required
    A1 = 0                           # structural damping (damping), 0 = none
    A2 = [[...], [...]]              # structural stiffness (stiffness), required
    B = 0                            # aerodynamic damping (aero_damping), times v; default 0
    C = [[...], [...]]               # aerodynamic stiffness (aero_stiffness), times v^2; default 0

Aerodynamic lag terms ``v^2 D s / (s + beta v / b)`` (optional; see :mod:`wingrs.lags`) need
the reference length ``b`` (a top-level field, before the tables) and one ``[[lags]]`` table
per term::

    reference_length = 1.0           # b of the lag roots -beta v / b (semichord; 1 if nondimensional)

    [[lags]]
    beta = 0.0455                    # > 0
    D = [[...], [...]]               # m x m; or E = (m x r) and F = (r x m) with D = E F

A table may name its form (``form = "roger"``, ``"factored"`` or any registered in
:data:`wingrs.lags.LAG_FORMS`) and give that form's fields; without ``form`` it is ``roger`` (``D``)
or ``factored`` (``E`` and ``F``). In an ``.npz`` archive the lag arrays are the members ``lag<j>_D``
(or ``lag<j>_E`` and ``lag<j>_F``, or a form's other array fields) and ``meta`` holds
``reference_length`` and ``lags = [{"beta": ...}, ...]`` (each table's other fields).

A vertical-gust input (optional; see :mod:`wingrs.gustinput`), the loads
``f = v force Psi(s b / v) w_g`` and the turbulence ``wingrs report`` compares them in::

    [gust]
    force = [-0.1, 0.03]             # m entries: force per unit gust velocity per unit speed
    sigma_w = 0.02                   # gust intensity (RMS of w_g, >= 0), model speed unit
    L_w = 500.0                      # scale length (> 0), model length unit
    kussner = true                   # optional, default true: Psi = Kussner's approximation
                                     # (needs reference_length); false: Psi = 1 (quasi-steady)
    form = "MIL-HDBK-1797"           # optional: L = 2 L_w; "MIL-F-8785C": L = L_w
    speeds = [1.0, 1.5]              # optional, speeds > 0 compared (default: the report's)

In an ``.npz`` archive ``force`` is the member ``gust_force`` and ``meta`` holds the other fields
as ``gust = {"sigma_w": ..., "L_w": ..., ...}``.

Control surfaces (optional; see :mod:`wingrs.surfaces`), one table per surface with m entries per
column (in an ``.npz`` archive they are in ``meta`` as ``control_surfaces = [...]``)::

    [[control_surfaces]]
    name = "aileron"
    unit = "rad"
    E0 = [...]                       # times d''; likewise E1 (d'), EB (v d'), E2 (d), EC (v^2 d)
    lags = [[...], [...]]            # one column per lag term (times v^2 s / (s + beta v / b))

Other kinds of model file: a file whose data has a registered top-level table instead of
``matrices`` (``[beam]``, ``[modal]``; :func:`register_kind`, done by :mod:`wingrs.loader`) is turned
into this schema by that kind's function, so ``WingModel.from_file`` reads it too.
"""

from __future__ import annotations

import io
import json
import os
import sys
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ._validation import MAX_DOF, as_square_or_zero, nested_array, nested_matrix, show
from .errors import InputError
from .lags import MAX_LAG_STATES, array_fields
from .modeltoml import toml_float, toml_matrix, toml_str, toml_value
from .surfaces import surface_plain, surface_toml

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = [
    "MATRIX_FIELDS",
    "ALIASES",
    "META_FIELDS",
    "FORMAT_VERSION",
    "MAX_FILE_BYTES",
    "parse_dict",
    "read",
    "write",
    "to_toml",
    "located",
    "register_kind",
    "expand_kind",
]

#: Canonical matrix names, in the order of ``M(s, v) = A0 s^2 + (A1 + v B) s + (A2 + v^2 C)``.
MATRIX_FIELDS = ("A0", "A1", "A2", "B", "C")
#: Descriptive names accepted in place of the canonical ones.
ALIASES = {"mass": "A0", "damping": "A1", "stiffness": "A2", "aero_damping": "B", "aero_stiffness": "C"}
_MEANING = {"A0": "inertia (mass)", "A1": "structural damping (damping)", "A2": "structural stiffness (stiffness)",
            "B": "aerodynamic damping, times v (aero_damping)",
            "C": "aerodynamic stiffness, times v^2 (aero_stiffness)"}
_REQUIRED = ("A0", "A1", "A2")
#: Metadata fields (the keyword arguments of :class:`wingrs.WingModel` besides the matrices).
META_FIELDS = ("name", "notes", "dofs", "inputs", "outputs", "design_speed", "speed_range", "units")
#: The format version this wingrs reads and writes.
FORMAT_VERSION = 1
#: Largest model file read (a 16 x 16 model written in full takes about 40 kB).
MAX_FILE_BYTES = 1 << 20
_TOP_LEVEL = {"version", "matrices", "reference_length", "lags", "gust", "control_surfaces", *META_FIELDS}
_GUST_MEMBER = "gust_force"


#: Model-file kinds beyond the matrices: a top-level table name -> the function that turns the file's
#: data (and the folder it was read from, None for a dict) into this module's schema.
_KINDS: dict[str, Callable[[Mapping[str, Any], Path | None], dict[str, Any]]] = {}


def register_kind(table: str, expand: Callable[[Mapping[str, Any], Path | None], dict[str, Any]]) -> None:
    """Register a kind of model file: data with the top-level ``table`` are read through ``expand``.

    Parameters
    ----------
    table : str
        The top-level table that marks the kind (``"beam"``, ``"modal"``).
    expand : callable
        ``expand(data, folder) -> dict`` in this module's schema (``folder``: where the file is, for
        the files it names; None for a dict).
    """
    _KINDS[table] = expand


def expand_kind(data: Any, folder: Path | None) -> Any:
    """``data`` in this module's schema: a registered kind expanded, anything else unchanged.

    Parameters
    ----------
    data : mapping
        A model file's data.
    folder : Path or None
        The file's folder.
    """
    if not isinstance(data, Mapping):
        return data
    kinds = [k for k in _KINDS if k in data]
    if not kinds:
        return data
    if len(kinds) > 1 or "matrices" in data:
        both = sorted({*kinds, *(["matrices"] if "matrices" in data else [])})
        raise InputError(f"a model file has one of `matrices`, {', '.join(f'`[{k}]`' for k in _KINDS)}; "
                         f"this one has {both}")
    return _KINDS[kinds[0]](data, folder)


def located(exc: InputError, source: str, given: Mapping[str, str] | None = None) -> InputError:
    """``exc`` with its message prefixed by the file (or ``source``) it came from.

    Parameters
    ----------
    exc : InputError
        The error raised while building the model.
    source : str
        The file name (or ``"model dict"``).
    given : mapping, optional
        Canonical matrix names -> the names the user wrote (aliases), so a message about
        ``A0`` also names ``matrices.mass`` when that is what the file says.
    """
    msg = str(exc)
    for canon, written in (given or {}).items():
        if written != canon and (f"`{canon}`" in msg or f" {canon}:" in msg or f" {canon} " in msg):
            msg += f" (`matrices.{written}` in the file)"
    return type(exc)(f"{source}: {msg}")


def parse_dict(data: Any, prefix: str = "") -> tuple[dict[str, Any], dict[str, str]]:
    """Check the structure of a model dict; return the ``WingModel`` keyword arguments.

    Parameters
    ----------
    data : mapping
        The schema of this module (the form of :meth:`wingrs.WingModel.to_dict`).
    prefix : str, optional
        Prepended to the field names in messages (``"matrices."`` is added for matrices).

    Returns
    -------
    kwargs : dict
        Matrices (validated, as arrays) and metadata (passed on unchecked: the
        ``WingModel`` constructor checks them).
    given : dict
        Canonical matrix name -> the name the data used (an alias or the name itself).
    """
    data = expand_kind(data, None)
    if not isinstance(data, Mapping):
        raise InputError(f"a model must be a table/dict of fields; got {type(data).__name__}")
    for key in data:
        if not isinstance(key, str) or key not in _TOP_LEVEL:
            hint = " (matrices go in the `matrices` table)" if key in MATRIX_FIELDS or key in ALIASES else ""
            raise InputError(f"unknown field `{prefix}{key}`{hint}; known fields are {sorted(_TOP_LEVEL)}")
    if "version" in data:
        ver = data["version"]
        if isinstance(ver, bool) or not isinstance(ver, int) or ver < 1:
            raise InputError(f"`{prefix}version` must be a positive integer; got {show(ver)}")
        if ver > FORMAT_VERSION:
            raise InputError(f"`{prefix}version` = {ver} is newer than this wingrs reads ({FORMAT_VERSION}); "
                             "upgrade wingrs")
    if "matrices" not in data:
        raise InputError(f"missing field `{prefix}matrices` (the table of A0, A1, A2, B, C)")
    mats = data["matrices"]
    if not isinstance(mats, Mapping):
        raise InputError(f"`{prefix}matrices` must be a table of A0, A1, A2, B, C; got {show(mats)}")
    given: dict[str, str] = {}
    raw: dict[str, Any] = {}
    for key, value in mats.items():
        canon = key if key in MATRIX_FIELDS else ALIASES.get(key) if isinstance(key, str) else None
        if canon is None:
            raise InputError(f"unknown field `{prefix}matrices.{key}`; known matrices are "
                             f"{list(MATRIX_FIELDS)} or their aliases {sorted(ALIASES)}")
        if canon in given:
            raise InputError(f"`{prefix}matrices.{key}` and `{prefix}matrices.{given[canon]}` both give {canon}")
        given[canon] = key
        raw[canon] = nested_matrix(value, f"{prefix}matrices.{key}")
    for canon in _REQUIRED:
        if canon not in raw:
            alias = next(a for a, c in ALIASES.items() if c == canon)
            raise InputError(f"missing field `{prefix}matrices.{canon}` ({alias}); write 0 for no such term"
                             if canon != "A0" else f"missing field `{prefix}matrices.A0` (mass)")
    kwargs: dict[str, Any] = {}
    a0_name = f"{prefix}matrices.{given['A0']}"
    a0 = raw["A0"]
    if np.ndim(a0) != 2:
        raise InputError(f"`{a0_name}` must be an m x m matrix (a list of rows); got {show(a0)}")
    m = len(a0)
    for canon in MATRIX_FIELDS:
        if canon in raw:
            kwargs[canon] = as_square_or_zero(raw[canon], f"{prefix}matrices.{given[canon]}", m)
    kwargs.update({k: data[k] for k in META_FIELDS if k in data})
    if "reference_length" in data:
        kwargs["reference_length"] = data["reference_length"]
    if "lags" in data:
        kwargs["lags"] = _parse_lags(data["lags"], prefix)
    if "gust" in data:  # checked field by field by wingrs.gustinput.as_gust
        if not isinstance(data["gust"], Mapping):
            raise InputError(f"`{prefix}gust` must be a table ([gust] in TOML) with force, sigma_w and L_w; "
                             f"got {show(data['gust'])}")
        kwargs["gust"] = data["gust"]
    if "control_surfaces" in data:  # checked field by field by wingrs.surfaces.as_control_surfaces
        kwargs["control_surfaces"] = data["control_surfaces"]
    return kwargs, given


def _parse_lags(lags: Any, prefix: str) -> list[dict[str, Any]]:
    """The ``lags`` list with each matrix's nesting checked (values are checked by the model)."""
    if not isinstance(lags, (list, tuple)):
        raise InputError(f"`{prefix}lags` must be a list of tables ([[lags]] in TOML) with beta and D; "
                         f"got {show(lags)}")
    out = []
    for j, item in enumerate(lags):
        if not isinstance(item, Mapping):
            raise InputError(f"`{prefix}lags[{j}]` must be a table with beta and D (or E and F); got {show(item)}")
        arrays = array_fields()
        out.append({k: (nested_array(v, f"{prefix}lags[{j}].{k}", MAX_LAG_STATES) if k in arrays else v)
                    for k, v in item.items()})
    return out


def read(path: str | os.PathLike[str]) -> tuple[dict[str, Any], dict[str, str]]:
    """Read a ``.toml`` or ``.npz`` model file; see :func:`parse_dict` for the result.

    Parameters
    ----------
    path : str or path-like
        The file.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    try:
        size = p.stat().st_size
        if p.is_dir():
            raise InputError(f"{p}: is a directory, not a model file")
        if suffix not in (".toml", ".npz"):
            raise InputError(f"{p}: unknown model file type {p.suffix!r}; use .toml or .npz")
    except FileNotFoundError:
        raise InputError(f"{p}: no such model file") from None
    except OSError as exc:
        raise InputError(f"{p}: cannot be read ({exc.strerror or exc})") from None
    if size > MAX_FILE_BYTES:
        raise InputError(f"{p}: the file is {size} bytes; a model file holds at most {MAX_DOF} x {MAX_DOF} "
                         f"matrices and may be at most {MAX_FILE_BYTES} bytes")
    try:
        data = _read_toml(p) if suffix == ".toml" else _read_npz(p)
        return parse_dict(expand_kind(data, p.parent))
    except InputError as exc:
        raise located(exc, str(p)) from None


def _read_bytes(p: Path) -> bytes:
    try:
        with open(p, "rb") as fh:
            blob = fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise InputError(f"cannot be read ({exc.strerror or exc})") from None
    if len(blob) > MAX_FILE_BYTES:
        raise InputError(f"the file is larger than {MAX_FILE_BYTES} bytes")
    return blob


def _read_toml(p: Path) -> dict[str, Any]:
    blob = _read_bytes(p)
    try:
        text = blob.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not a text file (not UTF-8 at byte {exc.start}); a model file is TOML text") from None
    if "\x00" in text:
        raise InputError("not a text file (it contains NUL bytes); a model file is TOML text")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML: {exc}") from None
    except RecursionError:
        raise InputError("not a usable TOML file: its arrays or tables are nested too deeply") from None


def _read_npz(p: Path) -> dict[str, Any]:
    blob = _read_bytes(p)
    try:
        archive = zipfile.ZipFile(io.BytesIO(blob))
    except (zipfile.BadZipFile, ValueError, OSError):
        raise InputError("not an .npz archive (not a zip file)") from None
    arrays: dict[str, np.ndarray] = {}
    with archive:
        for info in archive.infolist():
            key = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
            if key not in (*MATRIX_FIELDS, "meta", _GUST_MEMBER) and _lag_member(key) is None:
                raise InputError(f"unknown member `{info.filename}`; an .npz model holds A0, A1, A2, B, C, "
                                 f"lag<j>_D (or lag<j>_E, lag<j>_F), {_GUST_MEMBER} and meta")
            if info.file_size > MAX_FILE_BYTES:
                raise InputError(f"member `{key}` unpacks to {info.file_size} bytes (at most {MAX_FILE_BYTES})")
            try:
                with archive.open(info) as fh:
                    arrays[key] = np.lib.format.read_array(io.BytesIO(fh.read(MAX_FILE_BYTES + 1)),
                                                           allow_pickle=False)
            except ValueError as exc:
                if "allow_pickle" in str(exc) or "Object arrays" in str(exc):
                    raise InputError(f"member `{key}` is an object array; pickled data is never loaded") from None
                raise InputError(f"member `{key}` is not a valid .npy array: {exc}") from None
            except (zipfile.BadZipFile, OSError, EOFError) as exc:
                raise InputError(f"member `{key}` cannot be unpacked: {exc}") from None
    return _npz_to_dict(arrays)


def _npz_to_dict(arrays: dict[str, np.ndarray]) -> dict[str, Any]:
    data: dict[str, Any] = {}
    if "meta" in arrays:
        meta = arrays.pop("meta")
        if meta.dtype.kind != "U" or meta.ndim != 0:
            raise InputError("member `meta` must be a 0-d text array holding JSON")
        try:
            parsed = json.loads(str(meta[()]), parse_constant=_refuse_constant)
        except (ValueError, RecursionError) as exc:
            raise InputError(f"member `meta` is not valid JSON: {exc}") from None
        if not isinstance(parsed, dict):
            raise InputError("member `meta` must hold a JSON object of the metadata fields")
        if "matrices" in parsed:
            raise InputError("member `meta` must not hold `matrices`; they are the members A0 ... C")
        data.update(parsed)
    for key, arr in arrays.items():
        if arr.dtype.kind not in "fiu":
            raise InputError(f"member `{key}` must be a numeric array; got dtype {arr.dtype}")
    lag_arrays = {k: arrays.pop(k) for k in list(arrays) if _lag_member(k) is not None}
    if lag_arrays or "lags" in data:
        data["lags"] = _npz_lags(data.get("lags"), lag_arrays)
    if _GUST_MEMBER in arrays:
        gust = data.get("gust")
        if not isinstance(gust, dict):
            raise InputError(f"member `{_GUST_MEMBER}` needs `gust` = {{\"sigma_w\": ..., \"L_w\": ...}} in `meta`")
        if "force" in gust:
            raise InputError(f"`gust.force` is given both in `meta` and as member `{_GUST_MEMBER}`")
        data["gust"] = {**gust, "force": arrays.pop(_GUST_MEMBER)}
    data["matrices"] = arrays
    return data


def _lag_member(key: str) -> tuple[int, str] | None:
    """``(j, "D")`` for the member name ``lag<j>_D`` (likewise E, F), else None."""
    head, _, kind = key.partition("_")
    if not head.startswith("lag") or kind not in array_fields() or not head[3:].isdigit() or len(head) > 8:
        return None
    return int(head[3:]), kind


def _npz_lags(meta_lags: Any, arrays: dict[str, np.ndarray]) -> list[dict[str, Any]]:
    if not isinstance(meta_lags, list) or not all(isinstance(x, dict) for x in meta_lags):
        raise InputError("member `meta` must hold `lags` = [{\"beta\": ...}, ...] (one per lag<j>_ member set)")
    lags = [dict(x) for x in meta_lags]
    for key, arr in arrays.items():
        j, kind = _lag_member(key) or (0, "")
        if j >= len(lags):
            raise InputError(f"member `{key}` belongs to lag {j}, but `meta` lists {len(lags)} lags")
        if kind in lags[j]:
            raise InputError(f"`lags[{j}].{kind}` is given both in `meta` and as member `{key}`")
        lags[j][kind] = arr
    return lags


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed")


def write(path: str | os.PathLike[str], data: Mapping[str, Any], *, header: str = "") -> None:
    """Write a model dict (the form of :meth:`wingrs.WingModel.to_dict`) to ``.toml`` or ``.npz``.

    Parameters
    ----------
    path : str or path-like
        The file; its suffix chooses the format.
    data : mapping
        The model as plain data.
    header : str, optional
        Comment lines put at the top of a TOML file (each prefixed with ``#``).
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".toml", ".npz"):
        raise InputError(f"{p}: unknown model file type {p.suffix!r}; use .toml or .npz")
    if p.is_dir():
        raise InputError(f"{p}: is a directory")
    try:
        if suffix == ".toml":
            p.write_text(to_toml(data, header=header), encoding="utf-8")
        else:
            meta = {k: data[k] for k in META_FIELDS if data.get(k) is not None}
            meta["version"] = FORMAT_VERSION
            members: dict[str, Any] = {k: np.asarray(v, dtype=float) for k, v in data["matrices"].items()}
            if data.get("reference_length") is not None:
                meta["reference_length"] = data["reference_length"]
            if data.get("lags"):
                meta["lags"] = [{k: v for k, v in lag.items() if np.ndim(v) == 0} for lag in data["lags"]]
                for j, lag in enumerate(data["lags"]):
                    members.update({f"lag{j}_{k}": np.asarray(v, dtype=float) for k, v in lag.items() if np.ndim(v)})
            if data.get("gust") is not None:
                meta["gust"] = {k: v for k, v in data["gust"].items() if k != "force"}
                members[_GUST_MEMBER] = np.asarray(data["gust"]["force"], dtype=float)
            if data.get("control_surfaces"):  # in the JSON metadata (floats written exactly)
                meta["control_surfaces"] = [surface_plain(item) for item in data["control_surfaces"]]
            members["meta"] = np.array(json.dumps(meta))
            with open(p, "wb") as fh:
                np.savez(fh, **members)
    except OSError as exc:
        raise InputError(f"{p}: cannot be written ({exc.strerror or exc})") from None


def to_toml(data: Mapping[str, Any], header: str = "") -> str:
    """The TOML text of a model dict (floats written with ``repr``: an exact round trip).

    Parameters
    ----------
    data : mapping
        The model as plain data (the form of :meth:`wingrs.WingModel.to_dict`).
    header : str, optional
        Comment lines put at the top (each prefixed with ``#``).
    """
    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    lines.append(f"version = {FORMAT_VERSION}")
    for key in ("name", "notes"):
        if data.get(key) is not None:
            lines.append(f"{key} = {toml_str(str(data[key]))}")
    for key, what in (("dofs", "degrees of freedom q"), ("inputs", "force inputs f"),
                      ("outputs", "outputs (the q)")):
        if data.get(key) is not None:
            lines.append(f"# names of the {what}")
            lines.append(f"{key} = [" + ", ".join(toml_str(n) for n in data[key]) + "]")
    if data.get("design_speed") is not None:
        lines.append(f"design_speed = {toml_float(data['design_speed'])}")
    if data.get("speed_range") is not None:
        lo, hi = data["speed_range"]
        lines.append(f"speed_range = [{toml_float(lo)}, {toml_float(hi)}]")
    if data.get("reference_length") is not None:
        lines.append("# b of the lag roots -beta v / b")
        lines.append(f"reference_length = {toml_float(data['reference_length'])}")
    units = data.get("units") or {}
    if units:
        lines += ["", "[units]"] + [f"{k} = {toml_str(str(v))}" for k, v in units.items()]
    lines += ["", "# M(s, v) = A0 s^2 + (A1 + v B) s + (A2 + v^2 C); 0 means no such term", "[matrices]"]
    for key in MATRIX_FIELDS:
        if key in data["matrices"]:
            lines.append(f"# {_MEANING[key]}")
            lines.append(f"{key} = {toml_matrix(data['matrices'][key])}")
    for lag in data.get("lags") or ():
        lines += ["", "# aerodynamic lag term v^2 D s / (s + beta v / b), D = E F when factored", "[[lags]]"]
        lines += [f"{k} = {toml_value(v)}" for k, v in lag.items()]
    if data.get("gust") is not None:
        lines += _toml_gust(data["gust"])
    for item in data.get("control_surfaces") or ():
        lines += surface_toml(item)
    return "\n".join(lines) + "\n"


def _toml_gust(gust: Mapping[str, Any]) -> list[str]:
    """The ``[gust]`` table's lines (see the module for the fields)."""
    lines = ["", "# vertical gust: loads f = v force Psi(s b / v) w_g, Psi = Kussner's approximation or 1 "
             "(kussner = false);", "# turbulence of intensity sigma_w (speed unit) and scale length L_w "
             "(length unit)", "[gust]",
             "force = [" + ", ".join(toml_float(x) for x in np.asarray(gust["force"], dtype=float).ravel()) + "]",
             f"sigma_w = {toml_float(gust['sigma_w'])}", f"L_w = {toml_float(gust['L_w'])}"]
    if "kussner" in gust:
        lines.append(f"kussner = {'true' if gust['kussner'] else 'false'}")
    if "form" in gust:
        lines.append(f"form = {toml_str(str(gust['form']))}")
    if gust.get("speeds") is not None:
        lines.append("speeds = [" + ", ".join(toml_float(v) for v in gust["speeds"]) + "]")
    return lines
