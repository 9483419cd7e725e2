"""The document layer both reports share: what a report is made of and how it is written.

Holds (re-exports): ``blocks`` (the document value: sections of paragraphs, tables, matrices and
figures, and the number formatting), ``figures`` (figure specs drawn apart from the data, in forked
workers), ``panels`` (figure panels both reports draw), ``writers`` (HTML and Markdown) and ``output``
(the output directory, the files written, the warnings section, :class:`ReproductionReport`).
"""

from .blocks import Badge, Block, Cell, Document, Figure, Link, Matrix, Paragraph, Section, Table, fmt, slug
from .figures import FigureSpec, Rendering, render_all, render_png
from .output import ReproductionReport, check_output
from .writers import to_html, to_markdown

__all__ = ["Badge", "Block", "Cell", "Document", "Figure", "Link", "Matrix", "Paragraph", "Section", "Table", "fmt",
           "slug", "FigureSpec", "Rendering", "render_all", "render_png", "ReproductionReport", "check_output",
           "to_html", "to_markdown"]
