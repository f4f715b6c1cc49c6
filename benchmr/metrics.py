"""Path metrics as Bench-MR defines them (``PathEvaluation::evaluate``), and the ``benchmr-metrics`` command.

:func:`evaluate` computes the metrics on exactly the states it is given (Bench-MR evaluates the planner's
path interpolated to 500 states; that resampling is the caller's job). Every call returns the same keys;
a metric that does not apply is ``None`` (JSON ``null``), and no value is ever NaN or infinite.

Keys (unit), with the Bench-MR field each one reproduces:

- ``found`` (bool): the path has at least 2 states (``path_found``).
- ``path_length`` (m): Σ‖p_i − p_{i−1}‖ over the (x, y) of consecutive states; 0 for fewer than 2 states.
- ``max_curvature`` (1/m): the largest curvature 1/R of the circle through a triple of states chosen by the
  triple rule below; 0 for fewer than 3 states or when no triple forms. ``None`` for an empty path, where
  Bench-MR returns DBL_MAX.
- ``normalized_curvature`` (1, dimensionless): Σ κ·(‖p1p2‖ + ‖p2p3‖) over the same triples; 0 for fewer
  than 3 states (Bench-MR returns 0 for an empty path too).
- ``aol`` (rad/m): angle over length. Consecutive exact duplicates of a point are skipped; then the absolute
  wrapped change of segment heading, |wrap(atan2(seg_k) − atan2(seg_{k−1}))|, is summed over consecutive
  segments and divided by ``path_length``. A reversal adds π. ``None`` when ``path_length`` is 0 (an empty
  path, a single state or only repeated points), where Bench-MR divides 0 by 0.
- ``cusps`` (count): the vertices where that same heading change exceeds 60° (π/3 rad,
  ``cusp_angle_threshold``); Bench-MR stores the points, its Python side counts them.
- ``exact`` (bool): the last state lies within ``scenario.goal_tolerance`` of the goal, in position and in
  heading (:meth:`Scenario.reaches_goal`); False when the path is not found. Bench-MR tests position only,
  within 0.01. ``None`` without a scenario.
- ``collision_free`` (bool): every pose of ``dense_states`` (or, if not given, of the states densified with
  straight segments to ``environment.dense_check_step``, see :func:`densify_straight`) is free; False when
  the path is not found (Bench-MR's default ``path_collides`` is true). ``None`` without a scenario.
- ``mean_clearance``, ``min_clearance``, ``max_clearance`` (m): statistics of ``environment.clearance`` at
  the (x, y) of every state (``*_clearing_distance``). ``None`` without a scenario, for an empty path, or
  when the environment reports no finite clearance.

Triple rule (Bench-MR's ``MaxCurvatureMetric`` and ``NormalizedCurvatureMetric``): starting at index i,
p1 = path[i]; p2 is the first later state at least 0.3 m from p1 and p3 the first state after p2 at least
0.3 m from p2; the search stops when the path runs out. A triple with p1 = p3 (the path went out and came
back) is skipped. The next triple starts at the state after p3 (the outer loop's ``++i``), so triples never
share a state. κ is the Menger curvature 2·|(p2 − p1) × (p3 − p1)| / (‖p1p2‖‖p2p3‖‖p1p3‖), which is 1/R of
the circumscribed circle; it equals Bench-MR's closed-form centre computation up to rounding, except for
exactly collinear triples along an axis, where Bench-MR's formula gives 0/0: NaN there leaves its maximum
unchanged but turns its normalized curvature into NaN (``null``). benchmr gives such triples κ = 0, as
Bench-MR does for collinear triples in any other direction.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose, as_path, wrap_angles
from benchmr.robots import Robot, point_robot, polygon_robot
from benchmr.scenario import GoalTolerance, Scenario

#: minimum distance (m) between the states of a curvature triple (hard-coded in Bench-MR)
TRIPLE_SPACING = 0.3
#: heading change (rad) above which a vertex counts as a cusp (Bench-MR's ``cusp_angle_threshold``, 60°)
CUSP_ANGLE_THRESHOLD = math.pi / 3


class MetricField(NamedTuple):
    """One key of the dictionary returned by :func:`evaluate`."""

    name: str
    unit: str
    description: str


#: every key :func:`evaluate` returns, in order, with its unit and meaning
METRIC_FIELDS: tuple[MetricField, ...] = (
    MetricField("found", "bool", "the path has at least 2 states"),
    MetricField("path_length", "m", "sum of the distances between the (x, y) of consecutive states"),
    MetricField("max_curvature", "1/m",
                "largest curvature of a circle through a state triple spaced >= 0.3 m (Bench-MR's rule); "
                "null for an empty path"),
    MetricField("normalized_curvature", "1",
                "sum over the same triples of curvature times the triple's two side lengths"),
    MetricField("aol", "rad/m",
                "angle over length: sum of absolute heading changes between consecutive non-zero segments "
                "divided by the path length; null when the path length is 0"),
    MetricField("cusps", "count", "vertices where the heading changes by more than 60 degrees"),
    MetricField("exact", "bool",
                "the last state is within the goal tolerance in position and heading; null without a scenario"),
    MetricField("collision_free", "bool",
                "every pose of the densely re-checked path is free; null without a scenario"),
    MetricField("mean_clearance", "m", "mean distance to the nearest obstacle over the states"),
    MetricField("min_clearance", "m", "smallest distance to the nearest obstacle over the states"),
    MetricField("max_clearance", "m", "largest distance to the nearest obstacle over the states"),
)


def evaluate(states: object, scenario: Scenario | None = None, *,
             dense_states: object | None = None) -> dict[str, object]:
    """The metrics of a path of ``(x m, y m, yaw rad)`` states; keys and units as in :data:`METRIC_FIELDS`.

    Args:
        states: ``(N, 3)`` array-like, the states the metrics are computed on.
        scenario: gives ``exact``, ``collision_free`` and the clearances; without it they are ``None``.
        dense_states: ``(M, 3)`` poses to collision-check instead of densifying ``states`` with straight
            segments (pass the path sampled along its steer function).

    Raises ``ValueError`` for states that are not finite ``[x, y, yaw]`` rows.
    """
    path = _finite_path(states, "states")
    xy = path[:, :2]
    found = len(path) >= 2
    path_length = float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if found else 0.0
    max_curvature, normalized_curvature = curvature_triples(xy)
    heading_changes = _heading_changes(xy)
    result: dict[str, object] = dict.fromkeys(field.name for field in METRIC_FIELDS)
    result.update(
        found=found,
        path_length=path_length,
        max_curvature=None if len(path) == 0 else max_curvature,
        normalized_curvature=normalized_curvature,
        aol=float(np.sum(heading_changes)) / path_length if path_length > 0 else None,
        cusps=int(np.count_nonzero(heading_changes > CUSP_ANGLE_THRESHOLD)),
    )
    if scenario is None:
        return result

    result["exact"] = found and scenario.reaches_goal(path[-1])
    if found:
        if dense_states is None:
            checked = densify_straight(path, scenario.environment.dense_check_step,
                                       rotation_radius=scenario.robot.circumscribed_radius)
        else:
            checked = _finite_path(dense_states, "dense_states")
        result["collision_free"] = bool(np.all(scenario.collision_checker.are_free(checked)))
    else:
        result["collision_free"] = False
    if len(path) > 0:
        clearance = np.asarray(scenario.environment.clearance(np.ascontiguousarray(xy)), dtype=float)
        for key, value in (("mean_clearance", np.mean(clearance)), ("min_clearance", np.min(clearance)),
                           ("max_clearance", np.max(clearance))):
            result[key] = float(value) if math.isfinite(value) else None
    return result


def curvature_triples(xy: np.ndarray, spacing: float = TRIPLE_SPACING) -> tuple[float, float]:
    """Bench-MR's maximum (1/m) and normalized (dimensionless) curvature of ``(N, 2)`` points (m).

    Follows the triple rule of the module docstring; returns ``(0.0, 0.0)`` for fewer than 3 points.
    """
    points = [(float(x), float(y)) for x, y in np.asarray(xy, dtype=float)]
    count = len(points)
    max_curvature = 0.0
    normalized = 0.0
    i = 0
    while i < count - 2:
        x1, y1 = points[i]
        j = i + 1
        while j < count and math.hypot(points[j][0] - x1, points[j][1] - y1) < spacing:
            j += 1
        if j >= count:
            break
        x2, y2 = points[j]
        k = j + 1
        while k < count and math.hypot(points[k][0] - x2, points[k][1] - y2) < spacing:
            k += 1
        if k >= count:
            break
        x3, y3 = points[k]
        i = k + 1
        # p1 = p2 and p2 = p3 cannot occur (both pairs are >= spacing apart); p1 = p3 is a return trip
        if x1 == x3 and y1 == y3:
            continue
        a = math.hypot(x2 - x1, y2 - y1)
        b = math.hypot(x3 - x2, y3 - y2)
        c = math.hypot(x3 - x1, y3 - y1)
        cross = (x2 - x1) * (y3 - y1) - (y2 - y1) * (x3 - x1)
        curvature = 2.0 * abs(cross) / (a * b * c)
        max_curvature = max(max_curvature, curvature)
        normalized += curvature * (a + b)
    return max_curvature, normalized


def _heading_changes(xy: np.ndarray) -> np.ndarray:
    """|wrapped heading change| (rad) at each vertex between consecutive non-zero-length segments."""
    if len(xy) < 2:
        return np.zeros(0)
    moved = np.any(np.diff(xy, axis=0) != 0.0, axis=1)
    distinct = xy[np.concatenate(([True], moved))]
    segments = np.diff(distinct, axis=0)
    headings = np.arctan2(segments[:, 1], segments[:, 0])
    return np.abs(wrap_angles(np.diff(headings)))


def densify_straight(states: object, max_step: float, *, rotation_radius: float = 0.0) -> np.ndarray:
    """Poses on the straight segments between ``states`` with at most ``max_step`` (m) between neighbours.

    Positions are interpolated linearly and headings along the shorter arc. The spacing of a segment counts
    its length plus ``rotation_radius`` (m) × its heading change (rad), so a footprint vertex that far from
    the pose's origin also moves at most ``max_step``. Every input state is kept.
    """
    if not (math.isfinite(max_step) and max_step > 0):
        raise ValueError(f"densify_straight: max_step must be a positive number of metres, got {max_step}")
    path = as_path(states)
    if len(path) < 2:
        return path.copy()
    deltas = np.diff(path[:, :2], axis=0)
    turns = wrap_angles(np.diff(path[:, 2]))
    sweeps = np.hypot(deltas[:, 0], deltas[:, 1]) + rotation_radius * np.abs(turns)
    counts = np.maximum(1, np.ceil(sweeps / max_step)).astype(np.int64)
    segment = np.repeat(np.arange(len(counts)), counts)
    offsets = np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)
    fractions = offsets / counts[segment]
    dense = np.empty((len(segment) + 1, 3))
    dense[:-1, :2] = path[segment, :2] + fractions[:, None] * deltas[segment]
    dense[:-1, 2] = wrap_angles(path[segment, 2] + fractions * turns[segment])
    dense[-1] = path[-1]
    return dense


def _finite_path(states: object, label: str) -> np.ndarray:
    try:
        path = as_path(states)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{label}: {error}") from error
    if not np.all(np.isfinite(path)):
        raise ValueError(f"{label}: every state must hold finite numbers [x, y, yaw]")
    return path


# ---------------------------------------------------------------------------------------------------------
# the benchmr-metrics command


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
            "With a grid the clearance and collision_free are reported too (and exact if a goal is given)."
        ),
    )
    parser.add_argument("file", type=Path, help="the JSON file holding the path (units: metres, radians)")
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
    return metrics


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
