"""Planners that misbehave on purpose, to test that a run survives them (importable as ``fakes``)."""

from __future__ import annotations

import ctypes
import os
import time

from benchmr.planners.base import Planner, PlanResult, Problem


class CrashingPlanner(Planner):
    """Dies from a segmentation fault, as a buggy C++ planner would."""

    def solve(self, problem: Problem) -> PlanResult:
        ctypes.string_at(0)
        raise AssertionError("unreachable")


class AbortingPlanner(Planner):
    """Aborts the process (std::terminate in a C++ planner)."""

    def solve(self, problem: Problem) -> PlanResult:
        os.abort()


class HangingPlanner(Planner):
    """Ignores its time limit."""

    def solve(self, problem: Problem) -> PlanResult:
        time.sleep(3600)
        raise AssertionError("unreachable")


class RaisingPlanner(Planner):
    """Raises an exception."""

    def solve(self, problem: Problem) -> PlanResult:
        raise RuntimeError("planner exploded")


class ArcPlanner(Planner):
    """Returns a dense trajectory: a quarter circle of radius 5 m driven backwards from the start (as a lattice or
    forward-propagation planner would), without any steer function."""

    def solve(self, problem: Problem) -> PlanResult:
        import math

        import numpy as np

        from benchmr.core.path import Trajectory

        x, y, yaw = problem.scenario.start
        angles = np.linspace(0.0, math.pi / 2, 200)
        # reverse along a left-turning circle: the centre lies left of the start heading
        cx, cy = x - 5.0 * math.sin(yaw), y + 5.0 * math.cos(yaw)
        poses = np.column_stack([cx + 5.0 * np.sin(yaw - angles), cy - 5.0 * np.cos(yaw - angles), yaw - angles])
        poses[:, 2] = (poses[:, 2] + math.pi) % (2 * math.pi) - math.pi
        return PlanResult("approximate", Trajectory(poses, -np.ones(len(poses))), planning_time_s=0.001)
