"""Figures drawn by forked workers (Rendering) are the figures drawn here, byte for byte; a failing
figure raises its error; stopped workers leave the figures to get()."""

from __future__ import annotations

import numpy as np
import pytest

from wingrs.report.document.figures import FigureSpec, Rendering, render_all, render_png


def _line(k):
    def draw(fig):
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(np.arange(10.0), np.arange(10.0) ** (1 + k / 10))
        ax.set_xlabel("time (s)")
        ax.set_ylabel("q (m)")
    return draw


def _broken(fig):
    raise ValueError("no data for this panel")


SPECS = [FigureSpec(f"F{k}", f"figure {k}", _line(k), size=(3.0 + k / 4, 2.0)) for k in range(5)]


@pytest.mark.parametrize("workers", [0, 1, 2])
def test_workers_draw_the_same_bytes_in_the_order_of_the_specs(workers):
    here = [render_png(s) for s in SPECS]
    assert Rendering(SPECS, workers).get() == here
    assert render_all(SPECS, workers or 1) == here


def test_get_twice_returns_the_same():
    r = Rendering(SPECS, 2)
    assert r.get() == r.get()


def test_a_failing_figure_raises_its_error():
    r = Rendering([*SPECS[:2], FigureSpec("bad", "broken", _broken)], 2)
    with pytest.raises(ValueError, match="no data for this panel"):
        r.get()


def test_closed_before_it_finished_get_draws_here():
    r = Rendering(SPECS, 2)
    r.close()  # possibly before the workers finished: what they did not finish is drawn by get
    assert r.get() == [render_png(s) for s in SPECS]
