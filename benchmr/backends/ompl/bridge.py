"""The bridge that lets OMPL plan with any steer function: a MotionValidator that checks each motion along the
steer function's own curve (the planning core's counted motion check), and an objective whose motion cost is
the curve's length. Both are Python subclasses of OMPL classes (the wheel has trampolines for them; it has none
for state spaces, so a steer function cannot be an OMPL space).

Limits of the wheel, measured: the trampoline's ``checkMotion(s1, s2, lastValid)`` calls the two-argument form
and never fills ``lastValid``, so planners that keep partial motions (the KPIECE family) keep none; PRM and PRM*
deadlock with any Python objective (their second thread waits for the GIL).
"""

from __future__ import annotations

from typing import Any

from ompl import base as ob

from benchmr.backends.ompl.steering import pose_array
from benchmr.core.motion import MotionChecker


class SteerMotionValidator(ob.MotionValidator):
    """``checkMotion(a, b)``: the steer function's curve a→b is collision free (counted by ``motion``)."""

    def __init__(self, space_information: Any, motion: MotionChecker) -> None:
        super().__init__(space_information)
        self._is_free = motion.is_free

    def checkMotion(self, *args: Any) -> bool:
        return bool(self._is_free(pose_array(args[0]), pose_array(args[1])))


class SteerLengthObjective(ob.OptimizationObjective):
    """Path length along the steer function's curves: ``motionCost(a, b)`` = its distance a→b (m), counted."""

    def __init__(self, space_information: Any, motion: MotionChecker, threshold: float) -> None:
        super().__init__(space_information)
        self._distance = motion.distance
        self.setCostThreshold(ob.Cost(threshold))

    def stateCost(self, state: Any) -> Any:
        return ob.Cost(0.0)

    def motionCost(self, a: Any, b: Any) -> Any:
        return ob.Cost(self._distance(pose_array(a), pose_array(b)))
