"""The planner interface: a planner receives a :class:`Problem` and returns a :class:`PlanResult`.

Nothing here assumes OMPL: OMPL's planners are one backend (``benchmr.backends.ompl``); benchmr's own planners
(grid search, lattice, native sampling planners) implement the same interface. A planner names the
:class:`~benchmr.backends.base.Backend` that prepares the run's child process for it.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from benchmr.backends.base import NATIVE, Backend
from benchmr.core.path import Path, Trajectory, WaypointPath
from benchmr.core.problem import Problem
from benchmr.steering.base import SteerFunction

__all__ = ["PlanResult", "PlanStatus", "Planner", "Problem", "Trajectory", "WaypointPath"]

PlanStatus = Literal["exact", "approximate", "failed"]


@dataclass
class PlanResult:
    """What a planner returns: its path and statistics. ``None`` marks a statistic it cannot measure.

    ``collision_checks``, ``collision_time_s``, ``steer_calls`` and ``steer_time_s`` count the planner's effort
    as :mod:`benchmr.core.motion` defines it; a planner that checks through the problem reports
    :meth:`Problem.counters`, a native planner that counts in compiled code its own.
    """

    status: PlanStatus
    path: Path = field(default_factory=WaypointPath)
    planning_time_s: float = 0.0
    nodes: int | None = None
    cost: float | None = None
    collision_checks: int | None = None
    collision_time_s: float | None = None
    steer_calls: int | None = None
    steer_time_s: float | None = None
    progress: list[tuple[float, float]] = field(default_factory=list)  # (elapsed s, best cost)
    message: str = ""
    parameters: dict[str, Any] = field(default_factory=dict)  # effective planner parameters
    nearest_metric: str | None = None  # the metric nearest-neighbour search used, when it is not the steer's own
    #: forward-propagated paths: one row ``[u_1, ..., u_m, duration s]`` per control applied, in order (the
    #: model's controls in its units, see benchmr.dynamics.models); ``None`` for pose-to-pose paths
    controls: np.ndarray | None = None
    #: threads the planner planned with (the run's CPU time can reach threads × its wall time)
    threads: int = 1

    @property
    def waypoints(self) -> np.ndarray:
        """The poses that define the path (``(N, 3)``; empty ``(0, 3)`` when nothing was found)."""
        return self.path.poses


class Planner(ABC):
    """A motion planner. ``name`` is the public name (the YAML file's name)."""

    name: str = "abstract"
    #: whether the planner keeps improving its path until the time limit
    optimizing: bool = False
    #: what prepares the run's child process for this planner (seeding its library)
    backend: Backend = NATIVE

    def check_compatible(self, steer: SteerFunction) -> None:  # noqa: B027 - optional hook
        """Raise ``ValueError`` with a clear message if this planner gives invalid paths with ``steer``."""

    @abstractmethod
    def solve(self, problem: Problem) -> PlanResult:
        """Plan from the scenario's start to its goal within ``problem.time_limit`` seconds."""
