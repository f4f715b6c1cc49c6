"""The post-smoother interface: a smoother turns a planner's path into a shorter or smoother one."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from benchmr.planners.base import Problem


@dataclass
class SmoothResult:
    """A smoothed path (waypoints joined by the problem's steer function) and the time it took (s)."""

    waypoints: np.ndarray
    smoothing_time_s: float
    message: str = ""


class Smoother(ABC):
    """A post-smoother. ``name`` is the public name (the YAML file's name)."""

    name: str = "abstract"

    @abstractmethod
    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        """Smooth a path of ``(N, 3)`` waypoints found for ``problem``."""
