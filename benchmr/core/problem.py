"""A planning problem: everything a planner (of any backend) needs, built inside the run's child process."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from benchmr.collision.base import CollisionChecker
from benchmr.core.motion import Counters, MotionChecker
from benchmr.objectives.base import Objective
from benchmr.scenario import Scenario
from benchmr.steering.base import SteerFunction


@dataclass(eq=False)
class Problem:
    """A scenario with the components that plan in it.

    Attributes:
        scenario: environment, robot, start, goal and goal tolerance.
        steer: the steer function (its turning radius comes from the robot).
        checker: the collision test of the scenario's robot in its environment.
        objective: the cost to minimise and the early-stop rule.
        time_limit: wall-clock budget of the planner (s).
        motion_check_step: spacing (m) of collision checks along each motion during planning, rotation-aware
            (see :mod:`benchmr.core.motion`).
        seed: the run's seed.
        motion: the one counted motion check (built from the fields above; its margin covers the curves between
            its tested poses and the dense re-check's margin, see :mod:`benchmr.core.motion`).
    """

    scenario: Scenario
    steer: SteerFunction
    checker: CollisionChecker
    objective: Objective
    time_limit: float
    motion_check_step: float
    seed: int
    motion: MotionChecker = field(init=False)

    def __post_init__(self) -> None:
        self.motion = MotionChecker(self.steer, self.checker, self.motion_check_step, self.rotation_radius,
                                    self.scenario.environment.dense_check_step)
        self.objective.bind(self.scenario.environment)

    @property
    def rotation_radius(self) -> float:
        """The robot's circumscribed radius about its body origin (m); 0 for a point."""
        return float(self.scenario.robot.circumscribed_radius)

    def motion_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether the steer function's curve from ``a`` (assumed free) to ``b`` is collision free; counted."""
        return self.motion.is_free(a, b)

    def reset_counters(self) -> None:
        """Zero every counter: the single-pose checks and the motion check's."""
        self.checker.reset_counters()
        self.motion.reset()

    def counters(self) -> Counters:
        """The effort since the last reset: single-pose checks (e.g. sampled states) plus the motion checks."""
        single = Counters(collision_checks=self.checker.checks, collision_time_s=self.checker.check_time_s)
        return single + self.motion.counters
