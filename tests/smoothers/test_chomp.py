"""CHOMP on the distance field: the cost falls over the iterations, ends stay, obstacles are pushed away."""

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
from benchmr.smoothers.chomp import ChompSmoother, resample_by_arc_length, with_headings
from benchmr.steering.linear import LinearSteer

START, GOAL = [2.0, 10.0, 0.0], [38.0, 10.0, 0.0]


def grid() -> GridEnvironment:
    occupied = np.zeros((20, 40), dtype=bool)
    occupied[0:8, 18:22] = True  # a block just below the straight line y = 10
    return GridEnvironment(occupied, start=START, goal=GOAL)


def polygons() -> PolygonEnvironment:
    return PolygonEnvironment([[[18, 0], [22, 0], [22, 8], [18, 8]]], bounds=[0, 0, 40, 20], start=START, goal=GOAL)


def problem(environment: Environment) -> Problem:
    scenario = Scenario(environment, point_robot(), *environment.start_goal(point_robot()))
    return Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 1.0, 0.1, 0)


@pytest.mark.parametrize("environment", [grid(), polygons()], ids=["grid", "polygon"])
def test_cost_decreases_and_the_path_moves_away_from_the_obstacle(environment: Environment) -> None:
    task = problem(environment)
    wiggly = np.array([START, [10.0, 12.0, 0.0], [20.0, 9.0, 0.0], [30.0, 11.0, 0.0], GOAL])
    chomp = ChompSmoother()
    result = chomp.smooth(wiggly, task)
    costs = np.array(chomp.costs)
    assert len(costs) > 5 and np.all(np.diff(costs) < 0)  # strictly decreasing over the iterations
    assert costs[-1] < 0.8 * costs[0]
    poses = result.waypoints
    assert len(poses) == 102
    assert np.array_equal(poses[0], wiggly[0]) and np.array_equal(poses[-1], wiggly[-1])
    before = float(np.min(environment.clearance(resample_by_arc_length(LinearSteer().densify(wiggly, 0.05)[:, :2],
                                                                          102))))
    after = float(np.min(environment.clearance(poses[:, :2])))
    assert after > before + 0.2  # pushed away from the block below
    assert "iterations" in result.message and "collision free" in result.message


def test_headings_follow_the_path() -> None:
    t = np.linspace(0.0, math.pi / 2, 50)
    xy = np.column_stack([10 * np.sin(t), 10 * (1 - np.cos(t))])
    poses = with_headings(xy, 0.0, math.pi / 2)
    assert poses[0, 2] == 0.0 and poses[-1, 2] == math.pi / 2
    assert np.allclose(poses[1:-1, 2], t[1:-1], atol=0.01)


def test_bad_parameters_name_the_key() -> None:
    with pytest.raises(ValueError, match="nodes must be an integer >= 1"):
        ChompSmoother(nodes=0)
    with pytest.raises(ValueError, match="epsilon must be > 0"):
        ChompSmoother(epsilon=0.0)


def test_yaml_has_bench_mr_parameters() -> None:
    smoother = build(OmegaConf.load(CONF_DIR / "smoother" / "chomp.yaml"), "smoother", "chomp")
    assert isinstance(smoother, ChompSmoother)
    assert (smoother.nodes, smoother.alpha, smoother.epsilon, smoother.gamma, smoother.error_tolerance,
            smoother.max_iterations) == (100, 0.05, 4.0, 0.8, 1e-6, 1500)
