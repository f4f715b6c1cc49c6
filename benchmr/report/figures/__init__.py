"""The report's figures: each a function from the report's tables to a matplotlib figure, registered by name in
:data:`FIGURES`, one module per figure (:mod:`.success`, :mod:`.distributions`, :mod:`.anytime`,
:mod:`.time_split`, :mod:`.paths`, :mod:`.metric_vs_parameter`, :mod:`.reference_ratio`,
:mod:`.critical_difference`, :mod:`.difficulty`) and what they share in
:mod:`.common`.

A figure the data cannot support raises :class:`FigureSkipped` with the reason, and the report notes it in its
index instead of drawing an empty figure. Figures are built on :class:`matplotlib.figure.Figure` directly (no
pyplot, no global figure state or seaborn theme), the statistical panels with seaborn drawing onto explicit axes,
and written with the Agg renderer (PNG) and the PDF backend. The numbers a figure shows come from a table
function beside it (:func:`success_shares`, :func:`anytime_curves`, :func:`time_split_table`,
:func:`parameter_table`), so that tests can check the numbers rather than the pixels. The metrics a figure shows,
and their labels, come from :mod:`benchmr.metrics.definitions`.

A new figure is a module with a function ``(ReportData) -> Figure`` and one entry in :data:`FIGURES`.
"""

from __future__ import annotations

from benchmr.report.figures.anytime import (
    TIME_GRID_POINTS,
    AnytimeCurve,
    anytime_curves,
    anytime_figure,
    median_over_runs,
    step_values,
)
from benchmr.report.figures.common import (
    COLUMN_WIDTHS,
    FILE_SETTINGS,
    MAX_FACETS,
    PNG_DPI,
    Colour,
    FigureFunction,
    FigureSkipped,
    ReportData,
    choose_facet,
    is_count,
    metric_label,
    planner_colours,
    quiet_seaborn,
    save_figure,
    tidy_value_axis,
)
from benchmr.report.figures.critical_difference import cliques, critical_difference_figure
from benchmr.report.figures.difficulty import difficulty_figure, difficulty_trends
from benchmr.report.figures.distributions import DISTRIBUTION_METRICS, distribution_groups, distributions_figure
from benchmr.report.figures.metric_vs_parameter import PARAMETER_METRICS, metric_vs_parameter_figure, parameter_table
from benchmr.report.figures.paths import MAX_MAP_PANELS, map_panels, map_title, paths_figure
from benchmr.report.figures.reference_ratio import ANY_ANGLE_RATIO, reference_ratio_figure
from benchmr.report.figures.success import SUCCESS_MEASURES, success_figure, success_shares
from benchmr.report.figures.time_split import time_split_figure, time_split_table

#: every figure the report can draw, by the name a sweep file lists (in the report's order)
FIGURES: dict[str, FigureFunction] = {
    "success": success_figure,
    "distributions": distributions_figure,
    "critical_difference": critical_difference_figure,
    "anytime": anytime_figure,
    "time_split": time_split_figure,
    "paths": paths_figure,
    "metric_vs_parameter": metric_vs_parameter_figure,
    "reference_ratio": reference_ratio_figure,
    "difficulty": difficulty_figure,
}

__all__ = [
    "ANY_ANGLE_RATIO",
    "COLUMN_WIDTHS",
    "DISTRIBUTION_METRICS",
    "FIGURES",
    "FILE_SETTINGS",
    "MAX_FACETS",
    "MAX_MAP_PANELS",
    "PARAMETER_METRICS",
    "PNG_DPI",
    "SUCCESS_MEASURES",
    "TIME_GRID_POINTS",
    "AnytimeCurve",
    "Colour",
    "FigureFunction",
    "FigureSkipped",
    "ReportData",
    "anytime_curves",
    "anytime_figure",
    "choose_facet",
    "cliques",
    "critical_difference_figure",
    "difficulty_figure",
    "difficulty_trends",
    "distribution_groups",
    "distributions_figure",
    "is_count",
    "map_panels",
    "map_title",
    "median_over_runs",
    "metric_label",
    "metric_vs_parameter_figure",
    "parameter_table",
    "paths_figure",
    "planner_colours",
    "quiet_seaborn",
    "reference_ratio_figure",
    "save_figure",
    "step_values",
    "success_figure",
    "success_shares",
    "tidy_value_axis",
    "time_split_figure",
    "time_split_table",
]
