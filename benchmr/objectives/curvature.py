"""The curvature objective: minimise the paper's normalized curvature κ_norm, summed over cusp-free segments.

κ_norm = Σ_i ∫ κ(σ_i(t))·‖ṗ_σ_i(t)‖ dt over the cusp-free pieces σ_i of the path (Bench-MR's documentation): the
total absolute turning of the driving direction (rad). On a sampled path it is the sum, over consecutive
segments driven in the same direction, of the absolute change of the driving heading (the segment's heading,
plus π for a segment driven backwards, which a segment is when it points against its pose's yaw); a cusp (a
change of driving direction) adds nothing, a corner of a polyline adds its turning angle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.geometry import as_path
from benchmr.objectives.base import Objective


@njit(cache=True)
def total_turning(poses: np.ndarray) -> float:
    """Σ |Δ driving heading| (rad) over consecutive moving segments of ``(N, >=3)`` poses driven the same way."""
    total = 0.0
    have_previous = False
    previous_heading = 0.0
    previous_direction = 1.0
    for i in range(poses.shape[0] - 1):
        dx = poses[i + 1, 0] - poses[i, 0]
        dy = poses[i + 1, 1] - poses[i, 1]
        if dx == 0.0 and dy == 0.0:
            continue
        heading = math.atan2(dy, dx)
        yaw = poses[i, 2]
        direction = 1.0 if math.cos(heading - yaw) >= 0.0 else -1.0
        driving = heading if direction > 0 else heading + math.pi
        if have_previous and direction == previous_direction:
            change = (driving - previous_heading + math.pi) % (2.0 * math.pi) - math.pi
            total += abs(change)
        previous_heading = driving
        previous_direction = direction
        have_previous = True
    return total


class MinCurvature(Objective):
    """Normalized curvature κ_norm (dimensionless: rad of turning) of a dense path; planners minimise it.

    OMPL planners add, per motion, the total turning along the steer function's own curve sampled at the
    motion-check spacing (see :func:`total_turning`). ``cost_threshold``: stop once the best cost is at or below
    it; ``None``: never.
    """

    name = "min_curvature"

    def path_cost(self, states: np.ndarray) -> float:
        """κ_norm of ``states`` (rad); 0 for fewer than three states."""
        path = as_path(states)
        if len(path) < 3:
            return 0.0
        return float(total_turning(np.ascontiguousarray(path, dtype=np.float64)))
