"""GRIPS: collision free, start and goal poses kept, never longer on success, nodes inserted, pruning."""

from __future__ import annotations

import math

import numpy as np
import pytest
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.core.problem import Problem
from benchmr.environments.base import Environment
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.objectives.path_length import PathLength
from benchmr.robots import point_robot
from benchmr.scenario import Scenario
from benchmr.smoothers.grips import GripsSmoother, _Run
from benchmr.steering.base import SteerFunction
from benchmr.steering.linear import LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

START, GOAL = [2.5, 2.5, 0.0], [37.5, 27.5, math.pi / 2]


def grid() -> GridEnvironment:
    occupied = np.zeros((30, 40), dtype=bool)
    occupied[8:22, 10:14] = True
    occupied[0:12, 24:28] = True
    occupied[18:30, 30:33] = True
    return GridEnvironment(occupied, start=START, goal=GOAL)


def polygons() -> PolygonEnvironment:
    return PolygonEnvironment([[[10, 8], [14, 8], [14, 22], [10, 22]], [[24, 0], [28, 0], [28, 12], [24, 12]],
                               [[30, 18], [33, 18], [33, 30], [30, 30]]], bounds=[0, 0, 40, 30], start=START,
                              goal=GOAL)


def problem(environment: Environment, steer: SteerFunction) -> Problem:
    scenario = Scenario(environment, point_robot(), *environment.start_goal(point_robot()))
    return Problem(scenario, steer, scenario.collision_checker, PathLength(), 1.0, 0.1, 0)


def random_free_path(task: Problem, rng: np.random.Generator) -> np.ndarray:
    """A wandering collision-free path from start to goal: random free waypoints joined by free curves."""
    start, goal = np.array(START), np.array(GOAL)
    for _ in range(200):
        nodes = [start]
        for _ in range(60):
            pose = np.array([rng.uniform(0, 40), rng.uniform(0, 30), rng.uniform(-math.pi, math.pi)])
            if task.checker.is_free(*pose) and task.motion.is_free(nodes[-1], pose):
                nodes.append(pose)
                if len(nodes) >= 6 and task.motion.is_free(pose, goal):
                    return np.array([*nodes, goal])
    raise AssertionError("no random path found")


def dense_free(task: Problem, path: np.ndarray) -> bool:
    dense = task.steer.densify(path, 0.05, 0.0)
    return bool(task.checker.are_free(dense).all())


def curve_length(task: Problem, path: np.ndarray) -> float:
    dense = task.steer.densify(path, 0.01, 0.0)
    return float(np.sum(np.hypot(*np.diff(dense[:, :2], axis=0).T)))


@pytest.mark.parametrize("environment", [grid(), polygons()], ids=["grid", "polygon"])
@pytest.mark.parametrize("steer", [LinearSteer(), ReedsSheppSteer(2.0)], ids=["linear", "reeds_shepp"])
def test_free_ends_kept_and_never_longer(environment: Environment, steer: SteerFunction) -> None:
    task = problem(environment, steer)
    rng = np.random.default_rng(7)
    improved = 0
    for _ in range(6):
        path = random_free_path(task, rng)
        result = GripsSmoother().smooth(path, task)
        smoothed = result.waypoints
        assert np.array_equal(smoothed[0], path[0]) and np.array_equal(smoothed[-1], path[-1])  # headings too
        assert dense_free(task, smoothed), result.message
        assert "inserted nodes" in result.message and "pruning rounds" in result.message
        if result.message.endswith("collision free"):
            assert curve_length(task, smoothed) <= curve_length(task, path) * (1 + 1e-6)
            improved += curve_length(task, smoothed) < 0.9 * curve_length(task, path)
    assert improved >= 4  # wandering paths get much shorter


def test_colliding_segments_get_a_node_at_their_least_clearance_free_pose() -> None:
    task = problem(grid(), LinearSteer())
    run = _Run(task, GripsSmoother(min_node_distance=3.0))
    path = np.array([[5.0, 5.0, 0.0], [20.0, 15.0, 0.0], [20.0, 25.0, 0.0]])  # the first segment crosses a block
    assert not task.motion.is_free(path[0], path[1])
    new_path, added = run._insert_nodes(path)
    assert added == 1 and len(new_path) == 4
    node = new_path[1]
    assert task.checker.is_free(*node)
    assert math.hypot(*(node[:2] - path[0][:2])) >= 3.0 and math.hypot(*(node[:2] - path[1][:2])) >= 3.0
    # the node lies on the segment (linear steering)
    t = (node[0] - 5.0) / 15.0
    assert node[1] == pytest.approx(5.0 + 10.0 * t)


def test_pruning_removes_redundant_nodes_in_free_space() -> None:
    task = problem(grid(), LinearSteer())
    run = _Run(task, GripsSmoother())
    line = np.column_stack([np.linspace(15.0, 22.0, 8), np.full(8, 25.0), np.zeros(8)])
    pruned = run._prune(line)
    assert len(pruned) == 2 and np.array_equal(pruned[0], line[0]) and np.array_equal(pruned[-1], line[-1])


def test_an_unrepairable_colliding_input_is_returned_with_a_failure_message() -> None:
    task = problem(grid(), LinearSteer())
    through = np.array([START, [12.0, 15.0, 0.0], GOAL])  # the middle node lies inside a block
    result = GripsSmoother(gradient_descent_rounds=0).smooth(through, task)
    assert "FAILED" in result.message and np.array_equal(result.waypoints, through)


def test_bad_parameters_name_the_key() -> None:
    with pytest.raises(ValueError, match="eta_discount must be a number in"):
        GripsSmoother(eta_discount=0.0)
    with pytest.raises(ValueError, match="gradient_descent_rounds must be an integer"):
        GripsSmoother(gradient_descent_rounds=-1)


def test_yaml_has_bench_mr_defaults() -> None:
    smoother = build(OmegaConf.load(CONF_DIR / "smoother" / "grips.yaml"), "smoother", "grips")
    assert isinstance(smoother, GripsSmoother)
    assert (smoother.min_node_distance, smoother.eta, smoother.eta_discount, smoother.gradient_descent_rounds,
            smoother.max_pruning_rounds) == (3.0, 0.9, 0.8, 5, 100)
