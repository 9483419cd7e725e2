"""Writing a report to its directory: the checks made before any work, the files, and what was written.

Holds: :class:`ReproductionReport` (what :func:`wingrs.report.reproduce` and
:func:`wingrs.report.model_report` return), :func:`check_output` (an output directory refused before any
long work), :func:`write` (the document as HTML or Markdown, its PNGs and ``report.json``),
:func:`warning_section`, :func:`stamp`, :func:`versions` and :func:`log_warnings`.
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import os
import platform
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..._plain import plain
from ..._validation import as_int
from ...errors import InputError
from ...thesis.checks import Verdict
from .blocks import Block, Cell, Document, Paragraph, Section, Table
from .figures import render_all
from .writers import figure_path, to_html, to_markdown

__all__ = ["ReproductionReport", "check_output", "write", "warning_section", "stamp", "versions", "log_warnings",
           "log"]

log = logging.getLogger("wingrs.report")


@dataclass
class ReproductionReport:
    """What :func:`wingrs.report.reproduce` or :func:`wingrs.report.model_report` produced.

    Attributes
    ----------
    out_dir, report_path : Path
        The directory and the report file.
    figures : dict
        Figure key -> PNG path.
    verdicts : list of Verdict
        The printed numbers' verdicts (the thesis reproduction; empty for a model report).
    claims : list of Claim
        The thesis's claims checked (empty for a model report).
    data : ReproductionData or None
        The thesis chapters' data (None for a model report).
    study : ModelStudy or None
        The model study.
    document : Document or None
        The document written.
    extra : dict
        Anything else computed (the chapter beyond the thesis).
    """

    out_dir: Path
    report_path: Path
    figures: dict[str, Path]
    verdicts: list[Verdict]
    claims: list[Any]
    data: Any
    study: Any = None
    document: Document | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def counts(self) -> dict[str, int]:
        """Number of printed values per verdict."""
        out: dict[str, int] = {}
        for v in self.verdicts:
            out[v.verdict] = out.get(v.verdict, 0) + 1
        return out


def check_output(out_dir: str | Path, fmt: str, runs: Any) -> tuple[Path, int]:
    """Refuse, before any work, an output the report could not write.

    Parameters
    ----------
    out_dir : str or Path
        Output directory (created if missing; must not be a file, must be writable).
    fmt : str
        ``"html"`` or ``"md"``.
    runs : int
        Monte Carlo runs (>= 2).

    Returns
    -------
    Path, int
        The directory and the checked run count.
    """
    if fmt not in ("html", "md"):
        raise InputError(f"`format` must be 'html' or 'md'; got {fmt!r}")
    n = as_int(runs, "runs", minimum=2)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"output path {str(out)!r} is a file, not a directory")
    parent = out if out.exists() else next((p for p in out.parents if p.exists()), Path("."))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"output directory {str(out)!r} is not writable")
    try:
        (out / "figures").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the output directory {str(out)!r}: {exc.strerror}") from None
    return out, n


def warning_section(caught: list[warnings.WarningMessage]) -> Section:
    """The report's last section: every warning raised while it was computed, once each with its count (none is
    silent)."""
    counts: dict[tuple[str, str], int] = {}
    for w in caught:
        key = (w.category.__name__, str(w.message))
        counts[key] = counts.get(key, 0) + 1
    rows: list[list[Cell]] = [[cat, msg, str(n)] for (cat, msg), n in sorted(counts.items())]
    blocks: list[Block] = [Paragraph(f"{len(caught)} warnings ({len(counts)} different) were raised while this report "
                                     "was computed; each is listed once with how often it was raised." if caught else
                                     "No warning was raised while this report was computed.")]
    if rows:
        blocks.append(Table(["warning", "message", "times"], rows, css="warnings"))
    return Section("Warnings raised while computing", blocks, anchor="warnings")


def versions() -> str:
    """The versions of wingrs, numpy and Python, in one line."""
    from ..._core import __version__

    return f"wingrs {__version__}, numpy {np.__version__}, Python {platform.python_version()}"


def stamp(what: str, seed: int, runs: int, timestamp: bool) -> str:
    """The report's header line: what made it, with the seed and runs (and the time, the only line that varies)."""
    base = f"wingrs {what} (seed {seed}, {runs} runs)"
    if not timestamp:
        return base
    return f"Generated {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} by {base}"


def write(doc: Document, out: Path, fmt: str, summary: dict[str, Any],
           early: dict[str, bytes] | None = None, workers: int | None = None) -> tuple[Path, dict[str, Path]]:
    """Write the document (``report.html`` or ``report.md``), its figures (PNGs under ``figures/``) and
    ``report.json``; figures already drawn (``early``, key -> PNG) are not drawn again."""
    figs = doc.figures()
    done = early or {}
    late = render_all([f.spec for f in figs if f.spec.key not in done], workers)
    it = iter(late)
    pngs = [done[f.spec.key] if f.spec.key in done else next(it) for f in figs]
    paths: dict[str, Path] = {}
    for f, png in zip(figs, pngs, strict=True):
        path = out / figure_path(f)
        path.write_bytes(png)
        paths[f.spec.key] = path
    text = to_html(doc, {f.spec.key: p for f, p in zip(figs, pngs, strict=True)}) if fmt == "html" \
        else to_markdown(doc)
    report = out / ("report.html" if fmt == "html" else "report.md")
    report.write_text(text, encoding="utf-8")
    (out / "report.json").write_text(json.dumps(plain(summary), indent=1, default=float, allow_nan=False) + "\n",
                                     encoding="utf-8")
    return report, paths


def log_warnings(caught: list[warnings.WarningMessage]) -> None:
    """One log line when warnings were raised while the report was computed (they are listed in it)."""
    if caught:
        log.warning("%d warnings while computing, listed in the report (section 'Warnings raised while computing')",
                    len(caught))
