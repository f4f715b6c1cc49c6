"""The post-smoother interface: a smoother turns a planner's path into a shorter or smoother one."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from benchmr.backends.base import NATIVE, Backend
from benchmr.core.motion import Counters
from benchmr.planners.base import Problem


@dataclass
class SmoothResult:
    """A smoothed path (waypoints joined by the problem's steer function), the time it took (s) and its effort.

    ``counters`` holds the smoother's collision checks and steer calls (``None``: it made none).
    """

    waypoints: np.ndarray
    smoothing_time_s: float
    message: str = ""
    counters: Counters | None = None


class Smoother(ABC):
    """A post-smoother. ``name`` is the public name (the YAML file's name).

    A planner's path of any kind reaches it as poses: a trajectory's poses are treated as waypoints joined by
    the run's steer function, and the smoothed path is such a waypoint path.
    """

    name: str = "abstract"
    #: what prepares the run's child process for this smoother (seeding its library)
    backend: Backend = NATIVE
    #: whether the smoothed poses are a dense trajectory evaluated as it is (CHOMP), not waypoints to re-steer
    returns_trajectory: bool = False

    @abstractmethod
    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        """Smooth a path of ``(N, 3)`` poses found for ``problem``."""
