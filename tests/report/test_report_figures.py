"""Figures: which apply to which data (left out with a reason otherwise), and the map backdrop of ``paths``."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from matplotlib.figure import Figure

from benchmr.records import write_record
from benchmr.report.figures import FIGURES, FigureSkipped, ReportData, choose_facet
from benchmr.report.table import collect
from report.report_records import make_record


@pytest.fixture
def data(sweep: Path) -> ReportData:
    runs, progress = collect(sweep)
    return ReportData(runs=runs, progress=progress, sweep_dir=sweep)


def _subset(data: ReportData, runs: pd.DataFrame, progress: pd.DataFrame | None = None) -> ReportData:
    kept = data.progress[data.progress["run_id"].isin(runs["run_id"])] if progress is None else progress
    return ReportData(runs=runs.reset_index(drop=True), progress=kept.reset_index(drop=True), sweep_dir=data.sweep_dir)


def _skip_reason(name: str, data: ReportData) -> str:
    with pytest.raises(FigureSkipped) as skipped:
        FIGURES[name](data)
    return str(skipped.value)


def test_the_registry_names_every_figure() -> None:
    assert list(FIGURES) == [
        "success",
        "distributions",
        "anytime",
        "time_split",
        "paths",
        "metric_vs_parameter",
        "reference_ratio",
    ]


def test_facet_is_what_the_sweep_varies(data: ReportData) -> None:
    assert choose_facet(data.runs) == ("env.obstacle_ratio", [])
    steer_varies = data.runs.copy()
    steer_varies.loc[steer_varies["seed"] == 1, "steer"] = "reeds_shepp"
    assert choose_facet(steer_varies) == ("steer", ["env.obstacle_ratio"])
    assert choose_facet(data.runs[data.runs["env.obstacle_ratio"] == 0.1]) == (None, [])


def test_one_planner_and_nothing_varied_leaves_out_the_comparisons(data: ReportData) -> None:
    runs = data.runs
    alone = _subset(
        data, runs[(runs["planner"] == "rrt") & (runs["variant"] == "raw") & (runs["env.obstacle_ratio"] == 0.1)]
    )
    assert "one planner only" in _skip_reason("distributions", alone)
    assert "no anytime progress" in _skip_reason("anytime", alone)
    assert "no numeric environment parameter varies" in _skip_reason("metric_vs_parameter", alone)
    for name in ("success", "time_split", "paths", "reference_ratio"):
        assert isinstance(FIGURES[name](alone), Figure), name


def test_no_successful_run_leaves_out_the_path_figures(data: ReportData) -> None:
    runs = data.runs
    failed = _subset(data, runs[runs["run_id"] == "rrt-0.2-3-run"])
    for name in ("distributions", "paths", "reference_ratio"):
        assert _skip_reason(name, failed), name
    assert "no run found a path" in _skip_reason("paths", failed)
    assert isinstance(FIGURES["success"](failed), Figure)


def test_only_invalid_scenarios_leave_out_every_figure(data: ReportData) -> None:
    invalid = _subset(data, data.runs[data.runs["status"] == "invalid_scenario"])
    for name in FIGURES:
        assert _skip_reason(name, invalid), name


def test_no_reference_length_leaves_out_reference_ratio(data: ReportData) -> None:
    runs = data.runs.copy()
    runs["reference_length"] = float("nan")
    runs["reference_ratio"] = float("nan")
    assert "reference length" in _skip_reason("reference_ratio", _subset(data, runs))


def test_time_split_says_where_steering_is_not_measured(data: ReportData) -> None:
    figure = FIGURES["time_split"](data)
    assert "steering time not measured (counted in the rest) for: rrt_star" in figure.get_suptitle()
    assert any("rrt_star" in note for note in data.notes)


def test_paths_draw_the_rebuilt_map_and_cache_it(data: ReportData) -> None:
    figure = FIGURES["paths"](data)
    assert not any("could not be rebuilt" in note for note in data.notes), data.notes
    assert len(figure.axes[0].images) == 1  # the occupancy grid drawn under the paths
    assert len(figure.axes[0].patches) >= 10  # the robot's footprint along the first run's path
    record = data.record("env.obstacle_ratio=0.1,planner=rrt/seed=2/record.json")
    first, _ = data.environment(record)
    again, _ = data.environment(record)
    assert first is not None and first is again


def test_paths_without_a_rebuildable_map_are_drawn_with_a_note(tmp_path: Path) -> None:
    record = make_record("rrt", 0.1, 2)
    record["config"]["env"]["_target_"] = "benchmr.environments.nowhere.Missing"
    write_record(record, tmp_path / "sweep" / "job")
    runs, progress = collect(tmp_path / "sweep")
    data = ReportData(runs=runs, progress=progress, sweep_dir=tmp_path / "sweep")
    figure = FIGURES["paths"](data)
    assert any("could not be rebuilt" in note and "nowhere" in note for note in data.notes)
    assert len(figure.axes[0].lines) >= 2  # the raw and the smoothed path


def test_anytime_counts_runs_without_progress_as_unsolved(data: ReportData) -> None:
    progress = data.progress[data.progress["seed"] != 3]  # two of six rrt_star runs lose their progress
    figure = FIGURES["anytime"](_subset(data, data.runs, progress))
    labels = [line.get_label() for line in figure.axes[0].lines]
    assert labels == ["rrt_star (n=6)"]
