"""The ``reference_ratio`` figure: path length over the scenario's reference length (Moving AI scenarios)."""

from __future__ import annotations

import math
import textwrap

import seaborn as sns
from matplotlib.figure import Figure

from benchmr.report.figures.common import FigureSkipped, ReportData, both_true, planner_colours, quiet_seaborn
from benchmr.report.runs_table import counted, succeeded

#: the shortest an any-angle path can be relative to the 8-connected grid optimum between the same cells:
#: 1 / sqrt(4 - 2 sqrt(2)), where the straight line leaves the grid's directions by 22.5 degrees
ANY_ANGLE_RATIO = 1.0 / math.sqrt(4.0 - 2.0 * math.sqrt(2.0))


def reference_ratio_figure(data: ReportData) -> Figure:
    """Path length over the scenario's reference length per planner, where records carry one (Moving AI
    scenarios: the 8-connected grid optimum of the .scen file, which an any-angle path can beat by up to
    1 - 1/sqrt(4 - 2 sqrt(2)) ≈ 7.6 %; the caption says so when a path is shorter than its reference)."""
    rows = counted(data.runs)
    rows = rows[rows["reference_ratio"].notna()].assign(reference_ratio=lambda f: f["reference_ratio"].astype(float))
    if rows.empty:
        raise FigureSkipped("no found path in a scenario with a reference length (e.g. a Moving AI scenario)")
    exact = both_true(rows, "found", "exact")
    success = succeeded(rows)
    if not success.all():
        data.notes.append(
            f"reference_ratio: successful paths only; {int((~exact).sum())} approximate path(s) (they stop short of "
            f"the goal) and {int((exact & ~success).sum())} colliding path(s) left out"
        )
        rows = rows[success]
    if rows.empty:
        raise FigureSkipped("no successful path in a scenario with a reference length (approximate and colliding "
                            "paths are not compared)")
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
