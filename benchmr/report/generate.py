"""The report stage: a sweep folder's records → tables, figures and an index, in ``<sweep_dir>/report/``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from benchmr.cli import add_version
from benchmr.records import RecordError
from benchmr.report.figures import FIGURES, FigureSkipped, ReportData, save_figure
from benchmr.report.html import HTML_FILE, html_page
from benchmr.report.table import EXCLUDED_STATUSES, Collection, collect_records, collided, variant_view, write_tables
from benchmr.report.tables import SummaryNumbers, console_summary, summary_latex, summary_markdown

#: report items that are tables, not figures (a sweep file may list them beside the figures)
TABLES = ("summary",)
INDEX_FILE = "index.md"


def report_items(figures: Sequence[str] | None) -> list[str]:
    """The figures and tables to produce: all of them for ``None``; an unknown name is a ``ValueError``."""
    if figures is None:
        return [*FIGURES, *TABLES]
    names = [str(name).strip() for name in figures if str(name).strip()]
    unknown = [name for name in names if name not in FIGURES and name not in TABLES]
    if unknown:
        raise ValueError(
            f"report.figures: unknown name{'s' if len(unknown) > 1 else ''} "
            f"{', '.join(map(repr, unknown))}; valid names are: {', '.join([*FIGURES, *TABLES])}"
        )
    return list(dict.fromkeys(names))


def generate_report(
    sweep_dir: str | Path, figures: Sequence[str] | None = None, output: str | Path | None = None
) -> Path:
    """Read every record below ``sweep_dir`` and write the report; return the report folder.

    Args:
        sweep_dir: a folder holding job folders, each with a ``record.json`` or ``seed=<s>/record.json``.
        figures: the figure (and table) names to produce (see ``FIGURES`` and ``TABLES``); ``None`` for all.
            A figure the data cannot support is left out and noted in ``index.md``.
        output: the report folder; ``<sweep_dir>/report`` by default.

    Writes runs.parquet/csv, progress.parquet/csv, summary.md/tex, ``<figure>.png``/``.pdf``, index.md and
    index.html (one self-contained page, :mod:`benchmr.report.html`).
    """
    return _generate(Path(sweep_dir), report_items(figures), output)[0]


def _generate(root: Path, items: list[str], output: str | Path | None) -> tuple[Path, Collection]:
    collection = collect_records(root)
    folder = Path(output) if output is not None else root / "report"
    folder.mkdir(parents=True, exist_ok=True)
    written = write_tables(collection.runs, collection.progress, folder)
    if "summary" in items:
        numbers = SummaryNumbers.of(collection.runs)
        (folder / "summary.md").write_text(summary_markdown(collection.runs, numbers))
        (folder / "summary.tex").write_text(summary_latex(collection.runs, numbers))
        written += [folder / "summary.md", folder / "summary.tex"]
    data = ReportData(runs=collection.runs, progress=collection.progress, sweep_dir=root)
    drawn: dict[str, list[str]] = {}
    left_out: dict[str, str] = {}
    for name in (item for item in items if item in FIGURES):
        data.notes = []
        try:
            figure = FIGURES[name](data)
        except FigureSkipped as skipped:
            left_out[name] = str(skipped)
            for stale in (folder / f"{name}.png", folder / f"{name}.pdf"):  # from an earlier report of this sweep
                stale.unlink(missing_ok=True)
            continue
        written += save_figure(figure, folder, name)
        drawn[name] = data.notes
    index = _index(root, collection, written, drawn, left_out)
    (folder / INDEX_FILE).write_text(index)
    summary = (folder / "summary.md").read_text() if "summary" in items else None
    page = html_page(
        title=f"Report of {root}",
        overview=_overview(root, collection),
        summary_markdown=summary,
        figures={name: (folder / f"{name}.png", notes) for name, notes in drawn.items()},
        left_out=left_out,
        sweep_dir=root,
        runs=collection.runs,
        files=[p for p in written if p.suffix in (".parquet", ".csv", ".md", ".tex")],
    )
    (folder / HTML_FILE).write_text(page)
    return folder, collection


def _overview(root: Path, collection: Collection) -> list[str]:
    """The first lines of the index: what was read, and which runs count."""
    runs = collection.runs
    raw = runs[runs["variant"] == "raw"]
    statuses = raw["status"].value_counts().sort_index()
    return [
        f"{collection.record_count} records read ({len(raw)} runs, "
        f"{int((runs['variant'] == 'smoothed').sum())} with a smoothed path); statuses: "
        + ", ".join(f"{status} {count}" for status, count in statuses.items())
        + ".",
        f"Runs with status {' or '.join(EXCLUDED_STATUSES)} are left out of the shares and the summary.",
        *_colliding_lines(runs),
    ]


def _colliding_lines(runs: pd.DataFrame) -> list[str]:
    """How many paths reach the goal but collide, per planner, raw and smoothed (none: no line)."""
    lines = []
    for variant in ("raw", "smoothed"):
        if not (runs["variant"] == variant).any():
            continue
        view = variant_view(runs, variant)
        hits = view[collided(view)]
        if len(hits):
            counts = ", ".join(f"{planner} {n}" for planner, n in hits.groupby("planner").size().items())
            lines.append(
                f"{len(hits)} {variant} path(s) reach the goal but collide when re-checked densely ({counts}): "
                + ("status colliding, " if variant == "raw" else "")
                + "not successes (the summary's colliding column)."
            )
    return lines


def _index(
    root: Path, collection: Collection, written: list[Path], drawn: dict[str, list[str]], left_out: dict[str, str]
) -> str:
    raw = collection.runs[collection.runs["variant"] == "raw"]
    lines = [f"# Report of {root}", "", *_overview(root, collection), ""]
    hosts = sorted(raw["host"].dropna().astype(str).unique())
    cpus = sorted(raw["cpu"].dropna().astype(str).unique())
    lines += [f"Hardware: {', '.join(hosts) or 'unknown host'} ({'; '.join(cpus) or 'unknown CPU'}).", ""]
    if collection.skipped:
        lines += ["## Files skipped", ""]
        lines += [f"- `{path}`: {why}" for path, why in collection.skipped]
        lines.append("")
    lines += ["## Tables", ""]
    lines += [f"- [{p.name}]({p.name})" for p in written if p.suffix in (".parquet", ".csv", ".md", ".tex")]
    summary = [p for p in written if p.name == "summary.md"]
    if summary:
        lines += ["", "### Summary", "", summary[0].read_text()]
    lines += ["", "## Figures", ""]
    for name, notes in drawn.items():
        lines.append(f"- **{name}**: [{name}.png]({name}.png), [{name}.pdf]({name}.pdf)")
        lines += [f"  - {note}" for note in notes]
    if not drawn:
        lines.append("(none drawn)")
    if left_out:
        lines += ["", "## Left out", ""]
        lines += [f"- **{name}**: {why}" for name, why in left_out.items()]
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """``benchmr-report SWEEP_DIR [SWEEP_DIR_B] [--figures a,b] [--output DIR] [--plannerarena FILE.db]
    [--ompl-log DIR]``: write the report (or, with two sweeps, their comparison) and print a summary."""
    parser = argparse.ArgumentParser(prog="benchmr-report", description="Tables and figures from a sweep's records.")
    parser.add_argument(
        "sweep_dirs",
        type=Path,
        nargs="+",
        metavar="SWEEP_DIR",
        help="the sweep folder (job folders with record.json files); two folders A B: B compared with A, "
        "every figure side by side",
    )
    parser.add_argument(
        "--figures",
        default=None,
        help=f"comma-separated names (default: all that apply): {', '.join([*FIGURES, *TABLES])}",
    )
    parser.add_argument(
        "--output",
        type=Path,
        default=None,
        help="the report folder (default SWEEP_DIR/report; with two sweeps A/report-vs-<B's name>)",
    )
    parser.add_argument(
        "--plannerarena",
        type=Path,
        default=None,
        metavar="FILE.db",
        help="also write OMPL's benchmark database (what Planner Arena and ompl_benchmark_statistics read); with two "
        "sweeps, both in one file",
    )
    parser.add_argument(
        "--ompl-log", type=Path, default=None, metavar="DIR", help="also write OMPL's benchmark log files into DIR"
    )
    add_version(parser)
    arguments = parser.parse_args(argv)
    if len(arguments.sweep_dirs) > 2:
        parser.error("give one sweep folder, or two to compare")
    figures = None if arguments.figures is None else arguments.figures.split(",")
    try:
        items = report_items(figures)
        if len(arguments.sweep_dirs) == 2:
            from benchmr.report.compare import COMPARE_FILE, compare_sweeps

            a, b = arguments.sweep_dirs
            folder, collections = compare_sweeps(a, b, figures=items, output=arguments.output)
            print((folder / COMPARE_FILE).read_text())
            found = list(collections)
        else:
            folder, collection = _generate(arguments.sweep_dirs[0], items, arguments.output)
            print(console_summary(collection.runs))
            found = [collection]
    except (RecordError, ValueError, FileNotFoundError) as exc:
        print(f"benchmr-report: {exc}", file=sys.stderr)
        return 1
    if arguments.plannerarena is not None or arguments.ompl_log is not None:
        from benchmr.report import plannerarena

        experiments = [e for c in found for e in plannerarena.experiments(c.runs, c.progress)]
        if arguments.plannerarena is not None:
            print(f"Planner Arena database: {plannerarena.write_database(experiments, arguments.plannerarena)}")
        if arguments.ompl_log is not None:
            count = len(plannerarena.write_log(experiments, arguments.ompl_log))
            print(f"OMPL benchmark logs: {count} in {arguments.ompl_log}")
    print(f"report: {folder / HTML_FILE}" + ("" if len(found) == 2 else f" ({INDEX_FILE} beside it)"))
    return 0
