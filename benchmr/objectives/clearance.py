"""The maximum-minimum-clearance objective: maximise the smallest distance (m) between the path and the obstacles."""

from __future__ import annotations

import numpy as np

from benchmr.environments.base import Environment
from benchmr.geometry import as_path
from benchmr.objectives.base import Objective


class MaxMinClearance(Objective):
    """The smallest clearance (m) over a path's states; planners *maximise* it.

    Clearance is the environment's distance field (:meth:`Environment.clearance`): grids, the exact Euclidean
    distance field interpolated bilinearly; polygon worlds, the exact distance to the nearest obstacle. The cost
    of a path is exactly the ``min_clearance`` metric of the same states. The objective measures in the
    environment it is bound to (:meth:`bind`; every Problem binds its environment).

    ``cost_threshold`` (m): stop once the best path's smallest clearance is at or *above* it; ``None``: never.
    """

    name = "max_min_clearance"
    #: higher costs are better
    maximize = True

    def __init__(self, cost_threshold: float | None = None, stop_at_first_solution: bool = False) -> None:
        super().__init__(cost_threshold, stop_at_first_solution)
        self.environment: Environment | None = None

    def bind(self, environment: Environment) -> None:
        """Measure clearance in ``environment`` from now on."""
        self.environment = environment

    def clearance(self, xy: np.ndarray) -> np.ndarray:
        """The clearance (m) at ``(N, 2)`` points of the bound environment."""
        if self.environment is None:
            raise ValueError(
                f"objective {self.name}: clearance needs an environment; call bind(environment) first (every "
                "Problem binds its environment)"
            )
        return np.asarray(self.environment.clearance(np.ascontiguousarray(xy, dtype=float)), dtype=float)

    def path_cost(self, states: np.ndarray) -> float:
        """min over the states of the clearance at their (x, y) (m); +inf for an empty path or an obstacle-free map."""
        path = as_path(states)
        if len(path) == 0:
            return float("inf")
        return float(np.min(self.clearance(path[:, :2])))
