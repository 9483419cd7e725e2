"""Figures of the report: how one is specified, drawn, checked and rendered to PNG.

Holds: :class:`FigureSpec` (a key, a title and a function that fills a matplotlib
``Figure``), :func:`draw` (the matplotlib figure of a spec, nothing saved),
:func:`missing_labels` (axes without a label or a unit), and :func:`render_all`
(PNGs of many specs, in parallel worker processes where the platform forks). Uses
matplotlib's object-oriented API only (no pyplot state), so the bytes depend only on the
data.
"""

from __future__ import annotations

import functools
import io
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["FigureSpec", "draw", "render_png", "render_all", "Rendering", "missing_labels", "unit_of"]

_DPI = 80
_TITLES: Any = {"axes.titley": 1.0, "axes.titlepad": 6.0}  # rc keys are typed as literals
# Glyphs drawn as FreeType outlines without hinting: a third less time per text than matplotlib's default
# (forced auto-hinting), the same letters to the eye at 80 dpi.
_GLYPHS: Any = {"text.hinting": "no_hinting"}


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Attributes
    ----------
    key : str
        Identifier (a thesis figure number such as ``"7.7"``, or a name).
    title : str
        What the figure shows (the caption).
    draw : callable
        Fills a matplotlib ``Figure``.
    size : tuple of float
        Width and height in inches.
    gaps : tuple of float
        Horizontal and vertical space between panels, in inches.
    """

    key: str
    title: str
    draw: Callable[[Any], None]
    size: tuple[float, float] = (6.4, 4.0)
    gaps: tuple[float, float] = (0.95, 0.75)


def draw(spec: FigureSpec) -> Any:
    """The matplotlib figure of a spec (not saved).

    Parameters
    ----------
    spec : FigureSpec

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib
    from matplotlib.figure import Figure

    fig = Figure(figsize=spec.size, dpi=_DPI)
    # Titles at a fixed height above each panel (no panel of the report has labels on top), so that drawing
    # does not lay every panel's ticks out twice to place its title.
    with matplotlib.rc_context(_TITLES):
        spec.draw(fig)
    _lean_ticks(fig)
    _arrange(fig, spec.gaps)
    return fig


# Plain-text exponents for the log-axis labels: "\u00b9\u2070\u207b\u00b3" instead of mathtext's 10^{-3}.
_SUPERSCRIPT = str.maketrans("0123456789-\u2212", "\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079"
                             "\u207b\u207b")


def _lean_ticks(fig: Any) -> None:
    """Ticks a reader uses, and no more: drawing a figure's ticks is most of its cost.

    Where a panel kept matplotlib's default tick locators, the linear axes get 3 to 6 ticks at steps of
    1, 2 or 5 (short labels; matplotlib's default makes one per ~30 points of axis length), and every
    locator gives only the ticks inside the view (matplotlib makes a tick object for each location it is
    given, drawn or not). Logarithmic axes spanning more than 1.5 decades keep their minor ticks at 2 and
    5 only (none beyond 3 decades), and their labels are plain text with superscript digits (``10\u2075``)
    instead of mathtext; narrower ones keep the minor ticks, whose labels then carry the values.
    """
    from matplotlib.ticker import AutoLocator, LogFormatterSciNotation, LogLocator, MaxNLocator, NullLocator

    in_view, plain_log = _tickers()
    for ax in [*fig.get_axes(), *(child for parent in fig.get_axes() for child in parent.child_axes)]:  # colour bars
        for axis, lim in ((ax.xaxis, ax.get_xlim), (ax.yaxis, ax.get_ylim)):
            major, minor = axis.get_major_locator(), axis.get_minor_locator()
            if type(major) is AutoLocator:
                axis.set_major_locator(in_view(MaxNLocator(nbins=5, steps=[1, 2, 5, 10], min_n_ticks=3)))
            elif type(major) is LogLocator:
                axis.set_major_locator(in_view(major))
                lo, hi = sorted(abs(x) for x in lim())
                if type(minor) is LogLocator and hi > lo > 0 and hi / lo > 10**1.5:
                    base = axis.get_transform().base
                    axis.set_minor_locator(in_view(LogLocator(base, subs=(2.0, 5.0))) if hi / lo <= 1e3
                                           else NullLocator())
            for get, put in ((axis.get_major_formatter, axis.set_major_formatter),
                             (axis.get_minor_formatter, axis.set_minor_formatter)):
                f = get()
                if type(f) is LogFormatterSciNotation:
                    put(plain_log(base=axis.get_transform().base, labelOnlyBase=f.labelOnlyBase,
                                  minor_thresholds=f.minor_thresholds))


@functools.cache
def _tickers() -> tuple[Any, Any]:
    """The locator wrapper of :func:`_lean_ticks` (ticks inside the view only) and its plain-text log formatter."""
    import numpy as np
    from matplotlib.ticker import Locator, LogFormatterSciNotation

    class InView(Locator):
        """The locations of another locator that lie inside the view (matplotlib's own test, to 1e-10)."""

        def __init__(self, inner: Any) -> None:
            self.inner = inner

        def set_axis(self, axis: Any) -> None:
            super().set_axis(axis)
            self.inner.set_axis(axis)

        def tick_values(self, vmin: float, vmax: float) -> Any:
            return self.inner.tick_values(vmin, vmax)

        def nonsingular(self, v0: float, v1: float) -> Any:
            return self.inner.nonsingular(v0, v1)

        def view_limits(self, vmin: float, vmax: float) -> Any:
            return self.inner.view_limits(vmin, vmax)

        def __call__(self) -> Any:
            locs = np.asarray(self.inner())
            axis: Any = self.axis
            t = axis.get_transform()
            lo, hi = sorted(t.transform(axis.get_view_interval()))
            tol = 1e-10 * (hi - lo)
            with np.errstate(invalid="ignore", divide="ignore"):
                x = t.transform(locs) if locs.size else locs
            return locs[(x >= lo - tol) & (x <= hi + tol)]

    class PlainLog(LogFormatterSciNotation):
        """matplotlib's log labels with the exponent in superscript digits instead of mathtext."""

        def __call__(self, x: float, pos: Any = None) -> str:
            s = str(super().__call__(x, pos))
            if not s.startswith("$"):
                return s
            s = s.removeprefix("$\\mathdefault{").removesuffix("}$").replace("\\times", "\u00d7")
            head, _, power = s.partition("^{")
            return head + power.rstrip("}").translate(_SUPERSCRIPT)

    return InView, PlainLog


def _arrange(fig: Any, gaps: tuple[float, float]) -> None:
    """Margins and gaps in inches (room for labels and titles), cheaper than a layout engine."""
    specs = [ax.get_subplotspec() for ax in fig.get_axes() if ax.get_subplotspec() is not None]
    if not specs:
        return
    rows, cols = specs[0].get_gridspec().get_geometry()
    w, h = fig.get_size_inches()
    left, right, top, bottom = 0.85, 0.25, 0.45, 0.55
    hgap, vgap = gaps
    aw = max((w - left - right - (cols - 1) * hgap) / cols, 0.5)
    ah = max((h - top - bottom - (rows - 1) * vgap) / rows, 0.5)
    fig.subplots_adjust(left=left / w, right=1 - right / w, top=1 - top / h, bottom=bottom / h,
                        wspace=hgap / aw, hspace=vgap / ah)


def render_png(spec: FigureSpec) -> bytes:
    """The PNG bytes of a spec (deterministic: no timestamp or software metadata).

    Parameters
    ----------
    spec : FigureSpec
    """
    import matplotlib

    fig = draw(spec)
    buf = io.BytesIO()
    with matplotlib.rc_context(_GLYPHS):
        fig.savefig(buf, format="png", metadata={"Software": None}, pil_kwargs={"compress_level": 2})
    return buf.getvalue()


def unit_of(label: str) -> str:
    """The unit in a label's closing parentheses (``"time (s)"`` -> ``"s"``; nested ones are kept whole:
    ``"v (U/(b omega))"`` -> ``"U/(b omega)"``), or ``""``."""
    text = label.rstrip()
    if not text.endswith(")"):
        return ""
    depth = 0
    for i in range(len(text) - 1, -1, -1):
        depth += {")": 1, "(": -1}.get(text[i], 0)
        if depth == 0:
            return text[i + 1:-1].strip()
    return ""


def missing_labels(fig: Any) -> list[str]:
    """The axes of ``fig`` whose x or y label is missing or has no unit in parentheses.

    Colour bars and inset axes are checked too; an axis without numbered ticks (turned off, or shared and
    numbered on another panel) needs no label.

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    list of str
        One description per problem (empty when every axis is labelled with its unit).
    """
    out = []
    for i, ax in enumerate(fig.get_axes()):
        name = ax.get_title() or ax.get_label() or f"axes {i}"
        for which, label, sides in (("x", ax.get_xlabel(), ("labelbottom", "labeltop")),
                                    ("y", ax.get_ylabel(), ("labelleft", "labelright"))):
            axis = getattr(ax, f"{which}axis")
            params = axis.get_tick_params(which="major")
            numbered = any(params.get(side, side in ("labelbottom", "labelleft")) for side in sides)
            shown = axis.get_visible() and len(axis.get_majorticklocs()) > 0 and numbered
            if shown and not (label and unit_of(label)):
                out.append(f"{name}: {which} label {label!r}")
    return out


_SPECS: Sequence[FigureSpec] = ()

#: How much lower the drawing workers run than the caller (``os.nice``): what the caller computes
#: meanwhile is what the rest waits for, and the workers take the CPU it leaves.
NICE = 10


def _worker_start() -> None:
    """A drawing worker: Ctrl-C is the caller's to handle (it stops the workers), and a lower priority."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if NICE and hasattr(os, "nice"):
        try:
            os.nice(NICE)
        except OSError:  # not permitted: the same priority then
            pass


def _render_index(i: int) -> bytes:
    return render_png(_SPECS[i])


class Rendering:
    """PNGs of some specs being drawn by forked worker processes while the caller goes on; :meth:`get` waits.

    Parameters
    ----------
    specs : sequence of FigureSpec
    workers : int
        Processes (1 leaves the other cores to the caller). Without ``fork``, or with ``workers`` 0,
        the figures are drawn in :meth:`get`.
    """

    def __init__(self, specs: Sequence[FigureSpec], workers: int) -> None:
        global _SPECS
        import multiprocessing as mp

        self.specs = list(specs)
        self._pool: Any = None
        self._async: Any = None
        self._pngs: list[bytes] | None = None
        if workers < 1 or not self.specs or "fork" not in mp.get_all_start_methods():
            return
        # Imported once here, not once in every worker (about 0.6 s each).
        import matplotlib.backends.backend_agg  # noqa: F401
        import matplotlib.figure  # noqa: F401

        # Largest figures first, so that the workers finish together.
        self._order = sorted(range(len(self.specs)), key=lambda i: -self.specs[i].size[0] * self.specs[i].size[1])
        _SPECS = self.specs
        try:
            self._pool = mp.get_context("fork").Pool(min(workers, len(self.specs)), initializer=_worker_start)
        finally:
            _SPECS = ()
        self._async = self._pool.map_async(_render_index, self._order, chunksize=1)

    def get(self) -> list[bytes]:
        """The PNGs, in the order of the specs (waits for the workers)."""
        if self._pngs is None and self._pool is not None:
            try:
                self._async.wait()
            finally:
                self.close()
        if self._pngs is None:  # no workers, or they were stopped before they finished
            self._pngs = [render_png(s) for s in self.specs]
        return list(self._pngs)

    def close(self) -> None:
        """Stop the workers; what they have not finished, :meth:`get` draws here."""
        if self._pool is None:
            return
        pool, self._pool = self._pool, None
        ready = self._async.ready()
        try:
            if ready:
                pngs = self._async.get()  # raises the error of a figure that failed
                out: list[bytes] = [b""] * len(self.specs)
                for i, png in zip(self._order, pngs, strict=True):
                    out[i] = png
                self._pngs = out
        finally:
            if ready:
                pool.close()
            else:
                pool.terminate()
            pool.join()


def render_all(specs: Sequence[FigureSpec], workers: int | None = None) -> list[bytes]:
    """PNGs of ``specs``, in order, drawn by up to ``workers`` forked processes.

    Parameters
    ----------
    specs : sequence of FigureSpec
    workers : int, optional
        Processes (default: the CPU count; 1, or a platform without ``fork``, draws here).

    Returns
    -------
    list of bytes
    """
    n = workers or os.cpu_count() or 1
    return Rendering(specs, n if n > 1 and len(specs) >= 4 else 0).get()
