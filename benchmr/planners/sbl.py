"""benchmr's own SBL (Sánchez & Latombe 2003), compiled with numba: single-query, bidirectional, lazy.

Two trees, one from the start and one from the goal, expanded in turn: a node drawn by its tree's (x, y)
projection grid (a cell with probability ∝ 1/(nodes in it), then one of its nodes, as OMPL's SBL), a state near it
(as :class:`benchmr.planners.est.NativeEST`), cut at ``range`` of steer distance along the curve, kept when the
state itself is free: its edge is not checked yet. Edges are curves in the direction the path drives them (parent
→ node in the start tree, node → parent in the goal tree), so one-way steer functions work. When the new node's
cell holds nodes of the other tree, one of them is drawn and a node of its pose is joined to the new one; then the
edges on both paths to the roots are checked from the roots out, and the first that collides is removed with the
subtree below it (OMPL's ``isPathValid`` and ``removeMotion``). A solution is returned only when every edge on it
has been checked free. SBL has no goal bias (OMPL's has none).
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from benchmr.planners import cycles
from benchmr.planners.base import Problem
from benchmr.planners.density_core import GOAL_SIDE, START_SIDE
from benchmr.planners.est import NativeEST
from benchmr.planners.native_rrt import motion_kernel
from benchmr.sampling.halton import seed_offset


class NativeSBL(NativeEST):
    """benchmr's compiled SBL with any compiled steer function (see the module doc).

    Args:
        range, cell_size, max_nodes, max_iterations, sampler: as :class:`~benchmr.planners.est.NativeEST`.
    """

    name = "sbl"
    reported = ("cell_size", "max_nodes", "max_iterations", "sampler")

    def __init__(self, range: float = 0.0, cell_size: float = 0.0, max_nodes: int = 500_000,
                 max_iterations: int = 0, sampler: str = "uniform") -> None:
        super().__init__(range, 0.0, cell_size, max_nodes, max_iterations, sampler)

    def _run(self, core: Any, problem: Problem, limit_s: float, max_iterations: int,
             counters: np.ndarray) -> tuple[np.ndarray, ...]:
        scenario = problem.scenario
        box = scenario.environment.bounds
        side, nx, ny = self.grid(problem)
        halton = self.sampler == "halton"
        result: tuple[np.ndarray, ...] = core.sbl(
            problem.steer.kernel().params,  # type: ignore[attr-defined]
            motion_kernel(problem, self.name).args,  # the motion check's kernel, as the core's
            np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float),
            np.array([box.x_min, box.y_min, box.x_max, box.y_max], dtype=float), problem.motion_check_step,
            problem.rotation_radius, self.extension(problem), side, nx, ny, int(limit_s * cycles.calibrate()),
            max_iterations, self.max_nodes, problem.seed, halton, seed_offset(problem.seed) if halton else 0,
            counters)
        #: the last run's per-node edge flags (True: the edge to the parent has been checked free), for tests
        self.last_valid = result[3]
        return result

    def _waypoints(self, arrays: tuple[np.ndarray, ...], counters: np.ndarray,
                   problem: Problem) -> tuple[np.ndarray, float | None]:
        poses, parent = arrays[0], arrays[1]
        start_side, goal_side = int(counters[START_SIDE]), int(counters[GOAL_SIDE])
        if start_side < 0:
            return np.zeros((0, 3)), None
        chain = [start_side]
        while parent[chain[-1]] >= 0:
            chain.append(int(parent[chain[-1]]))
        back = [goal_side]
        while parent[back[-1]] >= 0:
            back.append(int(parent[back[-1]]))
        #: the last solution's node indices, from the start to the goal (the joining pose once), for tests
        self.last_path_nodes = chain[::-1] + back[1:]
        waypoints = poses[self.last_path_nodes].copy()
        cost = sum(problem.steer.distance(a, b) for a, b in itertools.pairwise(waypoints))
        return waypoints, float(cost)
