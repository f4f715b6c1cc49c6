"""The path-length objective: minimise the length of the path (m)."""

from __future__ import annotations

import numpy as np

from benchmr.geometry import as_path
from benchmr.objectives.base import Objective


class PathLength(Objective):
    """Path length (m): the sum of the Euclidean lengths of consecutive (x, y) steps of a dense path.

    Planners minimise the steer function's distance summed over the path's motions (m; for linear steering it
    adds 0.5 m/rad × the heading change), with the cost threshold of this objective.
    """

    name = "path_length"

    def path_cost(self, states: np.ndarray) -> float:
        """Σ ‖p_i − p_{i−1}‖ (m) over the (x, y) of ``states``; 0 for fewer than two states."""
        path = as_path(states)
        if len(path) < 2:
            return 0.0
        return float(np.sum(np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1]))))
