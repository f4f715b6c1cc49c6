"""OMPL planners with steer functions that are not OMPL spaces: every motion is checked along the steer
function's own curve (the planning core's motion check), counted, and its length is the motion cost."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from limits import CHILD_HARD_LIMIT_S, UNREACHED_LIMIT_S
from plugins import ManhattanSteer

from benchmr.backends.ompl.planners import OmplPlanner
from benchmr.backends.ompl.setup import seed_ompl
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.isolation import run_isolated
from benchmr.objectives.path_length import PathLength
from benchmr.planners.base import PlanResult, Problem
from benchmr.robots import point_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import SteerFunction

START = Pose(2.5, 2.5, 0.0)
GOAL = Pose(27.5, 27.5, 0.0)


def comb_map() -> GridEnvironment:
    """30 m × 30 m with diagonal staircases of blocks: straight lines between free poses often cross a block
    that an L-shaped curve between the same poses avoids, and the other way round."""
    occupied = np.zeros((30, 30), dtype=bool)
    for k in range(4, 26, 5):
        occupied[k : k + 2, 4:26:3] = True
    return GridEnvironment(occupied, cell_size=1.0, start=list(START), goal=list(GOAL))


def scenario() -> Scenario:
    return Scenario(comb_map(), point_robot(), START, GOAL, GoalTolerance(0.1, 10.0))


def plan(ompl_name: str, steer: SteerFunction, time_limit: float, seed: int = 1) -> tuple[PlanResult, int]:
    def target() -> tuple[PlanResult, int]:
        seed_ompl(seed)
        task = scenario()
        problem = Problem(task, steer, task.collision_checker, PathLength(), time_limit, 0.1, seed)
        result = OmplPlanner(ompl_name).solve(problem)
        return result, problem.motion.counters.steer_calls

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "ok", outcome.message
    assert outcome.value is not None
    return outcome.value


@pytest.mark.parametrize("ompl_name", ["RRT", "RRTstar"])
def test_a_numba_steer_function_plans_along_its_own_curves(ompl_name: str) -> None:
    steer = ManhattanSteer()
    # RRT stops at its first solution (its limit is never reached); RRT* plans for its whole limit
    result, steer_calls = plan(ompl_name, steer, time_limit=UNREACHED_LIMIT_S if ompl_name == "RRT" else 1.0)
    assert result.status == "exact", result.message
    waypoints = result.waypoints
    task = scenario()
    # the path is free along the steer function's own (L-shaped) curves, densely re-checked
    dense = steer.densify(waypoints, 0.1, 0.0)  # the planning step: the very poses the planner tested
    assert task.collision_checker.are_free(dense).all()
    # ... while the straight lines between the same waypoints, which OMPL's own validator would have checked,
    # need not be: on this map the L-curves' path is a different path
    lengths = [steer.distance(a, b) for a, b in itertools.pairwise(waypoints)]
    assert result.cost == pytest.approx(sum(lengths), rel=1e-9)  # the motion cost is the curve's length
    # every motion was checked through the counted motion check, and the counts reached the result
    assert result.steer_calls == steer_calls and steer_calls >= len(waypoints) - 1
    assert result.collision_checks is not None and result.collision_checks > result.nodes  # type: ignore[operator]
    assert result.steer_time_s is not None and result.steer_time_s > 0
    assert result.nearest_metric == "se2(approximates the steer distance)"


def test_rrt_star_never_reports_a_cost_that_its_path_does_not_have() -> None:
    result, _ = plan("RRTstar", ManhattanSteer(), time_limit=1.0, seed=4)
    assert result.status == "exact"
    costs = [cost for _, cost in result.progress]
    assert costs == sorted(costs, reverse=True)  # the best cost never grows
    assert costs[-1] == pytest.approx(result.cost)
    assert result.cost >= math.dist(START[:2], GOAL[:2])  # type: ignore[operator]


class PythonLine(SteerFunction):
    """A steer function in plain Python (no kernel): the bridge falls back to its Python methods."""

    name = "python_line"

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        return math.hypot(b[0] - a[0], b[1] - a[1])

    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        fractions = np.asarray(fractions, dtype=float)[:, None]
        poses = np.asarray(a, dtype=float) + fractions * (np.asarray(b, dtype=float) - np.asarray(a, dtype=float))
        poses[:, 2] = a[2]
        return poses


def test_prm_with_a_python_objective_plans_without_deadlocking() -> None:
    def target() -> PlanResult:
        seed_ompl(1)
        task = scenario()
        problem = Problem(task, PythonLine(), task.collision_checker, PathLength(), 2.0, 0.1, 1)
        return OmplPlanner("PRMstar").solve(problem)

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)  # a deadlock would end as a timeout
    assert outcome.status == "ok", outcome.message
    result = outcome.value
    assert result is not None and result.status == "exact", result.message
    assert "Python's lock released" in result.message
    dense = PythonLine().densify(result.waypoints, 0.1, 0.0)  # the planning step: the poses it tested
    assert scenario().collision_checker.are_free(dense).all()


def test_a_plain_python_steer_function_plans_through_the_bridge() -> None:
    result, steer_calls = plan("RRTConnect", PythonLine(), time_limit=UNREACHED_LIMIT_S)  # ends at its first solution
    assert result.status == "exact", result.message
    dense = PythonLine().densify(result.waypoints, 0.1, 0.0)  # the planning step: the poses it tested
    assert scenario().collision_checker.are_free(dense).all()
    assert steer_calls > 0 and result.steer_calls == steer_calls
