"""The ``benchmr-metrics`` command: score a path produced elsewhere with benchmr's rules.

It reads a JSON file (the path's states, optionally a grid, start, goal, goal tolerance and robot), builds a
:class:`~benchmr.scenario.Scenario` when a grid is given, and prints :func:`benchmr.metrics.evaluate`'s metrics
(the path metrics of :mod:`benchmr.metrics.definitions`) as JSON.

With a grid, the clearances are those of the path, not only of its states: consecutive states are joined by
straight segments (as for ``collision_free``), the mean is over those segments sampled every
``dense_check_step`` (a tenth of a cell), and the minimum and maximum also cover one point in every cell that a
segment crosses; a point in an occupied cell (or off the map) has clearance 0. So a path through an obstacle
never reports a positive minimum clearance, however sparse its states.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
import textwrap
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from benchmr.cli import add_version
from benchmr.collision.grid import GridPointChecker
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.metrics.definitions import select
from benchmr.metrics.formulas import densify_straight, evaluate
from benchmr.robots import Robot, point_robot, polygon_robot
from benchmr.scenario import GoalTolerance, Scenario


class InputError(ValueError):
    """A malformed ``benchmr-metrics`` input; the message names the key and what was expected."""


_INPUT_KEYS = ("states", "grid", "start", "goal", "goal_tolerance", "robot")
#: the robots the command knows, by the name the input's "robot" key gives
_ROBOTS: dict[str, Callable[[], Robot]] = {
    "point": point_robot,
    "car": partial(polygon_robot, "car", "car.svg", turning_radius=4.0),
}


def main(argv: Sequence[str] | None = None) -> int:
    """``benchmr-metrics FILE.json``: print the metrics of the path in FILE as JSON; 0 on success, 2 on bad input."""
    parser = argparse.ArgumentParser(
        prog="benchmr-metrics",
        description=(
            "Compute Bench-MR's path metrics for the states in a JSON file: "
            '{"states": [[x, y, yaw], ...]}, optionally with "grid": {"width", "height", "cell_size", '
            '"occupied": rows of 0/1 from y = 0}, "start" and "goal" poses [x, y, yaw], '
            '"goal_tolerance": {"position": m, "heading": rad} and "robot": "point" or "car". '
            "With a grid the clearances (along the straight segments joining the states, 0 inside obstacles) and "
            "collision_free are reported too (and exact if a goal is given)."
        ),
    )
    parser.epilog = "output keys:\n" + "\n".join(
        textwrap.fill(f"{m.name} ({m.unit or m.type}): {m.meaning}", width=100, initial_indent="  ",
                      subsequent_indent="      ", break_on_hyphens=False)
        for m in select(source="path")
    )
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument("file", type=Path, help="the JSON file holding the path (units: metres, radians)")
    add_version(parser)
    try:
        arguments = parser.parse_args(argv)
    except SystemExit as stop:
        return int(stop.code or 0)
    try:
        metrics = _metrics_of_file(arguments.file)
    except InputError as error:
        print(f"benchmr-metrics: {arguments.file}: {error}", file=sys.stderr)
        return 2
    print(json.dumps(metrics, indent=2, allow_nan=False))
    return 0


def _metrics_of_file(file: Path) -> dict[str, object]:
    data = _read_json(file)
    if not isinstance(data, dict):
        raise InputError(f"expected a JSON object with the key 'states', got {type(data).__name__}")
    unknown = sorted(set(data) - set(_INPUT_KEYS))
    if unknown:
        raise InputError(f"unknown key {unknown[0]!r}; expected keys: {', '.join(_INPUT_KEYS)}")
    if "states" not in data:
        raise InputError("missing key 'states' (expected a list of [x, y, yaw] states)")
    states = _states(data["states"])
    start = _pose(data["start"], "start") if "start" in data else None
    goal = _pose(data["goal"], "goal") if "goal" in data else None
    tolerance = _goal_tolerance(data["goal_tolerance"]) if "goal_tolerance" in data else GoalTolerance()
    robot_name = data.get("robot", "point")
    if not (isinstance(robot_name, str) and robot_name in _ROBOTS):
        raise InputError(f"key 'robot': expected one of {', '.join(map(repr, _ROBOTS))}, got {robot_name!r}")
    if "grid" not in data:
        return evaluate(states)

    occupied, cell_size = _grid(data["grid"])
    # no metric reads the start; without one it is the first state (for an empty path: the goal, or the origin)
    fallback = Pose(*states[0]) if len(states) else (goal or Pose(0.0, 0.0, 0.0))
    start = start if start is not None else fallback
    scenario_goal = goal if goal is not None else (Pose(*states[-1]) if len(states) else start)
    try:
        environment = GridEnvironment(occupied, cell_size=cell_size, start=start, goal=scenario_goal)
    except ValueError as error:
        raise InputError(f"key 'grid': {error}") from error
    scenario = Scenario(environment, _robot(robot_name), start=start, goal=scenario_goal,
                        goal_tolerance=tolerance)
    metrics = evaluate(states, scenario)
    if goal is None:
        metrics["exact"] = None
    if len(states) > 0:
        metrics.update(_path_clearances(states, environment))
    return metrics


def _path_clearances(states: np.ndarray, grid: GridEnvironment) -> dict[str, float | None]:
    """``mean_clearance``, ``min_clearance`` and ``max_clearance`` (m) along the straight segments joining
    ``states`` (see the module docstring); 0 in occupied cells and off the map."""
    sampled = densify_straight(states, grid.dense_check_step)[:, :2]
    crossed = _cell_points(states[:, :2], grid.cell_size)
    points = np.concatenate([sampled, crossed])
    values = np.asarray(grid.clearance(np.ascontiguousarray(points)), dtype=float)
    poses = np.column_stack([points, np.zeros(len(points))])
    values[~GridPointChecker(grid).are_free(poses)] = 0.0
    mean = float(np.mean(values[: len(sampled)]))
    low, high = float(np.min(values)), float(np.max(values))
    return {key: value if math.isfinite(value) else None
            for key, value in (("mean_clearance", mean), ("min_clearance", low), ("max_clearance", high))}


def _cell_points(xy: np.ndarray, cell_size: float) -> np.ndarray:
    """One point in every cell that the straight segments joining ``(N, 2)`` points (m) pass through: the midpoint
    of each piece of a segment between consecutive crossings of the grid's lines."""
    pieces = [np.zeros((0, 2))]
    for start, end in itertools.pairwise(xy):
        delta = end - start
        cuts = [np.array([0.0, 1.0])]
        for axis in range(2):
            if delta[axis] != 0.0:
                low, high = sorted((start[axis] / cell_size, end[axis] / cell_size))
                lines = np.arange(math.floor(low) + 1, math.ceil(high)) * cell_size
                cuts.append((lines - start[axis]) / delta[axis])
        t = np.unique(np.clip(np.concatenate(cuts), 0.0, 1.0))
        middles = (t[:-1] + t[1:]) / 2
        pieces.append(start + middles[:, None] * delta)
    return np.concatenate(pieces)


def _read_json(file: Path) -> Any:
    try:
        text = file.read_text(encoding="utf-8")
    except FileNotFoundError as error:
        raise InputError("no such file") from error
    except (OSError, UnicodeDecodeError) as error:
        raise InputError(f"cannot read the file as UTF-8 text: {error}") from error
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise InputError(f"invalid JSON at line {error.lineno} column {error.colno}: {error.msg}") from error


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _states(value: object) -> np.ndarray:
    if not isinstance(value, list):
        raise InputError(f"key 'states': expected a list of [x, y, yaw] states, got {type(value).__name__}")
    for index, state in enumerate(value):
        if not (isinstance(state, list) and len(state) == 3 and all(map(_is_number, state))):
            raise InputError(f"key 'states[{index}]': expected 3 finite numbers [x, y, yaw], got {state!r}")
    return np.array(value, dtype=float).reshape(-1, 3)


def _pose(value: object, key: str) -> Pose:
    if not (isinstance(value, list) and len(value) == 3 and all(map(_is_number, value))):
        raise InputError(f"key {key!r}: expected 3 finite numbers [x, y, yaw], got {value!r}")
    return Pose(*(float(v) for v in value))


def _goal_tolerance(value: object) -> GoalTolerance:
    if not isinstance(value, dict):
        raise InputError(f"key 'goal_tolerance': expected an object {{\"position\": m, \"heading\": rad}}, "
                         f"got {value!r}")
    unknown = sorted(set(value) - {"position", "heading"})
    if unknown:
        raise InputError(f"key 'goal_tolerance.{unknown[0]}': unknown; expected 'position' and/or 'heading'")
    for key, item in value.items():
        if not (_is_number(item) and item > 0):
            raise InputError(f"key 'goal_tolerance.{key}': expected a positive number, got {item!r}")
    return GoalTolerance(**{key: float(item) for key, item in value.items()})


def _grid(value: object) -> tuple[np.ndarray, float]:
    if not isinstance(value, dict):
        raise InputError(f"key 'grid': expected an object with width, height, cell_size and occupied, "
                         f"got {type(value).__name__}")
    unknown = sorted(set(value) - {"width", "height", "cell_size", "occupied"})
    if unknown:
        raise InputError(f"key 'grid.{unknown[0]}': unknown; expected width, height, cell_size, occupied")
    for key in ("width", "height", "occupied"):
        if key not in value:
            raise InputError(f"key 'grid': missing key {key!r}")
    width, height = value["width"], value["height"]
    for key, size in (("width", width), ("height", height)):
        if not (isinstance(size, int) and not isinstance(size, bool) and size > 0):
            raise InputError(f"key 'grid.{key}': expected a positive whole number of cells, got {size!r}")
    cell_size = value.get("cell_size", 1.0)
    if not (_is_number(cell_size) and cell_size > 0):
        raise InputError(f"key 'grid.cell_size': expected a positive number of metres, got {cell_size!r}")
    rows = value["occupied"]
    if not isinstance(rows, list) or len(rows) != height:
        got = f"{len(rows)} rows" if isinstance(rows, list) else type(rows).__name__
        raise InputError(f"key 'grid.occupied': expected a list of {height} rows (the height), got {got}")
    for y, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != width:
            got = f"{len(row)} values" if isinstance(row, list) else type(row).__name__
            raise InputError(f"key 'grid.occupied[{y}]': expected a row of {width} values (the width), got {got}")
        for x, cell in enumerate(row):
            if not (isinstance(cell, bool) or (_is_number(cell) and cell in (0, 1))):
                raise InputError(f"key 'grid.occupied[{y}][{x}]': expected 0, 1, true or false, got {cell!r}")
    return np.array(rows, dtype=bool).reshape(height, width), float(cell_size)


def _robot(name: str) -> Robot:
    try:
        return _ROBOTS[name]()
    except (FileNotFoundError, ValueError) as error:
        raise InputError(f"key 'robot': cannot build the {name!r} robot: {error}") from error


if __name__ == "__main__":
    sys.exit(main())
