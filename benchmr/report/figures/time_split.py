"""The ``time_split`` figure: where the planning time goes (collision checking, steering, the rest) per planner.

A time that a planner does not measure (null in the record) is never drawn as 0 %: it stays inside the remainder
of the planning time, which is then drawn hatched and labelled "not measured", and the part is named beside the
bar."""

from __future__ import annotations

import textwrap

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from benchmr.report.figures.common import FigureSkipped, ReportData, legend_columns, require_runs
from benchmr.report.runs_table import varying

#: the measured parts of the planning time: the table's column -> (the runs table's metric, the words of the figure)
PARTS = {"collision": ("collision_time", "collision checking"), "steering": ("steer_time", "steering")}
#: the hatch of a remainder that holds a time that was not measured
UNMEASURED_HATCH = "///"


def time_split_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The numbers of ``time_split``: per planner (and steer function where it varies), over the runs with a
    planning time, the mean collision checking and steering time (s; NaN where not measured: a part is measured
    for a group when every run of it has a value) and ``rest``, the mean planning time less the measured parts
    (s; it holds the unmeasured ones), with ``collision_measured`` and ``steering_measured``."""
    keys = ["planner"] + (["steer"] if varying(runs, "steer") else [])
    rows = []
    for key, group in runs[runs["planning_time"].notna()].groupby(keys, sort=True):
        remainder = group["planning_time"].astype(float)
        entry: dict[str, object] = {"label": " / ".join(map(str, key if isinstance(key, tuple) else (key,))),
                                    "runs": len(group)}
        for column, (metric, _) in PARTS.items():
            values = group[metric].astype(float)
            measured = bool(values.notna().all())
            entry[column] = values.mean() if measured else np.nan
            entry[f"{column}_measured"] = measured
            if measured:
                remainder = remainder - values
        entry["rest"] = remainder.clip(lower=0.0).mean()
        rows.append(entry)
    columns = ["label", "runs", *PARTS, "rest", *(f"{column}_measured" for column in PARTS)]
    return pd.DataFrame(rows, columns=columns)


def time_split_figure(data: ReportData) -> Figure:
    """Collision checking, steering and the rest of the planning time per planner: stacked horizontal bars of the
    means over runs, in seconds and as shares of the mean planning time; where a part is not measured, the rest
    (which holds it) is hatched and the bar names the part "not measured"."""
    raw = require_runs(data)
    table = time_split_table(raw)
    if table.empty:
        raise FigureSkipped("no run reports a planning time")
    labels = table["label"].tolist()
    positions = np.arange(len(table))
    parts = table[[*PARTS, "rest"]].to_numpy(dtype=float)
    parts = np.where(np.isnan(parts), 0.0, parts)  # an unmeasured part has no segment of its own: it is in the rest
    totals = parts.sum(axis=1)
    shares = 100.0 * parts / np.where(totals > 0, totals, 1.0)[:, None]
    measured = table[[f"{column}_measured" for column in PARTS]].to_numpy(dtype=bool)
    missing = [[words for (_, words), ok in zip(PARTS.values(), row, strict=True) if not ok] for row in measured]
    hatched = np.array([bool(names) for names in missing])
    colours = ["C3", "C1"]
    if data.width is None or data.width >= 6.0:
        figure = Figure(figsize=(9.0, 0.32 * len(table) + 1.8), layout="constrained")
        absolute, relative = figure.subplots(1, 2, sharey=True)
    else:  # a paper column: seconds above, shares below
        figure = Figure(figsize=(data.width, 2 * (0.32 * len(table) + 1.0) + 1.4), layout="constrained")
        absolute, relative = figure.subplots(2, 1, sharey=True)
        relative.tick_params(labelleft=True)
    for ax, values, unit in (
        (absolute, parts, "mean time (s)"),
        (relative, shares, "share of the mean planning time (%)"),
    ):
        left = np.zeros(len(table))
        for j, colour in enumerate(colours):
            drawn = measured[:, j]
            if drawn.any():
                ax.barh(positions[drawn], values[drawn, j], left=left[drawn], height=0.7, color=colour,
                        edgecolor="black", linewidth=0.4)  # fmt: skip
            left += values[:, j]
        bars = ax.barh(positions, values[:, -1], left=left, height=0.7, color="0.65", edgecolor="black",
                       linewidth=0.4)
        for bar, h in zip(bars, hatched, strict=True):
            bar.set_hatch(UNMEASURED_HATCH if h else None)
        ax.set_xlabel(unit, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", alpha=0.3)
    for position, names in zip(positions, missing, strict=True):
        if names:
            relative.text(99, position, f"not measured: {', '.join(names)}", ha="right", va="center", fontsize=6,
                          bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1})  # fmt: skip
    absolute.set_yticks(positions, [f"{label} *" if h else label for label, h in zip(labels, hatched, strict=True)])
    absolute.invert_yaxis()
    relative.set_xlim(0, 100)
    handles = [Patch(facecolor=colour, edgecolor="black", linewidth=0.4, label=words)
               for colour, (_, words) in zip(colours, PARTS.values(), strict=True)]  # fmt: skip
    handles.append(Patch(facecolor="0.65", edgecolor="black", linewidth=0.4, label="rest of planning"))
    if hatched.any():
        handles.append(Patch(facecolor="0.65", edgecolor="black", linewidth=0.4, hatch=UNMEASURED_HATCH,
                             label="rest, with the times not measured"))  # fmt: skip
    note = ("* a part is not measured (null in the records): it is inside the hatched rest, not drawn as 0 %"
            if hatched.any() else "")  # fmt: skip
    wrap = 110 if data.width is None else max(30, int(data.width * 15))  # characters of the note per line
    figure.legend(handles=handles, loc="outside upper center", fontsize=8, frameon=False,
                  ncols=legend_columns(data, len(handles), [str(h.get_label()) for h in handles]),
                  title="\n".join(textwrap.wrap(note, wrap)) or None, title_fontsize=7)  # fmt: skip
    for column, (_, words) in PARTS.items():
        unmeasured = [label for label, ok in zip(labels, table[f"{column}_measured"], strict=True) if not ok]
        if unmeasured:
            data.notes.append(f"time_split: {words} time not measured (inside the hatched rest) for: "
                              f"{', '.join(unmeasured)}")  # fmt: skip
    return figure
