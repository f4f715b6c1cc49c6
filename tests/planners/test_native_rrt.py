"""benchmr's compiled RRT and RRT*: exact nearest neighbours by the steer distance, valid collision-free paths
with each steer function, a best cost that never gets worse, and counters that add up."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from limits import OVERRUN_S, UNREACHED_LIMIT_S

from benchmr.check import trivial_scenario
from benchmr.core.problem import Problem
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.objectives.path_length import PathLength
from benchmr.planners.native_rrt import NativeRRT, NativeRRTStar, specialized_core
from benchmr.robots import point_robot, polygon_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import CompiledSteer
from benchmr.steering.cc_dubins import CCDubinsSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.hc_reeds_shepp import HCReedsSheppSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.posq import PosqSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def _problem(steer: CompiledSteer, time_limit: float = 0.5, seed: int = 0, robot: object = None) -> Problem:
    scenario = trivial_scenario(robot)  # type: ignore[arg-type]
    return Problem(scenario, steer, scenario.collision_checker, PathLength(), time_limit, 0.1, seed)


def _check_path(result: object, problem: Problem) -> None:
    waypoints = result.waypoints  # type: ignore[attr-defined]
    scenario = problem.scenario
    assert result.status == "exact"  # type: ignore[attr-defined]
    assert np.array_equal(waypoints[0], np.asarray(scenario.start, dtype=float))
    assert scenario.reaches_goal(waypoints[-1])
    dense = problem.steer.densify(waypoints, 0.05, problem.rotation_radius)
    assert np.all(scenario.collision_checker.are_free(dense))
    length = sum(problem.steer.distance(a, b) for a, b in itertools.pairwise(waypoints))
    assert result.cost == pytest.approx(length, rel=1e-9)  # type: ignore[attr-defined]


@pytest.mark.parametrize("steer", [LinearSteer(), ReedsSheppSteer(4.0), CCReedsSheppSteer(kappa=0.25)],
                         ids=["linear", "reeds_shepp", "cc_reeds_shepp"])
def test_k_nearest_is_exact_by_the_steer_distance(steer: CompiledSteer) -> None:
    scenario = trivial_scenario()
    kernel = steer.kernel()
    core = specialized_core(kernel, scenario.collision_checker.kernel())
    metric = steer.nearest_metric
    radius = float(metric.turning_radius or 0.0) if metric.kind in ("dubins", "reeds_shepp") else 0.0
    bound = 0 if metric.exact or radius == 0.0 else 2
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 20, (400, 2)), rng.uniform(-math.pi, math.pi, 400)])
    counters = np.zeros(9, dtype=np.int64)
    for _ in range(30):
        query = np.r_[rng.uniform(0, 20, 2), rng.uniform(-math.pi, math.pi)]
        found, dists = core.k_nearest(poses, len(poses), query, 7, kernel.params, radius, steer.heading_weight,
                                      bound, np.array([radius]), counters)
        brute = np.array([steer.distance(p, query) for p in poses])
        assert np.allclose(dists, np.sort(brute)[:7], rtol=1e-12)
        assert np.allclose(brute[found], dists, rtol=1e-12)
    assert counters[2] < 30 * len(poses)  # the lower bound spared steer calls


def test_native_rrt_finds_a_valid_path_and_counts_its_effort() -> None:
    problem = _problem(ReedsSheppSteer(4.0))
    result = NativeRRT().solve(problem)
    _check_path(result, problem)
    assert result.collision_checks > 0 and result.steer_calls > 0 and result.nodes >= 2
    assert 0 < result.steer_time_s + result.collision_time_s <= result.planning_time_s
    assert result.parameters["range"] == pytest.approx(0.2 * math.hypot(20, 20))
    assert result.progress == []


def _walled_problem(steer: CompiledSteer, time_limit: float) -> Problem:
    """A 30 m square with a wall across most of its middle: the goal is behind it."""
    occupied = np.zeros((30, 30), dtype=bool)
    occupied[:20, 14:16] = True
    grid = GridEnvironment(occupied, cell_size=1.0, start=[5.0, 5.0, 0.0], goal=[25.0, 5.0, 0.0], name="walled")
    scenario = Scenario(grid, point_robot(), Pose(5.0, 5.0, 0.0), Pose(25.0, 5.0, 0.0), GoalTolerance(0.1, 0.1))
    return Problem(scenario, steer, scenario.collision_checker, PathLength(), time_limit, 0.1, 0)


def test_native_rrt_star_never_makes_its_best_cost_worse_and_improves() -> None:
    problem = _walled_problem(ReedsSheppSteer(4.0), time_limit=1.0)
    result = NativeRRTStar().solve(problem)
    _check_path(result, problem)
    costs = [cost for _, cost in result.progress]
    times = [t for t, _ in result.progress]
    assert len(costs) >= 2 and costs[-1] < costs[0]
    assert all(later <= earlier for earlier, later in itertools.pairwise(costs))
    assert all(later >= earlier for earlier, later in itertools.pairwise(times))
    assert result.cost == pytest.approx(costs[-1])
    assert result.planning_time_s <= 1.0 + OVERRUN_S


def test_the_same_seed_gives_the_same_tree() -> None:
    first = NativeRRT().solve(_problem(ReedsSheppSteer(4.0), seed=5))
    second = NativeRRT().solve(_problem(ReedsSheppSteer(4.0), seed=5))
    assert np.array_equal(first.waypoints, second.waypoints) and first.nodes == second.nodes


def test_a_cost_threshold_stops_rrt_star() -> None:
    problem = _problem(ReedsSheppSteer(4.0), time_limit=UNREACHED_LIMIT_S)
    problem.objective = PathLength(cost_threshold=1000.0)
    result = NativeRRTStar().solve(problem)
    assert result.status == "exact" and result.planning_time_s < UNREACHED_LIMIT_S / 4


def test_bad_parameters_name_the_key() -> None:
    with pytest.raises(ValueError, match="goal_bias"):
        NativeRRT(goal_bias=1.5)
    with pytest.raises(ValueError, match="rewire_factor"):
        NativeRRTStar(rewire_factor=0.5)
    with pytest.raises(ValueError, match="max_nodes"):
        NativeRRT(max_nodes=1)


@pytest.mark.slow
@pytest.mark.parametrize("steer", [CCDubinsSteer(kappa=0.25), CCReedsSheppSteer(kappa=0.25),
                                   HCReedsSheppSteer(kappa=0.25), PosqSteer(), LinearSteer()],
                         ids=["cc_dubins", "cc_reeds_shepp", "hc_reeds_shepp", "posq", "linear"])
@pytest.mark.parametrize("planner", [NativeRRT(), NativeRRTStar()], ids=["native_rrt", "native_rrt_star"])
def test_every_steer_function_plans_collision_free_paths_with_the_car(steer: CompiledSteer, planner: NativeRRT) -> None:
    robot = polygon_robot("box", footprint=[[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]], turning_radius=4.0)
    grid = GridEnvironment(np.zeros((40, 40), dtype=bool), cell_size=1.0, start=[8.0, 8.0, 0.0],
                           goal=[30.0, 28.0, math.pi / 2], name="open")
    scenario = Scenario(grid, robot, Pose(8.0, 8.0, 0.0), Pose(30.0, 28.0, math.pi / 2), GoalTolerance(0.1, 0.1))
    problem = Problem(scenario, steer, scenario.collision_checker, PathLength(), 2.0, 0.1, 0)
    _check_path(planner.solve(problem), problem)
