"""Planners that misbehave on purpose, to test that a run survives them (importable as ``fakes``)."""

from __future__ import annotations

import ctypes
import os
import time

import numpy as np

from benchmr.planners.base import Planner, PlanResult, Problem
from benchmr.smoothers.base import Smoother, SmoothResult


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


class StraightThroughWallsPlanner(Planner):
    """Returns the straight start→goal segment as a dense trajectory and claims it exact, whatever lies between:
    a planner that ignores obstacles (the benchmark's re-check must catch it)."""

    def solve(self, problem: Problem) -> PlanResult:
        import numpy as np

        from benchmr.core.path import Trajectory

        start, goal = np.asarray(problem.scenario.start, float), np.asarray(problem.scenario.goal, float)
        fractions = np.linspace(0.0, 1.0, 200)[:, None]
        poses = start + fractions * (goal - start)
        poses[:-1, 2] = start[2]
        poses[-1] = goal
        return PlanResult("exact", Trajectory(poses, np.ones(len(poses))), planning_time_s=0.001, cost=None)


class StraightThroughWallsSmoother(Smoother):
    """"Smooths" any path into the straight segment from its first to its last pose, whatever lies between."""

    name = "straight_smoother"
    returns_trajectory = True

    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        fractions = np.linspace(0.0, 1.0, 200)[:, None]
        poses = waypoints[0] + fractions * (waypoints[-1] - waypoints[0])
        poses[:-1, 2] = waypoints[0, 2]
        poses[-1] = waypoints[-1]
        return SmoothResult(poses, smoothing_time_s=0.001)


class SegfaultingConstructorPlanner(Planner):
    """Dies from a segmentation fault while it is built (a binding that crashes in its constructor)."""

    def __init__(self) -> None:
        ctypes.string_at(0)

    def solve(self, problem: Problem) -> PlanResult:
        raise AssertionError("unreachable")


class HangingConstructorPlanner(Planner):
    """Never finishes being built."""

    def __init__(self) -> None:
        time.sleep(3600)

    def solve(self, problem: Problem) -> PlanResult:
        raise AssertionError("unreachable")


class SegfaultingCheckPlanner(RaisingPlanner):
    """Dies from a segmentation fault in its compatibility check."""

    def check_compatible(self, steer: object) -> None:
        ctypes.string_at(0)


class HangingCheckPlanner(RaisingPlanner):
    """Hangs in its compatibility check."""

    def check_compatible(self, steer: object) -> None:
        time.sleep(3600)


class MemoryHogPlanner(Planner):
    """Allocates memory until something stops it."""

    def solve(self, problem: Problem) -> PlanResult:
        hoard = []
        while True:
            hoard.append(bytearray(256 * 2**20))


class SpawningPlanner(Planner):
    """Starts a helper process (writing its pid to ``pid_file``), then ignores its time limit."""

    def __init__(self, pid_file: str) -> None:
        self.pid_file = pid_file

    def solve(self, problem: Problem) -> PlanResult:
        import subprocess

        helper = subprocess.Popen(["sleep", "600"])
        with open(self.pid_file, "w") as stream:
            stream.write(str(helper.pid))
        time.sleep(3600)
        raise AssertionError("unreachable")


class NanTimePlanner(Planner):
    """Returns a planning time of NaN."""

    def solve(self, problem: Problem) -> PlanResult:
        return PlanResult("failed", planning_time_s=float("nan"))


class HugePathPlanner(Planner):
    """Returns, at once, a straight path of ``waypoints`` waypoints, 0.5 m along the start's heading."""

    def __init__(self, waypoints: int = 2_000_000) -> None:
        self.waypoints = waypoints

    def solve(self, problem: Problem) -> PlanResult:
        import numpy as np

        from benchmr.core.path import WaypointPath

        x, y, yaw = problem.scenario.start
        steps = np.linspace(0.0, 0.5, self.waypoints)
        poses = np.column_stack([x + steps * np.cos(yaw), y + steps * np.sin(yaw), np.full(len(steps), yaw)])
        return PlanResult("approximate", WaypointPath(poses), planning_time_s=0.01)


class WorkerKillingPlanner(Planner):
    """Kills, after ``delay_s``, the process that runs the sweep's job (not only its own child): a dead worker, a
    lost node."""

    def __init__(self, delay_s: float = 0.0) -> None:
        import signal

        time.sleep(delay_s)
        os.kill(os.getppid(), signal.SIGKILL)

    def solve(self, problem: Problem) -> PlanResult:
        raise AssertionError("unreachable")


class SleepingPlanner(Planner):
    """Plans for ``duration_s`` (sleeping) and finds nothing: a run of a known length."""

    def __init__(self, duration_s: float = 0.5) -> None:
        self.duration_s = duration_s

    def solve(self, problem: Problem) -> PlanResult:
        time.sleep(self.duration_s)
        return PlanResult("failed", planning_time_s=self.duration_s)


class UntimedPlanner(ArcPlanner):
    """Counts its collision checks and steer calls but measures neither time (both ``None``)."""

    def solve(self, problem: Problem) -> PlanResult:
        import dataclasses

        result = super().solve(problem)
        return dataclasses.replace(result, collision_checks=200, collision_time_s=None, steer_calls=10,
                                   steer_time_s=None)


def daemonise(tag: str) -> None:
    """Start ``sleep 612.<tag>`` as a daemon: in its own session (``setsid``), its shell gone, so that it belongs
    to no process group of the run and its parent is whatever subreaper adopts it."""
    import subprocess

    subprocess.run(["setsid", "sh", "-c", f"sleep 612.{tag} >/dev/null 2>&1 &"], check=True)


class DaemonisingPlanner(Planner):
    """Daemonises a ``sleep`` (:func:`daemonise`), then returns (``then="return"``), ignores its time limit
    (``"hang"``) or dies from a segmentation fault (``"crash"``)."""

    def __init__(self, tag: str, then: str = "return") -> None:
        self.tag = tag
        self.then = then

    def solve(self, problem: Problem) -> PlanResult:
        daemonise(self.tag)
        if self.then == "hang":
            time.sleep(3600)
        elif self.then == "crash":
            ctypes.string_at(0)
        return PlanResult("failed", planning_time_s=0.0)
