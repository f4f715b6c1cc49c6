"""The planner interface: a planner receives a :class:`Problem` and returns a :class:`PlanResult`.

Nothing here assumes OMPL: OMPL's planners are one implementation (``benchmr.planners.ompl``); lattice and
grid-search planners implement the same interface in benchmr's own code.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from benchmr.environments.base import CollisionChecker
from benchmr.objectives.base import Objective
from benchmr.scenario import Scenario
from benchmr.steering.base import SteerFunction

PlanStatus = Literal["exact", "approximate", "failed"]


@dataclass(eq=False)
class Problem:
    """Everything a planner needs, built inside the run's child process.

    Attributes:
        scenario: environment, robot, start, goal and goal tolerance.
        steer: the steer function (its turning radius comes from the robot).
        checker: the collision test of the scenario's robot in its environment.
        objective: the cost to minimise and the early-stop rule.
        time_limit: wall-clock budget of the planner (s).
        motion_check_step: spacing (m) of collision checks along each motion during planning.
        seed: the run's seed (OMPL is seeded with seed + 1, as it cannot use 0, before any OMPL object exists).
    """

    scenario: Scenario
    steer: SteerFunction
    checker: CollisionChecker
    objective: Objective
    time_limit: float
    motion_check_step: float
    seed: int


@dataclass
class PlanResult:
    """What a planner returns: its path and statistics. ``None`` marks a statistic it cannot measure."""

    status: PlanStatus
    waypoints: np.ndarray  # (N, 3) poses (m, m, rad), start first; empty (0, 3) when nothing was found
    planning_time_s: float
    nodes: int | None = None
    cost: float | None = None
    steer_calls: int | None = None
    steer_time_s: float | None = None
    progress: list[tuple[float, float]] = field(default_factory=list)  # (elapsed s, best cost)
    message: str = ""
    parameters: dict[str, Any] = field(default_factory=dict)  # effective planner parameters


class Planner(ABC):
    """A motion planner. ``name`` is the public name (the YAML file's name)."""

    name: str = "abstract"
    #: whether the planner keeps improving its path until the time limit
    optimizing: bool = False

    def check_compatible(self, steer: SteerFunction) -> None:  # noqa: B027 - optional hook
        """Raise ``ValueError`` with a clear message if this planner gives invalid paths with ``steer``."""

    @abstractmethod
    def solve(self, problem: Problem) -> PlanResult:
        """Plan from the scenario's start to its goal within ``problem.time_limit`` seconds."""
