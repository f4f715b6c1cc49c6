"""Grid-search planners: ``astar`` (8-connected, no corner cutting, octile heuristic) and ``thetastar``
(any-angle Theta*, line of sight with the robot's collision model), benchmr's own compiled code
(:mod:`benchmr.search.anyangle`).

They search the environment's conservative raster (:mod:`benchmr.search.raster`; a grid environment's own
cells, or a polygon world rasterised at ``cell_size``) and ignore the run's steer function: the path is a
:class:`~benchmr.core.path.Trajectory` of straight segments through cell centres, from the exact start to the
exact goal, with headings along the direction of travel (a turn in place at each vertex, at the start and at the
goal), so that every metric applies. A footprint robot is checked as its circumscribed disc, so that every
heading and every turn in place is free (conservative). With a point robot on a Moving AI map, A*'s length is
the scenario file's optimal length.

Counts: ``nodes`` are expansions, ``collision_checks`` segment and vertex tests on the raster; ``collision_time``
the time in those tests, measured with the time-stamp counter inside the compiled search
(:mod:`benchmr.planners.cycles`) and with ``time.perf_counter`` for the start's and goal's tests (the raster's
preparation is not part of it). No steer function is called (``steer_calls`` and ``steer_time`` are null).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from benchmr.core.path import Trajectory
from benchmr.environments.grid import GridEnvironment
from benchmr.lattice.warm import NATIVE_SEARCH, warm_problem
from benchmr.planners import cycles
from benchmr.planners.base import Planner, PlanResult, Problem
from benchmr.planners.lattice import objective_refusal
from benchmr.search.anyangle import grid_search, segment_free
from benchmr.search.raster import anchored_raster


class GridSearchPlanner(Planner):
    """A* or Theta* on the environment's raster (see the module docstring).

    Args:
        name: the public name.
        any_angle: Theta* (True) or A* (False).
        cell_size: raster cell (m); ``null``: a grid environment's own cells, a polygon world's resolution.
    """

    backend = NATIVE_SEARCH

    def __init__(self, name: str = "astar", any_angle: bool = False, cell_size: float | None = None) -> None:
        self.name = name
        if cell_size is not None and not (isinstance(cell_size, int | float) and cell_size > 0
                                          and math.isfinite(cell_size)):
            raise ValueError(f"planner {name}: cell_size must be a number > 0 (m) or null, got {cell_size!r}")
        self.any_angle = bool(any_angle)
        self.cell_size = None if cell_size is None else float(cell_size)

    def parameters(self) -> dict[str, Any]:
        return {"any_angle": self.any_angle, "cell_size": self.cell_size}

    def solve(self, problem: Problem) -> PlanResult:
        refused = objective_refusal(self, problem, "the path length on its raster")
        if refused is not None:
            return refused
        rate = cycles.calibrate()  # once per process (the parent's rate is inherited)
        started = time.perf_counter()
        scenario = problem.scenario
        environment = scenario.environment
        cell = self.cell_size or environment.resolution
        bounds = environment.bounds
        if isinstance(environment, GridEnvironment) and self.cell_size is None:
            cell = environment.cell_size
        raster = anchored_raster(environment, bounds.x_min + cell / 2, bounds.y_min + cell / 2, cell)
        free = np.ascontiguousarray(~raster.blocked, dtype=np.uint8)
        radius = scenario.robot.circumscribed_radius / cell
        ny, nx = raster.shape
        start = np.array([(scenario.start.x - raster.origin_x) / cell, (scenario.start.y - raster.origin_y) / cell])
        goal = np.array([(scenario.goal.x - raster.origin_x) / cell, (scenario.goal.y - raster.origin_y) / cell])
        counters = np.zeros(3, dtype=np.int64)  # [expansions, checks, ticks in the compiled checks]
        ends = []
        ends_time = 0.0
        for label, point in (("start", start), ("goal", goal)):
            column, row = (int(v) for v in np.clip(np.round(point), 0, [nx - 1, ny - 1]))
            counters[1] += 2
            began = time.perf_counter()
            ok = (segment_free(free, point[0], point[1], point[0], point[1], radius)
                  and segment_free(free, point[0], point[1], float(column), float(row), radius))
            ends_time += time.perf_counter() - began
            if not ok:
                return PlanResult(status="failed", planning_time_s=time.perf_counter() - started, nodes=0,
                                  collision_checks=int(counters[1]), collision_time_s=ends_time,
                                  parameters=self.parameters(),
                                  message=f"the robot's circumscribed disc (radius {radius * cell:.2f} m: grid "
                                          f"planners check a footprint as that disc) at the {label} or on its way "
                                          f"to its cell's centre meets a blocked cell of the {cell:g} m raster")
            ends.append(row * nx + column)
        g, parent = grid_search(free, ends[0], ends[1], radius, self.any_angle, counters)
        nodes, checks = int(counters[0]), int(counters[1])
        collision_time = ends_time + float(counters[2]) / rate
        if not math.isfinite(g[ends[1]]):
            return PlanResult(status="failed", planning_time_s=time.perf_counter() - started, nodes=nodes,
                              collision_checks=checks, collision_time_s=collision_time, message="no path on the raster",
                              parameters=self.parameters())
        chain = [ends[1]]
        while chain[-1] != ends[0]:
            chain.append(int(parent[chain[-1]]))
        chain.reverse()
        flat = np.array(chain)
        centres = np.stack([raster.origin_x + (flat % nx) * cell, raster.origin_y + (flat // nx) * cell], axis=1)
        points = np.vstack([[scenario.start.x, scenario.start.y], centres, [scenario.goal.x, scenario.goal.y]])
        poses = travel_poses(points, scenario.start.yaw, scenario.goal.yaw)
        elapsed = time.perf_counter() - started
        return PlanResult(status="exact" if scenario.reaches_goal(poses[-1]) else "approximate",
                          path=Trajectory(poses), planning_time_s=elapsed, nodes=nodes, collision_checks=checks,
                          collision_time_s=collision_time,
                          cost=float(problem.objective.path_cost(poses)), progress=[],
                          message=f"raster length {g[ends[1]] * cell:.3f} m between the cell centres",
                          parameters=self.parameters())


def travel_poses(points: np.ndarray, start_yaw: float, goal_yaw: float) -> np.ndarray:
    """Poses along the polyline ``points`` (m) with the heading of travel on each segment: at every vertex the
    arriving and the leaving heading (a turn in place), starting at ``start_yaw`` and ending at ``goal_yaw``."""
    keep = np.concatenate([[True], np.hypot(*np.diff(points, axis=0).T) > 1e-12])
    points = points[keep]
    headings = np.arctan2(np.diff(points[:, 1]), np.diff(points[:, 0]))
    rows = [[*points[0], start_yaw]]
    for k, heading in enumerate(headings):
        rows.append([*points[k], heading])
        rows.append([*points[k + 1], heading])
    rows.append([*points[-1], goal_yaw])
    poses = np.array(rows, dtype=float)
    same = np.concatenate([[False], np.all(np.abs(np.diff(poses, axis=0)) < 1e-12, axis=1)])
    return poses[~same]


def _warm_up() -> None:
    """Run A* and Theta* once on :func:`~benchmr.lattice.warm.warm_problem` (loads their compiled search)."""
    problem = warm_problem()
    for planner in (GridSearchPlanner(), GridSearchPlanner(any_angle=True)):
        planner.solve(problem)


NATIVE_SEARCH.serves(_warm_up)
