"""Path metrics as Bench-MR defines them (``PathEvaluation::evaluate``): the formulas.

:func:`evaluate` computes the metrics on exactly the states it is given (Bench-MR evaluates the planner's
path interpolated to 500 states; that resampling is the caller's job). Every call returns the same keys, the
metrics of :mod:`benchmr.metrics.definitions` whose source is ``"path"``, in the table's order; a metric that
does not apply is ``None`` (JSON ``null``), and no value is ever NaN or infinite.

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
- ``collision_free`` (bool): no point of the robot at any pose along the path touches an obstacle or leaves
  the bounds, a guarantee rather than a sample: every pose of ``dense_states`` (or, if not given, of the states;
  either way densified with straight segments so that no point of the robot moves more than
  ``environment.dense_check_step`` between neighbours, see :func:`densify_straight`) is free with the
  footprint inflated by :func:`collision_margin` (half that step, which covers every pose between the tested
  ones; :mod:`benchmr.collision.base`). False when the path is not found (Bench-MR's default ``path_collides``
  is true). ``None`` without a scenario.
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

import math
from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from benchmr.collision.base import sweep_margin
from benchmr.geometry import as_path, wrap_angles
from benchmr.metrics.definitions import names

if TYPE_CHECKING:
    from benchmr.scenario import Scenario

#: minimum distance (m) between the states of a curvature triple (hard-coded in Bench-MR)
TRIPLE_SPACING = 0.3
#: heading change (rad) above which a vertex counts as a cusp (Bench-MR's ``cusp_angle_threshold``, 60°)
CUSP_ANGLE_THRESHOLD = math.pi / 3


def path_metric_names() -> tuple[str, ...]:
    """The keys :func:`evaluate` returns, in order: the metrics whose source is ``"path"``."""
    return names(source="path")


def evaluate(states: object, scenario: Scenario | None = None, *,
             dense_states: object | None = None) -> dict[str, object]:
    """The metrics of a path of ``(x m, y m, yaw rad)`` states; keys as :func:`path_metric_names`, units as in
    :data:`benchmr.metrics.definitions.METRICS`.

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
    result: dict[str, object] = dict.fromkeys(path_metric_names())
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
        step = scenario.environment.dense_check_step
        given = path if dense_states is None else _finite_path(dense_states, "dense_states")
        # a no-op on curves sampled at the step (their chords are shorter than their arcs); elsewhere, straight
        checked = densify_straight(given, step, rotation_radius=scenario.robot.circumscribed_radius)
        free = scenario.collision_checker.are_free(checked, margin=collision_margin(scenario))
        result["collision_free"] = bool(np.all(free))
    else:
        result["collision_free"] = False
    if len(path) > 0:
        clearance = np.asarray(scenario.environment.clearance(np.ascontiguousarray(xy)), dtype=float)
        for key, value in (("mean_clearance", np.mean(clearance)), ("min_clearance", np.min(clearance)),
                           ("max_clearance", np.max(clearance))):
            result[key] = float(value) if math.isfinite(value) else None
    return result


def collision_margin(scenario: Scenario) -> float:
    """The margin (m) of the ``collision_free`` re-check: half the environment's dense re-check step."""
    return sweep_margin(scenario.environment.dense_check_step)


def curvature_triples(xy: np.ndarray, spacing: float = TRIPLE_SPACING) -> tuple[float, float]:
    """Bench-MR's maximum (1/m) and normalized (dimensionless) curvature of ``(N, 2)`` points (m).

    Follows the triple rule of the module docstring; returns ``(0.0, 0.0)`` for fewer than 3 points.
    """
    points = np.ascontiguousarray(np.asarray(xy, dtype=float).reshape(-1, 2))
    max_curvature, normalized = _curvature_triples(points, float(spacing))
    return float(max_curvature), float(normalized)


@njit(cache=True)
def _curvature_triples(points: np.ndarray, spacing: float) -> tuple[float, float]:  # pragma: no cover - compiled
    count = points.shape[0]
    max_curvature = 0.0
    normalized = 0.0
    i = 0
    while i < count - 2:
        x1, y1 = points[i, 0], points[i, 1]
        j = i + 1
        while j < count and math.hypot(points[j, 0] - x1, points[j, 1] - y1) < spacing:
            j += 1
        if j >= count:
            break
        x2, y2 = points[j, 0], points[j, 1]
        k = j + 1
        while k < count and math.hypot(points[k, 0] - x2, points[k, 1] - y2) < spacing:
            k += 1
        if k >= count:
            break
        x3, y3 = points[k, 0], points[k, 1]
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
