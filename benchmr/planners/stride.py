"""benchmr's own STRIDE (Gipson, Moll & Kavraki 2013), compiled with numba: EST guided by a GNAT's density estimate.

As :class:`benchmr.planners.est.NativeEST` (the same sampling near a node, cut at ``range`` of steer distance, goal
bias, motion check and stop at the first solution), but the node to expand is drawn from a GNAT (Brin 1995) of the
tree with OMPL's sampler: down from the root, an internal node's pivot with probability 1/(its subtree's size),
else a child with weight r^estimated_dimension / (its subtree's size), r its range radius; in a leaf one element
uniformly. The GNAT splits a leaf of more than ``max_pts_per_leaf`` elements into ``degree`` children (pivots by
greedy k-centres; children's degrees between ``min_degree`` and ``max_degree``). Its metric is the (x, y)
distance with ``use_projected_distance``, else max(‖Δp‖, ρ·|Δθ|) with ρ the turning radius of the steer function's
nearest metric (1 m when it has none): a metric, and a lower bound of the Dubins / Reeds-Shepp length. As OMPL's
STRIDE, a colliding motion's free part is kept when it is more than ``min_valid_path_fraction`` of the motion (its
end re-checked as a motion of its own). Parameters: OMPL's names and defaults (``estimated_dimension`` 3: SE(2)'s).
"""

from __future__ import annotations

from typing import Any

from benchmr.planners.base import Problem
from benchmr.planners.est import NativeEST, integer, number


class NativeSTRIDE(NativeEST):
    """benchmr's compiled STRIDE with any compiled steer function (see the module doc).

    Args:
        range, goal_bias, max_nodes, max_iterations, sampler: as :class:`~benchmr.planners.est.NativeEST`.
        use_projected_distance: the GNAT's metric is the (x, y) distance (else the pose metric of the module doc).
        degree, min_degree, max_degree: a GNAT node's number of children, and its bounds after a split.
        max_pts_per_leaf: elements a GNAT leaf holds before it splits.
        estimated_dimension: d of the density weight r^d / subtree size.
        min_valid_path_fraction: the least free fraction of a colliding motion that is kept.
    """

    name = "stride"
    reported = ("goal_bias", "use_projected_distance", "degree", "min_degree", "max_degree", "max_pts_per_leaf",
                "estimated_dimension", "min_valid_path_fraction", "max_nodes", "max_iterations", "sampler")

    def __init__(self, range: float = 0.0, goal_bias: float = 0.05, use_projected_distance: bool = False,
                 degree: int = 16, max_degree: int = 18, min_degree: int = 12, max_pts_per_leaf: int = 6,
                 estimated_dimension: float = 3.0, min_valid_path_fraction: float = 0.2,
                 max_nodes: int = 500_000, max_iterations: int = 0, sampler: str = "uniform") -> None:
        super().__init__(range, goal_bias, 0.0, max_nodes, max_iterations, sampler)
        if not isinstance(use_projected_distance, bool):
            raise ValueError(f"planner {self.name}: use_projected_distance must be true or false, got "
                             f"{use_projected_distance!r}")
        self.use_projected_distance = use_projected_distance
        self.degree = integer(degree, "degree", self.name, 2)
        self.min_degree = integer(min_degree, "min_degree", self.name, 2)
        self.max_degree = integer(max_degree, "max_degree", self.name, 2)
        if not self.min_degree <= self.degree <= self.max_degree:
            raise ValueError(f"planner {self.name}: min_degree <= degree <= max_degree must hold, got "
                             f"{self.min_degree}, {self.degree}, {self.max_degree}")
        self.max_pts_per_leaf = integer(max_pts_per_leaf, "max_pts_per_leaf", self.name, 1)
        self.estimated_dimension = number(estimated_dimension, "estimated_dimension", self.name, 1.0)
        self.min_valid_path_fraction = number(min_valid_path_fraction, "min_valid_path_fraction", self.name, 0.0,
                                              1.0)

    def _gnat(self, problem: Problem) -> tuple[Any, ...]:
        metric = problem.steer.nearest_metric
        radius = float(metric.turning_radius or 0.0) if metric.kind in ("dubins", "reeds_shepp") else 0.0
        return (True, self.use_projected_distance, radius or 1.0, self.degree, self.min_degree, self.max_degree,
                self.max_pts_per_leaf, self.estimated_dimension, self.min_valid_path_fraction)
