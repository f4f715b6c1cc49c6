"""Figures a publisher accepts: TrueType (Type 42) fonts in every PDF, never Type 3 (IEEE's PDF checker refuses
them), the widths of one and two IEEE columns, and no text hidden behind a legend or another text."""

from __future__ import annotations

import html
import re
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.text import Text
from matplotlib.transforms import Bbox

from benchmr.report.figures import COLUMN_WIDTHS, FIGURES, FigureSkipped, ReportData, save_figure
from benchmr.report.generate import generate_report
from benchmr.report.runs_table import collect


@pytest.fixture
def data(sweep: Path) -> ReportData:
    runs, progress = collect(sweep)
    return ReportData(runs=runs, progress=progress, sweep_dir=sweep)


def _font_subtypes(pdf: Path) -> list[str]:
    """The ``/Subtype`` of every font dictionary of a PDF (matplotlib writes them uncompressed)."""
    text = pdf.read_bytes().decode("latin-1")
    return re.findall(r"/Type\s*/Font\b[^>]*?/Subtype\s*/(\w+)|/Subtype\s*/(\w+)[^>]*?/Type\s*/Font\b", text) and [
        a or b for a, b in re.findall(r"/Type\s*/Font\b[^>]*?/Subtype\s*/(\w+)|/Subtype\s*/(\w+)[^>]*?/Type\s*/Font\b",
                                      text)
    ]


def test_every_pdf_has_truetype_fonts_and_no_type3(sweep: Path, tmp_path: Path) -> None:
    folder = generate_report(sweep, output=tmp_path / "report", jobs=1)
    pdfs = sorted(folder.glob("*.pdf"))
    assert len(pdfs) >= 5
    for pdf in pdfs:
        subtypes = _font_subtypes(pdf)
        assert subtypes and "Type3" not in subtypes, (pdf.name, subtypes)
        assert b"/Type3" not in pdf.read_bytes(), pdf.name
        assert {"TrueType", "Type0"} & set(subtypes), (pdf.name, subtypes)  # Type 42: TrueType (or its CID form)
        if shutil.which("pdffonts"):  # poppler's own reading
            listing = subprocess.run(["pdffonts", str(pdf)], capture_output=True, text=True, check=True).stdout
            rows = listing.splitlines()[2:]
            assert rows and not any("Type 3" in row for row in rows), listing
            assert all("TrueType" in row for row in rows), listing


def _page_width_in(pdf: Path) -> float:
    box = re.search(rb"/MediaBox\s*\[\s*0\s+0\s+([0-9.]+)\s+([0-9.]+)\s*\]", pdf.read_bytes())
    assert box is not None
    return float(box.group(1)) / 72.0


@pytest.mark.parametrize("column", sorted(COLUMN_WIDTHS))
def test_width_option_sets_the_page_width_of_every_figure(sweep: Path, tmp_path: Path, column: str) -> None:
    folder = generate_report(sweep, figures=["success", "anytime", "distributions"], output=tmp_path / column,
                             width=COLUMN_WIDTHS[column])
    for name in ("success", "anytime", "distributions"):
        assert _page_width_in(folder / f"{name}.pdf") == pytest.approx(COLUMN_WIDTHS[column], abs=0.01)


def _texts(figure: Figure) -> Iterator[tuple[Text, Bbox, bool]]:
    """Every drawn, non-empty text of a drawn figure outside legends, its extent (display units) and whether it is
    a tick label (ticks outside an axis's view are not drawn: left out)."""
    renderer = FigureCanvasAgg(figure).get_renderer()
    inside = {id(t) for legend in figure.findobj(Legend) for t in legend.findobj(Text)}
    drawn_ticks: set[int] = set()
    all_ticks: set[int] = set()
    for axes in figure.axes:
        for axis in (axes.xaxis, axes.yaxis):
            low, high = sorted(axis.get_view_interval())
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                labels = {id(tick.label1), id(tick.label2)}
                all_ticks |= labels
                if low - 1e-9 * abs(high - low) <= tick.get_loc() <= high + 1e-9 * abs(high - low):
                    drawn_ticks |= labels
    for text in figure.findobj(Text):
        if id(text) in inside or not text.get_visible() or not text.get_text().strip():
            continue
        if (text.axes is not None and not text.axes.get_visible()) or (id(text) in all_ticks - drawn_ticks):
            continue
        yield text, text.get_window_extent(renderer), id(text) in drawn_ticks


def overlaps(figure: Figure) -> list[str]:
    """Texts that overlap a legend's box, or each other (tick labels among themselves are left to matplotlib)."""
    FigureCanvasAgg(figure).draw()
    renderer = FigureCanvasAgg(figure).get_renderer()
    found = []
    texts = list(_texts(figure))
    for legend in figure.findobj(Legend):
        box = legend.get_window_extent(renderer)
        found += [f"{t.get_text()!r} under the legend" for t, extent, _ in texts if extent.overlaps(box)]
    labels = [(t, e) for t, e, tick in texts if not tick]
    for i, (first, a) in enumerate(labels):
        for second, b in labels[i + 1:]:
            if a.overlaps(b):
                found.append(f"{first.get_text()!r} over {second.get_text()!r}")
    return found


def test_no_text_hides_behind_a_legend_or_another_text(data: ReportData, tmp_path: Path) -> None:
    checked = 0
    for name, function in FIGURES.items():
        try:
            figure = function(data)
        except FigureSkipped:
            continue
        save_figure(figure, tmp_path, name)  # the layout of the written files
        assert overlaps(figure) == [], name
        checked += 1
    assert checked >= 5


def test_success_bar_values_do_not_overlap_when_every_bar_is_full(data: ReportData, tmp_path: Path) -> None:
    runs = data.runs.copy()
    for column in ("found", "exact", "collision_free"):
        runs[column] = True
    runs["status"] = runs["status"].where(runs["status"] == "invalid_scenario", "solved")
    runs["planner"] = runs["planner"] + "_" + (runs["seed"] % 3).astype(str)  # six planners: narrow bars
    full = ReportData(runs=runs, progress=data.progress, sweep_dir=data.sweep_dir)
    figure = FIGURES["success"](full)
    save_figure(figure, tmp_path, "success")
    assert overlaps(figure) == []


#: the page's table font (px: 0.72 of the browser's 16 px) and a generous mean character width (em)
TABLE_FONT_PX = 16 * 0.72
CHARACTER_EM = 0.6
#: the widest a table may be: a 1,400 px window less the page's padding (2 em) and a scrollbar
WINDOW_PX = 1400 - 2 * 16 - 20


def table_widths(page: str) -> list[float]:
    """An upper estimate of each table's width (px): per column the longest unbreakable line of a cell (a header
    and a text cell wrap at spaces; a number cell does not, its interval is a line of its own), padding, border."""
    widths = []
    for table in re.findall(r"<table>(.*?)</table>", page, flags=re.S):
        columns: dict[int, float] = {}
        for row in re.findall(r"<tr>(.*?)</tr>", table, flags=re.S):
            for k, (_tag, attributes, cell) in enumerate(re.findall(r"<(th|td)([^>]*)>(.*?)</\1>", row, flags=re.S)):
                lines = [html.unescape(re.sub(r"<[^>]+>", "", part)) for part in cell.split('<span class="interval">')]
                number = 'class="number"' in attributes
                longest = max(len(word) for line in lines for word in ([line] if number else line.split() or [""]))
                columns[k] = max(columns.get(k, 0.0), (longest * CHARACTER_EM + 0.6) * TABLE_FONT_PX + 1)
        widths.append(sum(columns.values()))
    return widths


def test_the_summary_table_fits_a_1400_px_window(sweep: Path, tmp_path: Path) -> None:
    folder = generate_report(sweep, figures=["summary"], output=tmp_path / "report")
    page = (folder / "index.html").read_text()
    assert "max-width: 1360px" in page and 'class="interval"' in page
    widths = table_widths(page)
    assert widths and max(widths) <= WINDOW_PX, widths


def test_every_latex_table_is_shrunk_to_the_text_width_where_wider(sweep: Path) -> None:
    from benchmr.report.summary_tables import LATEX_FIT_WIDTH, summary_latex

    runs, _ = collect(sweep)
    lines = summary_latex(runs).splitlines()
    assert "graphicx" in lines[0]
    opening = [i for i, line in enumerate(lines) if line.startswith(r"\begin{tabular}")]
    assert opening and all(lines[i - 1] == LATEX_FIT_WIDTH for i in opening)
    closing = [i for i, line in enumerate(lines) if line == r"\end{tabular}"]
    assert len(closing) == len(opening) and all(lines[i + 1] == "}" for i in closing)
    text = "\n".join(lines)
    assert text.count("{") == text.count("}")  # every box closed
