"""Every figure at one IEEE column (``--width one``): no two texts overlap (tick labels, axis labels, titles, notes),
none lies under a legend, and no text or legend leaves the figure, measured on matplotlib's own text extents."""

from __future__ import annotations

from pathlib import Path

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.text import Text
from matplotlib.transforms import Bbox

from benchmr.records import write_record
from benchmr.report.figures import COLUMN_WIDTHS, FIGURES, FigureSkipped, ReportData, save_figure
from benchmr.report.figures.fitting import fit_texts
from benchmr.report.runs_table import collect
from report.report_records import SEEDS, make_record, write_sweep


@pytest.fixture(scope="module")
def three_planners(tmp_path_factory: pytest.TempPathFactory) -> ReportData:
    """The synthetic sweep with a third planner (so that Friedman's test, and the critical_difference figure,
    apply)."""
    root = write_sweep(tmp_path_factory.mktemp("one") / "sweep")
    for ratio in (0.1, 0.2):
        for seed in SEEDS:
            record = make_record("rrt_star", ratio, seed)
            record["components"]["planner"]["name"] = "informed_rrt_star"
            record["run_id"] = f"informed_rrt_star-{ratio}-{seed}-run"
            write_record(record, root / f"env.obstacle_ratio={ratio},planner=informed_rrt_star" / f"seed={seed}")
    runs, progress = collect(root)
    return ReportData(runs=runs, progress=progress, sweep_dir=root)


def _drawn_texts(figure: Figure) -> list[tuple[str, Bbox]]:
    """The extent of every drawn, non-empty text outside legends (tick labels of ticks in view included)."""
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    in_legends = {id(t) for legend in figure.findobj(Legend) for t in legend.findobj(Text)}
    out_of_view: set[int] = set()
    for axes in figure.axes:
        for axis in (axes.xaxis, axes.yaxis):
            low, high = sorted(axis.get_view_interval())
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                if not low - 1e-9 * (high - low) <= tick.get_loc() <= high + 1e-9 * (high - low):
                    out_of_view |= {id(tick.label1), id(tick.label2)}
    return [(t.get_text(), t.get_window_extent(renderer)) for t in figure.findobj(Text)
            if id(t) not in in_legends | out_of_view and t.get_visible() and t.get_text().strip()
            and (t.axes is None or t.axes.get_visible())]


def clashes(figure: Figure) -> list[str]:
    """Texts over texts, under legends, or outside the figure (0.5 px of slack), after a draw."""
    FigureCanvasAgg(figure).draw()
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    page = figure.bbox.padded(0.5)
    texts = _drawn_texts(figure)
    found = [f"{text!r} leaves the figure" for text, box in texts
             if box.x0 < page.x0 or box.y0 < page.y0 or box.x1 > page.x1 or box.y1 > page.y1]
    for legend in figure.findobj(Legend):
        box = legend.get_window_extent(renderer)
        if box.x0 < page.x0 or box.y0 < page.y0 or box.x1 > page.x1 or box.y1 > page.y1:
            found.append("a legend leaves the figure")
        found += [f"{text!r} under a legend" for text, extent in texts if extent.overlaps(box.padded(-0.5))]
    for i, (first, a) in enumerate(texts):
        found += [f"{first!r} over {second!r}" for second, b in texts[i + 1:]
                  if a.padded(-0.5).overlaps(b.padded(-0.5))]
    return found


def test_every_figure_at_one_column_has_no_overlapping_text(three_planners: ReportData, tmp_path: Path) -> None:
    width = COLUMN_WIDTHS["one"]
    checked = []
    for name, function in FIGURES.items():
        three_planners.width = width  # what generate_report sets for --width
        try:
            figure = function(three_planners)
        except FigureSkipped:
            continue
        save_figure(figure, tmp_path, name, width)
        assert figure.get_figwidth() == pytest.approx(width)
        assert clashes(figure) == [], name
        checked.append(name)
    assert {"success", "distributions", "critical_difference", "anytime", "time_split", "paths"} <= set(checked)


def test_the_fitting_wraps_and_shrinks_what_overlaps() -> None:
    """Without the fitting, a long title over a narrow panel leaves the figure and two long labels overlap; after it,
    nothing does (the checker can fail: it fails before)."""
    figure = Figure(figsize=(COLUMN_WIDTHS["one"], 2.0), layout="constrained")
    left, right = figure.subplots(1, 2)
    left.set_title("a very long title that is much wider than its panel and than the whole figure", fontsize=9)
    left.set_xlabel("a long axis label of the left panel", fontsize=9)
    right.set_xlabel("a long axis label of the right panel", fontsize=9)
    assert clashes(figure) != []
    assert fit_texts(figure) == []
    assert clashes(figure) == []
    assert "\n" in left.get_title()
