"""The ``difficulty`` figure: success and cost against the scenarios' difficulty measures, with Spearman's trend
test per planner.

Each record carries its scenario's difficulty (``scenario.difficulty``: the grid route's length over the
straight line, the narrowest clearance along it, its turns; :mod:`benchmr.scenario_set`). One column of panels
per measure that varies across the sweep: on top, per planner, the success share of the runs at each value
(binned into at most :data:`MAX_BINS` quantile bins) with Wilson's 95 % interval; below, the path length (m) of
each success. The legend of
each panel gives Spearman's ρ between the measure and the outcome (success as 0/1 over all runs; path length
over the successes) and its two-sided p-value, per planner (:func:`difficulty_trends`: the numbers, for tests).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from scipy import stats

from benchmr.report.figures.common import FigureSkipped, ReportData, planner_colours
from benchmr.report.runs_table import DIFFICULTY_COLUMNS, counted, succeeded, variant_view
from benchmr.report.statistics import wilson_interval

#: the measures, their axis labels and units
MEASURE_LABELS = {"ratio": "route length / straight line", "clearance": "narrowest clearance (m)",
                  "turns": "turns of the route"}
#: the most bins of a measure's axis (quantiles of its distinct values)
MAX_BINS = 6
#: the fewest runs a Spearman test is computed from
MIN_TREND_RUNS = 5


def _varying_measures(rows: pd.DataFrame) -> list[str]:
    out = []
    for name in DIFFICULTY_COLUMNS:
        column = f"difficulty.{name}"
        if column in rows and rows[column].notna().any() and rows[column].dropna().nunique() > 1:
            out.append(name)
    return out


def difficulty_trends(runs: pd.DataFrame) -> pd.DataFrame:
    """Spearman's ρ and p per planner and measure, of success (all runs) and of path length (successes), on the
    raw paths. Columns: planner, measure, outcome (``success`` or ``path_length``), n, rho, p."""
    rows = counted(variant_view(runs, "raw"))
    out = []
    for name in _varying_measures(rows):
        column = f"difficulty.{name}"
        for planner, group in rows.groupby("planner", sort=True):
            group = group[group[column].notna()]
            win = succeeded(group).astype(bool).to_numpy()
            x = group[column].astype(float).to_numpy()
            length = group["path_length"].astype(float).to_numpy()
            for outcome, xs, ys in (("success", x, win.astype(float)), ("path_length", x[win], length[win])):
                rho, p = math.nan, math.nan
                if len(xs) >= MIN_TREND_RUNS and np.ptp(xs) > 0 and np.ptp(ys) > 0:
                    result = stats.spearmanr(xs, ys)
                    rho, p = float(result.statistic), float(result.pvalue)
                out.append({"planner": planner, "measure": name, "outcome": outcome, "n": len(xs),
                            "rho": rho, "p": p})
    return pd.DataFrame(out, columns=["planner", "measure", "outcome", "n", "rho", "p"])


def _bins(values: pd.Series) -> pd.Series:
    distinct = np.unique(values.astype(float))
    if len(distinct) <= MAX_BINS:
        return values.astype(float)
    edges = np.unique(np.quantile(values.astype(float), np.linspace(0, 1, MAX_BINS + 1)))
    index = np.clip(np.searchsorted(edges, values.astype(float), side="right") - 1, 0, len(edges) - 2)
    centres = 0.5 * (edges[:-1] + edges[1:])
    return pd.Series(centres[index], index=values.index)


def _trend_text(trends: pd.DataFrame, planner: str, measure: str, outcome: str) -> str:
    row = trends[(trends["planner"] == planner) & (trends["measure"] == measure) & (trends["outcome"] == outcome)]
    if row.empty or not math.isfinite(float(row["rho"].iloc[0])):
        return f"{planner} (ρ: n/a)"
    return f"{planner} (ρ {float(row['rho'].iloc[0]):+.2f}, p {float(row['p'].iloc[0]):.2g})"


def difficulty_figure(data: ReportData) -> Figure:
    """Success share and path length against each varying difficulty measure, per planner (raw paths)."""
    rows = counted(variant_view(data.runs, "raw"))
    if rows.empty:
        raise FigureSkipped("no run that counts (every run was an error or an invalid scenario)")
    measures = _varying_measures(rows)
    if not measures:
        raise FigureSkipped("no difficulty measure varies across the sweep's scenarios (records older than the "
                            "scenario.difficulty block have none; one scenario has one value)")
    trends = difficulty_trends(data.runs)
    planners = sorted(rows["planner"].unique())
    colours = planner_colours(planners)
    width = 3.4 * len(measures) + 0.6
    stacked = data.width is not None and width > data.width  # a paper column: the measures one below the other
    if stacked:
        assert data.width is not None
        figure = Figure(figsize=(data.width, 2.9 * 2 * len(measures)), layout="constrained")
        axes = figure.subplots(2 * len(measures), 1, squeeze=False).reshape(len(measures), 2).T
    else:
        figure = Figure(figsize=(width, 5.6), layout="constrained")
        axes = figure.subplots(2, len(measures), squeeze=False)
    wins = succeeded(rows).astype(bool)
    for k, name in enumerate(measures):
        column = f"difficulty.{name}"
        subset = rows[rows[column].notna()]
        binned = _bins(subset[column])
        top, bottom = axes[0, k], axes[1, k]
        for planner in planners:
            mine = subset["planner"] == planner
            shares = []
            for value in sorted(binned[mine].unique()):
                at = mine & (binned == value)
                hits = int(wins[subset.index][at].sum())
                low, high = wilson_interval(hits, int(at.sum()))
                shares.append((value, 100.0 * hits / int(at.sum()), 100.0 * low, 100.0 * high))
            if shares:
                xs, ys, lows, highs = (np.array(v) for v in zip(*shares, strict=True))
                top.errorbar(xs, ys, yerr=[ys - lows, highs - ys], marker="o", capsize=3, color=colours[planner],
                             label=_trend_text(trends, planner, name, "success"))
            good = subset[mine & wins[subset.index]]
            bottom.scatter(good[column].astype(float), good["path_length"].astype(float), s=12, alpha=0.7,
                           color=colours[planner], label=_trend_text(trends, planner, name, "path_length"))
        top.set_ylim(-5, 105)
        top.set_ylabel("success (%)" if k == 0 or stacked else "")
        bottom.set_ylabel("path length (m)" if k == 0 or stacked else "")
        if stacked:
            top.set_xlabel(MEASURE_LABELS[name])
        bottom.set_xlabel(MEASURE_LABELS[name])
        for ax in (top, bottom):
            ax.legend(fontsize=6, loc="best", title="Spearman", title_fontsize=6)
            ax.grid(alpha=0.3)
    figure.suptitle(f"success and cost against difficulty (raw paths; n = {len(rows)} runs)", fontsize=9)
    return figure
