"""``benchmr-report A B``: two sweeps side by side (two benchmr or OMPL versions, two experiment files), as Planner
Arena's regression view: every figure drawn for A and for B and put side by side, and a table comparing each
group's success and medians between the sweeps, with tests (:mod:`benchmr.report.statistics`).

Groups are the summary's (:func:`benchmr.report.summary_tables.summary_keys`) that both sweeps have. The runs of A and B
pair up when they ran the same scenario and seed (same environment config and poses): Wilcoxon's signed-rank test
then, Mann-Whitney's U test otherwise; Holm-adjusted over the comparisons of one metric; Cliff's delta of B
against A (negative: B's values lower).
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from pathlib import Path

import pandas as pd
from PIL import Image, ImageDraw, ImageFont

from benchmr.metrics.definitions import metric as metric_definition
from benchmr.report import statistics
from benchmr.report.figures import FIGURES, FigureSkipped, ReportData
from benchmr.report.figures.common import PNG_DPI
from benchmr.report.html import HTML_FILE, html_page
from benchmr.report.runs_table import Collection, collect_records, succeeded
from benchmr.report.summary_tables import SUMMARY_METRICS, statistic_rows, summary_keys

COMPARE_FILE = "compare.md"


def sweep_labels(a: Path, b: Path) -> tuple[str, str]:
    """Short names of the two sweeps: their folder names, or ``A: ...``/``B: ...`` when those are equal."""
    if a.resolve().name != b.resolve().name:
        return a.resolve().name, b.resolve().name
    return f"A: {a}", f"B: {b}"


def _png(figure_name: str, data: ReportData) -> tuple[Image.Image | None, str]:
    try:
        figure = FIGURES[figure_name](data)
    except FigureSkipped as skipped:
        return None, str(skipped)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=PNG_DPI)
    buffer.seek(0)
    return Image.open(buffer).convert("RGB"), ""


def side_by_side(
    left: Image.Image | None, right: Image.Image | None, labels: Sequence[str], why: Sequence[str]
) -> Image.Image:
    """The two images next to each other under their labels (a panel saying why where a side has none)."""
    width = max(image.width for image in (left, right) if image is not None)
    height = max(image.height for image in (left, right) if image is not None)
    header = 40
    canvas = Image.new("RGB", (2 * width + 20, height + header), "white")
    draw = ImageDraw.Draw(canvas)
    font = ImageFont.load_default(size=22)
    for k, (image, label, reason) in enumerate(zip((left, right), labels, why, strict=True)):
        x = k * (width + 20)
        draw.text((x + 10, 8), label, fill="black", font=font)
        if image is None:
            draw.text((x + 10, header + 20), f"left out: {reason}", fill=(90, 90, 90), font=font)
        else:
            canvas.paste(image, (x, header))
    return canvas


def comparisons(
    a: pd.DataFrame, b: pd.DataFrame, labels: tuple[str, str]
) -> tuple[list[str], list[statistics.Comparison]]:
    """The groups' keys and, per summary metric and group present in both sweeps, the comparison of A's runs with
    B's (``a``/``b`` of each :class:`Comparison` are the sweep labels), Holm-adjusted per metric."""
    keys = [k for k in summary_keys(a) if k in summary_keys(b)]
    rows = pd.concat(
        [statistic_rows(a, keys).assign(sweep=labels[0]), statistic_rows(b, keys).assign(sweep=labels[1])],
        ignore_index=True,
    )
    found: list[statistics.Comparison] = []
    for metric in SUMMARY_METRICS:
        per_metric = []
        for key, group in rows.groupby(keys, sort=True, dropna=False):
            if group["sweep"].nunique() < 2:
                continue
            label = tuple(str(v) for v in (key if isinstance(key, tuple) else (key,)))
            # statistics.compare compares the values of two "planner"s: here the two sweeps
            per_metric.append(statistics.compare(group.assign(planner=group["sweep"]), metric, *labels, label))
        adjusted = statistics.holm([c.p for c in per_metric])
        found += [
            statistics.Comparison(**{**c.__dict__, "p_holm": q}) for c, q in zip(per_metric, adjusted, strict=True)
        ]
    return keys, found


def compare_markdown(a: pd.DataFrame, b: pd.DataFrame, labels: tuple[str, str]) -> str:
    """The comparison table: per group, each sweep's success (Wilson's 95 % interval) and each metric's medians,
    the test and its Holm-adjusted p-value, Cliff's delta of B against A."""
    keys, found = comparisons(a, b, labels)
    lines = [f"#### {labels[1]} against {labels[0]}", ""]
    success = []
    for name, runs in zip(labels, (a, b), strict=True):
        rows = statistic_rows(runs, keys)
        for key, group in rows.groupby(keys, sort=True, dropna=False):
            hits = int(succeeded(group).sum())
            low, high = statistics.wilson_interval(hits, len(group))
            values = key if isinstance(key, tuple) else (key,)
            success.append(
                [
                    *(str(v) for v in values),
                    name,
                    str(len(group)),
                    f"{100 * hits / len(group):.0f} [{100 * low:.0f}, {100 * high:.0f}]",
                ]
            )
    headings = [*keys, "sweep", "runs", "success % [95 % CI]"]
    lines += ["| " + " | ".join(headings) + " |", "| " + " | ".join([":---"] * (len(keys) + 1) + ["---:"] * 2) + " |"]
    lines += ["| " + " | ".join(row) + " |" for row in sorted(success)]
    lines += [
        "",
        "| "
        + " | ".join([*keys, "metric", "median A", "median B", "n A / B", "test", "p (Holm)", "Cliff's δ (B vs A)"])
        + " |",
    ]
    lines.append("| " + " | ".join([":---"] * (len(keys) + 1) + ["---:"] * 6) + " |")
    for c in found:
        decimals = metric_definition(c.metric).decimals
        delta = 0.0 - c.delta  # compare() gives a's values against b's: here A against B, shown as B against A
        lines.append(
            "| "
            + " | ".join(
                [
                    *c.group,
                    metric_definition(c.metric).label,
                    _text(c.median_a, decimals),
                    _text(c.median_b, decimals),
                    f"{c.n_a} / {c.n_b}" + (f" ({c.pairs} paired)" if c.test == "wilcoxon" else ""),
                    c.test,
                    "–" if math.isnan(c.p_holm) else f"{c.p_holm:.3f}",
                    "–" if math.isnan(delta) else f"{delta:+.2f} ({statistics.effect_size_words(delta)})",
                ]
            )
            + " |"
        )
    lines += [
        "",
        f"A is {labels[0]}, B is {labels[1]}. Success: exact, collision-free paths with Wilson's 95 % interval. "
        "Medians: path metrics over the successes, planning time over all runs with the others censored at the time "
        "limit. Runs pair up on the same scenario and seed (Wilcoxon signed-rank), else Mann-Whitney U; p "
        "Holm-adjusted per metric.",
    ]
    return "\n".join(lines) + "\n"


def _text(value: float, decimals: int) -> str:
    if math.isnan(value):
        return "–"
    return "> limit" if math.isinf(value) else f"{value:.{decimals}f}"


def compare_sweeps(
    a: Path, b: Path, figures: Sequence[str], output: Path | None = None
) -> tuple[Path, tuple[Collection, Collection]]:
    """Write the comparison of sweeps ``a`` and ``b`` (figures side by side, ``compare.md``, ``index.html``) into
    ``output`` (``<a>/report-vs-<b's folder name>`` by default); return the folder and both collections."""
    from benchmr.report.generate import sweep_folder

    a, b = sweep_folder(a)[0], sweep_folder(b)[0]  # an experiment's folder: its newest version
    collections = collect_records(a), collect_records(b)
    labels = sweep_labels(a, b)
    folder = output if output is not None else a / f"report-vs-{b.resolve().name}"
    folder.mkdir(parents=True, exist_ok=True)
    drawn: dict[str, tuple[Path, list[str]]] = {}
    left_out: dict[str, str] = {}
    for name in (item for item in figures if item in FIGURES):
        sides = []
        notes: list[str] = []
        for label, sweep, found in zip(labels, (a, b), collections, strict=True):
            data = ReportData(runs=found.runs, progress=found.progress, sweep_dir=sweep)
            sides.append(_png(name, data))
            notes += [f"{label}: {note}" for note in data.notes]
        if all(image is None for image, _ in sides):
            left_out[name] = "; ".join(f"{label}: {why}" for label, (_, why) in zip(labels, sides, strict=True))
            continue
        path = folder / f"{name}.png"
        side_by_side(sides[0][0], sides[1][0], labels, [why for _, why in sides]).save(path)
        drawn[name] = (path, notes)
    text = compare_markdown(collections[0].runs, collections[1].runs, labels)
    (folder / COMPARE_FILE).write_text(text)
    runs = pd.concat([collections[0].runs, collections[1].runs], ignore_index=True)
    page = html_page(
        title=f"{labels[1]} against {labels[0]}",
        overview=[f"A: {a} ({collections[0].record_count} records); B: {b} ({collections[1].record_count} records)."],
        summary_markdown=text,
        figures=drawn,
        left_out=left_out,
        sweep_dir=b,
        runs=runs,
        files=[folder / COMPARE_FILE],
    )
    (folder / HTML_FILE).write_text(page)
    return folder, collections
