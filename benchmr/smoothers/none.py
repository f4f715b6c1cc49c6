"""The identity smoother: keeps the planner's path as it is."""

from __future__ import annotations

import numpy as np

from benchmr.geometry import as_path
from benchmr.planners.base import Problem
from benchmr.smoothers.base import Smoother, SmoothResult


class NoSmoother(Smoother):
    """Returns the path unchanged, in 0 s, without OMPL."""

    name = "none"

    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        """A copy of ``waypoints``; ``problem`` is not used."""
        return SmoothResult(as_path(waypoints).copy(), 0.0, "no smoothing")
