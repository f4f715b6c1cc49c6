"""Planner Arena itself (the ``plannerarena`` package, the app plannerarena.org runs) reads benchmr's database: its
own loader (``plannerarena.database.load_database``) and the plot its Progress tab draws (loess smoothing of the
progress rows, ``plannerarena.progress``), on progress sampled on a regular period as OMPL's benchmark writes it."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from benchmr.report.plannerarena import export, progress_period, regular_progress
from benchmr.report.runs_table import collect
from report.report_records import write_sweep


def test_regular_progress_is_the_step_function_of_the_improvements() -> None:
    samples = regular_progress([0.13, 0.31], [9.0, 7.0], period=0.1, end=0.45)
    # none before the first solution; the last at or after the end (its final cost)
    assert samples == [(0.2, 9.0), (0.3, 9.0), (0.4, 7.0), (0.5, 7.0)]
    assert regular_progress([0.2], [3.0], period=0.1, end=0.2) == [(0.2, 3.0)]
    assert regular_progress([], [], period=0.1, end=1.0) == []
    assert progress_period(5.0) == 0.05 and progress_period(0.5) == pytest.approx(0.01)  # OMPL's, or limit/50


def _anytime_progress(runs: pd.DataFrame) -> pd.DataFrame:
    """Progress as RRT* writes it: one row per improvement, at irregular times (a few per run)."""
    generator = np.random.default_rng(0)
    rows = []
    raw = runs[(runs["variant"] == "raw") & (runs["planner"] == "rrt_star") & runs["found"].fillna(False)]
    for _, run in raw.iterrows():
        times = np.sort(generator.uniform(0.05, 0.95, 4))
        for time, cost in zip(times, 70.0 - 5.0 * np.arange(4) + generator.uniform(0, 1), strict=True):
            rows.append({"run_id": run["run_id"], "planner": run["planner"], "time": time, "best_cost": cost})
    return pd.DataFrame(rows)


def test_planner_arena_loads_the_database_and_draws_the_progress_tab(tmp_path: Path) -> None:
    database = pytest.importorskip("plannerarena.database", reason="pip install plannerarena (the dev extras)")
    p9 = pytest.importorskip("plotnine")
    import polars as pl

    runs, _ = collect(write_sweep(tmp_path / "sweep"))
    path = export(runs, _anytime_progress(runs), tmp_path / "benchmr.db")
    data = database.load_database(path)
    assert data["problem_names"] and not data["runs"].is_empty() and not data["progress"].is_empty()
    assert "best cost" in data["progress"].columns[2:]  # the Progress tab's attribute
    times = data["progress"]["time"].unique().sort().to_list()
    assert np.allclose(np.diff(times), progress_period(1.0))  # one regular period
    for problem in data["problem_names"]:  # as plannerarena.progress.progress_server draws it, per problem
        experiment = data["runs"].filter(pl.col("experiment") == problem)
        frame = data["progress"].join(experiment.select(["id", "planner"]), left_on="runid", right_on="id")
        if frame.is_empty():
            continue
        plot = (
            p9.ggplot(frame, p9.aes(x="time", y="best cost", color="planner", fill="planner"))
            + p9.xlab("time (s)")
            + p9.geom_smooth(na_rm=True, method="loess", span=0.1, se=False)
        )
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # plotnine turns a failed smoothing into a warning
            plot.draw()
