"""A weighted sum of additive objectives (path length and curvature), the weights in YAML."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from benchmr.objectives.base import Objective
from benchmr.objectives.curvature import MinCurvature
from benchmr.objectives.path_length import PathLength

#: the objectives a weighted sum may combine: their costs add up along a path, so a planner's cost-to-come is a sum
ADDITIVE_TERMS: dict[str, type[Objective]] = {"path_length": PathLength, "min_curvature": MinCurvature}


class WeightedSum(Objective):
    """Σ_k weight_k · cost_k of a path, over the named terms (``{path_length: 1.0, min_curvature: 2.0}``).

    Only additive objectives can be summed so that a planner's per-motion costs add up to the path's cost:
    ``max_min_clearance`` (a minimum over the path) is refused with a message.
    """

    name = "weighted_sum"

    def __init__(self, weights: Mapping[str, float], cost_threshold: float | None = None,
                 stop_at_first_solution: bool = False) -> None:
        super().__init__(cost_threshold, stop_at_first_solution)
        if not weights:
            raise ValueError("objective weighted_sum: weights must name at least one term, e.g. {path_length: 1.0}")
        self.terms: dict[str, tuple[float, Objective]] = {}
        for key, weight in dict(weights).items():
            if key not in ADDITIVE_TERMS:
                reason = (" (a minimum over the path, not a sum: a planner could not add its motion costs)"
                          if key == "max_min_clearance" else "")
                raise ValueError(f"objective weighted_sum: weights.{key} is not a summable objective{reason}; "
                                 f"expected some of {', '.join(ADDITIVE_TERMS)}")
            if isinstance(weight, bool) or not isinstance(weight, int | float) or not weight >= 0:
                raise ValueError(f"objective weighted_sum: weights.{key} must be a number >= 0, got {weight!r}")
            self.terms[key] = (float(weight), ADDITIVE_TERMS[key]())

    def path_cost(self, states: np.ndarray) -> float:
        """Σ weight · cost of each term on ``states``."""
        return float(sum(weight * term.path_cost(states) for weight, term in self.terms.values()))
