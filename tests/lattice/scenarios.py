"""Small scenarios for lattice tests."""

from __future__ import annotations

import math

import numpy as np

from benchmr.core.problem import Problem
from benchmr.environments.grid import GridEnvironment
from benchmr.objectives.path_length import PathLength
from benchmr.robots import Robot, point_robot
from benchmr.scenario import GoalTolerance, Pose, Scenario
from benchmr.steering.linear import LinearSteer


def small_map(seed: int, size: int = 12, ratio: float = 0.15) -> np.ndarray:
    """A ``size`` × ``size`` grid (1 m cells) with random blocked cells, the corners kept free."""
    rng = np.random.default_rng(seed)
    occupied = rng.random((size, size)) < ratio
    occupied[:3, :3] = False
    occupied[-3:, -3:] = False
    return occupied


def small_scenario(seed: int, robot: Robot | None = None, size: int = 12) -> Scenario:
    grid = GridEnvironment(small_map(seed, size), cell_size=1.0, name=f"small{seed}")
    return Scenario(grid, robot or point_robot(), Pose(1.5, 1.5, 0.0), Pose(size - 1.5, size - 1.5, math.pi / 2),
                    GoalTolerance(0.1, 0.1))


def problem_of(scenario: Scenario, time_limit: float = 60.0) -> Problem:
    return Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), time_limit, 0.05, 0)
