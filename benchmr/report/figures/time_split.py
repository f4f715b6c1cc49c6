"""The ``time_split`` figure: where the planning time goes (collision checking, steering, the rest) per planner."""

from __future__ import annotations

import textwrap

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from benchmr.report.figures.common import FigureSkipped, ReportData, require_runs
from benchmr.report.table import varying


def time_split_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The numbers of ``time_split``: per planner (and steer function where it varies), the mean collision
    checking, steering and remaining planning time (s) over the runs with a planning time, and whether steering
    was measured (an unmeasured steering time counts as part of the rest)."""
    keys = ["planner"] + (["steer"] if varying(runs, "steer") else [])
    rows = []
    for key, group in runs[runs["planning_time"].notna()].groupby(keys, sort=True):
        total = group["planning_time"].astype(float)
        checks = group["collision_time"].astype(float).fillna(0.0)
        steer = group["steer_time"].astype(float)
        measured = bool(steer.notna().any())
        steer = steer.fillna(0.0)
        rows.append(
            {
                "label": " / ".join(map(str, key if isinstance(key, tuple) else (key,))),
                "runs": len(group),
                "collision": checks.mean(),
                "steering": steer.mean(),
                "rest": (total - checks - steer).clip(lower=0.0).mean(),
                "steering_measured": measured,
            }
        )
    return pd.DataFrame(rows, columns=["label", "runs", "collision", "steering", "rest", "steering_measured"])


def time_split_figure(data: ReportData) -> Figure:
    """Collision checking, steering (where measured) and the rest of the planning time per planner: stacked
    horizontal bars of the means over runs, in seconds and as shares of the mean planning time."""
    raw = require_runs(data)
    table = time_split_table(raw)
    if table.empty:
        raise FigureSkipped("no run reports a planning time")
    labels = table["label"].tolist()
    positions = np.arange(len(table))
    parts = table[["collision", "steering", "rest"]].to_numpy(dtype=float)
    totals = parts.sum(axis=1)
    shares = 100.0 * parts / np.where(totals > 0, totals, 1.0)[:, None]
    measured = table["steering_measured"].to_numpy(dtype=bool)
    unmeasured = [label for label, ok in zip(labels, measured, strict=True) if not ok]
    segments = [("collision checking", "C3"), ("steering", "C1"), ("rest of planning", "0.65")]
    figure = Figure(figsize=(9.0, 0.32 * len(table) + 1.6), layout="constrained")
    absolute, relative = figure.subplots(1, 2, sharey=True)
    for ax, values, unit in (
        (absolute, parts, "mean time (s)"),
        (relative, shares, "share of the mean planning time (%)"),
    ):
        left = np.zeros(len(table))
        for j, (label, colour) in enumerate(segments):
            if j == 1 and not measured.any():
                continue
            ax.barh(
                positions,
                values[:, j],
                left=left,
                height=0.7,
                label=label,
                color=colour,
                edgecolor="black",
                linewidth=0.4,
            )
            left += values[:, j]
        ax.set_xlabel(unit, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", alpha=0.3)
    starred = [f"{label} *" if measured.any() and not ok else label for label, ok in zip(labels, measured, strict=True)]
    absolute.set_yticks(positions, starred)
    absolute.invert_yaxis()
    relative.set_xlim(0, 100)
    if not unmeasured:
        note = ""
    elif not measured.any():
        note = "steering time not measured for any run: it is part of the rest of planning"
    else:
        note = "* steering time not measured (part of the rest of planning)"
    handles, names = absolute.get_legend_handles_labels()
    figure.legend(
        handles,
        names,
        loc="outside upper center",
        ncols=len(names),
        fontsize=8,
        frameon=False,
        title="\n".join(textwrap.wrap(note, 110)) or None,
        title_fontsize=7,
    )
    if unmeasured:
        data.notes.append(f"time_split: steering time not measured (counted in the rest) for: {', '.join(unmeasured)}")
    return figure
