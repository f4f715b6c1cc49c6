"""benchmr's own RRT# (Arslan & Tsiotras 2013) and SST (Li, Littlefield & Bekris 2016), compiled with numba on the
same core as :mod:`benchmr.planners.native_rrt` (any compiled steer function: nearest neighbours, extension and
edges by its own distance and curve; grids and polygon worlds; ``sampler: halton``; the growing tree and the
bucket grid of :mod:`benchmr.planners.rrt_core`).

RRT# follows OMPL's ``RRTsharp`` (k-nearest, no informed sampling or pruning): a new vertex is extended from its
nearest as RRT does and joined by checked edges, both ways, to its k = ⌈k_rrt·log n⌉ nearest vertices; replanning
then makes every promising vertex consistent (its cost-to-come g equal to the least g(u) + c(u, v) over its
in-edges), least key first, so the tree always holds the shortest paths of the graph to the promising vertices.

SST follows OMPL's geometric ``SST``: best-first selection among active nodes within ``selection_radius`` of a
sample (else the nearest), extension by at most ``range`` (half of the time a random propagation, OMPL's
monteCarloProp), and a witness set of radius ``pruning_radius`` whose witnesses keep one active node each (the
cheapest that reached it); replaced nodes become inactive and inactive leaves are pruned, as the paper has it
(OMPL 2.0's SST never marks a replaced node inactive, so it prunes nothing).

Both record each improvement of their best cost with its time.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from benchmr.planners.native_rrt import NativeBackend, NativeRRT, _number
from benchmr.planners.rrt_core import ACTIVE, EDGES, WITNESSES


class NativeRRTSharp(NativeRRT):
    """RRT# (Arslan & Tsiotras 2013), as OMPL's ``RRTsharp`` with k-nearest neighbours (see the module doc).

    Args:
        range, goal_bias, max_nodes, sampler: as :class:`benchmr.planners.native_rrt.NativeRRT`.
        rewire_factor: scales k_rrt = rewire_factor · e · (1 + 1/3), as OMPL's ``rewire_factor``.
    """

    name = "rrt_sharp"
    optimizing = True
    star = True

    def __init__(self, range: float = 0.0, goal_bias: float = 0.05, rewire_factor: float = 1.1,
                 max_nodes: int = 500_000, sampler: str = "uniform") -> None:
        super().__init__(range, goal_bias, max_nodes, sampler)
        self.rewire_factor = _number(rewire_factor, "rewire_factor", self.name, 1.0)

    def _grow(self, core: Any, head: tuple, nearest: tuple, clock: tuple) -> tuple:
        return core.sharp_grow(*head, *nearest, *clock, self.rewire_factor)

    def _counted(self, counters: np.ndarray) -> str:
        return f", {counters[EDGES]} graph edges"


class NativeSST(NativeRRT):
    """SST (Li, Littlefield & Bekris 2016), as OMPL's geometric ``SST`` (see the module doc).

    Args:
        range, goal_bias, max_nodes, sampler: as :class:`benchmr.planners.native_rrt.NativeRRT` (``range`` 0 is
            self-configured, as for benchmr's other planners; OMPL's SST keeps a fixed 5 m).
        selection_radius: δ_BN (m, steer distance): the best-first selection's radius around a sample (OMPL: 5).
        pruning_radius: δ_s (m, steer distance): a witness's radius (OMPL: 3).
    """

    name = "sst"
    optimizing = True

    def __init__(self, range: float = 0.0, goal_bias: float = 0.05, selection_radius: float = 5.0,
                 pruning_radius: float = 3.0, max_nodes: int = 500_000, sampler: str = "uniform") -> None:
        super().__init__(range, goal_bias, max_nodes, sampler)
        self.selection_radius = _number(selection_radius, "selection_radius", self.name, 0.0, open_low=True)
        self.pruning_radius = _number(pruning_radius, "pruning_radius", self.name, 0.0, open_low=True)

    def _grow(self, core: Any, head: tuple, nearest: tuple, clock: tuple) -> tuple:
        return core.sst_grow(*head, *nearest, *clock, self.selection_radius, self.pruning_radius)

    def _counted(self, counters: np.ndarray) -> str:
        return f", {counters[ACTIVE]} active nodes, {counters[WITNESSES]} witnesses"

    def parameters(self, extension: float, seed: int) -> dict[str, Any]:
        values = super().parameters(extension, seed)
        values.update(selection_radius=self.selection_radius, pruning_radius=self.pruning_radius)
        return values


NativeRRTSharp.backend = NativeBackend(NativeRRTSharp)
NativeSST.backend = NativeBackend(NativeSST)
