"""benchmr's own EST (Hsu, Latombe & Motwani 1997), compiled with numba: the tree planner that expands where its
tree is sparse. SBL (:mod:`benchmr.planners.sbl`) and STRIDE (:mod:`benchmr.planners.stride`) share this module's
planner class and compiled core (:mod:`benchmr.planners.density_core`).

Each iteration draws a node of the tree by a density estimate (EST: a cell of the (x, y) projection grid with
probability ∝ 1/(nodes in it), then one of its nodes uniformly, as OMPL's ``ProjEST`` with its grid and PDF), draws
the goal (probability ``goal_bias``; the whole motion to it is checked, as OMPL's EST does) or a state near the
node (OMPL's ``sampleUniformNear``: x, y within ``range`` of the node's, heading within min(range, π); uniform, or
with ``sampler: halton`` the next Halton point; the steer curve node→state cut at ``range`` of steer distance, as
benchmr's RRT cuts; ``range = 0`` takes 0.2 × the bounds' diagonal, as OMPL takes 0.2 of its space's extent) and
adds the motion's end when the motion is free (the planning core's
motion check, :mod:`benchmr.core.motion`). It stops at its first node within the goal tolerance. The grid's cells
are ``cell_size`` m (0: 1/20 of the bounds' larger side, OMPL's default projection cell size).

Counters as :mod:`benchmr.planners.native_rrt`: steer and collision time measured inside the compiled loop with
the time-stamp counter (:mod:`benchmr.planners.cycles`), ``planning_time`` around the whole compiled call. Units:
metres, radians, seconds.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from benchmr.collision.base import CollisionKernel
from benchmr.dynamics.steer import geometric_refusal
from benchmr.objectives.path_length import PathLength
from benchmr.planners import cycles, density_core
from benchmr.planners.base import Planner, PlanResult, PlanStatus, Problem, WaypointPath
from benchmr.planners.density_core import (
    BEST,
    COLLISION_TICKS,
    EDGES,
    FULL,
    ITERATIONS,
    N_COUNTERS,
    NODES,
    REMOVED,
    SAMPLES,
    SOLVED_TICKS,
    STEER_CALLS,
    STEER_TICKS,
    TESTED,
)
from benchmr.planners.native_rrt import NativeBackend, motion_kernel, specialized_module
from benchmr.sampling import check_sampler
from benchmr.sampling.halton import seed_offset
from benchmr.scenario import Scenario
from benchmr.steering.base import CompiledSteer, SteerFunction, SteerKernel


def specialized_density_core(steer: SteerKernel, collision: CollisionKernel) -> Any:
    """:mod:`benchmr.planners.density_core` compiled for one steer and one collision kernel, cached on disk (as
    :func:`benchmr.planners.native_rrt.specialized_core` does for RRT's core)."""
    return specialized_module(density_core, [], steer, collision)


def number(value: Any, key: str, who: str, low: float, high: float = math.inf) -> float:
    """``value`` as a float in [low, high], else ``ValueError`` naming the planner and the key."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"planner {who}: {key} must be a finite number, got {value!r}")
    if value < low or value > high:
        bound = f">= {low:g}" + ("" if high == math.inf else f" and <= {high:g}")
        raise ValueError(f"planner {who}: {key} must be {bound}, got {value!r}")
    return float(value)


def integer(value: Any, key: str, who: str, low: int) -> int:
    """``value`` as an int >= low, else ``ValueError`` naming the planner and the key."""
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise ValueError(f"planner {who}: {key} must be an integer >= {low}, got {value!r}")
    return int(value)


class DensityBackend(NativeBackend):
    """benchmr's compiled code; compiles (or loads) EST/SBL/STRIDE's core for the run's kernels in the parent."""

    def prepare_problem(self, scenario: Scenario, steer: SteerFunction, motion_check_step: float = 0.1) -> None:
        if isinstance(steer, CompiledSteer):
            problem = Problem(scenario, steer, scenario.collision_checker, PathLength(), 1.0, motion_check_step, 0)
            from benchmr.planners.sbl import NativeSBL  # here: sbl and stride import this module
            from benchmr.planners.stride import NativeSTRIDE

            for planner in (NativeEST(), NativeSTRIDE(), NativeSBL()):
                planner.warm_up(problem)


DENSITY_CLOCK = DensityBackend()


class NativeEST(Planner):
    """benchmr's compiled EST with any compiled steer function (see the module doc).

    Args:
        range: extension length (m, steer distance); 0: 0.2 × the diagonal of the environment's bounds.
        goal_bias: probability of drawing the goal pose.
        cell_size: side of the (x, y) projection grid's cells (m); 0: 1/20 of the bounds' larger side.
        max_nodes: the planner stops (and says so) when its tree holds this many nodes (arrays grow as needed).
        max_iterations: stop after this many iterations (0: no limit; for tests that must not depend on speed).
        sampler: ``uniform`` or ``halton`` (the k-th state sample is the Halton point of index offset + k).
    """

    name = "est"
    optimizing = False
    backend = DENSITY_CLOCK
    #: Hydra/YAML parameters reported in the record besides range
    reported: tuple[str, ...] = ("goal_bias", "cell_size", "max_nodes", "max_iterations", "sampler")

    def __init__(self, range: float = 0.0, goal_bias: float = 0.05, cell_size: float = 0.0,
                 max_nodes: int = 500_000, max_iterations: int = 0, sampler: str = "uniform") -> None:
        self.sampler = check_sampler(self.name, sampler)
        self.range = number(range, "range", self.name, 0.0)
        self.goal_bias = number(goal_bias, "goal_bias", self.name, 0.0, 1.0)
        self.cell_size = number(cell_size, "cell_size", self.name, 0.0)
        self.max_nodes = integer(max_nodes, "max_nodes", self.name, 2)
        self.max_iterations = integer(max_iterations, "max_iterations", self.name, 0)

    def check_compatible(self, steer: SteerFunction) -> None:
        refusal = geometric_refusal(steer, self.name)
        if refusal is not None:
            raise ValueError(refusal)
        if not isinstance(steer, CompiledSteer):
            raise ValueError(f"planner {self.name} needs a compiled steer function (numba kernels); "
                             f"{steer.name!r} is not one")

    def extension(self, problem: Problem) -> float:
        """The extension length (m): ``range``, or 0.2 × the diagonal of the environment's bounds."""
        box = problem.scenario.environment.bounds
        return self.range or 0.2 * math.hypot(box.x_max - box.x_min, box.y_max - box.y_min)

    def grid(self, problem: Problem) -> tuple[float, int, int]:
        """The projection grid: (cell side m, cells along x, cells along y)."""
        box = problem.scenario.environment.bounds
        width, height = box.x_max - box.x_min, box.y_max - box.y_min
        side = self.cell_size or max(width, height) / 20.0
        return side, max(1, math.ceil(width / side)), max(1, math.ceil(height / side))

    def parameters(self, extension: float, seed: int) -> dict[str, Any]:
        values: dict[str, Any] = {"range": extension, **{key: getattr(self, key) for key in self.reported}}
        if self.sampler == "halton":
            values["halton_offset"] = seed_offset(seed)
        return values

    def _run(self, core: Any, problem: Problem, limit_s: float, max_iterations: int,
             counters: np.ndarray) -> tuple[np.ndarray, ...]:
        """One compiled run; returns the core's arrays (EST: poses, parent, cost)."""
        scenario = problem.scenario
        steer = problem.steer.kernel()  # type: ignore[attr-defined]
        box = scenario.environment.bounds
        bounds = np.array([box.x_min, box.y_min, box.x_max, box.y_max], dtype=float)
        tolerance = np.array([scenario.goal_tolerance.position, scenario.goal_tolerance.heading])
        side, nx, ny = self.grid(problem)
        halton = self.sampler == "halton"
        offset = seed_offset(problem.seed) if halton else 0
        result: tuple[np.ndarray, ...] = core.expand(
            steer.params, motion_kernel(problem, self.name).args, np.asarray(scenario.start, dtype=float),
            np.asarray(scenario.goal, dtype=float), bounds, tolerance, problem.motion_check_step,
            problem.rotation_radius, self.extension(problem), self.goal_bias, side, nx, ny, *self._gnat(problem),
            int(limit_s * cycles.calibrate()), max_iterations, self.max_nodes, problem.seed, halton, offset,
            counters)
        return result

    def _gnat(self, problem: Problem) -> tuple[Any, ...]:
        """STRIDE's arguments of :func:`~benchmr.planners.density_core.expand` (EST: unused placeholders)."""
        return (False, False, 1.0, 2, 2, 2, 2, 3.0, 0.0)

    def _core(self, problem: Problem) -> Any:
        self.check_compatible(problem.steer)
        assert isinstance(problem.steer, CompiledSteer)
        return specialized_density_core(problem.steer.kernel(), motion_kernel(problem, self.name))

    def warm_up(self, problem: Problem) -> None:
        """Compile (or load from numba's cache) the compiled loop for ``problem``'s kernels; plans nothing much."""
        self._run(self._core(problem), problem, 0.0, 1, np.zeros(N_COUNTERS, dtype=np.int64))

    def _waypoints(self, arrays: tuple[np.ndarray, ...], counters: np.ndarray,
                   problem: Problem) -> tuple[np.ndarray, float | None]:
        """The path (poses from the start) and its cost (m), or an empty path and None."""
        poses, parent, cost = arrays
        best = int(counters[BEST])
        if best < 0:
            return np.zeros((0, 3)), None
        chain = [best]
        while parent[chain[-1]] >= 0:
            chain.append(int(parent[chain[-1]]))
        return poses[chain[::-1]].copy(), float(cost[best])

    def solve(self, problem: Problem) -> PlanResult:
        if not (math.isfinite(problem.time_limit) and problem.time_limit > 0):
            raise ValueError(f"planner {self.name}: time_limit must be a finite number > 0 (s), got "
                             f"{problem.time_limit!r}")
        core = self._core(problem)
        rate = cycles.calibrate()
        self._run(core, problem, 0.0, 1, np.zeros(N_COUNTERS, dtype=np.int64))  # compile before the clock starts
        counters = np.zeros(N_COUNTERS, dtype=np.int64)
        started = time.perf_counter()
        arrays = self._run(core, problem, problem.time_limit, self.max_iterations, counters)
        planning_time = time.perf_counter() - started
        waypoints, path_cost = self._waypoints(arrays, counters, problem)
        status: PlanStatus = "failed" if path_cost is None else "exact"
        message = (f"{counters[ITERATIONS]} iterations, {counters[NODES]} nodes, {counters[EDGES]} edges checked, "
                   f"{counters[SAMPLES]} state samples")
        if counters[REMOVED]:
            message += f", {counters[REMOVED]} nodes removed by lazy checks"
        if status == "exact":
            message += f"; first solution after {counters[SOLVED_TICKS] / rate:.6f} s"
        if self.sampler == "halton":
            message += f"; sampler halton, index offset {seed_offset(problem.seed)} (from seed {problem.seed})"
        if counters[FULL]:
            message += f"; stopped: the tree is full (max_nodes = {self.max_nodes})"
        if self.max_iterations and counters[ITERATIONS] >= self.max_iterations and status == "failed":
            message += f"; stopped after max_iterations = {self.max_iterations}"
        if status == "failed":
            message += "; no solution"
        #: the last solve's statistics, for callers and tests: iterations, nodes, edges checked, removed nodes
        self.last_counts = {"iterations": int(counters[ITERATIONS]), "nodes": int(counters[NODES]),
                            "edges_checked": int(counters[EDGES]), "removed": int(counters[REMOVED])}
        return PlanResult(
            status=status, path=WaypointPath(waypoints), planning_time_s=planning_time, nodes=int(counters[NODES]),
            cost=path_cost, collision_checks=int(counters[TESTED]),
            collision_time_s=float(counters[COLLISION_TICKS]) / rate, steer_calls=int(counters[STEER_CALLS]),
            steer_time_s=float(counters[STEER_TICKS]) / rate, progress=[], message=message,
            parameters=self.parameters(self.extension(problem), problem.seed),
            nearest_metric=f"{problem.steer.name} distance (exact: the steer function's own)")

