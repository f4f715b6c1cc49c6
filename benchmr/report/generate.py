"""The report stage: a sweep folder's records → tables, figures and an index, in ``<sweep_dir>/report/``."""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from benchmr.cli import add_version
from benchmr.records import RecordError
from benchmr.report.claims import (
    CLAIMS_FILE,
    SECTION_MARK,
    VERDICTS,
    ClaimError,
    claims_markdown,
    judge_claims,
    sweep_claims,
    with_claims,
    write_claims,
)
from benchmr.report.figures import COLUMN_WIDTHS, FIGURES, FigureSkipped, ReportData, save_figure
from benchmr.report.html import HTML_FILE, html_page
from benchmr.report.runs_table import (
    EXCLUDED_STATUSES,
    Collection,
    collect_records,
    collided,
    variant_view,
    write_tables,
)
from benchmr.report.summary_tables import SummaryNumbers, console_summary, summary_latex, summary_markdown

#: report items that are tables, not figures (a sweep file may list them beside the figures)
TABLES = ("summary",)
INDEX_FILE = "index.md"
#: the figures that take longest to draw first (measured by ``benchmr-bench report``), so that the drawing
#: processes finish together
DRAWING_ORDER = ("anytime", "distributions", "critical_difference", "paths", "success", "time_split")
#: where the report says what it is doing (one line per step: read, computed, drew); ``None``: quiet
Progress = Callable[[str], None] | None


def version_folders(folder: Path) -> list[Path]:
    """The experiment's version folders in ``folder`` (``v<version>``, each a sweep of its own: it holds Hydra's
    ``multirun.yaml``), oldest first (numeric versions by number, then the others by name)."""
    if not folder.is_dir():
        return []
    found = [p for p in folder.iterdir() if p.is_dir() and p.name.startswith("v") and len(p.name) > 1
             and (p / "multirun.yaml").is_file()]
    return sorted(found, key=lambda p: (not p.name[1:].isdigit(), int(p.name[1:]) if p.name[1:].isdigit() else 0,
                                        p.name))


def sweep_folder(folder: Path) -> tuple[Path, str | None]:
    """The sweep folder to report for ``folder``: its newest version folder when it holds versions
    (``outputs/sweeps/quickstart`` -> ``outputs/sweeps/quickstart/v2``), else ``folder`` itself (a version folder,
    a folder given with ``hydra.sweep.dir``, or one written before results were versioned); and a line saying
    which version was chosen, or None."""
    versions = version_folders(folder)
    if not versions:
        return folder, None
    chosen = versions[-1]
    others = ", ".join(p.name for p in versions[:-1])
    return chosen, (f"{folder} holds {len(versions)} version{'s' if len(versions) > 1 else ''} of the experiment: "
                    f"reporting the newest, {chosen.name}" + (f" (the others: {others}; give one's folder to "
                                                              "report it)" if others else ""))


def superseded_records(root: Path) -> list[str]:
    """The records that reruns replaced, kept in ``<root>/superseded/<UTC start of the rerun>/``: one line each,
    ``superseded/<start>/<record>: <why>`` (from each folder's ``reasons.txt``)."""
    from benchmr.records import SUPERSEDED

    lines = []
    for reasons in sorted((root / SUPERSEDED).glob("*/reasons.txt")):
        try:
            text = reasons.read_text()
        except OSError:
            continue
        base = reasons.parent.relative_to(root).as_posix()
        lines += [f"{base}/{line}" for line in text.splitlines() if line.strip()]
    return lines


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
    sweep_dir: str | Path,
    figures: Sequence[str] | None = None,
    output: str | Path | None = None,
    width: float | None = None,
    jobs: int | None = None,
    progress: Progress = None,
) -> Path:
    """Read every record below ``sweep_dir`` and write the report; return the report folder.

    Args:
        sweep_dir: a folder holding job folders, each with a ``record.json`` or ``seed=<s>/record.json``.
        figures: the figure (and table) names to produce (see ``FIGURES`` and ``TABLES``); ``None`` for all.
            A figure the data cannot support is left out and noted in ``index.md``.
        output: the report folder; ``<sweep_dir>/report`` by default.
        width: the figures' width (inches; ``COLUMN_WIDTHS``: one or two IEEE columns); ``None``: their own.
        jobs: processes drawing the figures (default: one per core; 1: in this process).
        progress: called with one line per step (records read, summary computed, each figure drawn).

    Writes runs.parquet/csv, progress.parquet/csv, summary.md/tex, ``<figure>.png``/``.pdf``, index.md and
    index.html (one self-contained page, :mod:`benchmr.report.html`).
    """
    return _generate(Path(sweep_dir), report_items(figures), output, width, jobs, progress)[0]


@dataclass(frozen=True)
class Drawn:
    """One figure's outcome: its notes and files, or why it was left out; the seconds drawing and writing took."""

    name: str
    notes: list[str]
    paths: list[Path]
    left_out: str | None
    seconds: float


def draw_figure(data: ReportData, name: str, folder: Path, width: float | None) -> Drawn:
    """Draw the figure ``name`` from ``data`` and write it into ``folder`` (a left-out figure's files from an earlier
    report of the sweep are removed)."""
    started = time.perf_counter()
    data.notes = []
    data.width = width
    try:
        figure = FIGURES[name](data)
    except FigureSkipped as skipped:
        for stale in (folder / f"{name}.png", folder / f"{name}.pdf"):
            stale.unlink(missing_ok=True)
        return Drawn(name, [], [], str(skipped), time.perf_counter() - started)
    paths = save_figure(figure, folder, name, width)
    return Drawn(name, list(data.notes), paths, None, time.perf_counter() - started)


#: what the forked drawing processes read (set before they start: the report's data is not pickled)
_FORKED: tuple[ReportData, Path, float | None] | None = None


def _draw_forked(name: str) -> Drawn:
    assert _FORKED is not None
    data, folder, width = _FORKED
    return draw_figure(data, name, folder, width)


def default_jobs() -> int:
    """One drawing process per core this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


class FigureDrawing:
    """The figures drawn while the caller computes the tables: by ``jobs`` forked processes (where the platform
    forks), else in this process when :meth:`results` is iterated."""

    def __init__(self, data: ReportData, names: list[str], folder: Path, width: float | None, jobs: int) -> None:
        global _FORKED
        self._data, self._names, self._folder, self._width = data, names, folder, width
        forks = "fork" in multiprocessing.get_all_start_methods()
        self._pool = None
        if jobs > 1 and len(names) > 1 and forks:
            _FORKED = (data, folder, width)
            self._pool = ProcessPoolExecutor(min(jobs, len(names)), mp_context=multiprocessing.get_context("fork"))
            self._futures = [self._pool.submit(_draw_forked, name) for name in names]

    def results(self) -> Iterator[Drawn]:
        """Each figure's outcome, as it is done."""
        if self._pool is None:
            for name in self._names:
                yield draw_figure(self._data, name, self._folder, self._width)
            return
        try:
            for future in as_completed(self._futures):
                yield future.result()
        finally:
            self.close()

    def close(self) -> None:
        """Stop the drawing processes (the figures not drawn yet are not)."""
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)


def _generate(
    root: Path,
    items: list[str],
    output: str | Path | None,
    width: float | None = None,
    jobs: int | None = None,
    progress: Progress = None,
) -> tuple[Path, Collection]:
    started = time.perf_counter()

    def say(text: str) -> None:
        if progress is not None:
            progress(f"{text} ({time.perf_counter() - started:.1f} s)")

    root, chosen = sweep_folder(root)
    if chosen is not None and progress is not None:
        progress(chosen)
    collection = collect_records(root)
    say(f"read {collection.record_count} records")
    folder = Path(output) if output is not None else root / "report"
    folder.mkdir(parents=True, exist_ok=True)
    written = write_tables(collection.runs, collection.progress, folder)
    data = ReportData(runs=collection.runs, progress=collection.progress, sweep_dir=root)
    names = [item for item in items if item in FIGURES]
    tables = [item for item in items if item in TABLES]
    keys = {name: figure_key(collection.runs, collection.progress, name, width if name in FIGURES else None)
            for name in [*names, *tables]}
    outcomes: dict[str, Drawn] = reused_figures(folder, keys)
    for name in outcomes:
        say(f"kept {name}: its data, settings and code are unchanged")
    to_draw = sorted((n for n in names if n not in outcomes), key=lambda n: DRAWING_ORDER.index(n)
                     if n in DRAWING_ORDER else len(DRAWING_ORDER))
    drawing = FigureDrawing(data, to_draw, folder, width, default_jobs() if jobs is None else jobs)
    try:
        if "summary" in items:  # while the figures are drawn
            if "summary" not in outcomes:
                summary_started = time.perf_counter()
                numbers = SummaryNumbers.of(collection.runs)
                (folder / "summary.md").write_text(summary_markdown(collection.runs, numbers))
                (folder / "summary.tex").write_text(summary_latex(collection.runs, numbers))
                outcomes["summary"] = Drawn("summary", [], _outputs(folder, "summary"), None,
                                            time.perf_counter() - summary_started)
                say("computed the summary and its tests")
            written += outcomes["summary"].paths
        for outcome in drawing.results():
            outcomes[outcome.name] = outcome
            say(f"drew {outcome.name} in {outcome.seconds:.1f} s" if outcome.left_out is None else
                f"left out {outcome.name}: {outcome.left_out}")
    finally:
        drawing.close()
    _remember_figures(folder, keys, outcomes)
    drawn: dict[str, list[str]] = {}
    left_out: dict[str, str] = {}
    for name in names:  # in the report's order
        outcome = outcomes[name]
        if outcome.left_out is None:
            written += outcome.paths
            drawn[name] = outcome.notes
        else:
            left_out[name] = outcome.left_out
    claims_section = _claims(root, collection, folder, written, say)
    if "summary" in items:
        (folder / "summary.md").write_text(with_claims((folder / "summary.md").read_text(), claims_section))
    index = _index(root, collection, written, drawn, left_out)
    (folder / INDEX_FILE).write_text(index)
    summary = (folder / "summary.md").read_text() if "summary" in items else (claims_section or None)
    page = html_page(
        title=f"Report of {root}",
        overview=_overview(root, collection),
        summary_markdown=summary,
        figures={name: (folder / f"{name}.png", notes) for name, notes in drawn.items()},
        left_out=left_out,
        sweep_dir=root,
        runs=collection.runs,
        files=[p for p in written if p.suffix in (".parquet", ".csv", ".md", ".tex")],
        superseded=superseded_records(root),
    )
    (folder / HTML_FILE).write_text(page)
    say(f"wrote {folder / HTML_FILE}")
    return folder, collection


def _claims(root: Path, collection: Collection, folder: Path, written: list[Path], say: Callable[[str], None]) -> str:
    """Test the sweep's claims (:mod:`benchmr.report.claims`), write claims.md/csv; the summary's claims section."""
    try:
        claims, source = sweep_claims(root)
    except ClaimError as exc:
        say(f"claims not tested: {exc}")
        return f"{SECTION_MARK}\n\n## Claims\n\nNot tested: {exc}\n"
    verdicts = judge_claims(claims, collection.runs) if claims else []
    written += write_claims(verdicts, folder, source)
    if verdicts:
        say(f"tested {len(claims)} claims ({len(verdicts)} tests): " + ", ".join(
            f"{sum(v.verdict == name for v in verdicts)} {name}" for name in VERDICTS))
    return claims_markdown(verdicts, source)


#: the figures' (and the summary's) keys and outcomes of the last report in a folder (one whose key is unchanged is
#: not redrawn)
FIGURE_KEYS_FILE = ".figures.json"


def figure_key(runs: pd.DataFrame, progress: pd.DataFrame, name: str, width: float | None) -> str:
    """What a figure is drawn from, as a hash: the runs and progress tables, its name and width, benchmr's version
    and the report's code (every module of :mod:`benchmr.report`)."""
    import hashlib

    import benchmr

    digest = hashlib.sha256(f"{name}|{width}|{getattr(benchmr, '__version__', '')}".encode())
    for frame in (runs, progress):
        digest.update(pd.util.hash_pandas_object(frame.astype(str), index=False).to_numpy().tobytes())
        digest.update("|".join(map(str, frame.columns)).encode())
    for module in sorted(Path(__file__).parent.rglob("*.py")):
        digest.update(module.read_bytes())
    return digest.hexdigest()


def _outputs(folder: Path, name: str) -> list[Path]:
    """The files of a figure (PNG, PDF) or of the summary (Markdown, LaTeX)."""
    suffixes = (".md", ".tex") if name in TABLES else (".png", ".pdf")
    return [folder / f"{name}{suffix}" for suffix in suffixes]


def reused_figures(folder: Path, keys: dict[str, str]) -> dict[str, Drawn]:
    """The figures (and the summary) of the last report in ``folder`` whose key is unchanged and whose files are all
    there."""
    import json

    try:
        known = json.loads((folder / FIGURE_KEYS_FILE).read_text())
    except (OSError, ValueError):
        return {}
    reused = {}
    for name, key in keys.items():
        entry = known.get(name) if isinstance(known, dict) else None
        if not isinstance(entry, dict) or entry.get("key") != key:
            continue
        paths = _outputs(folder, name)
        if entry.get("left_out") is None and not all(path.is_file() for path in paths):
            continue
        reused[name] = Drawn(name, list(entry.get("notes", [])), [] if entry.get("left_out") else paths,
                             entry.get("left_out"), 0.0)
    return reused


def _remember_figures(folder: Path, keys: dict[str, str], outcomes: dict[str, Drawn]) -> None:
    import json

    entries = {name: {"key": keys[name], "notes": outcome.notes, "left_out": outcome.left_out}
               for name, outcome in outcomes.items() if name in keys}
    (folder / FIGURE_KEYS_FILE).write_text(json.dumps(entries, indent=1))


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
    replaced = superseded_records(root)
    if replaced:
        lines += ["", "## Superseded records", "",
                  f"{len(replaced)} earlier record{'s' if len(replaced) > 1 else ''} that reruns replaced (their "
                  "config or inputs changed), kept and not counted above:", ""]
        lines += [f"- `{line}`" for line in replaced]
    return "\n".join(lines) + "\n"


def _opened(path: Path) -> Path:
    """A sweep folder as given, or a result bundle's archive unpacked beside it (:func:`.bundle.unpack`)."""
    from benchmr.report.bundle import ARCHIVE_SUFFIX, unpack

    return unpack(path) if path.is_file() and path.name.endswith(ARCHIVE_SUFFIX) else path


def _bundle(sweep_dir: Path, target: Path, items: list[str], width: float | None, jobs: int | None,
            progress: Progress) -> int:
    """``--bundle``: copy the sweep into a bundle, draw its report and Planner Arena database there, pack it."""
    import shutil

    from benchmr.report import plannerarena
    from benchmr.report.bundle import ARCHIVE_SUFFIX, DATABASE_FILE, pack, write_bundle
    from benchmr.report.runs_table import CACHE_FOLDER

    root, chosen = sweep_folder(sweep_dir)
    if chosen is not None and progress is not None:
        progress(chosen)
    if not root.is_dir():
        raise FileNotFoundError(f"{root}: no such sweep folder")
    folder, files, experiment = write_bundle(root, target)
    if progress is not None:
        progress(f"copied {files} files of {root} into {folder}"
                 + ("" if experiment is None else f", and its experiment file {experiment.name}"))
    report, collection = _generate(folder, items, None, width, jobs, progress)
    database = plannerarena.write_database(plannerarena.experiments(collection.runs, collection.progress),
                                           folder / DATABASE_FILE)
    shutil.rmtree(folder / CACHE_FOLDER, ignore_errors=True)  # the report's reading cache: not the reader's
    print(console_summary(collection.runs))
    print(f"report: {report / HTML_FILE}; Planner Arena database: {database}")
    written = pack(folder, target) if target.name.endswith(ARCHIVE_SUFFIX) else folder
    print(f"bundle: {written} (benchmr-report {written} redraws from it)")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """``benchmr-report SWEEP_DIR [SWEEP_DIR_B] [--figures a,b] [--output DIR] [--plannerarena FILE.db]
    [--ompl-log DIR] [--bundle OUT]``: write the report (or, with two sweeps, their comparison; or a result bundle,
    :mod:`benchmr.report.bundle`) and print a summary. SWEEP_DIR may be a bundle's ``.tar.gz``."""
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
        "--width",
        choices=sorted(COLUMN_WIDTHS),
        default=None,
        help=f"figure width for a paper: one IEEE column ({COLUMN_WIDTHS['one']} in) or two "
        f"({COLUMN_WIDTHS['two']} in); default: each figure's own",
    )
    parser.add_argument(
        "--jobs", type=int, default=None, help="processes drawing the figures (default: one per core)"
    )
    parser.add_argument(
        "--quiet", action="store_true", help="no progress lines (on stderr) while reading, computing, drawing"
    )
    parser.add_argument(
        "--ompl-log", type=Path, default=None, metavar="DIR", help="also write OMPL's benchmark log files into DIR"
    )
    parser.add_argument(
        "--bundle",
        type=Path,
        default=None,
        metavar="OUT",
        help="write a result bundle into the new folder OUT (OUT.tar.gz: an archive): the records, configs, "
        "experiment file, package versions, the report and the Planner Arena database; benchmr-report OUT "
        "redraws from it",
    )
    add_version(parser)
    arguments = parser.parse_args(argv)
    if len(arguments.sweep_dirs) > 2:
        parser.error("give one sweep folder, or two to compare")
    figures = None if arguments.figures is None else arguments.figures.split(",")
    if arguments.jobs is not None and arguments.jobs < 1:
        parser.error(f"--jobs: expected a number of processes of 1 or more, got {arguments.jobs}")
    progress: Progress = None if arguments.quiet else (lambda line: print(f"benchmr-report: {line}", file=sys.stderr,
                                                                         flush=True))
    if arguments.bundle is not None and len(arguments.sweep_dirs) != 1:
        parser.error("--bundle: give one sweep folder")
    try:
        items = report_items(figures)
        arguments.sweep_dirs = [_opened(path) for path in arguments.sweep_dirs]
        if arguments.bundle is not None:
            return _bundle(arguments.sweep_dirs[0], arguments.bundle, items,
                           None if arguments.width is None else COLUMN_WIDTHS[arguments.width], arguments.jobs,
                           progress)
        if len(arguments.sweep_dirs) == 2:
            from benchmr.report.compare import COMPARE_FILE, compare_sweeps

            a, b = arguments.sweep_dirs
            folder, collections = compare_sweeps(a, b, figures=items, output=arguments.output)
            print((folder / COMPARE_FILE).read_text())
            found = list(collections)
        else:
            width = None if arguments.width is None else COLUMN_WIDTHS[arguments.width]
            folder, collection = _generate(
                arguments.sweep_dirs[0], items, arguments.output, width, arguments.jobs, progress
            )
            print(console_summary(collection.runs))
            claims_file = folder / CLAIMS_FILE
            if claims_file.is_file():
                print(claims_file.read_text())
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
