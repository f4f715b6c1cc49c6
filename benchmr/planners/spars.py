"""benchmr's own sparse roadmap spanners, compiled with numba: SPARS (Dobson, Krontiris & Bekris, "Sparse roadmap
spanners", WAFR 2012; OMPL's ``ompl::geometric::SPARS``) and SPARS2 (Dobson & Bekris, "Improving sparse roadmap
spanners", ICRA 2013; OMPL's ``SPARStwo``). The compiled core is :mod:`benchmr.planners.spars_core`.

Both grow a sparse graph S whose nodes are added by four criteria, tried in order for each valid state sample q
(uniform, or with ``sampler: halton`` the next Halton point): **coverage** (no node of S within Δ sees q: q becomes
a guard), **connectivity** (q sees nodes of S within Δ in different components: q joins them), **interface** (q's
two nearest nodes within Δ see q but share no edge: they are joined directly when their motion is free, else
through q) and **quality** (the spanner property: a path through S between two nodes of S next to each other must
not be longer than ``stretch_factor`` × the path the sample reveals; else a shortcut joins S). Δ =
``sparse_delta_fraction`` × the environment's maximum extent, δ = ``dense_delta_fraction`` × that extent (the
diagonal of its bounds, m; OMPL takes its state space's maximum extent). SPARS keeps a dense graph D of every
sample (each joined to its k = ⌈(e + e/3) log n⌉ nearest, OMPL's KStarStrategy) and judges quality on the shortest
paths of D between the interfaces of S's nodes (a node of D is on the interface of its representative, the nearest
node of S within Δ it sees, and another when a neighbour in D within δ has the other); SPARS2 keeps no D: it
stores per node v of S and pair (r, r') of its neighbours two interface points (a sample near q seen by v and a
witness within δ of it seen by r or r') and tests the stretch on them (OMPL's ``InterfaceData``).

Distances are the steer function's own, and edges are the steer function's curves, checked with the planning
core's counted motion check (margin included). A roadmap is undirected, so the planners refuse a one-way steer
function (Dubins, CC-Dubins, POSQ: the curve b→a is not the reversed curve a→b): the core would need both motions
of an edge free and take the larger distance, and then the way back between near poses, a loop longer than Δ,
leaves almost every sample a guard without edges (measured, Dubins r = 4 m on a 40 × 40 m map: 1,403 sparse nodes,
10 edges after 1,500 iterations).

One query per run, as OMPL's ``solve()``: start and goal are the first two nodes of S; the roadmap grows until
``max_failures`` consecutive samples add nothing to S (SPARS counts a sample that fails every criterion, SPARS2 every
sample until one adds), the time limit, or, with the objective's ``stop_at_first_solution``, start and goal being
connected (OMPL stops there only when the path satisfies the objective, whose path-length threshold of 0 never is).
The path is then the shortest path through S (Dijkstra by the steer distances); ``failed`` when S does not connect
them. The record's ``planner_parameters.roadmap`` holds the sizes (sparse and dense nodes and edges, guards by
criterion), the iterations, samples and why the growth stopped. Units: metres, radians, seconds.
"""

from __future__ import annotations

import heapq
import math
import time
from typing import Any

import numpy as np

from benchmr.collision.base import CollisionKernel
from benchmr.dynamics.steer import geometric_refusal
from benchmr.objectives.path_length import PathLength
from benchmr.planners import cycles, spars_core
from benchmr.planners.base import Planner, PlanResult, PlanStatus, Problem, WaypointPath
from benchmr.planners.est import integer, number
from benchmr.planners.native_rrt import NativeBackend, specialized_module
from benchmr.planners.spars_core import COLLISION_TICKS as COLLISION_TICKS_SLOT
from benchmr.planners.spars_core import (
    CONNECTED_ITERATION,
    CONNECTED_TICKS,
    CONNECTIVITY,
    COVERAGE,
    DENSE_EDGES,
    DENSE_NODES,
    FAILURES,
    INTERFACE,
    ITERATIONS,
    MOTIONS,
    N_COUNTERS,
    QUALITY,
    SAMPLES,
    SPARSE_EDGES,
    SPARSE_NODES,
    STEER_CALLS,
    STEER_TICKS,
    STOP,
    TESTED,
)
from benchmr.sampling import check_sampler
from benchmr.sampling.halton import seed_offset
from benchmr.scenario import Scenario
from benchmr.steering.base import CompiledSteer, SteerFunction, SteerKernel

#: why the growth stopped, by counters[STOP]
STOP_REASONS = {spars_core.STOP_FAILURES: "max_failures consecutive failures", spars_core.STOP_TIME: "time limit",
                spars_core.STOP_CONNECTED: "start and goal connected (stop_at_first_solution)",
                spars_core.STOP_FULL: "the sparse graph is full (max_nodes)",
                spars_core.STOP_ITERATIONS: "max_iterations"}


def specialized_spars_core(steer: SteerKernel, collision: CollisionKernel) -> Any:
    """:mod:`benchmr.planners.spars_core` compiled for one steer and one collision kernel, cached on disk (as
    :func:`benchmr.planners.native_rrt.specialized_core` does for RRT's core)."""
    return specialized_module(spars_core, ["benchmr.planners.rrt_core", "benchmr.planners.density_core"], steer,
                              collision)


class SparsBackend(NativeBackend):
    """benchmr's compiled code; compiles (or loads) the spanners' core for the run's kernels in the parent."""

    def prepare_problem(self, scenario: Scenario, steer: SteerFunction, motion_check_step: float = 0.1) -> None:
        if isinstance(steer, CompiledSteer):
            problem = Problem(scenario, steer, scenario.collision_checker, PathLength(), 1.0, motion_check_step, 0)
            NativeSPARS().warm_up(problem)


SPARS_CLOCK = SparsBackend()


class NativeSPARS(Planner):
    """benchmr's compiled SPARS with any compiled steer function (see the module doc).

    Args:
        stretch_factor: the spanner's stretch t (> 1): roadmap paths at most t × the dense graph's (OMPL: 3).
        sparse_delta_fraction: Δ as a fraction of the maximum extent (OMPL: 0.25).
        dense_delta_fraction: δ as a fraction of the maximum extent (OMPL: 0.001).
        max_failures: consecutive failed samples that end the growth (OMPL: SPARS 1000, SPARS2 5000).
        max_nodes: the growth stops when the sparse graph holds about this many nodes (its arrays grow as needed).
        max_iterations: stop after this many iterations (0: no limit; for tests that must not depend on speed).
        sampler: ``uniform`` or ``halton`` (the k-th state sample is the Halton point of index offset + k).
    """

    name = "spars"
    optimizing = False
    backend = SPARS_CLOCK
    dense = True
    default_failures = 1000

    def __init__(self, stretch_factor: float = 3.0, sparse_delta_fraction: float = 0.25,
                 dense_delta_fraction: float = 0.001, max_failures: int | None = None, max_nodes: int = 100_000,
                 max_iterations: int = 0, sampler: str = "uniform") -> None:
        self.sampler = check_sampler(self.name, sampler)
        self.stretch_factor = number(stretch_factor, "stretch_factor", self.name, 1.0)
        if self.stretch_factor <= 1.0:
            raise ValueError(f"planner {self.name}: stretch_factor must be > 1, got {stretch_factor!r}")
        self.sparse_delta_fraction = number(sparse_delta_fraction, "sparse_delta_fraction", self.name, 0.0, 1.0)
        self.dense_delta_fraction = number(dense_delta_fraction, "dense_delta_fraction", self.name, 0.0, 1.0)
        if self.sparse_delta_fraction <= 0.0:
            raise ValueError(f"planner {self.name}: sparse_delta_fraction must be > 0, got {sparse_delta_fraction!r}")
        self.max_failures = integer(self.default_failures if max_failures is None else max_failures,
                                    "max_failures", self.name, 1)
        self.max_nodes = integer(max_nodes, "max_nodes", self.name, 100)
        self.max_iterations = integer(max_iterations, "max_iterations", self.name, 0)
        #: the last solve's roadmap: ``spars_core.build``'s arrays and counters (for callers and tests)
        self.last_roadmap: tuple = ()
        self.last_counters = np.zeros(N_COUNTERS, dtype=np.int64)

    def check_compatible(self, steer: SteerFunction) -> None:
        refusal = geometric_refusal(steer, self.name)
        if refusal is not None:
            raise ValueError(refusal)
        if not isinstance(steer, CompiledSteer):
            raise ValueError(f"planner {self.name} needs a compiled steer function (numba kernels); "
                             f"{steer.name!r} is not one")
        if not steer.symmetric:
            raise ValueError(
                f"planner {self.name} builds an undirected roadmap, which the one-way steer function "
                f"{steer.name!r} does not connect: its way back between near poses is a loop longer than the "
                f"visibility range, so almost every sample becomes a guard without edges (measured: dubins r = 4 m, "
                f"1,500 iterations, 1,403 sparse nodes, 10 edges). Use steer=reeds_shepp, cc_reeds_shepp, "
                f"hc_reeds_shepp or linear")

    def extent(self, problem: Problem) -> float:
        """The maximum extent (m): the diagonal of the environment's bounds."""
        box = problem.scenario.environment.bounds
        return math.hypot(box.x_max - box.x_min, box.y_max - box.y_min)

    def deltas(self, problem: Problem) -> tuple[float, float]:
        """(Δ, δ) in m."""
        extent = self.extent(problem)
        return self.sparse_delta_fraction * extent, self.dense_delta_fraction * extent

    def _core(self, problem: Problem) -> Any:
        self.check_compatible(problem.steer)
        assert isinstance(problem.steer, CompiledSteer)
        return specialized_spars_core(problem.steer.kernel(), problem.checker.kernel(problem.motion.margin))

    def _run(self, core: Any, problem: Problem, limit_s: float, max_iterations: int,
             counters: np.ndarray) -> tuple[np.ndarray, ...]:
        scenario = problem.scenario
        steer = problem.steer.kernel()  # type: ignore[attr-defined]
        box = scenario.environment.bounds
        bounds = np.array([box.x_min, box.y_min, box.x_max, box.y_max], dtype=float)
        sparse_delta, dense_delta = self.deltas(problem)
        halton = self.sampler == "halton"
        offset = seed_offset(problem.seed) if halton else 0
        result: tuple[np.ndarray, ...] = core.build(
            steer.params, problem.checker.kernel(problem.motion.margin).args, bool(problem.steer.symmetric),
            np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float), bounds,
            problem.motion_check_step, problem.rotation_radius, self.dense, sparse_delta, dense_delta,
            self.stretch_factor, self.max_failures, int(limit_s * cycles.calibrate()), max_iterations,
            self.max_nodes, bool(problem.objective.stop_at_first_solution), problem.seed, halton, offset, counters)
        return result

    def warm_up(self, problem: Problem) -> None:
        """Compile (or load from numba's cache) the compiled loop for ``problem``'s kernels; plans nothing much."""
        self._run(self._core(problem), problem, 0.0, 1, np.zeros(N_COUNTERS, dtype=np.int64))

    def roadmap_path(self, source: int, target: int) -> tuple[list[int], float | None]:
        """The shortest path through the last solve's sparse graph from node ``source`` to ``target`` (node indices,
        its length in m by the steer distances), or ``([], None)`` when they are not connected."""
        head, to, weight, nxt = self.last_roadmap[2:6]
        dist = {source: 0.0}
        prev: dict[int, int] = {}
        heap = [(0.0, source)]
        done: set[int] = set()
        while heap:
            d, u = heapq.heappop(heap)
            if u in done:
                continue
            done.add(u)
            if u == target:
                chain = [u]
                while chain[-1] != source:
                    chain.append(prev[chain[-1]])
                return chain[::-1], d
            e = int(head[u])
            while e >= 0:
                v, alt = int(to[e]), d + float(weight[e])
                if alt < dist.get(v, math.inf):
                    dist[v] = alt
                    prev[v] = u
                    heapq.heappush(heap, (alt, v))
                e = int(nxt[e])
        return [], None

    def roadmap(self) -> dict[str, Any]:
        """The last solve's roadmap size and growth, as the record keeps it."""
        c = self.last_counters
        kinds = self.last_roadmap[1] if self.last_roadmap else np.zeros(0, dtype=np.int64)
        return {"sparse_nodes": int(c[SPARSE_NODES]), "sparse_edges": int(c[SPARSE_EDGES]),
                "dense_nodes": int(c[DENSE_NODES]), "dense_edges": int(c[DENSE_EDGES]),
                "guards": {name: int(np.count_nonzero(kinds == value)) for name, value in (
                    ("coverage", spars_core.COVERAGE_GUARD), ("connectivity", spars_core.CONNECTIVITY_GUARD),
                    ("interface", spars_core.INTERFACE_GUARD), ("quality", spars_core.QUALITY_GUARD))},
                "additions": {"coverage": int(c[COVERAGE]), "connectivity": int(c[CONNECTIVITY]),
                              "interface": int(c[INTERFACE]), "quality": int(c[QUALITY])},
                "iterations": int(c[ITERATIONS]), "samples": int(c[SAMPLES]),
                "consecutive_failures": int(c[FAILURES]), "motions_checked": int(c[MOTIONS]),
                "connected_at_iteration": int(c[CONNECTED_ITERATION]),
                "connected_after_s": (float(c[CONNECTED_TICKS]) / cycles.calibrate()
                                      if c[CONNECTED_ITERATION] >= 0 else None),
                "stopped_by": STOP_REASONS.get(int(c[STOP]), "unknown")}

    def parameters(self, problem: Problem) -> dict[str, Any]:
        sparse_delta, dense_delta = self.deltas(problem)
        values: dict[str, Any] = {
            "stretch_factor": self.stretch_factor, "sparse_delta_fraction": self.sparse_delta_fraction,
            "dense_delta_fraction": self.dense_delta_fraction, "max_failures": self.max_failures,
            "max_nodes": self.max_nodes, "max_iterations": self.max_iterations, "sampler": self.sampler,
            "sparse_delta": sparse_delta, "dense_delta": dense_delta, "roadmap": self.roadmap()}
        if self.sampler == "halton":
            values["halton_offset"] = seed_offset(problem.seed)
        return values

    def solve(self, problem: Problem) -> PlanResult:
        if not (math.isfinite(problem.time_limit) and problem.time_limit > 0):
            raise ValueError(f"planner {self.name}: time_limit must be a finite number > 0 (s), got "
                             f"{problem.time_limit!r}")
        core = self._core(problem)
        rate = cycles.calibrate()
        self._run(core, problem, 0.0, 1, np.zeros(N_COUNTERS, dtype=np.int64))  # compile before the clock starts
        counters = np.zeros(N_COUNTERS, dtype=np.int64)
        started = time.perf_counter()
        self.last_roadmap = self._run(core, problem, problem.time_limit, self.max_iterations, counters)
        self.last_counters = counters
        nodes, path_cost = self.roadmap_path(0, 1)
        planning_time = time.perf_counter() - started
        waypoints = self.last_roadmap[0][nodes].copy() if nodes else np.zeros((0, 3))
        status: PlanStatus = "exact" if nodes else "failed"
        roadmap = self.roadmap()
        message = (f"{roadmap['iterations']} iterations, {roadmap['samples']} state samples; sparse graph "
                   f"{roadmap['sparse_nodes']} nodes, {roadmap['sparse_edges']} edges")
        if self.dense:
            message += f"; dense graph {roadmap['dense_nodes']} nodes, {roadmap['dense_edges']} edges"
        message += f"; stopped by {roadmap['stopped_by']}"
        if status == "exact":
            message += (f"; start and goal connected after {counters[CONNECTED_TICKS] / rate:.6f} s "
                        f"(iteration {roadmap['connected_at_iteration']})")
        else:
            message += "; start and goal not connected"
        if self.sampler == "halton":
            message += f"; sampler halton, index offset {seed_offset(problem.seed)} (from seed {problem.seed})"
        return PlanResult(
            status=status, path=WaypointPath(waypoints), planning_time_s=planning_time,
            nodes=roadmap["sparse_nodes"] + roadmap["dense_nodes"], cost=path_cost,
            collision_checks=int(counters[TESTED]), collision_time_s=float(counters[COLLISION_TICKS_SLOT]) / rate,
            steer_calls=int(counters[STEER_CALLS]), steer_time_s=float(counters[STEER_TICKS]) / rate, progress=[],
            message=message, parameters=self.parameters(problem),
            nearest_metric=f"{problem.steer.name} distance (exact: the steer function's own)")


class NativeSPARS2(NativeSPARS):
    """benchmr's compiled SPARS2 (OMPL's SPARStwo): SPARS without the dense graph (see the module doc); the
    parameters as :class:`NativeSPARS`'s, ``max_failures`` defaulting to OMPL's 5000."""

    name = "spars2"
    dense = False
    default_failures = 5000
