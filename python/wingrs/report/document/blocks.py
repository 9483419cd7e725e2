"""The report as a document value: sections of paragraphs, tables, matrices and figures.

Holds: the block types a writer renders (:class:`Paragraph`, :class:`Table`,
:class:`Matrix`, :class:`Figure`, :class:`Link`, :class:`Badge`), :class:`Section`,
:class:`Document`, and the number formatting every writer shares. Builders turn computed
data into a Document; the writers (HTML, Markdown) read only the Document.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from .figures import FigureSpec

__all__ = ["Link", "Badge", "Matrix", "Paragraph", "Table", "Figure", "Section", "Document", "fmt", "slug", "Cell",
           "Block"]


def fmt(x: float, digits: int = 5) -> str:
    """A number to ``digits`` significant figures, in plain or scientific notation as fits.

    Parameters
    ----------
    x : float
        The number.
    digits : int, optional
        Significant figures.

    Returns
    -------
    str
    """
    x = float(x)
    if not np.isfinite(x):
        return "inf" if x > 0 else ("-inf" if x < 0 else "n/a")
    if x == 0:
        return "0"
    a = abs(x)
    if 1e-3 <= a < 10 ** digits:
        s = f"{x:.{digits}g}"
        return s if "e" not in s else f"{x:.{digits - 1}e}"
    return f"{x:.{digits - 1}e}"


def slug(text: str) -> str:
    """An anchor name made of the text's letters and digits."""
    return re.sub(r"-+", "-", "".join(ch if ch.isalnum() else "-" for ch in text.lower())).strip("-")


@dataclass(frozen=True)
class Link:
    """A link to a section or figure of the same document."""

    text: str
    target: str


@dataclass(frozen=True)
class Badge:
    """A verdict, shown coloured."""

    verdict: str


@dataclass(frozen=True)
class Matrix:
    """A small matrix (or vector), shown as a table of numbers."""

    values: np.ndarray
    digits: int = 5

    def rows(self) -> list[list[str]]:
        """The entries as strings, row by row."""
        a = np.atleast_2d(np.asarray(self.values, dtype=float))
        return [[fmt(x, self.digits) for x in row] for row in a]


Cell = str | Link | Badge | Matrix


@dataclass(frozen=True)
class Paragraph:
    """Text, with optional links after it."""

    text: str
    links: tuple[Link, ...] = ()


@dataclass(frozen=True)
class Table:
    """A table: a header row and rows of cells."""

    head: list[str]
    rows: list[list[Cell]]
    css: str = ""
    caption: str = ""


@dataclass(frozen=True)
class Figure:
    """A figure drawn by its spec; ``number`` is the report's figure number."""

    spec: FigureSpec
    number: str

    @property
    def anchor(self) -> str:
        """The figure's anchor."""
        return f"fig-{slug(self.spec.key)}"


Block = Paragraph | Table | Figure | Matrix


@dataclass
class Section:
    """A titled part of the document, with blocks and subsections."""

    title: str
    blocks: list[Block] = field(default_factory=list)
    children: list[Section] = field(default_factory=list)
    anchor: str = ""

    def __post_init__(self) -> None:
        if not self.anchor:
            self.anchor = slug(self.title)

    def walk(self) -> list[Section]:
        """This section and every subsection, in order."""
        out = [self]
        for c in self.children:
            out.extend(c.walk())
        return out

    def figures(self) -> list[Figure]:
        """Every figure in this section and below."""
        return [b for s in self.walk() for b in s.blocks if isinstance(b, Figure)]


@dataclass
class Document:
    """The whole report."""

    title: str
    stamp: str
    summary: Section
    sections: list[Section]

    def figures(self) -> list[Figure]:
        """Every figure, in order."""
        return [f for s in [self.summary, *self.sections] for f in s.figures()]
