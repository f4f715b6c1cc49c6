"""OMPL objectives written in Python for benchmr's clearance, curvature and weighted-sum objectives.

Each motion cost is computed along the steer function's own curve (the problem's motion checker samples it at the
motion-check spacing and counts the steer call), so OMPL optimises what the record measures, with any steer
function. PRM and PRM* use them through :func:`benchmr.backends.ompl.release.solve_without_gil`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from ompl import base as ob

from benchmr.backends.ompl.steering import pose_array
from benchmr.core.motion import MotionChecker
from benchmr.objectives.clearance import MaxMinClearance
from benchmr.objectives.curvature import MinCurvature, total_turning
from benchmr.objectives.path_length import PathLength
from benchmr.objectives.weighted_sum import WeightedSum


class ClearanceObjective(ob.OptimizationObjective):
    """Maximise the smallest clearance (m): OMPL's MaximizeMinClearanceObjective algebra, benchmr's distance field.

    A motion's cost is the smallest clearance along its curve; costs combine by ``min``; a higher cost is better;
    the identity is +inf and the infinite (worst) cost −inf. Satisfied once a cost is at or above ``threshold``.
    """

    def __init__(self, space_information: Any, motion: MotionChecker, objective: MaxMinClearance) -> None:
        super().__init__(space_information)
        self._curve = motion.curve
        self._clearance = objective.clearance
        if objective.stop_at_first_solution:
            self._threshold = -math.inf
        elif objective.cost_threshold is None:
            self._threshold = math.inf
        else:
            self._threshold = float(objective.cost_threshold)
        self.setCostThreshold(ob.Cost(self._threshold))

    def stateCost(self, state: Any) -> Any:
        return ob.Cost(float(self._clearance(pose_array(state)[None, :2])[0]))

    def motionCost(self, a: Any, b: Any) -> Any:
        poses = self._curve(pose_array(a), pose_array(b))
        return ob.Cost(float(np.min(self._clearance(poses[:, :2]))))

    def combineCosts(self, a: Any, b: Any) -> Any:
        return a if a.value() < b.value() else b

    def isCostBetterThan(self, a: Any, b: Any) -> bool:
        return bool(a.value() > b.value() + 1e-9)

    def isSatisfied(self, cost: Any) -> bool:
        return bool(cost.value() >= self._threshold)

    def identityCost(self) -> Any:
        return ob.Cost(math.inf)

    def infiniteCost(self) -> Any:
        return ob.Cost(-math.inf)


class AdditiveCurveObjective(ob.OptimizationObjective):
    """Σ over motions of ``Σ_k weight_k · term_k(curve)``, each term measured on the steer function's curve:
    path length is the steer distance (m), curvature the curve's total turning (rad). Lower is better."""

    def __init__(self, space_information: Any, motion: MotionChecker, weights: dict[str, float],
                 threshold: float) -> None:
        super().__init__(space_information)
        self._curve = motion.curve
        self._distance = motion.distance
        self._length = weights.get("path_length", 0.0)
        self._turning = weights.get("min_curvature", 0.0)
        self.setCostThreshold(ob.Cost(threshold))

    def stateCost(self, state: Any) -> Any:
        return ob.Cost(0.0)

    def motionCost(self, a: Any, b: Any) -> Any:
        start, end = pose_array(a), pose_array(b)
        cost = 0.0
        if self._length:
            cost += self._length * self._distance(start, end)
        if self._turning:
            cost += self._turning * float(total_turning(np.ascontiguousarray(self._curve(start, end))))
        return ob.Cost(cost)


def weights_of(objective: Any) -> dict[str, float]:
    """The term weights of a curvature or weighted-sum objective."""
    if isinstance(objective, WeightedSum):
        return {key: weight for key, (weight, _) in objective.terms.items()}
    if isinstance(objective, MinCurvature):
        return {"min_curvature": 1.0}
    if isinstance(objective, PathLength):
        return {"path_length": 1.0}
    raise TypeError(f"no additive terms for objective {type(objective).__name__}")
