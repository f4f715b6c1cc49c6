"""The ``metric_vs_parameter`` figure (Bench-MR's Fig. 11): the success share and, over the successes (exact and
collision-free paths), the metrics
of the "metric_vs_parameter" view against each physical environment parameter the sweep varies."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from benchmr.metrics import definitions
from benchmr.metrics.definitions import MetricMapping
from benchmr.report.figures.common import (
    MAX_FACETS,
    FigureSkipped,
    ReportData,
    found_rows,
    grouped,
    is_count,
    legend_columns,
    panel_columns,
    parameter_label,
    planner_colours,
    planner_handles,
    require_runs,
    tidy_value_axis,
    value_text,
)
from benchmr.report.runs_table import physical_parameters, succeeded, variant_view, varying

#: the path metrics of ``metric_vs_parameter`` (over the successes only, as Bench-MR's Fig. 11 over exact solutions),
#: with their labels
PARAMETER_METRICS: Mapping[str, str] = MetricMapping(
    lambda m: m.label, where=lambda m: "metric_vs_parameter" in m.shown_in
)


def parameter_table(raw: pd.DataFrame, parameter: str, by: Sequence[str] = ("planner",)) -> pd.DataFrame:
    """The numbers of ``metric_vs_parameter``: per value of the ``by`` columns and of ``parameter``, the runs,
    the success share (%, exact and collision-free) and, over the successes, the mean and standard deviation of
    each path metric of :data:`PARAMETER_METRICS` (``<metric>_mean``, ``<metric>_std``; NaN without a success,
    the std NaN with fewer than two) and the error bar drawn, ``<metric>_low`` = max(0, mean - std) (the metrics
    are non-negative, so the bar is clipped at 0) and ``<metric>_high`` = mean + std (both NaN without a std)."""
    keys = [*by, parameter]
    rows = raw[raw[parameter].notna()]
    exact = succeeded(rows)
    entries = []
    for key, group in rows.groupby(keys, sort=True):
        hits = group[exact.loc[group.index]]
        entry: dict[str, Any] = dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))
        entry[parameter] = float(entry[parameter])
        entry["runs"] = len(group)
        entry["success_share"] = 100.0 * len(hits) / len(group)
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
VARIANT_STYLES: tuple[tuple[Any, str], ...] = (("-", "o"), ("--", "s"), (":", "^"), ("-.", "D"))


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
    """The success share and, over the successes only, cusps, path length and normalized curvature against each
    environment parameter that the sweep varies and that is a physical quantity (see
    :func:`benchmr.report.runs_table.physical_parameters`; indices such as a scenario number are left out with a
    note), as Bench-MR's Fig. 11: mean ± standard deviation per planner (colour), the lower bar clipped at 0;
    a row of panels per parameter and per environment, robot and steer function where they vary; smoothed paths
    dashed where smoothers ran. The lines are spread a little along x so that their error bars do not hide each
    other."""
    raw = require_runs(data)
    parameters, others = physical_parameters(raw)
    not_drawn = [f"{column} varies but is {why}" for column, why in others.items()]
    if not parameters:
        raise FigureSkipped(
            "; ".join(["no physical environment parameter (a numeric quantity) varies in this sweep", *not_drawn])
        )
    if found_rows(raw).empty:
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
        groups = grouped(table, facets) if facets else {(): table}
        for key in sorted(groups):
            panels.append((parameter, dict(zip(facets, key, strict=True)), groups[key]))
    if len(panels) > MAX_FACETS:
        data.notes.append(f"metric_vs_parameter: only the first {MAX_FACETS} of {len(panels)} rows of panels are drawn")
        panels = panels[:MAX_FACETS]
    faceted = sorted({c for _, facet, _ in panels for c in facet})
    if faceted:
        data.notes.append(f"metric_vs_parameter: a row of panels per {', '.join(faceted)}")
    columns = {"success_share": "successes (% of runs)", **PARAMETER_METRICS}
    ncols, panel_width = panel_columns(data, len(columns), 3.4)  # a paper column: the metrics in rows of ncols
    per_panel = math.ceil(len(columns) / ncols)
    figure = Figure(figsize=(panel_width * ncols, 2.9 * len(panels) * per_panel + 0.7), layout="constrained")
    grid = figure.subplots(len(panels) * per_panel, ncols, squeeze=False)
    for extra in range(len(columns), per_panel * ncols):
        for row in range(len(panels)):
            grid[row * per_panel + extra // ncols, extra % ncols].set_visible(False)
    for row, (parameter, facet, table) in enumerate(panels):
        values = np.sort(table[parameter].unique().astype(float))
        spread = float(values[-1] - values[0]) or 1.0
        step = min(0.02, 0.24 / max(1, len(lines) - 1)) * spread
        offsets = {line: (i - (len(lines) - 1) / 2) * step for i, line in enumerate(lines)}
        facet_text = ", ".join(f"{c} {v}" for c, v in facet.items())
        for col, (metric, label) in enumerate(columns.items()):
            ax = grid[row * per_panel + col // ncols, col % ncols]
            shown = []
            for (planner, path), line in grouped(table, ["planner", "path"]).items():
                line = line.sort_values(parameter)
                x = line[parameter].to_numpy(dtype=float) + offsets[(planner, path)]
                y = line[metric if metric == "success_share" else f"{metric}_mean"].to_numpy(dtype=float)
                linestyle, marker = styles[path]
                colour = colours[planner]
                ax.plot(x, y, color=colour, linestyle=linestyle, marker=marker, markersize=4.5, linewidth=1.2)
                shown.append(y)
                if metric == "success_share":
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
            ax.set_xticks(values, [value_text(v) for v in values])
            ax.set_xlim(values[0] - 0.08 * spread, values[-1] + 0.08 * spread)
            ax.set_xlabel(parameter_label(parameter, raw), fontsize=8)
            ax.set_ylabel(label, fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
            if facet_text and col == 0:
                ax.set_title(facet_text, fontsize=9, loc="left")
            if metric == "success_share":
                ax.set_ylim(-5, 105)
            else:
                drawn = np.concatenate(shown) if shown else np.array([])
                tidy_value_axis(ax, drawn, integer=is_count(metric))
    handles: list[Any] = planner_handles(colours)
    if len(paths) > 1:
        handles += [
            Line2D([], [], color="black", linestyle=styles[p][0], marker=styles[p][1], markersize=4.5, label=p)
            for p in paths
        ]
    figure.legend(
        handles=handles,
        loc="outside upper center",
        ncols=legend_columns(data, min(len(handles), 6), [str(h.get_label()) for h in handles]),
        fontsize=8,
        frameon=False,
        title="path metrics over the successes (exact, collision-free) only: mean ± std, the lower bar clipped at 0 "
        "(the metrics are non-negative)",
        title_fontsize=8,
    )
    notes = [f"{definitions.metric(m).label}: {definitions.metric(m).note}" for m in PARAMETER_METRICS]
    notes = [note for m, note in zip(PARAMETER_METRICS, notes, strict=True) if definitions.metric(m).note]
    if notes:
        figure.supxlabel("\n".join(notes), fontsize=7, color="0.25")
        data.notes += [f"metric_vs_parameter, {note}" for note in notes]
    return figure
