"""The ``success`` figure: per planner, the shares of runs with a path found, an exact path and a collision-free
path (the outcome metrics), a successful path (exact and collision-free) and a colliding one (exact, failing the
re-check), per steer function and path variant."""

from __future__ import annotations

from collections.abc import Callable, Mapping

import pandas as pd
import seaborn as sns
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from benchmr.metrics.definitions import MetricMapping
from benchmr.report.figures.common import MAX_FACETS, ReportData, both_true, legend_columns, require_runs
from benchmr.report.runs_table import collided, succeeded, variant_view, varying
from benchmr.report.statistics import wilson_interval

#: the outcome metrics' shares of the ``success`` figure, with their legend labels
SUCCESS_MEASURES: Mapping[str, str] = MetricMapping(lambda m: m.label, where=lambda m: m.kind == "outcome")
#: the two shares that combine them: a success (exact and collision-free) and a colliding path (exact, not free)
COMBINED_MEASURES: dict[str, tuple[str, Callable[[pd.DataFrame], pd.Series]]] = {
    "success": ("success (exact, collision-free)", succeeded),
    "colliding": ("colliding (exact, fails the re-check)", collided),
}


def measures() -> dict[str, tuple[str, Callable[[pd.DataFrame], pd.Series]]]:
    """Every share of the ``success`` figure: name -> (legend label, the rows it counts)."""
    outcome = {name: (label, lambda rows, name=name: both_true(rows, "found", name))
               for name, label in SUCCESS_MEASURES.items()}
    return {**outcome, **COMBINED_MEASURES}


def success_shares(runs: pd.DataFrame) -> pd.DataFrame:
    """The numbers of the ``success`` figure: per path variant (raw, and smoothed for the runs configured with a
    smoother), steer function and planner, the runs that count and the share (%) of them with a path found, an
    exact path, a collision-free path, a success and a colliding path (:func:`measures`), with Wilson's 95 %
    interval. Columns: variant, steer, planner, runs, measure (its label), share, low, high (%)."""
    views = [variant_view(runs, "raw")]
    if (runs["variant"] == "smoothed").any():
        views.append(variant_view(runs, "smoothed"))
    rows = []
    for view in views:
        for (steer, planner), group in view.groupby(["steer", "planner"], sort=True):
            for label, counts in measures().values():
                hit = counts(group)
                low, high = wilson_interval(int(hit.sum()), len(group))
                rows.append(
                    {
                        "variant": group["variant"].iloc[0],
                        "steer": steer,
                        "planner": planner,
                        "runs": len(group),
                        "measure": label,
                        "share": 100.0 * float(hit.mean()),
                        "low": 100.0 * low,
                        "high": 100.0 * high,
                    }
                )
    return pd.DataFrame(rows, columns=["variant", "steer", "planner", "runs", "measure", "share", "low", "high"])


def success_figure(data: ReportData) -> Figure:
    """Per planner, the share of runs with a path found, an exact path and a collision-free path (Bench-MR's
    aggregate figure), a success and a colliding path, with Wilson's 95 % interval as an error bar: one panel per
    steer function (where it varies), a row for the smoothed paths of the runs configured with a smoother."""
    raw = require_runs(data)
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
    stacked = data.width is not None and width * ncols > data.width  # a paper column: one panel per row
    if stacked:
        assert data.width is not None
        side_by_side, width, nrows, ncols = False, data.width, len(variants) * len(steers), 1
    figure = Figure(figsize=(width * ncols, 3.3 * nrows + 0.4), layout="constrained")
    grid = figure.subplots(nrows, ncols, squeeze=False, sharey=True)
    axes = grid.T if side_by_side else grid.reshape(len(variants), len(steers)) if stacked else grid
    labels = [label for label, _ in measures().values()]
    blues = sns.color_palette("Blues", len(SUCCESS_MEASURES) + 1)[1:]
    palette = dict(zip(labels, [*blues, (0.30, 0.65, 0.30), (0.84, 0.24, 0.20)], strict=True))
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
                hue_order=labels,
                palette=palette,
                errorbar=None,
                edgecolor="black",
                linewidth=0.5,
                legend=False,
                ax=ax,
            )
            for container, measure in zip(ax.containers, labels, strict=False):
                ax.bar_label(container, fmt="%.0f", fontsize=6, padding=2, rotation=90)  # upright: would overlap
                intervals = panel[panel["measure"] == measure].set_index("planner")
                for bar, planner in zip(container, planners, strict=False):
                    if planner in intervals.index:
                        share, low, high = intervals.loc[planner, ["share", "low", "high"]].astype(float)
                        centre = bar.get_x() + bar.get_width() / 2
                        ax.errorbar(centre, share, yerr=[[share - low], [high - share]], fmt="none", ecolor="0.25",
                                    elinewidth=0.8, capsize=2)  # fmt: skip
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
        ncols=legend_columns(data, min(len(palette), 3), list(palette)),
        fontsize=8,
        frameon=False,
        title="error bars: Wilson's 95 % interval",
        title_fontsize=7,
    )
    excluded = len(data.runs[data.runs["variant"] == "raw"]) - len(raw)
    if excluded:
        data.notes.append(f"{excluded} run(s) with status invalid_scenario or error are left out of the shares")
    return figure
