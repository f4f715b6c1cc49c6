"""A scenario: environment, robot, start and goal poses, and the goal tolerances that define 'exact'."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from benchmr.environments.base import CollisionChecker, Environment
from benchmr.geometry import Pose, wrap_angle
from benchmr.robots import Robot


@dataclass(frozen=True)
class GoalTolerance:
    """How close (m, rad) a path's last pose must come to the goal to count as exact."""

    position: float = 0.1
    heading: float = 0.1

    def __post_init__(self) -> None:
        if not (self.position > 0 and self.heading > 0):
            raise ValueError(f"goal_tolerance: position and heading must be > 0, got {self}")


@dataclass(frozen=True, eq=False)
class Scenario:
    """One navigation problem for one robot."""

    environment: Environment
    robot: Robot
    start: Pose
    goal: Pose
    goal_tolerance: GoalTolerance = GoalTolerance()

    @cached_property
    def collision_checker(self) -> CollisionChecker:
        return self.environment.collision_checker(self.robot)

    def invalid_reason(self) -> str | None:
        """Why the start or goal is unusable for this robot (outside the map or in collision), or ``None``."""
        for label, pose in (("start", self.start), ("goal", self.goal)):
            if not all(math.isfinite(v) for v in pose):
                return f"{label} pose {tuple(pose)} is not finite"
            where = f"({pose.x:.3f}, {pose.y:.3f}, {pose.yaw:.3f})"
            box = self.environment.bounds
            if not (box.x_min <= pose.x <= box.x_max and box.y_min <= pose.y <= box.y_max):
                note = self.environment.frame_note
                return (f"{label} pose {where} is outside the map: its bounds are x {box.x_min:.3f}..{box.x_max:.3f} "
                        f"m, y {box.y_min:.3f}..{box.y_max:.3f} m" + (f" ({note})" if note else ""))
            if not self.collision_checker.is_free(pose.x, pose.y, pose.yaw):
                return f"{label} pose {where} is in collision or outside the map for robot {self.robot.name!r}"
        return None

    def reaches_goal(self, pose: np.ndarray | Pose) -> bool:
        """Whether ``pose`` is within the goal tolerance, in position and in heading."""
        x, y, yaw = (float(v) for v in pose)
        close = math.hypot(x - self.goal.x, y - self.goal.y) <= self.goal_tolerance.position
        return close and abs(wrap_angle(yaw - self.goal.yaw)) <= self.goal_tolerance.heading
