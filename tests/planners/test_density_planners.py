"""benchmr's compiled EST, SBL and STRIDE: the density bias solves a narrow passage that uniform expansion does not,
SBL returns only checked edges, the same seed gives the same path, and every returned path re-checks free."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from benchmr.check import trivial_scenario
from benchmr.core.problem import Problem
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.objectives.path_length import PathLength
from benchmr.planners.base import PlanResult
from benchmr.planners.est import NativeEST
from benchmr.planners.sbl import NativeSBL
from benchmr.planners.stride import NativeSTRIDE
from benchmr.robots import point_robot, polygon_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import CompiledSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

PLANNERS = {"est": NativeEST, "sbl": NativeSBL, "stride": NativeSTRIDE}


def _narrow(seed: int) -> Problem:
    """60 × 40 m; a 4 m thick wall across at x 28-32 m with one 2 m gap (y 19-21 m), and below the gap's exit a wall
    (y 14-16 m, x 32-56 m) that hides the goal from the gap and the first room; start in the first room's corner."""
    occupied = np.zeros((40, 60), dtype=bool)
    occupied[:, 28:32] = True
    occupied[19:21, 28:32] = False
    occupied[14:16, 32:56] = True
    grid = GridEnvironment(occupied, cell_size=1.0, start=[4.0, 4.0, 0.0], goal=[50.0, 5.0, 0.0], name="narrow")
    scenario = Scenario(grid, point_robot(), Pose(4.0, 4.0, 0.0), Pose(50.0, 5.0, 0.0), GoalTolerance(1.0, 3.2))
    return Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 100.0, 0.05, seed)


def _walled(steer: CompiledSteer, seed: int = 0, car: bool = True) -> Problem:
    """40 × 40 m with a wall across most of its middle: the goal is behind it; a 2 × 1 m box robot."""
    occupied = np.zeros((40, 40), dtype=bool)
    occupied[:28, 19:21] = True
    robot = (polygon_robot("box", footprint=[[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]], turning_radius=4.0)
             if car else point_robot())
    grid = GridEnvironment(occupied, cell_size=1.0, start=[8.0, 6.0, 0.0], goal=[32.0, 6.0, 0.0], name="walled")
    scenario = Scenario(grid, robot, Pose(8.0, 6.0, 0.0), Pose(32.0, 6.0, 0.0), GoalTolerance(0.1, 0.1))
    return Problem(scenario, steer, scenario.collision_checker, PathLength(), 30.0, 0.1, seed)


def _recheck(result: PlanResult, problem: Problem) -> None:
    """An independent re-check, as a run's record judges a path (``collision_free``): starts at the start, ends in
    the goal region, free at the environment's dense check step, cost adds up."""
    waypoints = result.waypoints
    scenario = problem.scenario
    assert result.status == "exact", result.message
    assert np.array_equal(waypoints[0], np.asarray(scenario.start, dtype=float))
    assert scenario.reaches_goal(waypoints[-1])
    dense = problem.steer.densify(waypoints, scenario.environment.dense_check_step, problem.rotation_radius)
    assert np.all(scenario.collision_checker.are_free(dense))
    length = sum(problem.steer.distance(a, b) for a, b in itertools.pairwise(waypoints))
    assert result.cost == pytest.approx(length, rel=1e-9)


def _iterations_to_solve(planner: NativeEST, seeds: range) -> list[int]:
    """Iterations each seed took to solve the narrow map (-1: unsolved within the planner's max_iterations)."""
    taken = []
    for seed in seeds:
        problem = _narrow(seed)
        result = planner.solve(problem)
        if result.status == "exact":
            _recheck(result, problem)
        taken.append(planner.last_counts["iterations"] if result.status == "exact" else -1)
    return taken


def test_the_narrow_passage_needs_the_density_bias() -> None:
    """Uniform expansion (one projection cell: every node equally likely) stays in the first room."""
    uniform = _iterations_to_solve(NativeEST(range=6.0, cell_size=1000.0, max_iterations=20_000), range(20))
    assert sum(t >= 0 for t in uniform) <= 2, uniform


def test_est_solves_the_narrow_passage_on_20_seeds_within_10000_iterations() -> None:
    taken = _iterations_to_solve(NativeEST(range=6.0, max_iterations=10_000), range(20))
    assert all(t >= 0 for t in taken), taken


def test_stride_solves_the_narrow_passage_on_20_seeds_within_30000_iterations() -> None:
    taken = _iterations_to_solve(NativeSTRIDE(range=6.0, max_iterations=30_000), range(20))
    assert all(t >= 0 for t in taken), taken


@pytest.mark.parametrize("steer", [ReedsSheppSteer(4.0), DubinsSteer(4.0), CCReedsSheppSteer(kappa=0.25)],
                         ids=["reeds_shepp", "dubins", "cc_reeds_shepp"])
def test_sbl_returns_only_checked_edges(steer: CompiledSteer) -> None:
    """Every edge of SBL's path was checked by its lazy resolution (and re-checks free in its driving direction),
    and some lazy checks failed on the way (else the test would not test laziness)."""
    planner = NativeSBL(max_iterations=200_000)
    removed = 0
    for seed in range(3):
        problem = _walled(steer, seed)
        result = planner.solve(problem)
        _recheck(result, problem)
        nodes = planner.last_path_nodes
        assert all(planner.last_valid[n] for n in nodes), "an unchecked edge on the returned path"
        assert all(problem.motion_free(a, b) for a, b in itertools.pairwise(result.waypoints))
        removed += planner.last_counts["removed"]
    assert removed > 0


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_the_same_seed_gives_the_same_path(name: str) -> None:
    first = PLANNERS[name]().solve(_walled(ReedsSheppSteer(4.0), seed=5))
    second = PLANNERS[name]().solve(_walled(ReedsSheppSteer(4.0), seed=5))
    other = PLANNERS[name]().solve(_walled(ReedsSheppSteer(4.0), seed=6))
    assert first.status == "exact"
    assert np.array_equal(first.waypoints, second.waypoints) and first.nodes == second.nodes
    assert not np.array_equal(first.waypoints, other.waypoints)


@pytest.mark.parametrize("steer", [ReedsSheppSteer(4.0), CCReedsSheppSteer(kappa=0.25), DubinsSteer(4.0)],
                         ids=["reeds_shepp", "cc_reeds_shepp", "dubins"])
@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_every_path_rechecks_free_with_the_car(name: str, steer: CompiledSteer) -> None:
    planner = PLANNERS[name](max_iterations=200_000)
    problem = _walled(steer)
    result = planner.solve(problem)
    _recheck(result, problem)
    assert result.collision_checks > 0 and result.steer_calls > 0 and result.nodes >= 2
    assert 0 < result.steer_time_s + result.collision_time_s <= result.planning_time_s
    assert f"{planner.last_counts['edges_checked']} edges checked" in result.message


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_poses_are_tested_with_the_motion_checks_kernel(name: str) -> None:
    """The planners test poses with the motion check's kernel (its margin), the one the core's motion check and the
    re-check's margin are built for: with it swapped for one of a 50 m margin nothing is free and the trivial
    problem fails. (Before, EST tested with the margin-0 kernel: an EST path on random_polygons seed 5, car,
    Reeds-Shepp, grazed an obstacle between check poses.)"""
    scenario = trivial_scenario()
    problem = Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 30.0, 0.1, 0)
    assert PLANNERS[name](max_iterations=2000).solve(problem).status == "exact"
    problem.motion.kernel = scenario.collision_checker.kernel(50.0)
    assert PLANNERS[name](max_iterations=2000).solve(problem).status == "failed"


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_halton_sampling_is_deterministic_and_reported(name: str) -> None:
    scenario = trivial_scenario()
    problem = Problem(scenario, ReedsSheppSteer(4.0), scenario.collision_checker, PathLength(), 5.0, 0.1, 3)
    result = PLANNERS[name](sampler="halton").solve(problem)
    _recheck(result, problem)
    assert result.parameters["sampler"] == "halton" and "halton_offset" in result.parameters


def test_the_tree_grows_past_its_first_capacity_and_max_nodes_stops_it() -> None:
    problem = _narrow(0)
    result = NativeEST(range=6.0, cell_size=1000.0, max_nodes=3000).solve(problem)
    assert result.nodes == 3000 and "the tree is full" in result.message


def test_bad_parameters_name_the_key() -> None:
    with pytest.raises(ValueError, match="goal_bias"):
        NativeEST(goal_bias=1.5)
    with pytest.raises(ValueError, match="max_iterations"):
        NativeSBL(max_iterations=-1)
    with pytest.raises(ValueError, match="min_degree <= degree <= max_degree"):
        NativeSTRIDE(degree=20)
    with pytest.raises(ValueError, match="min_valid_path_fraction"):
        NativeSTRIDE(min_valid_path_fraction=2.0)
    with pytest.raises(ValueError, match="use_projected_distance"):
        NativeSTRIDE(use_projected_distance=1)  # type: ignore[arg-type]
    assert math.isfinite(NativeSTRIDE().estimated_dimension)
