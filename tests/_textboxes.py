"""Where a figure's texts land once drawn: none may be clipped by the figure's edge or overlap another.

The report's simple figures are placed with fixed margins (plotting.figure.fixed_margins) instead of
the constrained layout, which measured every label; this is the check that the margins are enough.
"""

from __future__ import annotations

import itertools

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text


def _drawn_texts(fig, renderer) -> list:
    """(text, box in pixels) of every non-empty text the figure draws; of tick labels, only those of
    the ticks drawn (matplotlib keeps labels of ticks outside the view limits, undrawn); 3-D axes,
    which place their labels themselves, are left out."""
    skip, texts = set(), []
    for ax in fig.axes:
        if ax.name == "3d":
            skip.update(ax.findobj(Text))
            continue
        for axis in (ax.xaxis, ax.yaxis):
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                skip.update((tick.label1, tick.label2))
            for tick in axis._update_ticks():  # the ticks inside the view limits: the ones drawn
                texts += [lab for lab in (tick.label1, tick.label2) if lab.get_visible()]
    texts += [t for t in fig.findobj(Text) if t not in skip]
    out = []
    for t in texts:
        if t.get_visible() and t.get_text().strip():
            box = t.get_window_extent(renderer)
            if box.width > 0 and box.height > 0:
                out.append((t, box))
    return out


def text_problems(fig, dpi: float) -> list[str]:
    """Texts of ``fig`` drawn at ``dpi`` that stick out of the figure or overlap another (0.5 px slack)."""
    fig.dpi = dpi
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    W, H = fig.bbox.width, fig.bbox.height
    boxes = _drawn_texts(fig, canvas.get_renderer())
    out = [f"clipped: {t.get_text()!r}" for t, b in boxes
           if b.x0 < -0.5 or b.y0 < -0.5 or b.x1 > W + 0.5 or b.y1 > H + 0.5]
    for (t1, b1), (t2, b2) in itertools.combinations(boxes, 2):
        if min(b1.x1, b2.x1) - max(b1.x0, b2.x0) > 0.5 and min(b1.y1, b2.y1) - max(b1.y0, b2.y0) > 0.5:
            out.append(f"overlap: {t1.get_text()!r} / {t2.get_text()!r}")
    return out
