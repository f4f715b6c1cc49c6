"""Figures: which apply to which data (left out with a reason otherwise), and the map backdrop of ``paths``."""

from __future__ import annotations

import io
import logging
import math
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from benchmr.records import write_record
from benchmr.report.figures import (
    ANY_ANGLE_RATIO,
    DISTRIBUTION_METRICS,
    FIGURES,
    PNG_DPI,
    FigureSkipped,
    ReportData,
    anytime_curves,
    choose_facet,
    cliques,
    distribution_groups,
    map_panels,
    map_title,
    parameter_table,
    save_figure,
    success_shares,
    tidy_value_axis,
    time_split_table,
)
from benchmr.report.figures.common import parameter_label, parameter_unit
from benchmr.report.runs_table import collect, variant_view
from benchmr.report.statistics import wilson_interval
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
        "critical_difference",
        "anytime",
        "time_split",
        "paths",
        "metric_vs_parameter",
        "reference_ratio",
        "difficulty",
    ]


def test_each_figure_is_its_own_module() -> None:
    for name, function in FIGURES.items():
        assert function.__module__ == f"benchmr.report.figures.{name}", name
        assert function.__name__ == f"{name}_figure"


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
    assert "no physical environment parameter" in _skip_reason("metric_vs_parameter", alone)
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
    table = time_split_table(variant_view(data.runs, "raw")).set_index("label")
    assert table.loc["rrt", "runs"] == 6 and table.loc["rrt_star", "runs"] == 6
    # rrt: planning 0.01 * seed (mean 0.02 s), collision checks 30 %, steering 10 %, measured
    assert table.loc["rrt", ["collision", "steering", "rest"]].tolist() == pytest.approx([0.006, 0.002, 0.012])
    star = table.loc["rrt_star"]  # steering not measured: NaN, not 0; it stays in the rest
    assert star["collision"] == pytest.approx(0.3) and np.isnan(star["steering"]) and star["rest"] == pytest.approx(0.7)
    assert table["steering_measured"].tolist() == [True, False] and table["collision_measured"].all()
    figure = FIGURES["time_split"](data)
    assert [t.get_text() for t in figure.axes[0].get_yticklabels()] == ["rrt", "rrt_star *"]
    assert "* a part is not measured" in figure.legends[0].get_title().get_text()
    assert [t.get_text() for t in figure.axes[1].texts] == ["not measured: steering"]
    assert data.notes == ["time_split: steering time not measured (inside the hatched rest) for: rrt_star"]


def test_time_split_marks_an_unmeasured_collision_time_instead_of_drawing_zero(data: ReportData) -> None:
    runs = data.runs.copy()
    runs.loc[runs["planner"] == "rrt_star", "collision_time"] = None  # as lattice planners recorded 0.0 before
    subset = _subset(data, runs)
    table = time_split_table(variant_view(runs, "raw")).set_index("label")
    assert np.isnan(table.loc["rrt_star", "collision"]) and table.loc["rrt_star", "rest"] == pytest.approx(1.0)
    assert not table.loc["rrt_star", "collision_measured"]
    figure = FIGURES["time_split"](subset)
    relative = figure.axes[1]
    assert [t.get_text() for t in relative.texts] == ["not measured: collision checking, steering"]
    # rrt_star's bar (y = 1) is one hatched segment over 100 %: no collision segment, not even of width 0
    star = [bar for bar in relative.patches if abs(bar.get_y() + bar.get_height() / 2 - 1) < 1e-9]
    assert len(star) == 1 and star[0].get_hatch() and star[0].get_width() == pytest.approx(100.0)
    rrt = [bar for bar in relative.patches if abs(bar.get_y() + bar.get_height() / 2) < 1e-9]
    assert [bar.get_width() for bar in rrt] == pytest.approx([30.0, 10.0, 60.0]) and not any(b.get_hatch() for b in rrt)
    assert any(note.startswith("time_split: collision checking time not measured") for note in subset.notes)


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


def test_anytime_solution_times_count_successes_only(data: ReportData) -> None:
    raw = variant_view(data.runs, "raw")
    progress = data.progress[data.progress["seed"] != 3]  # two of six rrt_star runs lose their progress
    curves = anytime_curves(raw, progress)
    curve = curves["rrt_star"]
    # a log grid from half the first solution (rrt, 0.01 s) to the time limit
    assert curve.runs == 6 and curve.grid[0] == pytest.approx(0.005) and curve.grid[-1] == pytest.approx(1.0)
    assert np.all(np.diff(np.log(curve.grid)) == pytest.approx(np.log(200) / 199))
    # solved from the first progress entry (0.1 s); without progress, from the planning time (1 s); the
    # approximate run (ratio 0.2, seed 2) never, though it has progress
    assert curve.solved[curve.grid < 0.1].max() == 0
    assert curve.solved[(curve.grid >= 0.1) & (curve.grid < 1.0)] == pytest.approx(300 / 6)
    assert curve.solved[-1] == pytest.approx(500 / 6)
    low, high = wilson_interval(5, 6)
    assert curve.solved_low[-1] == pytest.approx(100 * low) and curve.solved_high[-1] == pytest.approx(100 * high)
    rrt = curves["rrt"]  # no anytime progress: its solved share only, from its planning times; its colliding run
    assert not rrt.has_cost and np.isnan(rrt.median).all()  # (ratio 0.1, seed 1) is never solved
    assert rrt.solved[rrt.grid < 0.01].max() == 0 and rrt.solved[-1] == pytest.approx(400 / 6)
    assert rrt.solved[(rrt.grid >= 0.01) & (rrt.grid < 0.02)] == pytest.approx(100 / 6)  # seed 1 of ratio 0.2 only


def test_anytime_median_is_over_all_runs(data: ReportData) -> None:
    raw = variant_view(data.runs, "raw")
    curve = anytime_curves(raw, data.progress)["rrt_star"]
    # six scenarios: costs over each scenario's best final cost; the approximate run counts as +inf throughout
    at = int(np.searchsorted(curve.grid, 0.3))
    assert curve.median[at] == pytest.approx((72 / 52 + 71 / 51) / 2)  # the 3rd and 4th of 6, none infinite
    assert curve.low[at] == pytest.approx(73 / 53) and curve.high[at] == math.inf  # ranks 1 and 6 of 6 (95 %)
    assert curve.median[-1] == pytest.approx(1.0) and np.isnan(curve.median[0]) and np.isnan(curve.low[0])


def test_anytime_of_one_scenario_keeps_the_costs(data: ReportData) -> None:
    raw = variant_view(data.runs, "raw")
    one = raw[(raw["env.obstacle_ratio"] == 0.1) & (raw["seed"] == 2)]
    curve = anytime_curves(one, data.progress)["rrt_star"]
    assert curve.runs == 1
    assert np.isnan(curve.median[0])  # no solution yet
    assert curve.median[np.searchsorted(curve.grid, 0.3)] == pytest.approx(72.0)
    assert curve.median[-1] == pytest.approx(52.0)


def test_anytime_legend_and_titles_state_n_per_panel(data: ReportData) -> None:
    figure = FIGURES["anytime"](data)
    assert figure.axes[0].get_title().endswith("n = 6 runs per planner")
    assert figure.axes[0].get_xscale() == "log" and figure.axes[1].get_xlabel() == "time (s, log scale)"
    assert [t.get_text() for t in figure.legends[0].get_texts()] == ["rrt", "rrt_star"]


def test_success_shares(data: ReportData) -> None:
    shares = success_shares(data.runs).set_index(["variant", "planner", "measure"])["share"]
    assert shares["raw", "rrt", "found"] == pytest.approx(500 / 6)
    assert shares["raw", "rrt", "collision-free"] == pytest.approx(400 / 6)
    assert shares["smoothed", "rrt", "collision-free"] == pytest.approx(500 / 6)
    assert shares["raw", "rrt_star", "exact"] == pytest.approx(500 / 6)
    assert shares["raw", "rrt_star", "found"] == 100
    figure = FIGURES["success"](data)
    heights = sorted(round(p.get_height(), 6) for p in figure.axes[0].patches)
    expected = shares["raw"].round(6).sort_values().tolist()
    assert heights == expected  # the bars drawn are the shares
    from benchmr.report.statistics import wilson_interval

    table = success_shares(data.runs).set_index(["variant", "planner", "measure"])
    assert table.loc[("raw", "rrt", "found"), ["low", "high"]].tolist() == pytest.approx(
        [100 * v for v in wilson_interval(5, 6)]
    )
    assert len(figure.axes[0].collections) == len(expected)  # one Wilson error bar per bar


def test_metric_vs_parameter_draws_the_means_and_deviations(data: ReportData) -> None:
    table = parameter_table(variant_view(data.runs, "raw"), "env.obstacle_ratio").set_index(
        ["planner", "env.obstacle_ratio"]
    )
    assert table.loc[("rrt", 0.2), "runs"] == 3 and table.loc[("rrt", 0.2), "success_share"] == pytest.approx(200 / 3)
    assert table.loc[("rrt", 0.2), "path_length_mean"] == pytest.approx(61.5)  # seeds 1 and 2; seed 3 failed
    assert table.loc[("rrt_star", 0.2), "path_length_mean"] == pytest.approx(52.0)  # seeds 1 and 3 exact
    assert table.loc[("rrt_star", 0.2), "path_length_std"] == pytest.approx(np.std([51, 53], ddof=1))
    figure = FIGURES["metric_vs_parameter"](data)
    path_length = figure.axes[1]  # columns: exact share, then the metrics in the table's order
    assert path_length.get_ylabel() == "path length (m)"
    drawn = np.concatenate([line.get_ydata() for line in path_length.lines])
    for (planner, ratio), row in table.iterrows():
        for value in (row["path_length_mean"], row["path_length_mean"] + row["path_length_std"]):
            assert np.isclose(drawn, value).any(), (planner, ratio, value)


def test_metric_vs_parameter_clips_the_lower_bar_at_zero(data: ReportData) -> None:
    table = parameter_table(variant_view(data.runs, "raw"), "env.obstacle_ratio").set_index(
        ["planner", "env.obstacle_ratio"]
    )
    # rrt at ratio 0.2: cusps 1 and 0 (seeds 1 and 2), mean 0.5, std 0.71: the bar would reach -0.21
    row = table.loc[("rrt", 0.2)]
    assert row["cusps_mean"] == pytest.approx(0.5) and row["cusps_std"] == pytest.approx(2**-0.5)
    assert row["cusps_low"] == 0.0 and row["cusps_high"] == pytest.approx(0.5 + 2**-0.5)
    # at ratio 0.1 (seed 1 collides: not a success; lengths 62, 63 of seeds 2, 3) the bar stays above 0
    row = table.loc[("rrt", 0.1)]
    assert row["runs"] == 3 and row["success_share"] == pytest.approx(200 / 3)
    assert row["path_length_low"] == pytest.approx(62.5 - np.std([62, 63], ddof=1))
    assert (table[[f"{m}_low" for m in ("cusps", "path_length", "normalized_curvature")]] >= 0).all().all()
    figure = FIGURES["metric_vs_parameter"](data)
    cusps = figure.axes[3]
    assert cusps.get_ylabel() == "cusps"
    drawn = np.concatenate([line.get_ydata() for line in cusps.lines])
    assert drawn.min() == 0.0 and np.isclose(drawn, 0.5 + 2**-0.5).any()
    bars = np.concatenate([np.asarray(c.get_segments())[:, :, 1].ravel() for c in cusps.collections])
    assert bars.min() == 0.0
    assert "lower bar clipped at 0" in figure.legends[0].get_title().get_text()


def test_metric_vs_parameter_leaves_out_indices_with_a_note(data: ReportData) -> None:
    runs = data.runs.assign(**{"env.scenario": data.runs["seed"].astype(float)})
    scenario_only = runs.assign(**{"env.obstacle_ratio": 0.1})
    reason = _skip_reason("metric_vs_parameter", _subset(data, scenario_only))
    assert "no physical environment parameter" in reason and "env.scenario varies but is an index" in reason
    both = _subset(data, runs)
    figure = FIGURES["metric_vs_parameter"](both)
    assert {ax.get_xlabel() for ax in figure.axes} == {"env.obstacle_ratio"}
    assert any(note.startswith("metric_vs_parameter: env.scenario left out: an index") for note in both.notes)


def test_metric_vs_parameter_has_a_row_per_steer_function(data: ReportData) -> None:
    steers = data.runs.assign(steer=np.where(data.runs["seed"] == 1, "reeds_shepp", "dubins"))
    faceted = _subset(data, steers)
    figure = FIGURES["metric_vs_parameter"](faceted)
    assert len(figure.axes) == 2 * 4
    assert [figure.axes[k].get_title(loc="left") for k in (0, 4)] == ["steer dubins", "steer reeds_shepp"]
    assert "metric_vs_parameter: a row of panels per steer" in faceted.notes
    table = parameter_table(variant_view(steers, "raw"), "env.obstacle_ratio", by=["steer", "planner"])
    reeds_shepp = table.set_index(["steer", "planner", "env.obstacle_ratio"]).loc[("reeds_shepp", "rrt_star", 0.2)]
    assert reeds_shepp["runs"] == 1 and reeds_shepp["path_length_mean"] == 51.0  # seed 1 only
    drawn = np.concatenate([line.get_ydata() for line in figure.axes[4 + 1].lines])
    assert np.isclose(drawn, 51.0).any() and not np.isclose(drawn, 52.0).any()  # 52: mean of seeds 1 and 3
    labels = [t.get_text() for t in figure.legends[0].get_texts()]
    assert labels == ["rrt", "rrt_star", "raw", "smoothed"]  # smoothed paths dashed


def test_anytime_says_why_a_panel_has_no_cost_curve(data: ReportData) -> None:
    steers = data.runs.assign(steer=np.where(data.runs["seed"] == 1, "reeds_shepp", "dubins"))
    # reeds_shepp (seed 1): no progress at all; dubins: three of four rrt_star runs succeed with progress
    progress = data.progress[data.progress["seed"] != 1]
    subset = _subset(data, steers, progress)
    figure = FIGURES["anytime"](subset)
    dubins, reeds_shepp = figure.axes[0], figure.axes[1]
    assert [t.get_text() for t in reeds_shepp.texts] == ["no anytime progress in this panel's runs"]
    assert list(reeds_shepp.get_yticks()) == [] and reeds_shepp.get_ylabel() == ""
    assert not dubins.texts and len(dubins.get_yticks()) > 0
    assert any("steer reeds_shepp" in note and "no cost curve" in note for note in subset.notes)
    solved = _subset(data, steers)
    figure = FIGURES["anytime"](solved)
    assert not figure.axes[0].texts and len(figure.axes[0].get_yticks()) > 0
    assert not any("no cost curve" in note for note in solved.notes)
    few = _subset(data, steers, data.progress[data.progress["seed"] == 2])  # dubins: one of four runs has a cost
    figure = FIGURES["anytime"](few)
    assert next(t.get_text() for t in figure.axes[0].texts).startswith("no median cost: at every time, half")


def test_reference_ratio_notes_paths_shorter_than_the_grid_optimum(data: ReportData) -> None:
    figure = FIGURES["reference_ratio"](data)  # reference 45 m, every path longer
    # the approximate rrt_star path (ratio 0.2, seed 2) and its smoothed one, the colliding raw rrt path (ratio
    # 0.1, seed 1) are not compared
    assert data.notes == [
        "reference_ratio: successful paths only; 2 approximate path(s) (they stop short of the goal) and 1 "
        "colliding path(s) left out"
    ]
    assert figure.get_supxlabel() == ""
    runs = data.runs.assign(reference_ratio=data.runs["path_length"] / 55.0)
    shorter = _subset(data, runs)
    figure = FIGURES["reference_ratio"](shorter)
    # below 55 m: the five exact rrt_star raw paths (51-53 m) and their smoothed ones (46-48 m); of 9 + 10 paths
    _, note = shorter.notes
    assert note.startswith("reference_ratio: 10 of 19 paths are shorter than the reference")
    assert "8-connected grid optimum of the Moving AI .scen file" in note and "~8 %" in note
    # 46-48 m smoothed paths are 13-16 % shorter than 55 m: more than any-angle paths can be
    assert note.endswith("; 5 by more than that, which the grid metric does not explain")
    # a straight segment at angle t to a grid axis against the 8-connected (octile) distance: cos t + (sqrt 2 - 1) sin t
    angles = np.linspace(0.0, np.pi / 4, 100_001)
    ratios = 1.0 / (np.cos(angles) + (np.sqrt(2.0) - 1.0) * np.sin(angles))
    assert float(ratios.min()) == pytest.approx(ANY_ANGLE_RATIO, rel=1e-9) and 0.92 < ANY_ANGLE_RATIO < 0.93
    assert " ".join(figure.get_supxlabel().split()) == note.removeprefix("reference_ratio: ")


def test_categorical_groups_that_look_like_numbers_log_nothing(
    data: ReportData, caplog: pytest.LogCaptureFixture
) -> None:
    raw_only = _subset(data, data.runs[data.runs["variant"] == "raw"])  # grouped by the ratio alone: "0.1", "0.2"
    with caplog.at_level(logging.INFO, logger="matplotlib"):
        figure = FIGURES["distributions"](raw_only)
        figure.savefig(io.BytesIO(), format="png")
    assert [t.get_text() for t in figure.axes[0].get_xticklabels()] == ["0.1", "0.2"]
    assert not [r for r in caplog.records if "categorical units" in r.getMessage()]


def test_distributions_group_by_the_first_two_varied_columns(data: ReportData) -> None:
    assert distribution_groups(data.runs) == (["env.obstacle_ratio"], [])
    runs = data.runs.copy()
    runs.loc[runs["seed"] == 1, "steer"] = "reeds_shepp"
    assert distribution_groups(runs) == (["steer", "env.obstacle_ratio"], [])
    runs.loc[runs["seed"] == 2, "robot"] = "car"
    assert distribution_groups(runs) == (["steer", "env.obstacle_ratio"], ["robot"])


def test_distributions_silence_seaborn_deprecations(data: ReportData) -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        figure = FIGURES["distributions"](data)
    assert not [w for w in caught if "vert" in str(w.message)], [str(w.message) for w in caught]
    labels = [ax.get_ylabel() for ax in figure.axes if ax.get_visible() and ax.get_ylabel()]
    assert labels == list(DISTRIBUTION_METRICS.values())
    assert [t.get_text() for t in figure.axes[0].get_xticklabels()] == [
        "0.1\nraw",
        "0.1\nsmoothed",
        "0.2\nraw",
        "0.2\nsmoothed",
    ]


def test_constant_metrics_get_a_readable_axis() -> None:
    ax = Figure().subplots()
    ax.plot([0, 1], [0.25 + 1e-14, 0.25 + 2e-14])
    tidy_value_axis(ax, np.array([0.25 + 1e-14, 0.25 + 2e-14]))
    low, high = ax.get_ylim()
    assert low < 0.25 < high and high - low == pytest.approx(0.025)
    assert not ax.yaxis.get_major_formatter().get_useOffset()
    counts = Figure().subplots()
    tidy_value_axis(counts, np.zeros(4), integer=True)
    assert counts.get_ylim() == (-0.5, 1.5)


def test_map_panels_show_each_environment_first() -> None:
    raw = pd.DataFrame(
        {
            "env": ["indoor"] * 6 + ["outdoor"] * 2,
            "scenario_id": ["a", "a", "a", "a", "b", "b", "c", "c"],
            "steer": ["dubins", "reeds_shepp"] * 4,
        }
    )
    assert map_panels(raw) == [("a", "dubins"), ("a", "reeds_shepp"), ("c", "dubins"), ("c", "reeds_shepp")]
    assert map_panels(raw.assign(steer="dubins")) == [("a", None), ("c", None), ("b", None)]
    assert map_panels(raw, limit=1) == [("a", "dubins")]


def test_map_titles_name_the_scenario_not_every_parameter() -> None:
    rows = pd.DataFrame(
        {
            "env": ["random_indoor"],
            "env.branches": [50.0],
            "env.corridor_radius": [5.0],
            "env.obstacle_ratio": [np.nan],  # another environment's parameter
            "env.seed": [2],
            "env.border": [True],
        }
    )
    assert map_title(rows, "point", "dubins") == "random_indoor · robot point · dubins\nmap seed 2"
    swept = map_title(rows, "point", None, swept=["env.corridor_radius", "env.obstacle_ratio"])
    assert swept == "random_indoor · robot point\ncorridor_radius 5, map seed 2"
    assert map_title(rows.drop(columns="env.seed"), "car", None) == "random_indoor · robot car"


def test_paths_keep_start_and_goal_arrows_inside_the_axes(data: ReportData) -> None:
    figure = FIGURES["paths"](data)
    for ax in figure.axes:
        if not ax.get_visible():
            continue
        (x_low, x_high), (y_low, y_high) = ax.get_xlim(), ax.get_ylim()
        for arrow in ax.texts:  # annotate() arrows: their tips (xy) lie within the limits
            x, y = arrow.xy
            assert x_low <= x <= x_high and y_low <= y <= y_high


def test_parameter_axes_carry_the_units_of_the_config_files() -> None:
    runs = pd.DataFrame({"env": ["random_indoor", "random_polygons", "random_outdoor"]})
    assert parameter_label("env.corridor_radius", runs) == "env.corridor_radius (cells)"
    assert parameter_label("env.spacing", runs) == "env.spacing (m)"
    assert parameter_label("env.obstacle_ratio", runs) == "env.obstacle_ratio"  # a fraction: no unit
    assert parameter_unit("env.obstacle_ratio", ["random_outdoor"]) == "1"
    assert parameter_unit("env.branches", ["random_indoor"]) is None  # a count the file gives no unit


def test_paths_legend_is_outside_the_maps(data: ReportData) -> None:
    figure = FIGURES["paths"](data)
    assert all(ax.get_legend() is None for ax in figure.axes)
    (legend,) = figure.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "rrt",
        "rrt_star",
        "start",
        "goal",
        "smoothed",
        "approximate (short of goal)",  # rrt_star at ratio 0.2, seed 2: drawn dotted
        "robot footprint",
    ]
    dotted = [line for ax in figure.axes for line in ax.lines if line.get_linestyle() == ":"]
    assert len(dotted) == 1


def test_save_figure_writes_png_at_its_resolution_and_a_pdf(tmp_path: Path) -> None:
    figure = Figure(figsize=(3.0, 2.0), layout="constrained")
    figure.subplots().plot([0, 1], [0, 1])
    png, pdf = save_figure(figure, tmp_path / "out", "line")
    header = png.read_bytes()
    assert header[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
    assert (width, height) == (3 * PNG_DPI, 2 * PNG_DPI)
    assert pdf.read_bytes()[:5] == b"%PDF-"


def test_importing_the_report_package_stays_light() -> None:
    code = "import sys, benchmr.report; print(sorted({'pandas', 'matplotlib', 'seaborn'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_distributions_compare_exact_paths_and_say_what_surprises(data: ReportData) -> None:
    from benchmr.report.figures.distributions import _distribution_rows

    rows = _distribution_rows(data.runs, ["raw"])
    # 12 runs: one without a path, one approximate (rrt_star), one colliding (rrt)
    assert len(rows) == 9 and rows["exact"].all() and rows["collision_free"].all()
    figure = FIGURES["distributions"](data)
    assert any("1 approximate path(s) left out (rrt_star 1)" in note for note in data.notes)
    assert any("1 colliding raw path(s) left out (rrt 1)" in note for note in data.notes)
    curvature = next(ax for ax in figure.axes if ax.get_ylabel() == "max curvature (1/m)")
    assert "cusp" in curvature.get_title() and "Bench-MR" in curvature.get_title()
    bounds = [line.get_ydata()[0] for line in curvature.lines if line.get_linestyle() == "--"]
    assert bounds == [pytest.approx(0.25)]  # 1 / the steer function's 4 m turning radius
    assert any(note.startswith("distributions, max curvature (1/m): a cusp") for note in data.notes)


def test_critical_difference_cliques_by_hand() -> None:
    assert cliques({"a": 1.0, "b": 1.5, "c": 2.9}, 0.74) == [("a", "b")]
    assert cliques({"a": 1.0, "b": 1.6, "c": 2.2}, 0.74) == [("a", "b"), ("b", "c")]
    assert cliques({"a": 1.0, "b": 2.0, "c": 3.0}, 0.5) == []
    assert cliques({"a": 1.0, "b": 1.2, "c": 1.3}, 2.0) == [("a", "b", "c")]


def test_critical_difference_needs_three_planners(data: ReportData) -> None:
    assert "3 planners or more" in _skip_reason("critical_difference", data)
    copy = data.runs[data.runs["planner"] == "rrt"]
    three = pd.concat([data.runs, copy.assign(planner="prm", run_id=copy["run_id"] + "-prm")])
    figure = FIGURES["critical_difference"](_subset(data, three))
    titles = [ax.get_title() for ax in figure.axes if ax.get_visible()]
    assert any(title.startswith("path length (m)") and "Friedman" in title for title in titles)


def test_difficulty_trends_on_the_synthetic_sweep(data: ReportData) -> None:
    from benchmr.report.figures import difficulty_trends

    trends = difficulty_trends(data.runs).set_index(["planner", "measure", "outcome"])
    # rrt_star's path length is 50 + seed and its ratio 1 + obstacle ratio + 0.05 seed: the seed orders both
    star = trends.loc[("rrt_star", "turns", "path_length")]
    assert star["rho"] == pytest.approx(1.0) and star["n"] >= 3
    # rrt fails at the hardest scenario (ratio 1.35) and collides at the easiest (1.15): no monotone trend
    rrt = trends.loc[("rrt", "ratio", "success")]
    assert rrt["n"] == 6 and rrt["rho"] == pytest.approx(0.0, abs=1e-12) and rrt["p"] == pytest.approx(1.0)
    assert set(trends.index.get_level_values("measure")) == {"ratio", "clearance", "turns"}
