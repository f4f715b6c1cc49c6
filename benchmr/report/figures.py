"""The report's figures: each a function from the report's tables to a matplotlib figure, registered by name.

A figure the data cannot support raises :class:`FigureSkipped` with the reason, and the report notes it in its
index instead of drawing an empty figure. Figures are built on :class:`matplotlib.figure.Figure` directly (no
pyplot, no global figure state) and written with the Agg renderer (PNG) and the PDF backend.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Polygon

from benchmr.records import read_record
from benchmr.report.table import (
    comparison_columns,
    counted,
    swept_parameters,
    variant_view,
    varying,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from benchmr.environments.base import Environment

#: the metrics of the ``distributions`` figure, with their axis labels
DISTRIBUTION_METRICS = {
    "path_length": "path length (m)",
    "max_curvature": "max curvature (1/m)",
    "normalized_curvature": "normalized curvature",
    "aol": "AOL (rad/m)",
    "mean_clearance": "mean clearance (m)",
    "cusps": "cusps",
    "planning_time": "planning time (s)",
}
#: the path metrics of ``metric_vs_parameter`` (over exact solutions only, as Bench-MR's Fig. 11)
PARAMETER_METRICS = {"cusps": "cusps", "path_length": "path length (m)", "normalized_curvature": "normalized curvature"}
MAX_FACETS = 6
MAX_MAP_PANELS = 4
RUNS_PER_PLANNER_DRAWN = 3
FOOTPRINTS_PER_PATH = 10
TIME_GRID_POINTS = 200


class FigureSkipped(Exception):
    """The data cannot support a figure; the message says why."""


@dataclass
class ReportData:
    """What a figure is drawn from: the runs and progress tables and the sweep folder the records are in.

    ``notes`` collects remarks a figure makes about itself (what it pooled, what it could not draw), for the
    report's index. Environments rebuilt from a record's config are cached per distinct environment config.
    """

    runs: pd.DataFrame
    progress: pd.DataFrame
    sweep_dir: Path
    notes: list[str] = field(default_factory=list)
    _environments: dict[str, tuple[Environment | None, str]] = field(default_factory=dict, repr=False)

    def record(self, relative_path: str) -> dict[str, Any]:
        """The record at ``relative_path`` (relative to the sweep folder), read and validated."""
        return read_record(self.sweep_dir / relative_path)

    def environment(self, record: dict[str, Any]) -> tuple[Environment | None, str]:
        """The environment a record ran in, rebuilt from its config, or ``(None, why it could not be)``."""
        config = record["config"]
        key = json.dumps(config.get("env"), sort_keys=True, default=str)
        if key not in self._environments:
            self._environments[key] = _rebuild_environment(record)
        return self._environments[key]


def _rebuild_environment(record: dict[str, Any]) -> tuple[Environment | None, str]:
    """Build the record's environment from its ``config.env`` node, as :func:`benchmr.run.compose_scenario` does
    (the start and goal are taken from the record, so the robot and the start/goal search are not needed)."""
    from omegaconf import OmegaConf

    from benchmr.components import build

    try:
        environment = build(OmegaConf.create(record["config"]["env"]), "env", record["components"]["env"]["name"])
    except Exception as exc:  # any failure to rebuild only costs the map backdrop
        return None, f"{type(exc).__name__}: {exc}"
    return environment, ""


FigureFunction = Callable[[ReportData], Figure]


def planner_colours(planners: Sequence[str]) -> dict[str, tuple[float, ...]]:
    """One colour per planner (sorted by name), the same in every figure of a report."""
    names = sorted(set(planners))
    cmap = colormaps["tab10" if len(names) <= 10 else "tab20"]
    return {name: tuple(cmap(i % cmap.N)) for i, name in enumerate(names)}


def _labels(frame: pd.DataFrame, columns: list[str]) -> pd.Series:
    return frame[columns].astype(str).agg(" / ".join, axis=1)


def _require_runs(data: ReportData) -> pd.DataFrame:
    raw = variant_view(data.runs, "raw")
    if raw.empty:
        raise FigureSkipped("no run counts (every run ended invalid_scenario or error)")
    return raw


def _found(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["found"].fillna(False).astype(bool)]


def success_figure(data: ReportData) -> Figure:
    """Per planner, the share of runs with a path found, an exact path and a collision-free path (Bench-MR's
    aggregate figure); a second panel for the smoothed paths of the runs configured with a smoother."""
    raw = _require_runs(data)
    keys = comparison_columns(raw)
    views = {"raw": raw}
    if (data.runs["variant"] == "smoothed").any():
        views["smoothed"] = variant_view(data.runs, "smoothed")
    width_groups = max(len(_groups(view, keys)) for view in views.values())
    figure = Figure(figsize=(max(5.0, 1.2 * width_groups + 2.0) * len(views), 4.2), layout="constrained")
    axes = figure.subplots(1, len(views), squeeze=False)[0]
    measures = {"found": "found", "exact": "exact", "collision_free": "collision-free"}
    width = 0.8 / len(measures)
    for ax, (variant, view) in zip(axes, views.items(), strict=True):
        frames = _groups(view, keys)
        groups = sorted(frames)
        for j, (column, label) in enumerate(measures.items()):
            shares = [100.0 * _both(frames[group], "found", column).mean() for group in groups]
            positions = np.arange(len(groups)) + (j - (len(measures) - 1) / 2) * width
            bars = ax.bar(positions, shares, width=width, label=label, color=f"C{j}")
            ax.bar_label(bars, fmt="%.0f", fontsize=7)
        ax.set_xticks(
            np.arange(len(groups)),
            [f"{_group_label(g)}\n(n={len(frames[g])})" for g in groups],
            rotation=30,
            ha="right",
        )
        ax.set_ylim(0, 125)
        ax.set_yticks(range(0, 101, 20))
        ax.set_ylabel("share of runs (%)")
        ax.set_title(f"{variant} paths")
        ax.legend(loc="upper center", ncols=len(measures), fontsize=8)
    excluded = len(data.runs[data.runs["variant"] == "raw"]) - len(raw)
    if excluded:
        data.notes.append(f"{excluded} run(s) with status invalid_scenario or error are left out of the shares")
    return figure


def _groups(frame: pd.DataFrame, keys: list[str]) -> dict[tuple[Any, ...], pd.DataFrame]:
    """The rows of ``frame`` by the values of ``keys`` (always tuples)."""
    return {key if isinstance(key, tuple) else (key,): rows for key, rows in frame.groupby(keys)}


def _both(frame: pd.DataFrame, first: str, second: str) -> pd.Series:
    """Rows where two nullable boolean columns are both true (missing counts as false)."""
    return frame[first].fillna(False).astype(bool) & frame[second].fillna(False).astype(bool)


def _group_label(group: Any) -> str:
    return " / ".join(map(str, group)) if isinstance(group, tuple) else str(group)


def choose_facet(rows: pd.DataFrame) -> tuple[str | None, list[str]]:
    """The column to facet by (the first that varies of steer, smoother, env, a swept env parameter, robot) and
    the other varying ones (pooled in each facet)."""
    candidates = ["steer", "smoother", "env", *swept_parameters(rows), "robot"]
    varied = [c for c in candidates if varying(rows, c)]
    return (varied[0] if varied else None), varied[1:]


def _boxes(
    ax: Axes,
    frame: pd.DataFrame,
    metric: str,
    planners: list[str],
    variants: list[str],
    colours: dict[str, tuple[float, ...]],
) -> None:
    width = 0.8 / len(variants)
    for j, variant in enumerate(variants):
        rows = frame[frame["variant"] == variant]
        values, positions, colour_list = [], [], []
        for i, planner in enumerate(planners):
            series = rows.loc[rows["planner"] == planner, metric].astype(float).dropna()
            if metric == "planning_time" and variant == "smoothed":
                smoothing = rows.loc[rows["planner"] == planner, "smoothing_time"].astype(float).fillna(0.0)
                series = (series + smoothing.reindex(series.index)).dropna()
            if series.empty:
                continue
            values.append(series.to_numpy())
            positions.append(i + (j - (len(variants) - 1) / 2) * width)
            colour_list.append(colours[planner])
        if not values:
            continue
        parts = ax.boxplot(
            values,
            positions=positions,
            widths=width * 0.9,
            patch_artist=True,
            manage_ticks=False,
            flierprops={"markersize": 2},
            medianprops={"color": "black"},
            showmeans=True,
            meanprops={"marker": "^", "markerfacecolor": "green", "markeredgecolor": "green", "markersize": 4},
        )
        for patch, colour in zip(parts["boxes"], colour_list, strict=True):
            patch.set_facecolor(colour)
            patch.set_alpha(1.0 if variant == "raw" else 0.45)
            if variant == "smoothed":
                patch.set_hatch("//")
    ax.set_xticks(range(len(planners)), planners, rotation=30, ha="right", fontsize=8)
    ax.set_xlim(-0.6, len(planners) - 0.4)


def distributions_figure(data: ReportData) -> Figure:
    """Box plots (median black, mean green) of the path metrics and planning time per planner, faceted by what
    the sweep varies, raw and smoothed side by side when smoothers ran (the smoothed planning time includes the
    smoothing time)."""
    raw = _require_runs(data)
    rows = counted(data.runs)
    if _found(raw).empty:
        raise FigureSkipped("no run found a path")
    facet, pooled = choose_facet(rows)
    planners = sorted(rows["planner"].unique())
    variants = ["raw"] + (["smoothed"] if (rows["variant"] == "smoothed").any() else [])
    if len(planners) < 2 and facet is None and len(variants) < 2:
        raise FigureSkipped("one planner only and nothing else varies: no comparison to draw")
    facet_values: list[Any] = [None]
    if facet is not None:
        facet_values = sorted(rows[facet].dropna().unique(), key=str)
        if len(facet_values) > MAX_FACETS:
            data.notes.append(
                f"distributions: only the first {MAX_FACETS} of {len(facet_values)} values of {facet} are drawn"
            )
            facet_values = facet_values[:MAX_FACETS]
    if pooled:
        data.notes.append(f"distributions: faceted by {facet}; pooled over {', '.join(pooled)}")
    colours = planner_colours(planners)
    column_width = max(2.6, 0.45 * len(planners) * len(variants) + 1.0)
    metrics = list(DISTRIBUTION_METRICS.items())
    if facet is None:  # one panel per metric, four to a row
        ncols = min(4, len(metrics))
        nrows = math.ceil(len(metrics) / ncols)
        figure = Figure(figsize=(column_width * ncols, 2.6 * nrows + 0.4), layout="constrained")
        axes = figure.subplots(nrows, ncols, squeeze=False)
        for k, (metric, label) in enumerate(metrics):
            ax = axes[k // ncols, k % ncols]
            _boxes(ax, rows, metric, planners, variants, colours)
            ax.set_ylabel(label, fontsize=8)
        for k in range(len(metrics), nrows * ncols):
            axes[k // ncols, k % ncols].set_visible(False)
    else:  # one row per metric, one column per value of the facet
        figure = Figure(figsize=(column_width * len(facet_values), 2.1 * len(metrics) + 0.6), layout="constrained")
        axes = figure.subplots(len(metrics), len(facet_values), squeeze=False)
        for col, value in enumerate(facet_values):
            subset = rows[rows[facet] == value]
            for row, (metric, label) in enumerate(metrics):
                ax = axes[row, col]
                _boxes(ax, subset, metric, planners, variants, colours)
                if col == 0:
                    ax.set_ylabel(label, fontsize=8)
                if row == 0:
                    ax.set_title(f"{facet} = {value}", fontsize=9)
                if row < len(metrics) - 1:
                    ax.tick_params(labelbottom=False)
    if len(variants) > 1:
        figure.legend(
            handles=[
                Patch(facecolor="grey", label="raw"),
                Patch(facecolor="grey", alpha=0.45, hatch="//", label="smoothed"),
            ],
            loc="outside upper right",
            ncols=2,
            fontsize=8,
        )
    return figure


def step_values(times: np.ndarray, costs: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """A run's best cost (a step function of time, +inf before its first solution) sampled on ``grid`` (s)."""
    order = np.argsort(times, kind="stable")
    times, costs = times[order], costs[order]
    best = np.minimum.accumulate(np.where(np.isfinite(costs), costs, np.inf)) if len(costs) else costs
    index = np.searchsorted(times, grid, side="right") - 1
    values = np.full(grid.shape, np.inf)
    valid = index >= 0
    values[valid] = best[index[valid]]
    return values


def anytime_figure(data: ReportData) -> Figure:
    """Best cost against time per planner: the median over runs, with the band between the 25th and 75th
    percentiles; a run without a solution yet counts as infinite cost (the median is drawn where defined)."""
    progress = data.progress
    if progress.empty:
        raise FigureSkipped("no anytime progress in the records (no optimizing planner reported its best cost)")
    raw = _require_runs(data)
    planners = sorted(progress["planner"].unique())
    raw = raw[raw["planner"].isin(planners)]
    panel_keys = [c for c in ("env", "steer") if varying(raw, c)]
    frames = _groups(raw, panel_keys) if panel_keys else {(): raw}
    panels = sorted(frames)
    if len(panels) > MAX_FACETS:
        data.notes.append(f"anytime: only the first {MAX_FACETS} of {len(panels)} (env, steer) panels are drawn")
        panels = panels[:MAX_FACETS]
    colours = planner_colours(planners)
    by_run = dict(iter(progress.groupby("run_id")))
    figure = Figure(figsize=(5.0 * len(panels), 4.0), layout="constrained")
    axes = figure.subplots(1, len(panels), squeeze=False)[0]
    for ax, panel in zip(axes, panels, strict=True):
        subset = frames[panel]
        if panel_keys:
            ax.set_title(", ".join(f"{c} = {v}" for c, v in zip(panel_keys, panel, strict=True)), fontsize=9)
        grid = np.linspace(0.0, float(subset["time_limit"].max()), TIME_GRID_POINTS)
        for planner in planners:
            run_ids = subset.loc[subset["planner"] == planner, "run_id"]
            if run_ids.empty:
                continue
            curves = []
            for run_id in run_ids:
                steps = by_run.get(run_id)
                if steps is None:
                    curves.append(np.full(grid.shape, np.inf))
                else:
                    curves.append(step_values(steps["time"].to_numpy(), steps["best_cost"].to_numpy(), grid))
            stacked = np.vstack(curves)
            with np.errstate(invalid="ignore"):
                low, median, high = np.quantile(stacked, [0.25, 0.5, 0.75], axis=0)
            low, median, high = (np.where(np.isfinite(v), v, np.nan) for v in (low, median, high))
            ax.plot(grid, median, color=colours[planner], label=f"{planner} (n={len(curves)})", drawstyle="steps-post")
            ax.fill_between(grid, low, high, color=colours[planner], alpha=0.2, linewidth=0, step="post")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("best cost")
        ax.legend(fontsize=8)
    figure.suptitle("best cost over time: median over runs, band 25-75 %", fontsize=10)
    return figure


def time_split_figure(data: ReportData) -> Figure:
    """Collision checking, steering (where measured) and the rest of the planning time per planner: stacked
    bars of the means over runs."""
    raw = _require_runs(data)
    raw = raw[raw["planning_time"].notna()]
    if raw.empty:
        raise FigureSkipped("no run reports a planning time")
    keys = comparison_columns(raw)
    frames = _groups(raw, keys)
    groups = sorted(frames)
    collision, steering, rest, unmeasured = [], [], [], []
    for group in groups:
        rows = frames[group]
        total = rows["planning_time"].astype(float)
        checks = rows["collision_time"].astype(float).fillna(0.0)
        steer = rows["steer_time"].astype(float)
        if steer.isna().all():
            unmeasured.append(_group_label(group))
        steer = steer.fillna(0.0)
        collision.append(checks.mean())
        steering.append(steer.mean())
        rest.append((total - checks - steer).clip(lower=0.0).mean())
    figure = Figure(figsize=(2 * max(4.5, 0.9 * len(groups) + 2.0), 4.5), layout="constrained")
    absolute, relative = figure.subplots(1, 2)
    positions = np.arange(len(groups))
    labels = [_group_label(g) for g in groups]
    totals = np.add(np.add(collision, steering), rest)
    scale = np.where(totals > 0, 100.0 / np.where(totals > 0, totals, 1.0), 0.0)
    for ax, factor, unit in (
        (absolute, np.ones(len(groups)), "mean time (s)"),
        (relative, scale, "share of the mean planning time (%)"),
    ):
        parts = [np.multiply(collision, factor), np.multiply(steering, factor), np.multiply(rest, factor)]
        ax.bar(positions, parts[0], label="collision checking", color="C3")
        ax.bar(positions, parts[1], bottom=parts[0], label="steering", color="C1")
        ax.bar(positions, parts[2], bottom=parts[0] + parts[1], label="rest of planning", color="C7")
        for i, label in enumerate(labels):
            if label in unmeasured:
                ax.annotate(
                    "steering\nnot measured",
                    (positions[i], parts[0][i]),
                    xytext=(0, 3),
                    textcoords="offset points",
                    ha="center",
                    va="bottom",
                    fontsize=7,
                )
        ax.set_xticks(positions, labels, rotation=30, ha="right")
        ax.set_ylabel(unit)
    absolute.legend(fontsize=8)
    if unmeasured:
        text = "steering time not measured (counted in the rest) for: " + ", ".join(unmeasured)
        figure.suptitle(text, fontsize=9)
        data.notes.append(f"time_split: {text}")
    return figure


def _draw_pose(ax: Axes, pose: Sequence[float], length: float, colour: str, label: str) -> None:
    x, y, yaw = (float(v) for v in pose)
    ax.annotate(
        "",
        xy=(x + length * math.cos(yaw), y + length * math.sin(yaw)),
        xytext=(x, y),
        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 2.0},
        zorder=5,
    )
    ax.plot([x], [y], "o", color=colour, markersize=4, label=label, zorder=5)


def _footprints(ax: Axes, trajectory: np.ndarray, footprint: np.ndarray, colour: tuple[float, ...]) -> None:
    step = max(1, len(trajectory) // FOOTPRINTS_PER_PATH)
    for x, y, yaw in trajectory[::step]:
        c, s = math.cos(yaw), math.sin(yaw)
        corners = footprint @ np.array([[c, s], [-s, c]]) + np.array([x, y])
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor=colour, linewidth=0.7, alpha=0.8))


def paths_figure(data: ReportData) -> Figure:
    """Paths over the environment map, one panel per scenario (a few at most), one colour per planner, with
    the robot's footprint at intervals along the first run's path and the start and goal poses as arrows."""
    raw = _found(_require_runs(data))
    raw = raw[raw["record"] != ""]
    if raw.empty:
        raise FigureSkipped("no run found a path")
    order = raw.groupby("scenario_id").size().sort_values(ascending=False, kind="stable")
    scenarios = list(order.index[:MAX_MAP_PANELS])
    if len(order) > MAX_MAP_PANELS:
        data.notes.append(f"paths: {MAX_MAP_PANELS} of {len(order)} scenarios drawn (those with the most paths)")
    colours = planner_colours(raw["planner"].unique())
    ncols = min(2, len(scenarios))
    nrows = math.ceil(len(scenarios) / ncols)
    figure = Figure(figsize=(5.5 * ncols, 5.5 * nrows), layout="constrained")
    axes = figure.subplots(nrows, ncols, squeeze=False).ravel()
    for ax in axes[len(scenarios) :]:
        ax.set_visible(False)
    distinguishing = [c for c in raw.columns if c.startswith("env.") and varying(raw, c)]
    for ax, scenario in zip(axes[: len(scenarios)], scenarios, strict=True):
        rows = raw[raw["scenario_id"] == scenario].sort_values(["planner", "seed"])
        first = data.record(rows["record"].iloc[0])
        environment, why = data.environment(first)
        if environment is not None:
            environment.draw(ax)
            bounds = environment.bounds
            ax.set_xlim(bounds.x_min, bounds.x_max)
            ax.set_ylim(bounds.y_min, bounds.y_max)
        else:
            data.notes.append(
                f"paths: the map of scenario {scenario} could not be rebuilt ({why}); paths are drawn without it"
            )
        size = _extent(first)
        for planner, group in rows.groupby("planner"):
            for k, relative in enumerate(group["record"].iloc[:RUNS_PER_PLANNER_DRAWN]):
                record = data.record(relative)
                trajectory = np.asarray(record["paths"]["raw"]["trajectory"], dtype=float)
                if len(trajectory) < 2:
                    continue
                ax.plot(
                    trajectory[:, 0],
                    trajectory[:, 1],
                    color=colours[planner],
                    linewidth=1.4 if k == 0 else 0.8,
                    alpha=1.0 if k == 0 else 0.6,
                    label=planner if k == 0 else None,
                    zorder=3,
                )
                smoothed = np.asarray(record["paths"]["smoothed"]["trajectory"], dtype=float)
                if k == 0 and len(smoothed) >= 2:
                    ax.plot(
                        smoothed[:, 0], smoothed[:, 1], color=colours[planner], linestyle="--", linewidth=1.0, zorder=3
                    )
                footprint = record["scenario"]["robot"].get("footprint")
                if k == 0 and footprint:
                    _footprints(ax, trajectory, np.asarray(footprint, dtype=float), colours[planner])
        arrow = 0.06 * size
        _draw_pose(ax, first["scenario"]["start"], arrow, "green", "start")
        _draw_pose(ax, first["scenario"]["goal"], arrow, "red", "goal")
        ax.set_aspect("equal")
        details = ", ".join(f"{c.removeprefix('env.')}={rows[c].iloc[0]}" for c in distinguishing)
        ax.set_title(f"{rows['env'].iloc[0]}" + (f" ({details})" if details else ""), fontsize=9)
        ax.legend(fontsize=7, loc="best")
    if (data.runs["variant"] == "smoothed").any():
        figure.suptitle("solid: raw paths; dashed: smoothed", fontsize=9)
    return figure


def _extent(record: dict[str, Any]) -> float:
    environment = record["scenario"].get("environment") or {}
    width, height = environment.get("width_m"), environment.get("height_m")
    if isinstance(width, int | float) and isinstance(height, int | float):
        return float(math.hypot(width, height))
    trajectory = np.asarray(record["paths"]["raw"]["trajectory"], dtype=float)
    return float(np.ptp(trajectory[:, :2], axis=0).max()) if len(trajectory) else 10.0


def metric_vs_parameter_figure(data: ReportData) -> Figure:
    """The exact share and, over exact solutions only, cusps, path length and normalized curvature against each
    swept numeric environment parameter per planner (mean ± standard deviation), as Bench-MR's Fig. 11."""
    raw = _require_runs(data)
    parameters = swept_parameters(raw)
    if not parameters:
        raise FigureSkipped("no numeric environment parameter varies in this sweep")
    if _found(raw).empty:
        raise FigureSkipped("no run found a path")
    planners = sorted(raw["planner"].unique())
    colours = planner_colours(planners)
    columns = {"exact": "exact solutions (% of runs)", **PARAMETER_METRICS}
    figure = Figure(figsize=(4.0 * len(columns), 3.3 * len(parameters)), layout="constrained")
    axes = figure.subplots(len(parameters), len(columns), squeeze=False)
    for row, parameter in enumerate(parameters):
        values = np.sort(raw[parameter].dropna().unique().astype(float))
        spread = float(values[-1] - values[0]) or 1.0
        for i, planner in enumerate(planners):
            rows = raw[raw["planner"] == planner]
            shift = (i - (len(planners) - 1) / 2) * 0.01 * spread
            exact_mask = _both(rows, "found", "exact")
            share = exact_mask.groupby(rows[parameter]).mean() * 100.0
            axes[row, 0].plot(
                share.index.astype(float) + shift,
                share.to_numpy(),
                "o-",
                color=colours[planner],
                label=planner,
                markersize=4,
            )
            exact_rows = rows[exact_mask]
            for col, metric in enumerate(PARAMETER_METRICS, start=1):
                stats = exact_rows[metric].astype(float).groupby(exact_rows[parameter]).agg(["mean", "std"])
                if stats.empty:
                    continue
                axes[row, col].errorbar(
                    stats.index.astype(float) + shift,
                    stats["mean"],
                    yerr=stats["std"].fillna(0),
                    fmt="o-",
                    color=colours[planner],
                    capsize=3,
                    markersize=4,
                )
        for col, label in enumerate(columns.values()):
            axes[row, col].set_xlabel(parameter)
            axes[row, col].set_ylabel(label, fontsize=8)
        axes[row, 0].set_ylim(-5, 105)
    axes[0, 0].legend(fontsize=7)
    figure.suptitle("path metrics over exact solutions only (mean ± std)", fontsize=10)
    return figure


def reference_ratio_figure(data: ReportData) -> Figure:
    """Path length over the scenario's reference (optimal) length per planner, where records carry one."""
    rows = counted(data.runs)
    rows = rows[rows["reference_ratio"].notna()]
    if rows.empty:
        raise FigureSkipped("no found path in a scenario with a reference length (e.g. a Moving AI scenario)")
    planners = sorted(rows["planner"].unique())
    variants = [v for v in ("raw", "smoothed") if (rows["variant"] == v).any()]
    figure = Figure(figsize=(max(5.0, 0.7 * len(planners) * len(variants) + 2.0), 4.0), layout="constrained")
    ax = figure.subplots()
    _boxes(ax, rows, "reference_ratio", planners, variants, planner_colours(planners))
    ax.axhline(1.0, color="black", linewidth=0.8, linestyle=":")
    ax.set_ylabel("path length / reference length")
    if len(variants) > 1:
        ax.legend(
            handles=[
                Patch(facecolor="grey", label="raw"),
                Patch(facecolor="grey", alpha=0.45, hatch="//", label="smoothed"),
            ],
            fontsize=8,
        )
    return figure


#: every figure the report can draw, by the name a sweep file lists
FIGURES: dict[str, FigureFunction] = {
    "success": success_figure,
    "distributions": distributions_figure,
    "anytime": anytime_figure,
    "time_split": time_split_figure,
    "paths": paths_figure,
    "metric_vs_parameter": metric_vs_parameter_figure,
    "reference_ratio": reference_ratio_figure,
}


def save_figure(figure: Figure, folder: Path, name: str) -> list[Path]:
    """Write ``figure`` as ``<name>.png`` (150 dpi) and ``<name>.pdf`` into ``folder``; return the paths."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / f"{name}.png", folder / f"{name}.pdf"]
    figure.savefig(paths[0], dpi=150)
    figure.savefig(paths[1])
    return paths
