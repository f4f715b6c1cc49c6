"""The report stage (``benchmr-report``): a sweep's records → a tidy table → figures, tables and an index.

The heavy modules (pandas, matplotlib) load on first use, so importing :mod:`benchmr.report` stays light.

    from benchmr.report import generate_report, collect, console_summary
    report_dir = generate_report("outputs/sweeps/quickstart", figures=["success", "paths"])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["FIGURES", "collect", "console_summary", "generate_report", "main"]


def generate_report(
    sweep_dir: str | Path,
    figures: Sequence[str] | None = None,
    output: str | Path | None = None,
    width: float | None = None,
    jobs: int | None = None,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """Write the report of the sweep in ``sweep_dir`` (see :func:`benchmr.report.generate.generate_report`)."""
    from benchmr.report.generate import generate_report as generate

    return generate(sweep_dir, figures=figures, output=output, width=width, jobs=jobs, progress=progress)


def collect(sweep_dir: str | Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The ``(runs, progress)`` tables of a sweep folder (see :func:`benchmr.report.runs_table.collect`)."""
    from benchmr.report.runs_table import collect as collect_tables

    return collect_tables(sweep_dir)


def console_summary(runs: pd.DataFrame) -> str:
    """A one-screen table per planner (see :func:`benchmr.report.summary_tables.console_summary`)."""
    from benchmr.report.summary_tables import console_summary as summary

    return summary(runs)


def main(argv: Sequence[str] | None = None) -> int:
    """The ``benchmr-report`` console script."""
    from benchmr.report.generate import main as report_main

    return report_main(argv)


def __getattr__(name: str) -> Any:
    if name == "FIGURES":
        from benchmr.report.figures import FIGURES

        return FIGURES
    raise AttributeError(f"module 'benchmr.report' has no attribute {name!r}")
