"""Halton sampling in OMPL: PRM and PRM* build their roadmaps from benchmr's Halton poses; the others refuse it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from limits import CHILD_HARD_LIMIT_S

from benchmr.backends.ompl import OMPL
from benchmr.backends.ompl.planners import OmplPlanner
from benchmr.backends.ompl.setup import seed_ompl
from benchmr.core.motion import MotionChecker
from benchmr.core.problem import Problem
from benchmr.environments.grid import GridEnvironment
from benchmr.isolation import run_isolated
from benchmr.objectives.path_length import PathLength
from benchmr.robots import point_robot
from benchmr.sampling.halton import HaltonSequence, seed_offset
from benchmr.scenario import Scenario
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def scenario() -> Scenario:
    occupied = np.zeros((30, 30), dtype=bool)
    occupied[10:20, 12:18] = True
    grid = GridEnvironment(occupied, start=[3.5, 3.5, 0.0], goal=[26.5, 26.5, math.pi / 2])
    return Scenario(grid, point_robot(), *grid.start_goal(point_robot()))


def plan(ompl_name: str, seed: int) -> tuple[str, np.ndarray, str]:
    task = scenario()
    steer = ReedsSheppSteer(4.0)
    # compile (or load) the kernels here, as a run's parent does: on a fresh checkout they would eat the limit
    MotionChecker(steer, task.collision_checker, 0.1, 0.0).warm_up(np.asarray(task.start, dtype=float))
    OMPL.prepare_parent()  # the Halton kernel

    def target() -> tuple[str, np.ndarray, str]:
        seed_ompl(seed, "none")
        # OMPL's PRM grows its roadmap from the valid-state sampler for its first 0.4 s (2 × ROADMAP_BUILD_TIME),
        # then alternates with expanding it by random bounce motions drawn from the space's own sampler: within
        # 0.3 s every milestone is a Halton pose, however loaded the machine (with 1 s, a slow run's best path
        # could pass through an expansion milestone)
        problem = Problem(task, steer, task.collision_checker, PathLength(), 0.3, 0.1, seed)
        result = OmplPlanner(ompl_name, sampler="halton").solve(problem)
        return result.status, result.waypoints, result.message

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "ok", outcome.message
    return outcome.value  # type: ignore[return-value]


@pytest.mark.parametrize("ompl_name", ["PRM", "PRMstar"])
def test_roadmap_milestones_are_halton_poses_of_the_seeds_offset(ompl_name: str) -> None:
    seed = 3
    status, waypoints, message = plan(ompl_name, seed)
    assert status == "exact", message
    assert f"sampler halton, index offset {seed_offset(seed)}" in message
    halton = HaltonSequence((0.0, 30.0), (0.0, 30.0), seed_offset(seed)).take(200_000)
    for pose in waypoints[1:-1]:  # every inner waypoint is a roadmap milestone: one of the Halton poses
        nearest = np.min(np.abs(halton[:, 0] - pose[0]) + np.abs(halton[:, 1] - pose[1])
                         + np.abs(np.remainder(halton[:, 2] - pose[2] + math.pi, 2 * math.pi) - math.pi))
        assert nearest < 1e-9


def test_seeds_differ_through_the_offset() -> None:
    first = plan("PRMstar", 1)[1]
    second = plan("PRMstar", 2)[1]
    assert first.shape != second.shape or not np.allclose(first, second)


def test_planners_without_a_valid_state_sampler_refuse_halton() -> None:
    with pytest.raises(ValueError, match=r"RRTstar.*cannot replace.*only PRM and PRM\*"):
        OmplPlanner("RRTstar", sampler="halton")
    with pytest.raises(ValueError, match="sampler must be one of uniform, halton"):
        OmplPlanner("PRM", sampler="sobol")
