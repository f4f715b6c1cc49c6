"""The ``distributions`` figure: box plots of the metrics of the "distributions" view (path quality and planning
time) of the exact paths, a box per planner, grouped by what the sweep varies; approximate paths are left out
with a note (they stop short of the goal, so their quality does not compare)."""

from __future__ import annotations

import math
import textwrap
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import pandas as pd
import seaborn as sns
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from benchmr.metrics import definitions
from benchmr.metrics.definitions import MetricMapping
from benchmr.report.figures.common import (
    MAX_FACETS,
    FigureSkipped,
    ReportData,
    both_true,
    choose_facet,
    found_rows,
    is_count,
    panel_columns,
    parameter_label,
    planner_colours,
    planner_handles,
    quiet_seaborn,
    require_runs,
    tidy_value_axis,
    value_text,
)
from benchmr.report.runs_table import collided, counted, succeeded, variant_view

if TYPE_CHECKING:
    from matplotlib.axes import Axes

#: the metrics of the ``distributions`` figure (the "distributions" view of the metric definitions), with their
#: axis labels
DISTRIBUTION_METRICS: Mapping[str, str] = MetricMapping(
    lambda m: m.label, where=lambda m: "distributions" in m.shown_in
)


def _distribution_rows(runs: pd.DataFrame, variants: list[str]) -> pd.DataFrame:
    """The counted runs with a successful path (exact and collision-free), of each path variant, one row per run
    and variant; the smoothed planning time includes the smoothing time; metrics as floats (seaborn does not take
    nullable dtypes)."""
    frames = []
    for variant in variants:
        view = variant_view(runs, variant)
        view = view[succeeded(view)].copy()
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
    """Box plots (median line, mean triangle) of the path metrics and the planning time of the successes, one
    panel per metric, a box per planner, grouped along x by what the sweep varies (steer function, smoother,
    environment, ...) and by path variant (raw, smoothed) when smoothers ran; the smoothed planning time includes
    the smoothing time."""
    raw = require_runs(data)
    rows = counted(data.runs)
    if found_rows(raw).empty:
        raise FigureSkipped("no run found a path")
    if not succeeded(raw).any():
        raise FigureSkipped("no run found a successful path (exact and collision-free; approximate and colliding "
                            "paths are not compared)")
    approximate = found_rows(raw)[~both_true(found_rows(raw), "found", "exact")]
    if len(approximate):
        counts = ", ".join(f"{planner} {n}" for planner, n in approximate.groupby("planner").size().items())
        data.notes.append(
            f"distributions: successful paths only; {len(approximate)} approximate path(s) left out ({counts}): they "
            "stop short of the goal, so their quality does not compare"
        )
    colliding = raw[collided(raw)]
    if len(colliding):
        counts = ", ".join(f"{planner} {n}" for planner, n in colliding.groupby("planner").size().items())
        data.notes.append(
            f"distributions: successful paths only; {len(colliding)} colliding raw path(s) left out ({counts}): they "
            "reach the goal through an obstacle, so their quality does not compare"
        )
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
        table["group"] = table[columns].apply(lambda row: "\n".join(map(value_text, row)), axis=1)
        order = list(combos.apply(lambda row: "\n".join(map(value_text, row)), axis=1))
        named = [parameter_label(level, rows) if "." in level else level for level in levels]
        grouped, xlabel = True, " / ".join(named + (["path"] if len(variants) > 1 else []))
    # the groups at positions 0, 1, ... on a numeric axis: group labels such as "0.1" would otherwise go through
    # matplotlib's categorical units, which log an INFO message for every panel when labels look like numbers
    table["position"] = table["group"].map({label: float(i) for i, label in enumerate(order)})
    colours = planner_colours(planners)
    boxes = len(order) * (len(planners) if grouped else 1)
    panel_width = max(2.8, 0.3 * boxes + 1.2)
    ncols = 4 if panel_width <= 4.5 else 2 if panel_width <= 9 else 1
    ncols, panel_width = panel_columns(data, ncols, panel_width)  # a paper column's width: fewer columns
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
                flierprops={"rasterized": True},  # thousands of outliers: pixels in the PDF, not vector marks
                showmeans=True,
                meanprops={"marker": "^", "markerfacecolor": "white", "markeredgecolor": "black", "markersize": 4},
                medianprops={"color": "black"},
                legend=False,
                ax=ax,
            )
        tidy_value_axis(ax, table[metric].to_numpy(dtype=float), integer=is_count(metric))
        _definition_notes(ax, metric, table, data)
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
    handles: list[Any] = planner_handles(colours)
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


def turning_radii(rows: pd.DataFrame) -> list[float]:
    """The distinct turning radii (m) of the runs' steer functions (the robot's where the steer has none)."""
    for column in ("steer.turning_radius", "robot.turning_radius"):
        if column in rows.columns:
            radii = rows[column].dropna().astype(float)
            radii = radii[radii > 0]
            if len(radii):
                return sorted(set(radii.tolist()))
    return []


def _definition_notes(ax: Axes, metric: str, table: pd.DataFrame, data: ReportData) -> None:
    """A metric's note (where its definition surprises, from the metric definitions) under the panel's title, and
    for curvatures (1/m) the bound 1 / turning radius as a dashed line."""
    definition = definitions.metric(metric)
    if definition.note:
        ax.set_title(textwrap.fill(definition.note, width=48), fontsize=6.5, color="0.25")
        data.notes.append(f"distributions, {definition.label}: {definition.note}")
    if definition.unit == "1/m":
        for radius in turning_radii(table):
            ax.axhline(1.0 / radius, color="0.3", linestyle="--", linewidth=0.8, zorder=0)
            ax.annotate(
                f"1/r, r = {value_text(radius)} m",
                xy=(1.0, 1.0 / radius),
                xycoords=("axes fraction", "data"),
                ha="right",
                va="bottom",
                fontsize=6.5,
                color="0.3",
            )
