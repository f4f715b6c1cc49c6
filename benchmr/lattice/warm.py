"""The backend of the lattice and grid planners: their compiled searches are loaded (or compiled) once per process
in the parent, on a tiny map, before a run's child forks.

Each planner module registers its own warm-up (:meth:`~benchmr.backends.base.WarmedBackend.serves`) on
:func:`warm_problem`; this module imports no planner (imports go one way: planners -> here).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from benchmr.backends.base import WarmedBackend

if TYPE_CHECKING:
    from benchmr.core.problem import Problem


def warm_problem() -> Problem:
    """A point robot on an empty 6 m × 6 m grid of 1 m cells, from (1.5, 1.5, 0) to (4.5, 4.5, π/2)."""
    from benchmr.core.problem import Problem
    from benchmr.environments.grid import GridEnvironment
    from benchmr.objectives.path_length import PathLength
    from benchmr.robots import point_robot
    from benchmr.scenario import GoalTolerance, Pose, Scenario
    from benchmr.steering.linear import LinearSteer

    grid = GridEnvironment(np.zeros((6, 6), dtype=bool), cell_size=1.0, name="warm-up")
    scenario = Scenario(grid, point_robot(), Pose(1.5, 1.5, 0.0), Pose(4.5, 4.5, math.pi / 2), GoalTolerance())
    return Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 1.0, 0.1, 0)


def warm_up_shared() -> None:
    """Calibrate the compiled clock (children inherit its rate) and load the lattice Dijkstra (heuristic)."""
    from benchmr.lattice.lattice import Lattice
    from benchmr.lattice.primitives import load_primitives
    from benchmr.planners import cycles
    from benchmr.search.lattice import dijkstra_lattice

    global _WARM
    cycles.calibrate()
    if _WARM:
        return
    lattice = Lattice(load_primitives("unicycle_0.25.mprim"), warm_problem().scenario)
    a = lattice.arrays
    dijkstra_lattice(a.free, 0, a.dx, a.dy, a.end_heading, a.cost, a.swept_start, a.swept, a.by_start,
                     a.by_start_ids)
    _WARM = True


_WARM = False

#: the backend of the lattice and grid planners
NATIVE_SEARCH = WarmedBackend(warm_up_shared)
