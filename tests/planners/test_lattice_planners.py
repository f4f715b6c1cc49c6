"""Lattice planners: ARA* at ε = 1 is optimal (equals Dijkstra), ARA* improves monotonically within its bounds,
AD*, ANA* and MHA* give valid paths within their bounds, and every path re-checks collision free."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from lattice.scenarios import problem_of, small_scenario

from benchmr.environments.polygon import PolygonEnvironment
from benchmr.lattice.lattice import Lattice
from benchmr.planners.lattice import ADStar, ANAStar, ARAStar, LatticePlanner, MHAStar
from benchmr.robots import Robot, point_robot
from benchmr.scenario import GoalTolerance, Pose, Scenario
from benchmr.search.lattice import dijkstra_lattice
from benchmr.steering.linear import LinearSteer

SEEDS = [0, 1, 2, 3]
BOX = Robot("box", footprint=np.array([[-0.3, -0.2], [0.4, -0.2], [0.4, 0.2], [-0.3, 0.2]]))


def optimal_cost(planner: LatticePlanner, scenario: Scenario) -> float:
    lattice = Lattice(planner.primitive_set, scenario)
    a = lattice.arrays
    start = lattice.nearest_state(scenario.start.x, scenario.start.y, scenario.start.yaw)
    g = dijkstra_lattice(a.free, start, a.dx, a.dy, a.end_heading, a.cost, a.swept_start, a.swept, a.by_start,
                         a.by_start_ids)
    return float(g[lattice.goal_states(None, None, None)].min())


def assert_valid(result, scenario: Scenario) -> None:
    poses = result.path.poses
    assert result.status == "exact"
    assert poses[0] == pytest.approx(np.asarray(scenario.start, dtype=float))
    assert scenario.reaches_goal(poses[-1])
    assert np.all(np.abs(poses[:, 2]) <= math.pi + 1e-12)
    dense = result.path.densify(LinearSteer(), 0.02, scenario.robot.circumscribed_radius)
    assert scenario.collision_checker.are_free(dense).all()
    assert isinstance(result.nodes, int) and result.nodes > 0
    assert isinstance(result.collision_checks, int) and result.collision_checks > 0
    costs = [c for _, c in result.progress]
    assert all(b <= a for a, b in itertools.pairwise(costs))
    assert result.cost == pytest.approx(costs[-1])


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("heuristic", ["euclidean", "dijkstra"])
def test_arastar_at_epsilon_one_equals_dijkstras_optimal_lattice_cost(seed: int, heuristic: str) -> None:
    scenario = small_scenario(seed)
    planner = ARAStar(initial_epsilon=1.0, heuristic=heuristic)
    optimum = optimal_cost(planner, scenario)
    result = planner.solve(problem_of(scenario))
    if not math.isfinite(optimum):
        assert result.status == "failed"
        return
    assert_valid(result, scenario)
    assert planner.solutions[-1][1] == pytest.approx(optimum, abs=1e-6)


@pytest.mark.parametrize("seed", SEEDS)
def test_arastar_improves_monotonically_within_epsilon_of_the_optimum(seed: int) -> None:
    scenario = small_scenario(seed)
    planner = ARAStar()
    optimum = optimal_cost(planner, scenario)
    result = planner.solve(problem_of(scenario))
    if not math.isfinite(optimum):
        pytest.skip("no lattice path on this map")
    assert_valid(result, scenario)
    costs = [c for _, c, _ in planner.solutions]
    epsilons = [e for _, _, e in planner.solutions]
    times = [t for t, _, _ in planner.solutions]
    assert all(b < a for a, b in itertools.pairwise(costs))
    assert all(b < a for a, b in itertools.pairwise(epsilons)) and epsilons[0] == 3.0
    assert times == sorted(times)
    for cost, eps in zip(costs, epsilons, strict=True):
        assert optimum - 1e-6 <= cost <= eps * optimum + 1e-6
    assert costs[-1] == pytest.approx(optimum) and "ε = 1" in result.message


@pytest.mark.parametrize("seed", SEEDS)
def test_adstar_searching_backward_reaches_the_same_optimum(seed: int) -> None:
    scenario = small_scenario(seed)
    planner = ADStar()
    optimum = optimal_cost(planner, scenario)
    result = planner.solve(problem_of(scenario))
    if not math.isfinite(optimum):
        pytest.skip("no lattice path on this map")
    assert_valid(result, scenario)
    costs = [c for _, c, _ in planner.solutions]
    assert costs[-1] == pytest.approx(optimum)
    assert all(optimum - 1e-6 <= c <= e * optimum + 1e-6 for _, c, e in planner.solutions)


@pytest.mark.parametrize("seed", SEEDS)
def test_anastar_improves_to_the_optimum(seed: int) -> None:
    scenario = small_scenario(seed)
    planner = ANAStar()
    optimum = optimal_cost(planner, scenario)
    result = planner.solve(problem_of(scenario))
    if not math.isfinite(optimum):
        pytest.skip("no lattice path on this map")
    assert_valid(result, scenario)
    costs = [c for _, c, _ in planner.solutions]
    assert all(b < a for a, b in itertools.pairwise(costs))
    assert costs[-1] == pytest.approx(optimum)
    assert "open list exhausted" in result.message


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize(("w1", "w2"), [(1.0, 1.0), (2.0, 1.5), (3.0, 2.0)])
def test_mhastar_respects_its_suboptimality_bound(seed: int, w1: float, w2: float) -> None:
    scenario = small_scenario(seed)
    planner = MHAStar(w1=w1, w2=w2)
    optimum = optimal_cost(planner, scenario)
    result = planner.solve(problem_of(scenario))
    if not math.isfinite(optimum):
        pytest.skip("no lattice path on this map")
    assert_valid(result, scenario)
    cost = planner.solutions[-1][1]
    assert optimum - 1e-6 <= cost <= w1 * w2 * optimum + 1e-6
    if w1 * w2 == 1.0:
        assert cost == pytest.approx(optimum)


@pytest.mark.parametrize("planner", [ARAStar(), ADStar(), ANAStar(), MHAStar()], ids=lambda p: p.name)
def test_footprint_paths_in_a_polygon_world_recheck_collision_free(planner: LatticePlanner) -> None:
    world = PolygonEnvironment([[[3, 0], [4, 0], [4, 4], [3, 4]], [[6, 3], [7, 3], [7, 8], [6, 8]]],
                               bounds=[0, 0, 9, 8])
    scenario = Scenario(world, BOX, Pose(1.0, 1.0, math.pi / 2), Pose(8.0, 1.0, -math.pi / 2), GoalTolerance())
    result = planner.solve(problem_of(scenario, time_limit=10.0))
    assert_valid(result, scenario)


def test_an_unreachable_goal_fails_cleanly() -> None:
    occupied = np.zeros((8, 8), dtype=bool)
    occupied[:, 4] = True
    from benchmr.environments.grid import GridEnvironment

    scenario = Scenario(GridEnvironment(occupied), point_robot(), Pose(1.5, 1.5, 0.0), Pose(6.5, 1.5, 0.0),
                        GoalTolerance())
    result = ARAStar().solve(problem_of(scenario))
    assert result.status == "failed" and "no path" in result.message
    assert result.nodes is not None and result.nodes > 0


def test_a_goal_between_lattice_points_gives_an_approximate_path() -> None:
    scenario = small_scenario(0)
    off = Scenario(scenario.environment, point_robot(), scenario.start, Pose(10.6, 10.4, math.pi / 2),
                   GoalTolerance(0.1, 0.1))
    result = ARAStar().solve(problem_of(off))
    assert result.status == "approximate"
    assert result.path.poses[-1][:2] == pytest.approx([10.5, 10.5])


def test_a_start_heading_between_lattice_headings_turns_in_place_first() -> None:
    scenario = small_scenario(0)
    turned = Scenario(scenario.environment, point_robot(), Pose(1.5, 1.5, 0.1), scenario.goal, GoalTolerance())
    result = ARAStar().solve(problem_of(turned))
    assert result.path.poses[0] == pytest.approx([1.5, 1.5, 0.1])
    assert result.path.poses[1] == pytest.approx([1.5, 1.5, 0.0])


def test_bad_parameters_fail_with_the_key() -> None:
    with pytest.raises(ValueError, match="heuristic must be one of"):
        ARAStar(heuristic="manhattan")
    with pytest.raises(ValueError, match="initial_epsilon"):
        ARAStar(initial_epsilon=0.5)
    with pytest.raises(ValueError, match="w2"):
        MHAStar(w2=0.5)


def test_objectives_other_than_path_length_are_refused_with_their_name() -> None:
    from benchmr.core.problem import Problem
    from benchmr.objectives.clearance import MaxMinClearance
    from benchmr.planners.grid import GridSearchPlanner

    scenario = small_scenario(0)
    objective = MaxMinClearance()
    objective.name = "max_min_clearance"
    problem = Problem(scenario, LinearSteer(), scenario.collision_checker, objective, 5.0, 0.05, 0)
    for planner in (ARAStar(), GridSearchPlanner()):
        result = planner.solve(problem)
        assert result.status == "failed" and "max_min_clearance is not supported" in result.message
