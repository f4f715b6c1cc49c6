"""The ``anytime`` figure: per planner, against time (log axis), the median best cost over ALL its runs (a run
without a solution yet counts as +inf, so the median exists once half the runs are solved and never rises when a
slow run joins) with a 95 % interval of that median from order statistics, and the share of runs solved with
Wilson's 95 % band; from the records' anytime progress. A run counts as solved only if its final path is a success
(exact and collision-free): a colliding run's progress is not trusted."""

from __future__ import annotations

import math
import textwrap
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from benchmr.report import statistics
from benchmr.report.figures.common import (
    MAX_FACETS,
    FigureSkipped,
    ReportData,
    grouped,
    legend_columns,
    log_time_axis,
    panel_columns,
    planner_colours,
    require_runs,
)
from benchmr.report.runs_table import succeeded, varying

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


@dataclass
class AnytimeCurve:
    """One planner's anytime behaviour over its runs, on a logarithmic time grid.

    ``solved`` is the share (%) of the runs with a solution at each time of ``grid`` (a run whose final path is a
    success is solved from its first anytime progress entry on, or, without progress, from its planning time; a
    run without success never is), ``solved_low``/``solved_high`` its Wilson 95 % interval (%).
    ``median`` is the median over ALL runs of the best cost (or of the best cost relative to the best final cost of
    the run's scenario when the runs are of several scenarios), a run not solved by then counting as +inf: NaN
    while half of the runs or more are unsolved (the median lies beyond every measured cost). ``low`` and ``high``
    bound it with 95 % (order statistics, :func:`benchmr.report.statistics.median_interval`, valid with infinite
    values): ``high`` +inf where the bound is an unsolved run, both NaN where ``low`` is one or with fewer than
    :data:`benchmr.report.statistics.MIN_MEDIAN_INTERVAL` runs. A solved run without progress has no known cost
    and counts as +inf in the cost. All NaN for a planner without anytime progress (``has_cost`` False).
    """

    grid: np.ndarray  # s
    low: np.ndarray
    median: np.ndarray
    high: np.ndarray
    solved: np.ndarray  # %
    solved_low: np.ndarray  # %
    solved_high: np.ndarray  # %
    runs: int
    has_cost: bool


def progress_arrays(progress: pd.DataFrame) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per run id, its progress ``(times s, best costs)`` as arrays (one sort and split, not a frame per run)."""
    if progress.empty:
        return {}
    ordered = progress.sort_values(["run_id", "time"], kind="stable")
    ids = ordered["run_id"].to_numpy()
    times, costs = ordered["time"].to_numpy(dtype=float), ordered["best_cost"].to_numpy(dtype=float)
    starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
    ends = np.r_[starts[1:], len(ids)]
    return {str(ids[a]): (times[a:b], costs[a:b]) for a, b in zip(starts, ends, strict=True)}


def solution_times(runs: pd.DataFrame, by_run: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, float]:
    """Per run, the time (s) of its first solution: +inf when its final path is not a success (exact and
    collision-free, :func:`benchmr.report.runs_table.succeeded`), else its first anytime progress entry, else its
    planning time."""
    success = succeeded(runs)
    times = {}
    for run_id, ok, planning_time in zip(runs["run_id"], success, runs["planning_time"], strict=True):
        steps = by_run.get(run_id)
        if not ok:
            times[run_id] = math.inf
        elif steps is not None and len(steps[0]):
            times[run_id] = float(steps[0].min())
        elif not pd.isna(planning_time):
            times[run_id] = float(planning_time)
        else:
            times[run_id] = math.inf
    return times


def time_grid(first_times: Sequence[float], end: float, points: int) -> np.ndarray:
    """A logarithmic grid (s) from half the earliest solution time (1 ms without one) to ``end``."""
    finite = [t for t in first_times if math.isfinite(t) and t > 0]
    start = max(min(finite) / 2 if finite else 1e-3, 1e-6)
    end = max(end, start * 10)
    return np.geomspace(start, end, points)


def median_over_runs(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Column-wise median of ``values`` (runs × times, +inf: not solved yet) and its 95 % interval from order
    statistics: the median NaN where it falls on an unsolved run; the upper bound +inf where it is one, both bounds
    NaN where the lower one is one or no interval exists (see :class:`AnytimeCurve`)."""
    ordered = np.sort(values, axis=0)  # +inf last
    n = ordered.shape[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # inf + inf
        middle = (ordered[(n - 1) // 2] + ordered[n // 2]) / 2
    median = np.where(np.isfinite(middle), middle, np.nan)
    rank = statistics.median_interval_rank(n)
    if rank is None:
        return median, np.full(median.shape, np.nan), np.full(median.shape, np.nan)
    low, high = ordered[rank], ordered[n - 1 - rank]
    bounded = np.isfinite(low)
    return median, np.where(bounded, low, np.nan), np.where(bounded, high, np.nan)


def solved_share(solved: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The share (%) of runs solved at each time (``solved``: runs × times, booleans) with Wilson's 95 %
    interval (%)."""
    n = solved.shape[0]
    counts = solved.sum(axis=0)
    bounds = np.array([statistics.wilson_interval(k, n) for k in range(n + 1)])  # one per possible count
    return 100.0 * counts / n, 100.0 * bounds[counts, 0], 100.0 * bounds[counts, 1]


def anytime_curves(
    runs: pd.DataFrame, progress: pd.DataFrame, points: int = TIME_GRID_POINTS
) -> dict[str, AnytimeCurve]:
    """Per planner of ``runs`` (one row per run), its :class:`AnytimeCurve`.

    Each run's best cost is a step function on a common logarithmic time grid up to the latest time limit or
    progress sample (s). When the runs are of more than one scenario, each run's cost is divided by the best final
    cost any run reached in its scenario (so that the runs of different maps can be pooled; 1 is the best found).
    """
    by_run = progress_arrays(progress)
    first = solution_times(runs, by_run)
    end = max([float(runs["time_limit"].max()), *(float(by_run[r][0].max()) for r in runs["run_id"] if r in by_run)])
    grid = time_grid(list(first.values()), end, points)
    unsolved = np.full(grid.shape, np.inf)
    values = {}
    for run_id in runs["run_id"]:
        steps = by_run.get(run_id)
        counted = steps is not None and math.isfinite(first[run_id])
        values[run_id] = step_values(steps[0], steps[1], grid) if counted and steps is not None else unsolved
    if runs["scenario_id"].nunique() > 1:
        for ids in runs.groupby("scenario_id")["run_id"]:
            best = min(values[r][-1] for r in ids[1])
            if np.isfinite(best) and best > 0:
                for run_id in ids[1]:
                    values[run_id] = values[run_id] / best
    with_progress = set(progress["planner"].unique())
    curves = {}
    for planner in sorted(runs["planner"].unique()):
        ids = runs.loc[runs["planner"] == planner, "run_id"]
        median, low, high = median_over_runs(np.vstack([values[r] for r in ids]))
        solved, solved_low, solved_high = solved_share(np.vstack([grid >= first[r] for r in ids]))
        curves[planner] = AnytimeCurve(grid, low, median, high, solved, solved_low, solved_high, len(ids),
                                       planner in with_progress)
    return curves


def _band_top(curves: Sequence[AnytimeCurve]) -> float:
    """The top of a cost panel (a little above every finite median and bound): where a band unbounded above
    ends; +inf without any finite value."""
    finite = [v for c in curves for a in (c.low, c.median, c.high) for v in a[np.isfinite(a)]]
    if not finite:
        return math.inf
    low, high = min(finite), max(finite)
    return high + 0.1 * max(high - low, 0.05 * abs(high), 1e-9)


def _counts_text(counts: dict[str, int]) -> str:
    """``n = 10 runs per planner``, or each planner's count where they differ."""
    if len(set(counts.values())) == 1:
        n = next(iter(counts.values()))
        return f"n = {n} run{'s' if n != 1 else ''} per planner"
    return "n = " + ", ".join(f"{planner} {n}" for planner, n in counts.items())


def anytime_figure(data: ReportData) -> Figure:
    """Per panel (environment and steer function where they vary): above, the median best cost over all runs (an
    unsolved run counts as +inf) with the 95 % interval of the median as a band (to the top of the panel where its
    upper bound is an unsolved run; relative to the best cost of each scenario when a panel pools several), per
    planner with anytime progress; below, the share of runs solved with Wilson's 95 % band, per planner; time on a
    logarithmic axis. Each panel's title states n."""
    progress = data.progress
    if progress.empty:
        raise FigureSkipped("no anytime progress in the records (no optimizing planner reported its best cost)")
    raw = require_runs(data)
    panel_keys = [c for c in ("env", "steer") if varying(raw, c)]
    frames = grouped(raw, panel_keys) if panel_keys else {(): raw}
    panels = sorted(frames)
    if len(panels) > MAX_FACETS:
        data.notes.append(f"anytime: only the first {MAX_FACETS} of {len(panels)} (env, steer) panels are drawn")
        panels = panels[:MAX_FACETS]
    colours = planner_colours(list(raw["planner"].unique()))
    ncols, panel_width = panel_columns(data, 2 if len(panels) == 4 else min(3, len(panels)), 4.2, least=3.0)
    nrows = math.ceil(len(panels) / ncols)
    figure = Figure(figsize=(panel_width * ncols, 4.5 * nrows + 0.5), layout="constrained")
    axes = figure.subplots(2 * nrows, ncols, squeeze=False, height_ratios=[2.2, 1.0] * nrows)
    relative = False
    for k, panel in enumerate(panels):
        cost_ax, solved_ax = axes[2 * (k // ncols), k % ncols], axes[2 * (k // ncols) + 1, k % ncols]
        subset = frames[panel]
        curves = anytime_curves(subset, progress[progress["run_id"].isin(subset["run_id"])])
        pooled = subset["scenario_id"].nunique() > 1
        relative |= pooled
        top = _band_top([c for c in curves.values() if c.has_cost])
        for planner, curve in curves.items():  # order statistics of step functions: drawn as steps
            colour = colours[planner]
            if curve.has_cost:
                high = np.where(np.isinf(curve.high), top, curve.high)  # unbounded above: to the panel's top
                cost_ax.fill_between(curve.grid, curve.low, high, color=colour, alpha=0.2, linewidth=0, step="post")
                cost_ax.plot(curve.grid, curve.median, color=colour, linewidth=1.4, drawstyle="steps-post")
                if np.isfinite(curve.median[-1]):  # the final median as a dot: visible even when reached at the end
                    cost_ax.plot(curve.grid[-1:], curve.median[-1:], "o", color=colour, markersize=4, clip_on=False)
            solved_ax.fill_between(curve.grid, curve.solved_low, curve.solved_high, color=colour, alpha=0.15,
                                   linewidth=0, step="post")
            solved_ax.plot(curve.grid, curve.solved, color=colour, linewidth=1.4, drawstyle="steps-post")
        if math.isfinite(top):
            cost_ax.set_ylim(top=top)
        title = ", ".join(f"{c} {v}" for c, v in zip(panel_keys, panel, strict=True))
        scenarios = subset["scenario_id"].nunique()
        counts = {planner: curve.runs for planner, curve in curves.items()}
        head = f"{title}{' · ' if title else ''}{scenarios} scenario{'s' if scenarios > 1 else ''}"
        cost_ax.set_title(f"{head}\n{_counts_text(counts)}", fontsize=8)
        cost_ax.set_ylabel("best cost / best in scenario" if pooled else "best cost (m)", fontsize=8)
        drawn = [c for c in curves.values() if c.has_cost]
        if not any(np.isfinite(c.median).any() or np.isfinite(c.low).any() for c in drawn):
            why = ("no anytime progress in this panel's runs" if not drawn else
                   "no median cost: at every time, half of the runs or more have no successful solution with a cost")
            cost_ax.text(0.5, 0.5, why, transform=cost_ax.transAxes, ha="center", va="center", fontsize=8, color="0.3")
            cost_ax.set_yticks([])
            cost_ax.set_ylabel("")
            data.notes.append(f"anytime: {title or 'the panel'}: {why} (no cost curve drawn)")
        cost_ax.set_xlabel("")
        cost_ax.tick_params(labelbottom=False, labelsize=7)
        solved_ax.set_ylabel("runs solved (%)", fontsize=8)
        solved_ax.set_xlabel("time (s, log scale)", fontsize=8)
        solved_ax.set_ylim(-5, 105)
        solved_ax.set_yticks([0, 50, 100])
        solved_ax.tick_params(labelsize=7)
        grid = next(iter(curves.values())).grid
        for ax in (cost_ax, solved_ax):
            log_time_axis(ax.xaxis)
            ax.set_xlim(float(grid[0]), float(grid[-1]))
            ax.grid(alpha=0.3, which="both")
    for k in range(len(panels), nrows * ncols):
        axes[2 * (k // ncols), k % ncols].set_visible(False)
        axes[2 * (k // ncols) + 1, k % ncols].set_visible(False)
    figure.legend(
        handles=[Patch(facecolor=c, label=p) for p, c in colours.items()],
        loc="outside upper center",
        ncols=legend_columns(data, min(len(colours), 5), list(colours)),
        fontsize=8,
        frameon=False,
        title="\n".join(
            textwrap.wrap(
                "cost: median over all runs, an unsolved one as +∞ (drawn once half are solved); band: its 95 % "
                f"interval (order statistics, {statistics.MIN_MEDIAN_INTERVAL}+ runs; to the top: unbounded)"
                + ("; relative to the best of each scenario" if relative else "")
                + ". Below: share of runs solved (exact, collision-free), Wilson's 95 % band",
                width=int(11 * figure.get_figwidth()),
            )
        ),
        title_fontsize=8,
    )
    if relative:
        data.notes.append(
            "anytime: panels pooling several scenarios show each run's cost over the best final cost in its scenario"
        )
    without = sorted(set(raw["planner"]) - set(progress["planner"]))
    if without:
        data.notes.append(
            f"anytime: {', '.join(without)} report no anytime progress: only their share of runs solved is drawn"
        )
    return figure
