"""Measurements of OMPL itself for ``benchmr-bench`` (reached through :meth:`OmplBackend.measure`, so that no module
outside the backend imports OMPL): how many steer calls per second OMPL's own state spaces make.

OMPL is called from Python through the wheel, so every rate includes the binding's cost of one call; the same
loop over OMPL's ``SE2StateSpace.distance`` (a few arithmetic operations) measures that cost in the same run.
"""

from __future__ import annotations

import time

import numpy as np
from ompl import base as ob

from benchmr.backends.ompl.steering import set_pose


def steer_rates(starts: np.ndarray, goals: np.ndarray, turning_radius: float) -> dict[str, float]:
    """Calls per second of ``distance`` of OMPL's Dubins (forward only) and Reeds-Shepp spaces of
    ``turning_radius`` (m), and of SE(2) (the binding's own cost), over the pose pairs ``starts[i]``→``goals[i]``
    (rows x m, y m, yaw rad); states are allocated before the clock starts."""
    spaces = {"dubins": ob.DubinsStateSpace(float(turning_radius), False),
              "reeds_shepp": ob.ReedsSheppStateSpace(float(turning_radius)),
              "se2 (binding cost)": ob.SE2StateSpace()}
    rates: dict[str, float] = {}
    for name, space in spaces.items():
        pairs = [(set_pose(space.allocState(), a), set_pose(space.allocState(), b))
                 for a, b in zip(starts, goals, strict=True)]
        distance = space.distance
        distance(*pairs[0])
        started = time.perf_counter()
        for a, b in pairs:
            distance(a, b)
        rates[name] = len(pairs) / (time.perf_counter() - started)
    return rates
