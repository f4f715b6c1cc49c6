"""SST, Stable Sparse RRT (Li, Littlefield & Bekris, IJRR 2016), with forward propagation of a model: benchmr's
own compiled planner (the ompl wheel cannot construct OMPL's ``control::SST``).

Each iteration (OMPL's ``control::SST``, which follows the paper):

1. *Best-first selection*: draw a state (the goal with probability ``goal_bias``, else a state sample: uniform,
   or with ``sampler="halton"`` the next Halton point, index offset from the run's seed); among the active nodes within
   ``selection_radius`` (δ_BN) of it take the one of least cost, or the nearest active node when none is that
   close.
2. *Monte-Carlo propagation*: a uniformly random control for a uniformly random number of propagation steps in
   [``min_control_duration``, ``max_control_duration``], collision-checked densely, keeping the valid steps
   (at least ``min_control_duration`` of them).
3. *Witness set*: the new state's nearest witness; a new witness at the state itself when that witness is farther
   than ``pruning_radius`` (δ_s). The new node enters the tree only if it is cheaper than the witness's
   representative; it then becomes the representative, the old one turns inactive, and inactive leaves are
   removed from the tree, repeatedly up the branch. So every witness has at most one active node.

The cost is the path length driven (m); the best cost only falls. Distances are the model's state metric
(:func:`benchmr.dynamics.integrate.state_distance`); the goal is the scenario's goal tolerance on the pose. SST keeps
improving until the time limit (or the objective's stop rule). Nearest neighbours are found exactly on a uniform grid of
the positions (:func:`benchmr.planners.propagation.grid_nearest`).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from benchmr.dynamics.steer import propagation_model
from benchmr.objectives.path_length import PathLength
from benchmr.planners import cycles
from benchmr.planners.base import Planner, PlanResult, PlanStatus, Problem
from benchmr.planners.propagation import (
    BATCH_ITERATIONS,
    BEST_NODE,
    CLOSEST_NODE,
    COUNT_SLOTS,
    ITERATIONS,
    NODES,
    PROPAGATION,
    PROPAGATIONS,
    RECORDED_SAMPLES,
    SAMPLES,
    TESTED,
    WITNESSES,
    PropagationSettings,
    check_durations,
    check_search_limits,
    grid_cell,
    grid_insert,
    make_grid,
    measured_times,
    seed_random,
    specialized,
    state_bounds,
    trajectory_of,
    warm_problems,
)
from benchmr.sampling import check_sampler
from benchmr.sampling.halton import seed_offset
from benchmr.steering.base import SteerFunction


class SstTree:
    """SST's arrays, grown as needed: nodes (state, parent, control, steps, cost, active, in tree, children) and
    witnesses (state, representative node). Slots are never reused, so a removed node's branch stays readable.
    ``drawn``: the first :data:`RECORDED_SAMPLES` state samples, in the order drawn (``counts[SAMPLES]`` of them)."""

    def __init__(self, root: np.ndarray, control_dim: int, grid: np.ndarray, capacity: int = 4096) -> None:
        dim = len(root)
        self.grid = grid
        cells = int(grid[3] * grid[4])
        self.node_head = np.full(cells, -1, dtype=np.int64)
        self.witness_head = np.full(cells, -1, dtype=np.int64)
        self.node_next = np.full(capacity, -1, dtype=np.int64)
        self.witness_next = np.full(capacity, -1, dtype=np.int64)
        self.witness_used = np.zeros(capacity, dtype=np.bool_)
        self.states = np.zeros((capacity, dim))
        self.parent = np.full(capacity, -1, dtype=np.int64)
        self.controls = np.zeros((capacity, control_dim))
        self.steps = np.zeros(capacity, dtype=np.int64)
        self.cost = np.zeros(capacity)
        self.active = np.zeros(capacity, dtype=np.bool_)
        self.in_tree = np.zeros(capacity, dtype=np.bool_)
        self.children = np.zeros(capacity, dtype=np.int64)
        self.witness_states = np.zeros((capacity, dim))
        self.witness_node = np.full(capacity, -1, dtype=np.int64)
        self.counts = np.zeros(COUNT_SLOTS, dtype=np.int64)
        self.best = np.array([math.inf, math.inf])
        self.drawn = np.zeros((RECORDED_SAMPLES, dim))
        self.states[0] = root
        self.active[0] = self.in_tree[0] = True
        self.witness_states[0] = root
        self.witness_node[0] = 0
        self.witness_used[0] = True
        cell = grid_cell(root, grid)
        grid_insert(self.node_head, self.node_next, 0, cell)
        grid_insert(self.witness_head, self.witness_next, 0, cell)
        self.counts[NODES] = self.counts[WITNESSES] = 1
        self.counts[BEST_NODE] = -1
        self.counts[CLOSEST_NODE] = 0

    def reserve(self, more: int) -> None:
        """Make room for ``more`` nodes and witnesses."""
        needed = int(max(self.counts[NODES], self.counts[WITNESSES])) + more
        capacity = len(self.parent)
        if needed <= capacity:
            return
        grown = max(needed, 2 * capacity)
        for name in ("states", "parent", "controls", "steps", "cost", "active", "in_tree", "children",
                     "witness_states", "witness_node", "witness_used", "node_next", "witness_next"):
            old = getattr(self, name)
            empty = -1 if name in ("parent", "witness_node", "node_next", "witness_next") else 0
            new = np.full((grown, *old.shape[1:]), empty, dtype=old.dtype)
            new[:capacity] = old
            setattr(self, name, new)

    def branch(self, node: int) -> list[int]:
        """The nodes from the root to ``node``."""
        chain = []
        while node >= 0:
            chain.append(node)
            node = int(self.parent[node])
        return chain[::-1]


class FpSst(Planner):
    """SST with forward propagation (see the module doc). Parameters take OMPL's names and defaults.

    Args:
        goal_bias: probability of drawing the goal state.
        selection_radius: δ_BN (state metric): best-first selection radius.
        pruning_radius: δ_s (state metric): witness radius.
        propagation_step_size: s per propagation step (Bench-MR: 0.1).
        min_control_duration, max_control_duration: a control's duration in propagation steps (Bench-MR: 2, 10).
        max_iterations: stop after this many iterations (0: only the time limit stops it), for reproducible runs.
        sampler: ``uniform`` or ``halton`` (the k-th state sample is the Halton point of index offset + k, bases 2,
            3, 5 for x, y, heading and 7, 11 for the single-track's v, δ; the offset from the run's seed:
            :func:`benchmr.sampling.halton.seed_offset`); the goal bias, controls and durations stay random.
    """

    name = "fp_sst"
    optimizing = True
    backend = PROPAGATION

    def __init__(self, goal_bias: float = 0.05, selection_radius: float = 0.2, pruning_radius: float = 0.1,
                 propagation_step_size: float = 0.1, min_control_duration: int = 2, max_control_duration: int = 10,
                 max_iterations: int = 0, sampler: str = "uniform", name: str | None = None) -> None:
        self.name = name or self.name
        self.sampler = check_sampler(self.name, sampler)
        self.goal_bias, self.max_iterations = check_search_limits(self.name, goal_bias, max_iterations)
        for key, value in (("selection_radius", selection_radius), ("pruning_radius", pruning_radius)):
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"planner {self.name}: {key} must be a finite number >= 0, got {value!r}")
        self.selection_radius = float(selection_radius)
        self.pruning_radius = float(pruning_radius)
        self.propagation_step_size, self.min_control_duration, self.max_control_duration = check_durations(
            self.name, propagation_step_size, min_control_duration, max_control_duration)
        self.last_tree: SstTree | None = None  # the tree of the last solve (for tests and inspection)

    def check_compatible(self, steer: SteerFunction) -> None:
        propagation_model(steer, self.name)

    def parameters(self) -> dict[str, Any]:
        return {"goal_bias": self.goal_bias, "selection_radius": self.selection_radius,
                "pruning_radius": self.pruning_radius, "propagation_step_size": self.propagation_step_size,
                "min_control_duration": self.min_control_duration,
                "max_control_duration": self.max_control_duration, "max_iterations": self.max_iterations,
                "sampler": self.sampler}

    def solve(self, problem: Problem) -> PlanResult:
        model = propagation_model(problem.steer, self.name)
        if not isinstance(problem.objective, PathLength):
            raise ValueError(f"planner {self.name} minimises the path length driven; objective "
                             f"{problem.objective.name!r} is not supported")
        scenario = problem.scenario
        kernel = model.kernel()
        collision = problem.checker.kernel(problem.motion.margin)  # the motion check's margin: a free verdict
        settings = PropagationSettings(self.propagation_step_size, self.min_control_duration,
                                       self.max_control_duration, problem.motion_check_step,
                                       problem.rotation_radius)
        low, high = state_bounds(problem, model)
        root = model.initial_state(np.asarray(scenario.start, dtype=float))
        goal = model.initial_state(np.asarray(scenario.goal, dtype=float))
        tolerance = scenario.goal_tolerance
        grid = make_grid(problem)
        tree = SstTree(root, model.control_dim, grid)
        halton = self.sampler == "halton"
        offset = seed_offset(problem.seed) if halton else 0
        stop_first = problem.objective.stop_at_first_solution
        threshold = problem.objective.cost_threshold

        core = specialized(collision.pose_free)

        def batch(count: int) -> None:
            core.sst_batch(count, kernel.kind, kernel.params, kernel.integration_step,
                       kernel.control_low, kernel.control_high, low, high, halton, offset, goal, tolerance.position,
                       tolerance.heading, self.goal_bias, self.selection_radius, self.pruning_radius,
                       settings.propagation_step_size, settings.min_control_duration,
                       settings.max_control_duration, collision.args, settings.check_step,
                       settings.rotation_radius, tree.states, tree.parent, tree.controls, tree.steps, tree.cost,
                       tree.active, tree.in_tree, tree.children, tree.witness_states, tree.witness_node,
                       tree.witness_used, tree.grid, tree.node_head, tree.node_next, tree.witness_head,
                       tree.witness_next, tree.counts, tree.best, tree.drawn)

        warm = SstTree(root, model.control_dim, grid, capacity=4)  # compile (or load) before the clock starts
        seed_random(problem.seed)
        core.sst_batch(1, kernel.kind, kernel.params, kernel.integration_step,
                   kernel.control_low, kernel.control_high, low, high, halton, offset, goal, tolerance.position,
                   tolerance.heading,
                   self.goal_bias, self.selection_radius, self.pruning_radius, settings.propagation_step_size,
                   settings.min_control_duration, settings.max_control_duration, collision.args,
                   settings.check_step, settings.rotation_radius, warm.states, warm.parent,
                   warm.controls, warm.steps, warm.cost, warm.active, warm.in_tree, warm.children,
                   warm.witness_states, warm.witness_node, warm.witness_used, warm.grid, warm.node_head,
                   warm.node_next, warm.witness_head, warm.witness_next, warm.counts, warm.best, warm.drawn)
        seed_random(problem.seed)
        cycles.calibrate()  # once per process (the parent's rate is inherited)
        progress: list[tuple[float, float]] = []
        started = time.perf_counter()
        while True:
            count = BATCH_ITERATIONS
            if self.max_iterations:
                count = min(count, self.max_iterations - int(tree.counts[ITERATIONS]))
                if count <= 0:
                    break
            tree.reserve(count)
            batch(count)
            elapsed = time.perf_counter() - started
            best = float(tree.best[0])
            if math.isfinite(best) and (not progress or best < progress[-1][1]):
                progress.append((elapsed, best))
            if elapsed >= problem.time_limit:
                break
            if math.isfinite(best) and (stop_first or (threshold is not None and best <= threshold)):
                break
        planning_time = time.perf_counter() - started
        self.last_tree = tree
        return self._result(model, settings, tree, planning_time, progress, offset=offset if halton else None,
                            seed=problem.seed)

    def _result(self, model: Any, settings: PropagationSettings, tree: SstTree, planning_time: float,
                progress: list[tuple[float, float]], offset: int | None, seed: int) -> PlanResult:
        best_node = int(tree.counts[BEST_NODE])
        status: PlanStatus = "exact" if best_node >= 0 else "approximate"
        node = best_node if best_node >= 0 else int(tree.counts[CLOSEST_NODE])
        chain = tree.branch(node)
        message = f"{int(tree.counts[ITERATIONS])} iterations, {int(tree.counts[WITNESSES])} witnesses, " \
                  f"{int(np.count_nonzero(tree.in_tree[:int(tree.counts[NODES])]))} nodes in the tree, " \
                  f"{int(tree.counts[SAMPLES])} state samples"
        parameters = self.parameters()
        if offset is not None:
            message += f"; sampler halton, index offset {offset} (from seed {seed})"
            parameters["halton_offset"] = offset
        collision_time, steer_time = measured_times(tree.counts)
        if len(chain) < 2:
            return PlanResult(status="failed", planning_time_s=planning_time, nodes=int(tree.counts[NODES]),
                              collision_checks=int(tree.counts[TESTED]), steer_calls=int(tree.counts[PROPAGATIONS]),
                              message=message + "; no propagation left the start", parameters=parameters,
                              collision_time_s=collision_time, steer_time_s=steer_time)
        if status == "approximate":
            message += f"; approximate solution, {float(tree.best[1]):.4g} from the goal (‖Δp‖ + 0.5·|Δθ|)"
        path, controls = trajectory_of(model, settings, tree.states[chain[:-1]], tree.controls[chain[1:]],
                                       tree.steps[chain[1:]])
        return PlanResult(status=status, path=path, planning_time_s=planning_time, nodes=int(tree.counts[NODES]),
                          cost=float(tree.cost[node]), collision_checks=int(tree.counts[TESTED]),
                          steer_calls=int(tree.counts[PROPAGATIONS]), collision_time_s=collision_time,
                          steer_time_s=steer_time,
                          progress=progress if status == "exact" else [], message=message,
                          parameters=parameters, controls=controls,
                          nearest_metric="state metric: ‖Δp‖ + 0.5·|Δθ| + Σ|Δ others|")


def _warm_up() -> None:
    """One iteration on each warm-up problem (compiles or loads :func:`~benchmr.planners.fp_core.sst_batch`)."""
    for problem in warm_problems():
        FpSst(max_iterations=1).solve(problem)


PROPAGATION.serves(_warm_up)
