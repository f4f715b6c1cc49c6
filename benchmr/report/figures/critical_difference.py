"""The ``critical_difference`` figure (Demšar 2006): the planners' mean ranks over the scenarios (Friedman's
test) on an axis of ranks, the critical difference of Nemenyi's test as a bar, and a thick line joining the
planners whose mean ranks differ by less than it (not significantly different at 5 %)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from matplotlib.figure import Figure

from benchmr.metrics import definitions
from benchmr.report.figures.common import (
    MAX_FACETS,
    FigureSkipped,
    ReportData,
    panel_columns,
    planner_colours,
    require_runs,
)


def cliques(mean_ranks: Mapping[str, float], critical_difference: float) -> list[tuple[str, ...]]:
    """The maximal runs of planners (in rank order) whose mean ranks lie within less than ``critical_difference``
    of each other; a planner alone in its run is left out (it differs from every other)."""
    ordered = sorted(mean_ranks, key=lambda name: mean_ranks[name])
    found: list[tuple[str, ...]] = []
    for start in range(len(ordered)):
        end = start
        while (
            end + 1 < len(ordered) and mean_ranks[ordered[end + 1]] - mean_ranks[ordered[start]] < critical_difference
        ):
            end += 1
        group = tuple(ordered[start : end + 1])
        if len(group) > 1 and not any(set(group) <= set(other) for other in found):
            found.append(group)
    return found


def critical_difference_figure(data: ReportData) -> Figure:
    """One panel per summary metric and group (steer function, smoother, path variant where they vary): mean ranks
    (1 is best) over the scenario-seed blocks where every planner has a value, Friedman's χ² and p, Nemenyi's
    critical difference."""
    from benchmr.report.summary_tables import all_friedman

    require_runs(data)
    results = all_friedman(data.runs)
    if not results:
        raise FigureSkipped("Friedman's test needs 3 planners or more with values on 2 or more scenario-seed blocks")
    if len(results) > MAX_FACETS * 2:
        data.notes.append(f"critical_difference: only the first {MAX_FACETS * 2} of {len(results)} panels are drawn")
        results = results[: MAX_FACETS * 2]
    planners = sorted({p for _, result in results for p in result.mean_ranks})
    colours = planner_colours(planners)
    ncols, panel_width = panel_columns(data, min(2, len(results)), 5.6, least=3.4)
    nrows = math.ceil(len(results) / ncols)
    figure = Figure(figsize=(panel_width * ncols, 2.3 * nrows), layout="constrained")
    axes = figure.subplots(nrows, ncols, squeeze=False).ravel()
    for ax in axes[len(results) :]:
        ax.set_visible(False)
    for ax, (group, result) in zip(axes, results, strict=False):
        k = len(result.mean_ranks)
        ordered = sorted(result.mean_ranks.items(), key=lambda item: item[1])
        for i, (planner, rank) in enumerate(ordered):
            height = 1.0 + 0.45 * i
            ax.plot([rank, rank], [0.0, height], color=colours[planner], linewidth=1.0)
            ax.plot([rank], [0.0], "o", color=colours[planner], markersize=5)
            ax.text(rank, height, f" {planner} {rank:.2f}", fontsize=7, va="center", ha="left")
        for j, clique in enumerate(cliques(result.mean_ranks, result.critical_difference)):
            low, high = result.mean_ranks[clique[0]], result.mean_ranks[clique[-1]]
            ax.plot([low, high], [-0.25 - 0.2 * j] * 2, color="black", linewidth=3, solid_capstyle="butt")
        top = 1.0 + 0.45 * k
        ax.plot([1.0, 1.0 + result.critical_difference], [top, top], color="black", linewidth=1.5)
        ax.text(1.0, top + 0.1, f"CD = {result.critical_difference:.2f}", fontsize=7, va="bottom")
        ax.set_xlim(0.8, k + 0.6)
        ax.set_ylim(-0.3 - 0.2 * k, top + 0.6)
        ax.set_yticks([])
        ax.set_xticks(range(1, k + 1))
        ax.set_xlabel("mean rank (1 is best)", fontsize=8)
        ax.tick_params(labelsize=7)
        for side in ("left", "right", "top"):
            ax.spines[side].set_visible(False)
        where = ", ".join(f"{key} {value}" for key, value in group.items())
        p_text = "p < 0.001" if result.p < 0.001 else f"p = {result.p:.3f}"
        ax.set_title(
            f"{definitions.metric(result.metric).label}{' · ' + where if where else ''}\n"
            f"Friedman χ² = {result.statistic:.2f}, {p_text},{' ' if data.width is None else chr(10)}"
            f"N = {result.blocks} scenario-seed blocks",
            fontsize=8,
        )
    figure.suptitle(
        "thick line: mean ranks closer than Nemenyi's critical difference (CD, 5 %): not significantly different",
        fontsize=8,
    )
    return figure
