"""Texts that fit a narrow figure (one IEEE column): find the texts that overlap another text or a legend, or
leave the figure (:func:`text_problems`, matplotlib's own window extents after a draw), and fix them
(:func:`fit_texts`): long labels and titles wrapped at spaces, crowded tick labels turned or made smaller, what
still does not fit made smaller, a round at a time until nothing overlaps."""

from __future__ import annotations

import textwrap
from collections.abc import Iterator
from dataclasses import dataclass

from matplotlib.axis import Axis, XAxis
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.text import Text
from matplotlib.transforms import Bbox

#: the smallest font a fitted text is given (points)
MIN_FONT_PT = 5.0
#: how much smaller a text gets per round that it still does not fit
SHRINK = 0.88
#: rounds of fitting (each draws the figure once)
MAX_ROUNDS = 10
#: display units (pixels at the figure's dpi) two extents may share before they count as overlapping
TOLERANCE_PX = 0.5


@dataclass(frozen=True)
class Placed:
    """A drawn text, its extent (display units), and the axis whose tick label it is (None: not a tick label)."""

    text: Text
    extent: Bbox
    tick_axis: Axis | None


def _tick_labels(figure: Figure) -> tuple[dict[int, Axis], set[int]]:
    """Every tick label's axis (by ``id``), and the labels of ticks outside their axis's view (not drawn)."""
    axis_of: dict[int, Axis] = {}
    hidden: set[int] = set()
    for axes in figure.axes:
        for axis in (axes.xaxis, axes.yaxis):
            low, high = sorted(axis.get_view_interval())
            slack = 1e-9 * abs(high - low)
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                for label in (tick.label1, tick.label2):
                    axis_of[id(label)] = axis
                    if not low - slack <= tick.get_loc() <= high + slack:
                        hidden.add(id(label))
    return axis_of, hidden


def placed_texts(figure: Figure) -> Iterator[Placed]:
    """Every drawn, non-empty text of a drawn figure outside legends (their own layout keeps them apart)."""
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    in_legend = {id(t) for legend in figure.findobj(Legend) for t in legend.findobj(Text)}
    axis_of, hidden = _tick_labels(figure)
    for text in figure.findobj(Text):
        if id(text) in in_legend or id(text) in hidden or not text.get_visible() or not text.get_text().strip():
            continue
        if text.axes is not None and not text.axes.get_visible():
            continue
        yield Placed(text, text.get_window_extent(renderer), axis_of.get(id(text)))


def _draw(figure: Figure) -> None:
    if not isinstance(figure.canvas, FigureCanvasAgg):
        FigureCanvasAgg(figure)
    figure.canvas.draw()


def _collisions(figure: Figure) -> list[tuple[Placed | Legend, Placed | Legend | None]]:
    """(text or legend, what it collides with: another text, a legend, or None for leaving the figure)."""
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    texts = list(placed_texts(figure))
    page = figure.bbox.padded(TOLERANCE_PX)
    found: list[tuple[Placed | Legend, Placed | Legend | None]] = []
    for placed in texts:
        e = placed.extent
        if e.x0 < page.x0 or e.y0 < page.y0 or e.x1 > page.x1 or e.y1 > page.y1:
            found.append((placed, None))
    for legend in figure.findobj(Legend):
        if not legend.get_visible():
            continue
        whole = legend.get_window_extent(renderer)
        if whole.x0 < page.x0 or whole.y0 < page.y0 or whole.x1 > page.x1 or whole.y1 > page.y1:
            found.append((legend, None))
        box = whole.padded(-TOLERANCE_PX)
        found += [(placed, legend) for placed in texts if placed.extent.overlaps(box)]
    shrunk = [placed.extent.padded(-TOLERANCE_PX) for placed in texts]
    for i, first in enumerate(texts):
        for j in range(i + 1, len(texts)):
            if shrunk[i].overlaps(shrunk[j]):
                found.append((first, texts[j]))
    return found


def _describe(placed: Placed | Legend, other: Placed | Legend | None) -> str:
    if isinstance(placed, Legend):
        return f"the legend {placed.get_title().get_text()!r} leaves the figure"
    if other is None:
        return f"{placed.text.get_text()!r} leaves the figure"
    if isinstance(other, Legend):
        return f"{placed.text.get_text()!r} under a legend"
    return f"{placed.text.get_text()!r} over {other.text.get_text()!r}"


def text_problems(figure: Figure) -> list[str]:
    """Draw ``figure`` (its layout engine runs) and name each text that leaves it, lies under a legend or overlaps
    another text (tick labels included), one line each; ``[]`` when every text is clear."""
    _draw(figure)
    return [_describe(placed, other) for placed, other in _collisions(figure)]


def _wrapped(text: str, narrower: float) -> str | None:
    """``text`` wrapped at spaces to ``narrower`` of its longest line's length, or None when it cannot wrap."""
    lines = text.split("\n")
    longest = max(len(line) for line in lines)
    width = max(6, int(longest * narrower))
    wrapped = "\n".join(part for line in lines for part in (textwrap.wrap(line, width, break_long_words=False,
                                                                          break_on_hyphens=False) or [""]))
    return wrapped if wrapped != text else None


def _shrink(text: Text) -> bool:
    size = float(text.get_fontsize())
    if size <= MIN_FONT_PT:
        return False
    text.set_fontsize(max(MIN_FONT_PT, size * SHRINK))
    return True


def _fix_tick_labels(axis: Axis, crowded: bool) -> None:
    """Tick labels in the way: an x axis's labels that crowd each other turned upright first, then all of the
    axis's labels made smaller."""
    labels = [t for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()] for t in (tick.label1, tick.label2)]
    if crowded and isinstance(axis, XAxis) and labels and all(t.get_rotation() == 0 for t in labels):
        axis.axes.tick_params(axis="x", labelrotation=90)
        return
    size = min(float(t.get_fontsize()) for t in labels) if labels else MIN_FONT_PT
    if size > MIN_FONT_PT:
        axis.axes.tick_params(axis="x" if isinstance(axis, XAxis) else "y",
                              labelsize=max(MIN_FONT_PT, size * SHRINK))


def _fix_text(text: Text) -> None:
    """A label, title or note in the way: wrapped at spaces, else (a line without spaces) made smaller."""
    wrapped = _wrapped(text.get_text(), 0.7)
    if wrapped is not None:
        text.set_text(wrapped)
    else:
        _shrink(text)


def _fix_legend(legend: Legend, figure: Figure) -> None:
    """A legend that leaves the figure: wider than it, its title wrapped where the title is what is too wide; else
    its texts made smaller (its columns are the figure's choice: :func:`.common.legend_columns`)."""
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    box, page = legend.get_window_extent(renderer), figure.bbox
    if box.width > page.width - 2 * TOLERANCE_PX:
        title = legend.get_title()
        wrapped = _wrapped(title.get_text(), 0.7) if title.get_text() else None
        if wrapped is not None and title.get_window_extent(renderer).width > 0.9 * page.width:
            title.set_text(wrapped)
            return
    for text in legend.findobj(Text):
        _shrink(text)


def fit_texts(figure: Figure, rounds: int = MAX_ROUNDS) -> list[str]:
    """Fix the texts of ``figure`` that leave it, lie under a legend or overlap another (see the module
    docstring), a round at a time; return what still does not fit (``[]``: everything does)."""
    for _ in range(rounds):
        _draw(figure)
        collisions = _collisions(figure)
        if not collisions:
            return []
        axes_done: set[int] = set()
        texts_done: set[int] = set()
        for placed, other in collisions:
            if isinstance(placed, Legend):
                _fix_legend(placed, figure)
                continue
            pair = [placed] + ([other] if isinstance(other, Placed) else [])
            ticks = [p for p in pair if p.tick_axis is not None]
            labels = [p for p in pair if p.tick_axis is None]
            # fix the label (not the ticks) when a label and tick labels collide; two tick labels: their axis
            for chosen in labels or ticks:
                if chosen.tick_axis is not None:
                    if id(chosen.tick_axis) not in axes_done:
                        axes_done.add(id(chosen.tick_axis))
                        _fix_tick_labels(chosen.tick_axis, crowded=len(ticks) == 2)
                elif id(chosen.text) not in texts_done:
                    texts_done.add(id(chosen.text))
                    _fix_text(chosen.text)
            if isinstance(other, Legend) and not labels:
                for text in other.findobj(Text):
                    _shrink(text)
    return text_problems(figure)
