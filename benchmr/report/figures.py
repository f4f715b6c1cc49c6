"""The report's figures: each a function from the report's tables to a matplotlib figure, registered by name.

A figure the data cannot support raises :class:`FigureSkipped` with the reason, and the report notes it in its
index instead of drawing an empty figure. Figures are built on :class:`matplotlib.figure.Figure` directly (no
pyplot, no global figure state or seaborn theme), the statistical panels with seaborn drawing onto explicit axes,
and written with the Agg renderer (PNG) and the PDF backend. The numbers a figure shows come from a table
function beside it (:func:`success_shares`, :func:`anytime_curves`, :func:`time_split_table`,
:func:`parameter_table`), so that tests can check the numbers rather than the pixels.
"""

from __future__ import annotations

import json
import math
import textwrap
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon
from matplotlib.ticker import MaxNLocator, ScalarFormatter

from benchmr.metrics import definitions
from benchmr.metrics.definitions import MetricMapping
from benchmr.records import read_record
from benchmr.report.table import (
    counted,
    physical_parameters,
    swept_parameters,
    variant_view,
    varying,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from benchmr.environments.base import Environment

#: the metrics of the ``distributions`` figure (the "distributions" view of the metric definitions), with their
#: axis labels
DISTRIBUTION_METRICS: Mapping[str, str] = MetricMapping(
    lambda m: m.label, where=lambda m: "distributions" in m.shown_in
)
#: the path metrics of ``metric_vs_parameter`` (over exact solutions only, as Bench-MR's Fig. 11), with their labels
PARAMETER_METRICS: Mapping[str, str] = MetricMapping(
    lambda m: m.label, where=lambda m: "metric_vs_parameter" in m.shown_in
)
#: the shares of the ``success`` figure (the outcome metrics), with their legend labels
SUCCESS_MEASURES: Mapping[str, str] = MetricMapping(lambda m: m.label, where=lambda m: m.kind == "outcome")
MAX_FACETS = 6
MAX_MAP_PANELS = 4
RUNS_PER_PLANNER_DRAWN = 3
FOOTPRINTS_PER_PATH = 10
TIME_GRID_POINTS = 200
#: the shortest an any-angle path can be relative to the 8-connected grid optimum between the same cells:
#: 1 / sqrt(4 - 2 sqrt(2)), where the straight line leaves the grid's directions by 22.5 degrees
ANY_ANGLE_RATIO = 1.0 / math.sqrt(4.0 - 2.0 * math.sqrt(2.0))
#: resolution of the PNG files (dots per inch); the PDF files are vector graphics
PNG_DPI = 120
#: characters per line of a map panel's parameter list
TITLE_WIDTH = 52


def metric_label(name: str) -> str:
    """The axis or legend label of a metric, with its unit (from :mod:`benchmr.metrics.definitions`)."""
    return definitions.metric(name).label


def is_count(name: str) -> bool:
    """Whether a metric is a whole number (drawn with integer ticks)."""
    return definitions.metric(name).type == "int"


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


@contextmanager
def quiet_seaborn() -> Iterator[None]:
    """Silence the deprecation warnings seaborn 0.13 triggers in newer matplotlib (boxplot's ``vert=``)."""
    with warnings.catch_warnings():
        for category in (DeprecationWarning, PendingDeprecationWarning):
            warnings.filterwarnings("ignore", message=r".*\bvert\b", category=category)
        yield


#: an RGBA colour
Colour = tuple[float, float, float, float]


def planner_colours(planners: Sequence[str]) -> dict[str, Colour]:
    """One colour per planner (sorted by name), the same in every figure of a report."""
    names = sorted(set(planners))
    cmap = colormaps["tab10" if len(names) <= 10 else "tab20"]
    return {name: _rgba(cmap(i % cmap.N)) for i, name in enumerate(names)}


def _rgba(value: Sequence[float]) -> Colour:
    red, green, blue, alpha = (float(v) for v in value)
    return (red, green, blue, alpha)


def _planner_handles(colours: dict[str, Colour]) -> list[Patch]:
    return [Patch(facecolor=colour, edgecolor="black", linewidth=0.5, label=name) for name, colour in colours.items()]


def _require_runs(data: ReportData) -> pd.DataFrame:
    raw = variant_view(data.runs, "raw")
    if raw.empty:
        raise FigureSkipped("no run counts (every run ended invalid_scenario or error)")
    return raw


def _found(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["found"].fillna(False).astype(bool)]


def _groups(frame: pd.DataFrame, keys: list[str]) -> dict[tuple[Any, ...], pd.DataFrame]:
    """The rows of ``frame`` by the values of ``keys`` (always tuples)."""
    return {key if isinstance(key, tuple) else (key,): rows for key, rows in frame.groupby(keys)}


def _both(frame: pd.DataFrame, first: str, second: str) -> pd.Series:
    """Rows where two nullable boolean columns are both true (missing counts as false)."""
    return frame[first].fillna(False).astype(bool) & frame[second].fillna(False).astype(bool)


def _value_text(value: Any) -> str:
    """A parameter value, short: ``50`` for 50.0, ``0.1`` for 0.1, ``True`` for True."""
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, int | float | np.integer | np.floating):
        number = float(value)
        return str(int(number)) if number.is_integer() else f"{number:g}"
    return str(value)


def _tidy_value_axis(ax: Axes, values: np.ndarray, integer: bool = False) -> None:
    """Readable value ticks: no offset notation, a visible range for a constant metric, integers for counts."""
    finite = values[np.isfinite(values)]
    if len(finite) and np.ptp(finite) <= 1e-9 * max(1.0, float(np.abs(finite).max())):
        centre = float(np.median(finite))
        if integer:  # integer ticks either side (0 and 1 for a constant 0)
            ax.set_ylim(*((-0.5, 1.5) if centre == 0.0 else (centre - 1.0, centre + 1.0)))
        else:
            half = 0.5 if centre == 0.0 else 0.05 * abs(centre)
            ax.set_ylim(centre - half, centre + half)
    formatter = ax.yaxis.get_major_formatter()
    if isinstance(formatter, ScalarFormatter):
        formatter.set_useOffset(False)
    if integer:
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))


def choose_facet(rows: pd.DataFrame) -> tuple[str | None, list[str]]:
    """The column to facet by (the first that varies of steer, smoother, env, a swept env parameter, robot) and
    the other varying ones (pooled in each facet)."""
    candidates = ["steer", "smoother", "env", *swept_parameters(rows), "robot"]
    varied = [c for c in candidates if varying(rows, c)]
    return (varied[0] if varied else None), varied[1:]


def success_shares(runs: pd.DataFrame) -> pd.DataFrame:
    """The numbers of the ``success`` figure: per path variant (raw, and smoothed for the runs configured with a
    smoother), steer function and planner, the runs that count and the share (%) of them with a path found, an
    exact path and a collision-free path. Columns: variant, steer, planner, runs, measure, share."""
    views = [variant_view(runs, "raw")]
    if (runs["variant"] == "smoothed").any():
        views.append(variant_view(runs, "smoothed"))
    rows = []
    for view in views:
        for (steer, planner), group in view.groupby(["steer", "planner"], sort=True):
            for column, label in SUCCESS_MEASURES.items():
                hit = _both(group, "found", column)
                rows.append(
                    {
                        "variant": group["variant"].iloc[0],
                        "steer": steer,
                        "planner": planner,
                        "runs": len(group),
                        "measure": label,
                        "share": 100.0 * float(hit.mean()),
                    }
                )
    return pd.DataFrame(rows, columns=["variant", "steer", "planner", "runs", "measure", "share"])


def success_figure(data: ReportData) -> Figure:
    """Per planner, the share of runs with a path found, an exact path and a collision-free path (Bench-MR's
    aggregate figure): one panel per steer function (where it varies), a row for the smoothed paths of the runs
    configured with a smoother."""
    raw = _require_runs(data)
    shares = success_shares(data.runs)
    planners = sorted(raw["planner"].unique())
    variants = list(dict.fromkeys(shares["variant"]))
    steers = sorted(shares["steer"].unique()) if varying(raw, "steer") else [None]
    if len(steers) > MAX_FACETS:
        data.notes.append(f"success: only the first {MAX_FACETS} of {len(steers)} steer functions are drawn")
        steers = steers[:MAX_FACETS]
    width = max(3.2, 0.95 * len(planners) + 1.0)
    side_by_side = len(steers) == 1  # the variants in a row; otherwise a row per variant
    nrows, ncols = (1, len(variants)) if side_by_side else (len(variants), len(steers))
    figure = Figure(figsize=(width * ncols, 3.3 * nrows + 0.4), layout="constrained")
    grid = figure.subplots(nrows, ncols, squeeze=False, sharey=True)
    axes = grid.T if side_by_side else grid
    blues = sns.color_palette("Blues", len(SUCCESS_MEASURES) + 1)[1:]
    palette = dict(zip(SUCCESS_MEASURES.values(), blues, strict=True))
    for row, variant in enumerate(variants):
        for col, steer in enumerate(steers):
            ax = axes[row, col]
            panel = shares[shares["variant"] == variant]
            if steer is not None:
                panel = panel[panel["steer"] == steer]
            counts = panel.groupby("planner")["runs"].first()
            if panel.empty:
                ax.text(
                    0.5,
                    0.5,
                    "no run configured\nwith a smoother",
                    ha="center",
                    va="center",
                    fontsize=8,
                    color="0.4",
                    transform=ax.transAxes,
                )
                ax.set_title(f"{variant} paths" + ("" if steer is None else f", steer {steer}"), fontsize=9)
                ax.set_xticks([])
                continue
            sns.barplot(
                data=panel,
                x="planner",
                y="share",
                hue="measure",
                order=planners,
                hue_order=list(SUCCESS_MEASURES.values()),
                palette=palette,
                errorbar=None,
                edgecolor="black",
                linewidth=0.5,
                legend=False,
                ax=ax,
            )
            for container in ax.containers:
                ax.bar_label(container, fmt="%.0f", fontsize=7, padding=1)
            ax.set_xticks(
                range(len(planners)),
                [f"{p}\n(n={counts[p]})" if p in counts.index else p for p in planners],
                fontsize=8,
                rotation=20 if len(planners) > 4 else 0,
            )
            ax.set_xlabel("")
            ax.set_ylabel("share of runs (%)" if ax.get_subplotspec().is_first_col() else "")
            ax.set_ylim(0, 112)
            ax.set_yticks(range(0, 101, 20))
            ax.grid(axis="y", alpha=0.3)
            ax.set_title(f"{variant} paths" + ("" if steer is None else f", steer {steer}"), fontsize=9)
    figure.legend(
        handles=[Patch(facecolor=colour, edgecolor="black", linewidth=0.5, label=m) for m, colour in palette.items()],
        loc="outside upper center",
        ncols=len(palette),
        fontsize=8,
        frameon=False,
    )
    excluded = len(data.runs[data.runs["variant"] == "raw"]) - len(raw)
    if excluded:
        data.notes.append(f"{excluded} run(s) with status invalid_scenario or error are left out of the shares")
    return figure


def _distribution_rows(runs: pd.DataFrame, variants: list[str]) -> pd.DataFrame:
    """The counted runs of each path variant, one row per run and variant; the smoothed planning time includes
    the smoothing time; metrics as floats (seaborn does not take nullable dtypes)."""
    frames = []
    for variant in variants:
        view = variant_view(runs, variant)
        view = view[view["found"].fillna(False).astype(bool)].copy()
        for metric in DISTRIBUTION_METRICS:
            view[metric] = view[metric].astype(float)
        if variant == "smoothed":
            view["planning_time"] = view["planning_time"] + view["smoothing_time"].astype(float).fillna(0.0)
        frames.append(view)
    return pd.concat(frames, ignore_index=True)


def distribution_groups(rows: pd.DataFrame) -> tuple[list[str], list[str]]:
    """The columns that group the boxes of ``distributions`` along x (what the sweep varies, see
    :func:`choose_facet`: the first, and the second too when the two make at most :data:`MAX_FACETS`
    combinations) and the varying columns pooled within a group."""
    facet, pooled = choose_facet(rows)
    if facet is None:
        return [], []
    levels = [facet]
    if pooled and len(rows[[facet, pooled[0]]].astype(str).drop_duplicates()) <= MAX_FACETS:
        levels.append(pooled.pop(0))
    return levels, pooled


def distributions_figure(data: ReportData) -> Figure:
    """Box plots (median line, mean triangle) of the path metrics and the planning time of the paths found, one
    panel per metric, a box per planner, grouped along x by what the sweep varies (steer function, smoother,
    environment, ...) and by path variant (raw, smoothed) when smoothers ran; the smoothed planning time includes
    the smoothing time."""
    raw = _require_runs(data)
    rows = counted(data.runs)
    if _found(raw).empty:
        raise FigureSkipped("no run found a path")
    levels, pooled = distribution_groups(rows)
    planners = sorted(rows["planner"].unique())
    variants = ["raw"] + (["smoothed"] if (rows["variant"] == "smoothed").any() else [])
    if len(planners) < 2 and not levels and len(variants) < 2:
        raise FigureSkipped("one planner only and nothing else varies: no comparison to draw")
    table = _distribution_rows(data.runs, variants)
    if pooled:
        data.notes.append(f"distributions: grouped by {', '.join(levels)}; pooled over {', '.join(pooled)}")
    if not levels and len(variants) == 1:
        table["group"] = table["planner"]
        grouped, order, xlabel = False, planners, ""
    else:
        columns = levels + (["variant"] if len(variants) > 1 else [])
        combos = table[columns].drop_duplicates()
        combos = combos.sort_values(columns, key=lambda c: c if pd.api.types.is_numeric_dtype(c) else c.astype(str))
        if len(combos) > MAX_FACETS * len(variants):
            data.notes.append(
                f"distributions: only the first {MAX_FACETS * len(variants)} of {len(combos)} groups are drawn"
            )
            combos = combos.iloc[: MAX_FACETS * len(variants)]
        table = table.merge(combos, on=columns)
        table["group"] = table[columns].apply(lambda row: "\n".join(map(_value_text, row)), axis=1)
        order = list(combos.apply(lambda row: "\n".join(map(_value_text, row)), axis=1))
        grouped, xlabel = True, " / ".join(levels + (["path"] if len(variants) > 1 else []))
    # the groups at positions 0, 1, ... on a numeric axis: group labels such as "0.1" would otherwise go through
    # matplotlib's categorical units, which log an INFO message for every panel when labels look like numbers
    table["position"] = table["group"].map({label: float(i) for i, label in enumerate(order)})
    colours = planner_colours(planners)
    boxes = len(order) * (len(planners) if grouped else 1)
    panel_width = max(2.8, 0.3 * boxes + 1.2)
    ncols = 4 if panel_width <= 4.5 else 2 if panel_width <= 9 else 1
    metrics = list(DISTRIBUTION_METRICS.items())
    nrows = math.ceil((len(metrics) + 1) / ncols)  # one slot for the legend
    figure = Figure(figsize=(panel_width * ncols, 2.7 * nrows), layout="constrained")
    axes = figure.subplots(nrows, ncols, squeeze=False).ravel()
    for ax, (metric, label) in zip(axes, metrics, strict=False):
        with quiet_seaborn():
            sns.boxplot(
                data=table,
                x="position",
                y=metric,
                hue="planner",
                hue_order=planners,
                palette=colours,
                native_scale=True,
                dodge=grouped,
                width=0.8,
                linewidth=0.8,
                fliersize=2,
                showmeans=True,
                meanprops={"marker": "^", "markerfacecolor": "white", "markeredgecolor": "black", "markersize": 4},
                medianprops={"color": "black"},
                legend=False,
                ax=ax,
            )
        _tidy_value_axis(ax, table[metric].to_numpy(dtype=float), integer=is_count(metric))
        ax.set_ylabel(label, fontsize=8)
        ax.set_xlabel(xlabel, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_xticks(range(len(order)), order)
        ax.set_xlim(-0.6, len(order) - 0.4)
        if not grouped:
            ax.tick_params(axis="x", labelrotation=25)
        ax.grid(axis="y", alpha=0.3)
    legend_ax = axes[len(metrics)]
    legend_ax.axis("off")
    handles: list[Any] = _planner_handles(colours)
    handles += [
        Line2D([], [], color="black", label="median"),
        Line2D([], [], marker="^", linestyle="", markerfacecolor="white", markeredgecolor="black", label="mean"),
    ]
    legend_ax.legend(handles=handles, loc="center", fontsize=8, frameon=False, title="planner", title_fontsize=8)
    for ax in axes[len(metrics) + 1 :]:
        ax.set_visible(False)
    if pooled:
        figure.suptitle(f"pooled over {', '.join(pooled)}", fontsize=9)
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


def unsolved_quantiles(values: np.ndarray, quantiles: Sequence[float]) -> list[np.ndarray]:
    """Column-wise quantiles (linear interpolation) of ``values`` where +inf stands for "no solution yet": NaN
    where a quantile falls on or beyond an unsolved run, exact otherwise (``np.quantile`` itself returns NaN
    for a quantile that lands exactly on a finite value next to an infinite one, as inf * 0 is NaN)."""
    sentinel = np.finfo(float).max / 4
    finite = np.where(np.isfinite(values), values, sentinel)
    result = np.quantile(finite, list(quantiles), axis=0)
    return [np.where(q < sentinel * 1e-3, q, np.nan) for q in result]


@dataclass
class AnytimeCurve:
    """One planner's best cost over time, over its runs: quantiles and the share of runs with a solution.

    ``low``, ``median`` and ``high`` (25th, 50th and 75th percentiles; NaN where more than that share of the runs
    has no solution yet) are costs, or costs relative to the best final cost of the run's scenario when the runs
    are of several scenarios; ``solved`` is the share (%) of the runs with a solution at each time of ``grid``.
    """

    grid: np.ndarray  # s
    low: np.ndarray
    median: np.ndarray
    high: np.ndarray
    solved: np.ndarray  # %
    runs: int


def anytime_curves(
    runs: pd.DataFrame, progress: pd.DataFrame, points: int = TIME_GRID_POINTS
) -> dict[str, AnytimeCurve]:
    """Per planner of ``progress``, the :class:`AnytimeCurve` over its runs in ``runs`` (one row per run).

    Each run's best cost is a step function on a common time grid from 0 to the latest time limit or progress
    sample (s); a run without progress counts as unsolved throughout. When the runs are of more than one
    scenario, each run's cost is divided by the best final cost any run reached in its scenario (so that the
    runs of different maps can be pooled; 1 is the best cost found).
    """
    planners = sorted(progress["planner"].unique())
    runs = runs[runs["planner"].isin(planners)]
    by_run = dict(iter(progress.groupby("run_id")))
    end = max(
        [float(runs["time_limit"].max()), *(float(by_run[r]["time"].max()) for r in runs["run_id"] if r in by_run)]
    )
    grid = np.linspace(0.0, end, points)
    values = {}
    for run_id in runs["run_id"]:
        steps = by_run.get(run_id)
        values[run_id] = (
            np.full(grid.shape, np.inf)
            if steps is None
            else step_values(steps["time"].to_numpy(), steps["best_cost"].to_numpy(), grid)
        )
    if runs["scenario_id"].nunique() > 1:
        for _, scenario in runs.groupby("scenario_id"):
            best = min(values[r][-1] for r in scenario["run_id"])
            if np.isfinite(best) and best > 0:
                for run_id in scenario["run_id"]:
                    values[run_id] = values[run_id] / best
    curves = {}
    for planner in planners:
        ids = runs.loc[runs["planner"] == planner, "run_id"]
        if ids.empty:
            continue
        stacked = np.vstack([values[r] for r in ids])
        low, median, high = unsolved_quantiles(stacked, (0.25, 0.5, 0.75))
        solved = 100.0 * np.isfinite(stacked).mean(axis=0)
        curves[planner] = AnytimeCurve(grid, low, median, high, solved, len(ids))
    return curves


def anytime_figure(data: ReportData) -> Figure:
    """Best cost against time per planner (the median over runs, with the band between the 25th and 75th
    percentiles; relative to the best cost of each scenario when a panel pools several), and below it the share
    of runs with a solution; a panel per environment and steer function where they vary."""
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
    ncols = 2 if len(panels) == 4 else min(3, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    figure = Figure(figsize=(4.2 * ncols, 4.3 * nrows + 0.4), layout="constrained")
    axes = figure.subplots(2 * nrows, ncols, squeeze=False, height_ratios=[2.2, 1.0] * nrows)
    relative = False
    for k, panel in enumerate(panels):
        cost_ax, solved_ax = axes[2 * (k // ncols), k % ncols], axes[2 * (k // ncols) + 1, k % ncols]
        subset = frames[panel]
        curves = anytime_curves(subset, progress[progress["run_id"].isin(subset["run_id"])])
        pooled = subset["scenario_id"].nunique() > 1
        relative |= pooled
        for planner, curve in curves.items():  # quantiles of step functions: drawn as steps, not re-estimated
            colour = colours[planner]
            cost_ax.fill_between(curve.grid, curve.low, curve.high, color=colour, alpha=0.2, linewidth=0, step="post")
            cost_ax.plot(curve.grid, curve.median, color=colour, linewidth=1.4, drawstyle="steps-post")
            if np.isfinite(curve.median[-1]):  # the final median as a dot: visible even when reached at the end
                cost_ax.plot(curve.grid[-1:], curve.median[-1:], "o", color=colour, markersize=4, clip_on=False)
            solved_ax.plot(curve.grid, curve.solved, color=colour, linewidth=1.4, drawstyle="steps-post")
        title = ", ".join(f"{c} {v}" for c, v in zip(panel_keys, panel, strict=True))
        scenarios = subset["scenario_id"].nunique()
        cost_ax.set_title(
            f"{title}{' · ' if title else ''}{scenarios} scenario{'s' if scenarios > 1 else ''}", fontsize=9
        )
        cost_ax.set_ylabel("best cost / best in scenario" if pooled else "best cost", fontsize=8)
        if not any(np.isfinite(curve.median).any() for curve in curves.values()):  # nothing drawn: say why
            solved = any(curve.solved[-1] > 0 for curve in curves.values())
            why = (
                "fewer than half of the runs solved the problem\nwithin the time limit: no median cost"
                if solved
                else "no solution within the time limit"
            )
            cost_ax.text(0.5, 0.5, why, transform=cost_ax.transAxes, ha="center", va="center", fontsize=8, color="0.3")
            cost_ax.set_yticks([])
            cost_ax.set_ylabel("")
            data.notes.append(f"anytime: {title or 'the panel'}: {' '.join(why.split())} (no cost curve drawn)")
        cost_ax.set_xlabel("")
        cost_ax.tick_params(labelbottom=False, labelsize=7)
        solved_ax.set_ylabel("runs solved (%)", fontsize=8)
        solved_ax.set_xlabel("time (s)", fontsize=8)
        solved_ax.set_ylim(-5, 105)
        solved_ax.set_yticks([0, 50, 100])
        solved_ax.tick_params(labelsize=7)
        for ax in (cost_ax, solved_ax):
            ax.set_xlim(0.0, float(curves[next(iter(curves))].grid[-1]) if curves else 1.0)
            ax.grid(alpha=0.3)
    for k in range(len(panels), nrows * ncols):
        axes[2 * (k // ncols), k % ncols].set_visible(False)
        axes[2 * (k // ncols) + 1, k % ncols].set_visible(False)
    counts = raw.groupby("planner").size()
    figure.legend(
        handles=[Patch(facecolor=c, label=f"{p} (n={counts.get(p, 0)})") for p, c in colours.items()],
        loc="outside upper center",
        ncols=min(len(colours), 5),
        fontsize=8,
        frameon=False,
        title="\n".join(
            textwrap.wrap(
                "line: median over runs; band: 25-75 %"
                + ("; costs relative to the best of each scenario" if relative else ""),
                width=int(11 * figure.get_figwidth()),
            )
        ),
        title_fontsize=8,
    )
    if relative:
        data.notes.append(
            "anytime: panels pooling several scenarios show each run's cost over the best final cost in its scenario"
        )
    return figure


def time_split_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The numbers of ``time_split``: per planner (and steer function where it varies), the mean collision
    checking, steering and remaining planning time (s) over the runs with a planning time, and whether steering
    was measured (an unmeasured steering time counts as part of the rest)."""
    keys = ["planner"] + (["steer"] if varying(runs, "steer") else [])
    rows = []
    for key, group in runs[runs["planning_time"].notna()].groupby(keys, sort=True):
        total = group["planning_time"].astype(float)
        checks = group["collision_time"].astype(float).fillna(0.0)
        steer = group["steer_time"].astype(float)
        measured = bool(steer.notna().any())
        steer = steer.fillna(0.0)
        rows.append(
            {
                "label": " / ".join(map(str, key if isinstance(key, tuple) else (key,))),
                "runs": len(group),
                "collision": checks.mean(),
                "steering": steer.mean(),
                "rest": (total - checks - steer).clip(lower=0.0).mean(),
                "steering_measured": measured,
            }
        )
    return pd.DataFrame(rows, columns=["label", "runs", "collision", "steering", "rest", "steering_measured"])


def time_split_figure(data: ReportData) -> Figure:
    """Collision checking, steering (where measured) and the rest of the planning time per planner: stacked
    horizontal bars of the means over runs, in seconds and as shares of the mean planning time."""
    raw = _require_runs(data)
    table = time_split_table(raw)
    if table.empty:
        raise FigureSkipped("no run reports a planning time")
    labels = table["label"].tolist()
    positions = np.arange(len(table))
    parts = table[["collision", "steering", "rest"]].to_numpy(dtype=float)
    totals = parts.sum(axis=1)
    shares = 100.0 * parts / np.where(totals > 0, totals, 1.0)[:, None]
    measured = table["steering_measured"].to_numpy(dtype=bool)
    unmeasured = [label for label, ok in zip(labels, measured, strict=True) if not ok]
    segments = [("collision checking", "C3"), ("steering", "C1"), ("rest of planning", "0.65")]
    figure = Figure(figsize=(9.0, 0.32 * len(table) + 1.6), layout="constrained")
    absolute, relative = figure.subplots(1, 2, sharey=True)
    for ax, values, unit in (
        (absolute, parts, "mean time (s)"),
        (relative, shares, "share of the mean planning time (%)"),
    ):
        left = np.zeros(len(table))
        for j, (label, colour) in enumerate(segments):
            if j == 1 and not measured.any():
                continue
            ax.barh(
                positions,
                values[:, j],
                left=left,
                height=0.7,
                label=label,
                color=colour,
                edgecolor="black",
                linewidth=0.4,
            )
            left += values[:, j]
        ax.set_xlabel(unit, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", alpha=0.3)
    starred = [f"{label} *" if measured.any() and not ok else label for label, ok in zip(labels, measured, strict=True)]
    absolute.set_yticks(positions, starred)
    absolute.invert_yaxis()
    relative.set_xlim(0, 100)
    if not unmeasured:
        note = ""
    elif not measured.any():
        note = "steering time not measured for any run: it is part of the rest of planning"
    else:
        note = "* steering time not measured (part of the rest of planning)"
    handles, names = absolute.get_legend_handles_labels()
    figure.legend(
        handles,
        names,
        loc="outside upper center",
        ncols=len(names),
        fontsize=8,
        frameon=False,
        title="\n".join(textwrap.wrap(note, 110)) or None,
        title_fontsize=7,
    )
    if unmeasured:
        data.notes.append(f"time_split: steering time not measured (counted in the rest) for: {', '.join(unmeasured)}")
    return figure


def _draw_pose(ax: Axes, pose: Sequence[float], length: float, colour: str) -> None:
    x, y, yaw = (float(v) for v in pose)
    ax.annotate(
        "",
        xy=(x + length * math.cos(yaw), y + length * math.sin(yaw)),
        xytext=(x, y),
        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 2.0},
        zorder=5,
    )
    ax.plot([x], [y], "o", color=colour, markersize=4, zorder=5)


def _footprints(ax: Axes, trajectory: np.ndarray, footprint: np.ndarray, colour: Colour) -> None:
    step = max(1, len(trajectory) // FOOTPRINTS_PER_PATH)
    for x, y, yaw in trajectory[::step]:
        c, s = math.cos(yaw), math.sin(yaw)
        corners = footprint @ np.array([[c, s], [-s, c]]) + np.array([x, y])
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor=colour, linewidth=0.7, alpha=0.8))


def map_panels(raw: pd.DataFrame, limit: int = MAX_MAP_PANELS) -> list[tuple[str, str | None]]:
    """The ``(scenario_id, steer)`` panels of the ``paths`` figure (steer ``None`` when it does not vary): the
    scenarios with the most paths, one of each environment first, times the steer functions, ``limit`` at most."""
    steers: list[str | None] = sorted(raw["steer"].unique()) if varying(raw, "steer") else [None]
    steers = steers[:limit]
    counts = raw.groupby(["env", "scenario_id"]).size().reset_index(name="paths")
    counts = counts.sort_values(["paths", "env", "scenario_id"], ascending=[False, True, True], kind="stable")
    firsts = counts.drop_duplicates("env")
    ordered = [*firsts["scenario_id"], *counts.loc[~counts.index.isin(firsts.index), "scenario_id"]]
    scenarios = ordered[: max(1, limit // len(steers))]
    panels = []
    for scenario in scenarios:
        for steer in steers:
            rows = raw[raw["scenario_id"] == scenario]
            if steer is None or (rows["steer"] == steer).any():
                panels.append((scenario, steer))
    return panels


def map_title(rows: pd.DataFrame, robot: str, steer: str | None, width: int = TITLE_WIDTH) -> str:
    """A map panel's title: the environment's name, robot and steer function, then its own (non-null)
    parameters, wrapped to ``width`` characters a line."""
    first = rows.iloc[0]
    params = [
        f"{c.removeprefix('env.')}={_value_text(first[c])}"
        for c in rows.columns
        if c.startswith("env.") and not pd.isna(first[c])
    ]
    head = f"{first['env']} · robot {robot}" + (f" · {steer}" if steer is not None else "")
    return "\n".join([head, *textwrap.wrap(", ".join(params), width=width)])


def paths_figure(data: ReportData) -> Figure:
    """Paths over the environment map, one panel per scenario (a few at most; a column per steer function where
    it varies), one colour per planner, with the robot's footprint at intervals along each planner's first
    path and the start (green) and goal (red) poses as arrows; smoothed paths dashed."""
    raw = _found(_require_runs(data))
    raw = raw[raw["record"] != ""]
    if raw.empty:
        raise FigureSkipped("no run found a path")
    panels = map_panels(raw)
    scenarios = raw["scenario_id"].nunique()
    shown = len({scenario for scenario, _ in panels})
    if shown < scenarios:
        data.notes.append(f"paths: {shown} of {scenarios} scenarios drawn (one of each environment first)")
    colours = planner_colours(raw["planner"].unique())
    steer_columns = len({steer for _, steer in panels})
    ncols = steer_columns if steer_columns > 1 else min(2, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    figure = Figure(figsize=(4.6 * ncols, 4.9 * nrows + 0.6), layout="constrained")
    axes = figure.subplots(nrows, ncols, squeeze=False).ravel()
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    smoothed_drawn = footprints_drawn = several_runs = False
    for ax, (scenario, steer) in zip(axes, panels, strict=False):
        rows = raw[raw["scenario_id"] == scenario]
        if steer is not None:
            rows = rows[rows["steer"] == steer]
        rows = rows.sort_values(["planner", "seed"])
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
        for planner, group in rows.groupby("planner"):
            several_runs |= len(group) > 1
            for k, relative in enumerate(group["record"].iloc[:RUNS_PER_PLANNER_DRAWN]):
                record = data.record(relative)
                trajectory = np.asarray(record["paths"]["raw"]["trajectory"], dtype=float)
                if len(trajectory) < 2:
                    continue
                ax.plot(
                    trajectory[:, 0],
                    trajectory[:, 1],
                    color=colours[planner],
                    linewidth=1.5 if k == 0 else 0.8,
                    alpha=1.0 if k == 0 else 0.55,
                    zorder=3,
                )
                smoothed = np.asarray(record["paths"]["smoothed"]["trajectory"], dtype=float)
                if k == 0 and len(smoothed) >= 2:
                    smoothed_drawn = True
                    ax.plot(
                        smoothed[:, 0],
                        smoothed[:, 1],
                        color=colours[planner],
                        linestyle="--",
                        linewidth=1.0,
                        zorder=3,
                    )
                footprint = record["scenario"]["robot"].get("footprint")
                if k == 0 and footprint:
                    footprints_drawn = True
                    _footprints(ax, trajectory, np.asarray(footprint, dtype=float), colours[planner])
        arrow = 0.06 * _extent(first)
        _draw_pose(ax, first["scenario"]["start"], arrow, "green")
        _draw_pose(ax, first["scenario"]["goal"], arrow, "red")
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        robot = str(first["scenario"]["robot"].get("name") or rows["robot"].iloc[0])
        ax.set_title(map_title(rows, robot, steer), fontsize=8)
    handles: list[Any] = [Line2D([], [], color=c, linewidth=1.5, label=p) for p, c in colours.items()]
    handles += [
        Line2D([], [], color="green", marker=">", linewidth=2.0, label="start"),
        Line2D([], [], color="red", marker=">", linewidth=2.0, label="goal"),
    ]
    if smoothed_drawn:
        handles.append(Line2D([], [], color="black", linestyle="--", linewidth=1.0, label="smoothed"))
    if footprints_drawn:
        handles.append(Patch(fill=False, edgecolor="black", linewidth=0.7, label="robot footprint"))
    figure.legend(
        handles=handles,
        loc="outside lower center",
        ncols=min(len(handles), 6),
        fontsize=8,
        frameon=False,
        title=f"thick: each planner's first run; thin: up to {RUNS_PER_PLANNER_DRAWN - 1} more seeds"
        if several_runs
        else None,
        title_fontsize=7,
    )
    return figure


def _extent(record: dict[str, Any]) -> float:
    environment = record["scenario"].get("environment") or {}
    width, height = environment.get("width_m"), environment.get("height_m")
    if isinstance(width, int | float) and isinstance(height, int | float):
        return float(math.hypot(width, height))
    trajectory = np.asarray(record["paths"]["raw"]["trajectory"], dtype=float)
    return float(np.ptp(trajectory[:, :2], axis=0).max()) if len(trajectory) else 10.0


def parameter_table(raw: pd.DataFrame, parameter: str, by: Sequence[str] = ("planner",)) -> pd.DataFrame:
    """The numbers of ``metric_vs_parameter``: per value of the ``by`` columns and of ``parameter``, the runs,
    the exact share (%) and, over the exact solutions, the mean and standard deviation of each path metric of
    :data:`PARAMETER_METRICS` (``<metric>_mean``, ``<metric>_std``; NaN without an exact solution, the std NaN
    with fewer than two) and the error bar drawn, ``<metric>_low`` = max(0, mean - std) (the metrics are
    non-negative, so the bar is clipped at 0) and ``<metric>_high`` = mean + std (both NaN without a std)."""
    keys = [*by, parameter]
    rows = raw[raw[parameter].notna()]
    exact = _both(rows, "found", "exact")
    entries = []
    for key, group in rows.groupby(keys, sort=True):
        hits = group[exact.loc[group.index]]
        entry: dict[str, Any] = dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))
        entry[parameter] = float(entry[parameter])
        entry["runs"] = len(group)
        entry["exact_share"] = 100.0 * len(hits) / len(group)
        for metric in PARAMETER_METRICS:
            values = hits[metric].astype(float).dropna()
            mean = values.mean() if len(values) else math.nan
            std = values.std() if len(values) > 1 else math.nan
            entry[f"{metric}_mean"], entry[f"{metric}_std"] = mean, std
            entry[f"{metric}_low"] = max(0.0, mean - std) if not math.isnan(std) else math.nan
            entry[f"{metric}_high"] = mean + std
        entries.append(entry)
    return pd.DataFrame(entries)


#: the columns ``metric_vs_parameter`` puts in separate rows of panels where they vary
PARAMETER_FACETS = ("env", "robot", "steer")
#: line styles of the path variants in ``metric_vs_parameter``: raw solid, smoothed dashed (one marker each)
VARIANT_STYLES = (("-", "o"), ("--", "s"), (":", "^"), ("-.", "D"))


def _parameter_rows(data: ReportData, raw: pd.DataFrame) -> pd.DataFrame:
    """The rows of ``metric_vs_parameter``: the raw paths and, where smoothers ran, the smoothed ones, with a
    ``path`` column naming the variant ("raw", "smoothed", or "smoothed (<smoother>)" where smoothers vary)."""
    frames = [raw.assign(path="raw")]
    if (data.runs["variant"] == "smoothed").any():
        smoothed = variant_view(data.runs, "smoothed")
        names = [f"smoothed ({name})" for name in smoothed["smoother"]]
        frames.append(smoothed.assign(path=names if varying(smoothed, "smoother") else "smoothed"))
    rows = pd.concat(frames, ignore_index=True)
    for metric in PARAMETER_METRICS:
        rows[metric] = rows[metric].astype(float)
    return rows


def metric_vs_parameter_figure(data: ReportData) -> Figure:
    """The exact share and, over exact solutions only, cusps, path length and normalized curvature against each
    environment parameter that the sweep varies and that is a physical quantity (see
    :func:`benchmr.report.table.physical_parameters`; indices such as a scenario number are left out with a
    note), as Bench-MR's Fig. 11: mean ± standard deviation per planner (colour), the lower bar clipped at 0;
    a row of panels per parameter and per environment, robot and steer function where they vary; smoothed paths
    dashed where smoothers ran. The lines are spread a little along x so that their error bars do not hide each
    other."""
    raw = _require_runs(data)
    parameters, others = physical_parameters(raw)
    not_drawn = [f"{column} varies but is {why}" for column, why in others.items()]
    if not parameters:
        raise FigureSkipped(
            "; ".join(["no physical environment parameter (a numeric quantity) varies in this sweep", *not_drawn])
        )
    if _found(raw).empty:
        raise FigureSkipped("no run found a path")
    data.notes += [f"metric_vs_parameter: {column} left out: {why}" for column, why in others.items()]
    rows = _parameter_rows(data, raw)
    planners = sorted(raw["planner"].unique())
    colours = planner_colours(planners)
    paths = list(dict.fromkeys(rows["path"]))
    styles = dict(zip(paths, VARIANT_STYLES, strict=False))
    lines = [(planner, path) for planner in planners for path in paths]
    panels: list[tuple[str, dict[str, Any], pd.DataFrame]] = []  # (parameter, facet values, table)
    for parameter in parameters:
        present = rows[rows[parameter].notna()]
        facets = [c for c in PARAMETER_FACETS if varying(present, c)]
        table = parameter_table(present, parameter, by=[*facets, "planner", "path"])
        groups = _groups(table, facets) if facets else {(): table}
        for key in sorted(groups):
            panels.append((parameter, dict(zip(facets, key, strict=True)), groups[key]))
    if len(panels) > MAX_FACETS:
        data.notes.append(f"metric_vs_parameter: only the first {MAX_FACETS} of {len(panels)} rows of panels are drawn")
        panels = panels[:MAX_FACETS]
    faceted = sorted({c for _, facet, _ in panels for c in facet})
    if faceted:
        data.notes.append(f"metric_vs_parameter: a row of panels per {', '.join(faceted)}")
    columns = {"exact_share": "exact solutions (% of runs)", **PARAMETER_METRICS}
    figure = Figure(figsize=(3.4 * len(columns), 2.9 * len(panels) + 0.7), layout="constrained")
    axes = figure.subplots(len(panels), len(columns), squeeze=False)
    for row, (parameter, facet, table) in enumerate(panels):
        values = np.sort(table[parameter].unique().astype(float))
        spread = float(values[-1] - values[0]) or 1.0
        step = min(0.02, 0.24 / max(1, len(lines) - 1)) * spread
        offsets = {line: (i - (len(lines) - 1) / 2) * step for i, line in enumerate(lines)}
        facet_text = ", ".join(f"{c} {v}" for c, v in facet.items())
        for col, (metric, label) in enumerate(columns.items()):
            ax = axes[row, col]
            shown = []
            for (planner, path), line in _groups(table, ["planner", "path"]).items():
                line = line.sort_values(parameter)
                x = line[parameter].to_numpy(dtype=float) + offsets[(planner, path)]
                y = line[metric if metric == "exact_share" else f"{metric}_mean"].to_numpy(dtype=float)
                linestyle, marker = styles[path]
                colour = colours[planner]
                ax.plot(x, y, color=colour, linestyle=linestyle, marker=marker, markersize=4.5, linewidth=1.2)
                shown.append(y)
                if metric == "exact_share":
                    continue
                low, high = line[f"{metric}_low"].to_numpy(dtype=float), line[f"{metric}_high"].to_numpy(dtype=float)
                bars = np.isfinite(low)
                if bars.any():
                    ax.errorbar(
                        x[bars],
                        y[bars],
                        yerr=[y[bars] - low[bars], high[bars] - y[bars]],
                        fmt="none",
                        ecolor=colour,
                        elinewidth=1.0,
                        capsize=3,
                    )
                    shown += [low[bars], high[bars]]
            ax.set_xticks(values, [_value_text(v) for v in values])
            ax.set_xlim(values[0] - 0.08 * spread, values[-1] + 0.08 * spread)
            ax.set_xlabel(parameter, fontsize=8)
            ax.set_ylabel(label, fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            if facet_text and col == 0:
                ax.set_title(facet_text, fontsize=9, loc="left")
            if metric == "exact_share":
                ax.set_ylim(-5, 105)
            else:
                drawn = np.concatenate(shown) if shown else np.array([])
                _tidy_value_axis(ax, drawn, integer=is_count(metric))
    handles: list[Any] = _planner_handles(colours)
    if len(paths) > 1:
        handles += [
            Line2D([], [], color="black", linestyle=styles[p][0], marker=styles[p][1], markersize=4.5, label=p)
            for p in paths
        ]
    figure.legend(
        handles=handles,
        loc="outside upper center",
        ncols=min(len(handles), 6),
        fontsize=8,
        frameon=False,
        title="path metrics over exact solutions only: mean ± std, the lower bar clipped at 0 (the metrics are "
        "non-negative)",
        title_fontsize=8,
    )
    return figure


def reference_ratio_figure(data: ReportData) -> Figure:
    """Path length over the scenario's reference length per planner, where records carry one (Moving AI
    scenarios: the 8-connected grid optimum of the .scen file, which an any-angle path can beat by up to
    1 - 1/sqrt(4 - 2 sqrt(2)) ≈ 7.6 %; the caption says so when a path is shorter than its reference)."""
    rows = counted(data.runs)
    rows = rows[rows["reference_ratio"].notna()].assign(reference_ratio=lambda f: f["reference_ratio"].astype(float))
    if rows.empty:
        raise FigureSkipped("no found path in a scenario with a reference length (e.g. a Moving AI scenario)")
    planners = sorted(rows["planner"].unique())
    variants = [v for v in ("raw", "smoothed") if (rows["variant"] == v).any()]
    figure = Figure(figsize=(max(4.0, 0.7 * len(planners) * len(variants) + 2.0), 3.6), layout="constrained")
    ax = figure.subplots()
    two = len(variants) > 1
    with quiet_seaborn():
        sns.boxplot(
            data=rows,
            x="planner",
            y="reference_ratio",
            hue="variant" if two else "planner",
            order=planners,
            hue_order=variants if two else planners,
            palette=dict(zip(variants, sns.color_palette("Blues", 3)[1:], strict=True))
            if two
            else planner_colours(planners),
            dodge=two,
            width=0.7,
            linewidth=0.8,
            fliersize=2,
            medianprops={"color": "black"},
            legend=two,
            ax=ax,
        )
        sns.stripplot(  # the runs themselves: scenarios with a reference length are often few
            data=rows,
            x="planner",
            y="reference_ratio",
            hue="variant" if two else None,
            order=planners,
            hue_order=variants if two else None,
            dodge=two,
            color="black" if not two else None,
            palette={v: "black" for v in variants} if two else None,
            size=3,
            jitter=0.15,
            legend=False,
            ax=ax,
        )
    ax.axhline(1.0, color="black", linewidth=0.8, linestyle=":")
    ax.set_xlabel("")
    ax.set_ylabel("path length / reference length", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(axis="y", alpha=0.3)
    if two:
        ax.legend(title="path", fontsize=8, title_fontsize=8)
    shorter = int((rows["reference_ratio"] < 1.0).sum())
    if shorter:
        note = (
            f"{shorter} of {len(rows)} paths are shorter than the reference: the reference is the 8-connected grid "
            "optimum of the Moving AI .scen file, which any-angle paths can beat by up to ~8 %"
        )
        beyond = int((rows["reference_ratio"] < ANY_ANGLE_RATIO).sum())
        if beyond:
            note += f"; {beyond} by more than that, which the grid metric does not explain"
        figure.supxlabel(
            "\n".join(textwrap.wrap(note, width=int(14 * figure.get_figwidth()), break_on_hyphens=False)), fontsize=7
        )
        data.notes.append(f"reference_ratio: {note}")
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
    """Write ``figure`` as ``<name>.png`` (:data:`PNG_DPI`) and ``<name>.pdf`` into ``folder``; return the paths.

    The layout is computed once, for the PNG; the PDF reuses it (the layout engine is switched off after the
    first save), which saves a third of the time of writing both.
    """
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / f"{name}.png", folder / f"{name}.pdf"]
    figure.savefig(paths[0], dpi=PNG_DPI)
    figure.set_layout_engine("none")
    figure.savefig(paths[1])
    return paths
