"""The ``anytime`` figure: best cost against time per planner (median and quartiles over runs) and the share of
runs solved, from the records' anytime progress."""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from benchmr.report.figures.common import MAX_FACETS, FigureSkipped, ReportData, grouped, planner_colours, require_runs
from benchmr.report.table import varying

#: points of the common time grid the runs' best costs are sampled on
TIME_GRID_POINTS = 200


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
    raw = require_runs(data)
    planners = sorted(progress["planner"].unique())
    raw = raw[raw["planner"].isin(planners)]
    panel_keys = [c for c in ("env", "steer") if varying(raw, c)]
    frames = grouped(raw, panel_keys) if panel_keys else {(): raw}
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
