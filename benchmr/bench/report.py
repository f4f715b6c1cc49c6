"""``benchmr-bench report SWEEP_DIR``: the time ``benchmr-report`` takes on a sweep, and where it goes.

    benchmr-bench report outputs/sweeps/quickstart            # the quickstart's report (README: under 5 s idle)

prints, each with wall and CPU seconds (CPU of this process and its children, so the drawing processes count):

- the whole command, ``benchmr-report SWEEP_DIR --output TMP --quiet`` in a fresh interpreter into a new report
  folder (the best of ``--runs`` tries; the figures drawn by one process per core, as a user runs it), once with
  ``--jobs 1``, and once more into that folder (the records unchanged: every figure kept, not redrawn);
- its fixed cost: starting Python and importing the report (pandas, matplotlib, seaborn, scipy.stats);
- in this process, one step at a time (one process): reading the records, the summary and its tests, and per
  figure building it and writing the PNG and the PDF.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")

IMPORTS = "import benchmr.report.generate, benchmr.report.figures, seaborn, scipy.stats"


def _cpu() -> float:
    """CPU seconds (user + system) of this process and its finished children."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _timed(function: Callable[[], T]) -> tuple[T, float, float]:
    """``function()``'s result, wall and CPU seconds."""
    wall, cpu = time.perf_counter(), _cpu()
    result = function()
    return result, time.perf_counter() - wall, _cpu() - cpu


def _command(arguments: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds of ``python ARGUMENTS`` (benchmr's environment variables left out)."""
    environment = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    result, wall, cpu = _timed(lambda: subprocess.run([sys.executable, *arguments], capture_output=True, text=True,
                                                      env=environment, check=False))
    if result.returncode != 0:
        raise SystemExit(f"benchmr-bench report: {' '.join(arguments)} exited with {result.returncode}:\n"
                         f"{result.stderr[-2000:]}")
    return wall, cpu


def _line(what: str, wall: float, cpu: float) -> None:
    print(f"{what:<44} {wall:7.2f} s wall {cpu:7.2f} s CPU")


def bench_report(sweep_dir: str, runs: int) -> None:
    """Print the report's time on ``sweep_dir`` (see the module docstring)."""
    from benchmr.report.generate import default_jobs, sweep_folder

    sweep, _ = sweep_folder(Path(sweep_dir))  # an experiment's folder: its newest version
    if not sweep.is_dir():
        raise SystemExit(f"benchmr-bench report: no sweep folder {sweep}")
    with tempfile.TemporaryDirectory(prefix="benchmr-bench-report-") as folder:
        def command(output: str) -> list[str]:  # a new report folder: every figure drawn
            return ["-c", "from benchmr.report import main; raise SystemExit(main())", str(sweep), "--output",
                    str(Path(folder) / output), "--quiet"]

        tries = [_command(command(f"try-{k}")) for k in range(max(1, runs))]
        wall, cpu = min(tries)
        _line(f"benchmr-report ({default_jobs()} drawing processes, best of {len(tries)})", wall, cpu)
        _line("benchmr-report --jobs 1", *_command([*command("one-process"), "--jobs", "1"]))
        _line("again, records unchanged (figures kept)", *_command(command("one-process")))
        _line("of which: Python and the report's imports", *_command(["-c", IMPORTS]))
        _steps(sweep, Path(folder))


def _steps(sweep: Path, folder: Path) -> None:
    """Each step of the report in this process, one at a time."""
    from benchmr.report.figures import FIGURES, FILE_SETTINGS, PNG_DPI, FigureSkipped, ReportData
    from benchmr.report.generate import TABLES
    from benchmr.report.runs_table import collect_records
    from benchmr.report.summary_tables import SummaryNumbers, summary_latex, summary_markdown

    collection, wall, cpu = _timed(lambda: collect_records(sweep))
    _line(f"read {collection.record_count} records", wall, cpu)
    numbers, wall, cpu = _timed(lambda: SummaryNumbers.of(collection.runs))
    _line(f"{TABLES[0]}: numbers and tests", wall, cpu)
    _, wall, cpu = _timed(lambda: (summary_markdown(collection.runs, numbers), summary_latex(collection.runs, numbers)))
    _line(f"{TABLES[0]}: Markdown and LaTeX", wall, cpu)
    import matplotlib

    data = ReportData(runs=collection.runs, progress=collection.progress, sweep_dir=sweep)
    for name, function in FIGURES.items():
        try:
            figure, wall, cpu = _timed(lambda function=function: function(data))  # type: ignore[misc]
        except FigureSkipped:
            continue
        with matplotlib.rc_context(FILE_SETTINGS):
            _, png_wall, png_cpu = _timed(partial(figure.savefig, folder / f"{name}.png", dpi=PNG_DPI))
            figure.set_layout_engine("none")
            _, pdf_wall, pdf_cpu = _timed(partial(figure.savefig, folder / f"{name}.pdf"))
        _line(f"{name}: build", wall, cpu)
        _line(f"{name}: PNG ({PNG_DPI} dpi, with the layout)", png_wall, png_cpu)
        _line(f"{name}: PDF", pdf_wall, pdf_cpu)
