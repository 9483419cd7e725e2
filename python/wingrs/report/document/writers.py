"""Writers: a :class:`~wingrs.report.document.blocks.Document` as self-contained HTML (jinja2) or Markdown.

Holds: :func:`to_html` (one file, the stylesheet and every PNG inlined) and
:func:`to_markdown` (the PNGs beside it, under ``figures/``). The writers read only the
document and the figures' bytes.
"""

from __future__ import annotations

import base64
import re
from importlib import resources

from .blocks import Badge, Document, Figure, Link, Matrix, Paragraph, Section, Table, slug

__all__ = ["to_html", "to_markdown", "figure_path"]

_NUMERIC = re.compile(r"^[-+]?(\d[\d.]*([eE][-+]?\d+)?|inf|n/a)( %)?$")


def figure_path(fig: Figure) -> str:
    """Where the Markdown report expects a figure's PNG (relative to the report)."""
    return f"figures/{fig.anchor}.png"


def _environment() -> object:
    import jinja2

    env = jinja2.Environment(loader=jinja2.PackageLoader("wingrs.report.document", "templates"), autoescape=True,
                             trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)
    env.filters["slug"] = slug
    env.tests.update({
        "badge": lambda x: isinstance(x, Badge), "link": lambda x: isinstance(x, Link),
        "matrix": lambda x: isinstance(x, Matrix), "paragraph": lambda x: isinstance(x, Paragraph),
        "table": lambda x: isinstance(x, Table), "figure": lambda x: isinstance(x, Figure),
        "numeric_text": lambda x: isinstance(x, str) and bool(_NUMERIC.match(x.strip())),
    })
    return env


def to_html(doc: Document, pngs: dict[str, bytes]) -> str:
    """The document as one HTML file.

    Parameters
    ----------
    doc : Document
    pngs : dict
        Figure key -> PNG bytes.

    Returns
    -------
    str
    """
    env = _environment()
    css = resources.files("wingrs.report.document").joinpath("templates/style.css").read_text(encoding="utf-8")
    images = {k: base64.b64encode(v).decode("ascii") for k, v in pngs.items()}
    template = env.get_template("report.html.j2")  # type: ignore[attr-defined]
    return str(template.render(doc=doc, css=css, images=images))


def _md_cell(c: object) -> str:
    if isinstance(c, Badge):
        return f"**{c.verdict}**"
    if isinstance(c, Link):
        return f"[{c.text}](#{c.target})"
    if isinstance(c, Matrix):
        return "[" + "; ".join(", ".join(r) for r in c.rows()) + "]"
    return str(c).replace("|", "\\|").replace("\n", " ")


def _md_blocks(sec: Section, level: int) -> list[str]:
    out = [f"<a id=\"{sec.anchor}\"></a>\n\n{'#' * level} {sec.title}\n"]
    for b in sec.blocks:
        if isinstance(b, Paragraph):
            links = " " + ", ".join(f"[{lk.text}](#{lk.target})" for lk in b.links) if b.links else ""
            out.append(b.text + links + "\n")
        elif isinstance(b, Table):
            lines = ["| " + " | ".join(_md_cell(h) for h in b.head) + " |", "|" + "---|" * len(b.head)]
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in b.rows]
            out.append("\n".join(lines) + "\n")
        elif isinstance(b, Figure):
            out.append(f"<a id=\"{b.anchor}\"></a>\n\n![Figure {b.number}: {b.spec.title}]({figure_path(b)})\n\n"
                       f"*Figure {b.number}. {b.spec.title}*\n")
        elif isinstance(b, Matrix):
            out.append(_md_cell(b) + "\n")
    for c in sec.children:
        out.extend(_md_blocks(c, level + 1))
    return out


def to_markdown(doc: Document) -> str:
    """The document as Markdown (figures referenced under ``figures/``).

    Parameters
    ----------
    doc : Document

    Returns
    -------
    str
    """
    parts = [f"# {doc.title}\n", doc.stamp + "\n"]
    parts += _md_blocks(doc.summary, 2)
    parts.append("## Contents\n")
    parts += [f"{i}. [{s.title}](#{s.anchor})" for i, s in enumerate(doc.sections, 1)]
    parts.append("")
    for s in doc.sections:
        parts += _md_blocks(s, 2)
    return "\n".join(parts)
