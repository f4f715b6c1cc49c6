"""The ``paths`` figure: paths over the rebuilt environment map, with the robot's footprint and the start and goal
poses."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon

from benchmr.report.figures.common import (
    Colour,
    FigureSkipped,
    ReportData,
    found_rows,
    legend_columns,
    planner_colours,
    require_runs,
    value_text,
)
from benchmr.report.runs_table import swept_axes, varying

if TYPE_CHECKING:
    from matplotlib.axes import Axes

#: the most map panels (scenarios times steer functions)
MAX_MAP_PANELS = 4
#: the runs drawn per planner and panel (the first thick, the others thin)
RUNS_PER_PLANNER_DRAWN = 3
#: footprints drawn along each planner's first path
FOOTPRINTS_PER_PATH = 10


def _draw_pose(ax: Axes, pose: Sequence[float], length: float, colour: str) -> None:
    x, y, yaw = (float(v) for v in pose)
    ax.annotate(
        "",
        xy=(x + length * math.cos(yaw), y + length * math.sin(yaw)),
        xytext=(x, y),
        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 2.0},
        zorder=5,
    )
    ax.plot([x], [y], "o", color=colour, markersize=4, zorder=5)


def _footprints(ax: Axes, trajectory: np.ndarray, footprint: np.ndarray, colour: Colour) -> None:
    step = max(1, len(trajectory) // FOOTPRINTS_PER_PATH)
    for x, y, yaw in trajectory[::step]:
        c, s = math.cos(yaw), math.sin(yaw)
        corners = footprint @ np.array([[c, s], [-s, c]]) + np.array([x, y])
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor=colour, linewidth=0.7, alpha=0.8))


def map_panels(raw: pd.DataFrame, limit: int = MAX_MAP_PANELS) -> list[tuple[str, str | None]]:
    """The ``(scenario_id, steer)`` panels of the ``paths`` figure (steer ``None`` when it does not vary): the
    scenarios with the most paths, one of each environment first, times the steer functions, ``limit`` at most."""
    steers: list[str | None] = sorted(raw["steer"].unique()) if varying(raw, "steer") else [None]
    steers = steers[:limit]
    counts = raw.groupby(["env", "scenario_id"]).size().reset_index(name="paths")
    counts = counts.sort_values(["paths", "env", "scenario_id"], ascending=[False, True, True], kind="stable")
    firsts = counts.drop_duplicates("env")
    ordered = [*firsts["scenario_id"], *counts.loc[~counts.index.isin(firsts.index), "scenario_id"]]
    scenarios = ordered[: max(1, limit // len(steers))]
    panels = []
    for scenario in scenarios:
        for steer in steers:
            rows = raw[raw["scenario_id"] == scenario]
            if steer is None or (rows["steer"] == steer).any():
                panels.append((scenario, steer))
    return panels


def map_title(rows: pd.DataFrame, robot: str, steer: str | None, swept: Sequence[str] = ()) -> str:
    """A map panel's title: the environment's name, robot and steer function, then what tells this scenario apart
    in the sweep: the swept parameters (``swept``, e.g. ``corridor_radius 3``) and the seed of a map drawn per
    seed (``env.seed``), not the environment's every parameter."""
    first = rows.iloc[0]
    head = f"{first['env']} · robot {robot}" + (f" · {steer}" if steer is not None else "")
    details = [
        f"{c.removeprefix('env.')} {value_text(first[c])}" for c in swept if c in rows.columns and not pd.isna(first[c])
    ]
    seeds = rows["env.seed"].dropna().unique() if "env.seed" in rows.columns else []
    if len(seeds) == 1:
        details.append(f"map seed {value_text(seeds[0])}")
    return "\n".join([head, ", ".join(details)]) if details else head


def _pose_tips(pose: Sequence[float], length: float) -> tuple[list[float], list[float]]:
    """The x and y of a pose arrow's base and tip (m)."""
    x, y, yaw = (float(v) for v in pose)
    return [x, x + length * math.cos(yaw)], [y, y + length * math.sin(yaw)]


def paths_figure(data: ReportData) -> Figure:
    """Paths over the environment map, one panel per scenario (a few at most; a column per steer function where
    it varies), one colour per planner, with the robot's footprint at intervals along each planner's first
    path and the start (green) and goal (red) poses as arrows; smoothed paths dashed, approximate paths (which stop
    short of the goal) dotted."""
    raw = found_rows(require_runs(data))
    raw = raw[raw["record"] != ""]
    if raw.empty:
        raise FigureSkipped("no run found a path")
    panels = map_panels(raw)
    scenarios = raw["scenario_id"].nunique()
    shown = len({scenario for scenario, _ in panels})
    if shown < scenarios:
        data.notes.append(f"paths: {shown} of {scenarios} scenarios drawn (one of each environment first)")
    colours = planner_colours(raw["planner"].unique())
    swept = swept_axes(raw)
    steer_columns = len({steer for _, steer in panels})
    ncols = steer_columns if steer_columns > 1 else min(2, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    figure = Figure(figsize=(4.6 * ncols, 4.9 * nrows + 0.6), layout="constrained")
    axes = figure.subplots(nrows, ncols, squeeze=False).ravel()
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    smoothed_drawn = footprints_drawn = several_runs = approximate_drawn = False
    for ax, (scenario, steer) in zip(axes, panels, strict=False):
        rows = raw[raw["scenario_id"] == scenario]
        if steer is not None:
            rows = rows[rows["steer"] == steer]
        rows = rows.sort_values(["planner", "seed"])
        first = data.record(rows["record"].iloc[0])
        environment, why = data.environment(first)
        if environment is not None:
            environment.draw(ax)
            bounds = environment.bounds
            ax.set_xlim(bounds.x_min, bounds.x_max)
            ax.set_ylim(bounds.y_min, bounds.y_max)
        else:
            data.notes.append(
                f"paths: the map of scenario {scenario} could not be rebuilt ({why}); paths are drawn without it"
            )
        for planner, group in rows.groupby("planner"):
            several_runs |= len(group) > 1
            for k, relative in enumerate(group["record"].iloc[:RUNS_PER_PLANNER_DRAWN]):
                record = data.record(relative)
                trajectory = np.asarray(record["paths"]["raw"]["trajectory"], dtype=float)
                if len(trajectory) < 2:
                    continue
                approximate = record["status"] == "approximate"  # stops short of the goal: dotted, as in the legend
                approximate_drawn |= approximate
                ax.plot(
                    trajectory[:, 0],
                    trajectory[:, 1],
                    color=colours[planner],
                    linewidth=1.5 if k == 0 else 0.8,
                    linestyle=":" if approximate else "-",
                    alpha=1.0 if k == 0 else 0.55,
                    zorder=3,
                )
                smoothed = np.asarray(record["paths"]["smoothed"]["trajectory"], dtype=float)
                if k == 0 and len(smoothed) >= 2:
                    smoothed_drawn = True
                    ax.plot(
                        smoothed[:, 0],
                        smoothed[:, 1],
                        color=colours[planner],
                        linestyle="--",
                        linewidth=1.0,
                        zorder=3,
                    )
                footprint = record["scenario"]["robot"].get("footprint")
                if k == 0 and footprint:
                    footprints_drawn = True
                    _footprints(ax, trajectory, np.asarray(footprint, dtype=float), colours[planner])
        arrow = 0.06 * _extent(first)
        _draw_pose(ax, first["scenario"]["start"], arrow, "green")
        _draw_pose(ax, first["scenario"]["goal"], arrow, "red")
        if environment is not None:  # widen the map's limits so that an arrow at its edge is not clipped
            (start_x, start_y), (goal_x, goal_y) = (_pose_tips(first["scenario"][k], arrow) for k in ("start", "goal"))
            xs, ys = start_x + goal_x, start_y + goal_y
            margin = 0.25 * arrow
            ax.set_xlim(min(bounds.x_min, min(xs) - margin), max(bounds.x_max, max(xs) + margin))
            ax.set_ylim(min(bounds.y_min, min(ys) - margin), max(bounds.y_max, max(ys) + margin))
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        robot = str(first["scenario"]["robot"].get("name") or rows["robot"].iloc[0])
        ax.set_title(map_title(rows, robot, steer, swept), fontsize=8)
    handles: list[Any] = [Line2D([], [], color=c, linewidth=1.5, label=p) for p, c in colours.items()]
    handles += [
        Line2D([], [], color="green", marker=">", linewidth=2.0, label="start"),
        Line2D([], [], color="red", marker=">", linewidth=2.0, label="goal"),
    ]
    if smoothed_drawn:
        handles.append(Line2D([], [], color="black", linestyle="--", linewidth=1.0, label="smoothed"))
    if approximate_drawn:
        handles.append(Line2D([], [], color="black", linestyle=":", linewidth=1.5, label="approximate (short of goal)"))
    if footprints_drawn:
        handles.append(Patch(fill=False, edgecolor="black", linewidth=0.7, label="robot footprint"))
    figure.legend(
        handles=handles,
        loc="outside lower center",
        ncols=legend_columns(data, min(len(handles), 6), [str(h.get_label()) for h in handles]),
        fontsize=8,
        frameon=False,
        title=f"thick: each planner's first run; thin: up to {RUNS_PER_PLANNER_DRAWN - 1} more seeds"
        if several_runs
        else None,
        title_fontsize=7,
    )
    return figure


def _extent(record: dict[str, Any]) -> float:
    environment = record["scenario"].get("environment") or {}
    width, height = environment.get("width_m"), environment.get("height_m")
    if isinstance(width, int | float) and isinstance(height, int | float):
        return float(math.hypot(width, height))
    trajectory = np.asarray(record["paths"]["raw"]["trajectory"], dtype=float)
    return float(np.ptp(trajectory[:, :2], axis=0).max()) if len(trajectory) else 10.0
