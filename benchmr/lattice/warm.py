"""Load (or compile) every compiled search of the lattice and grid planners once per process, on a tiny map."""

from __future__ import annotations

import math

import numpy as np

_WARM = False


def warm_up() -> None:
    """Run every lattice and grid planner once on an empty 6 m × 6 m grid (a no-op after the first call)."""
    global _WARM
    if _WARM:
        return
    from benchmr.core.problem import Problem
    from benchmr.environments.grid import GridEnvironment
    from benchmr.lattice.lattice import Lattice
    from benchmr.objectives.path_length import PathLength
    from benchmr.planners.grid import GridSearchPlanner
    from benchmr.planners.lattice import ADStar, ANAStar, ARAStar, MHAStar
    from benchmr.robots import point_robot
    from benchmr.scenario import GoalTolerance, Pose, Scenario
    from benchmr.search.lattice import dijkstra_lattice
    from benchmr.steering.linear import LinearSteer

    grid = GridEnvironment(np.zeros((6, 6), dtype=bool), cell_size=1.0, name="warm-up")
    scenario = Scenario(grid, point_robot(), Pose(1.5, 1.5, 0.0), Pose(4.5, 4.5, math.pi / 2), GoalTolerance())
    problem = Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 1.0, 0.1, 0)
    for planner in (ARAStar(primitives="unicycle_0.25.mprim"), ADStar(), ANAStar(), MHAStar(),
                    GridSearchPlanner(), GridSearchPlanner(any_angle=True)):
        planner.solve(problem)
    lattice = Lattice(ARAStar().primitive_set, scenario)
    a = lattice.arrays
    dijkstra_lattice(a.free, 0, a.dx, a.dy, a.end_heading, a.cost, a.swept_start, a.swept, a.by_start,
                     a.by_start_ids)
    _WARM = True
