"""PDST, Path-Directed Subdivision Trees (Ladd & Kavraki 2004), with forward propagation of a model: benchmr's
own compiled planner (the ompl wheel cannot construct OMPL's ``control::PDST``).

A sample is a path segment: one control applied for a number of propagation steps from a state on another
sample's segment. Every sample lies in a cell of a binary space partition of the environment's (x, y) bounds (by
its segment's end). Each iteration selects the sample of highest priority — fewest selections in the largest cell,
i.e. the least ``2^selections / cell area`` — or, with probability ``goal_bias``, the sample that ends nearest the
goal (benchmr's goal bias: OMPL's default directed control sampler draws one random control, so OMPL's goal bias
only moves the target state); propagates a random control for a random duration from a random state along the
selected segment, collision-checked densely (as every forward-propagation planner here); and splits the selected
sample's cell in half along its longer side, so that repeatedly selected regions lose priority and the tree spreads
out without any distance metric. It stops at its first sample that reaches the goal tolerance.

PDST draws no state samples (OMPL's PDST draws one only as the target of its directed control sampler, which with
one control sample ignores it), so ``sampler`` takes only ``uniform``: ``halton`` would have nothing to act on.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from benchmr.dynamics.steer import propagation_model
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
    TESTED,
    WITNESSES,
    PropagationSettings,
    check_durations,
    check_search_limits,
    measured_times,
    seed_random,
    specialized,
    trajectory_of,
    warm_problems,
)
from benchmr.sampling import check_sampler
from benchmr.steering.base import SteerFunction


class PdstTree:
    """PDST's samples (start state, end state, parent, branch step on the parent, control, steps, selections,
    cell) and its binary space partition (cell boxes ``[x0, y0, x1, y1]``, first child or -1)."""

    def __init__(self, root: np.ndarray, control_dim: int, bounds: tuple[float, float, float, float],
                 capacity: int = 4096) -> None:
        dim = len(root)
        self.starts = np.zeros((capacity, dim))
        self.ends = np.zeros((capacity, dim))
        self.parent = np.full(capacity, -1, dtype=np.int64)
        self.branch = np.zeros(capacity, dtype=np.int64)
        self.controls = np.zeros((capacity, control_dim))
        self.steps = np.zeros(capacity, dtype=np.int64)
        self.selected = np.zeros(capacity, dtype=np.int64)
        self.cell_of = np.zeros(capacity, dtype=np.int64)
        self.cells = np.zeros((2 * capacity + 1, 4))
        self.children = np.full(2 * capacity + 1, -1, dtype=np.int64)
        self.counts = np.zeros(COUNT_SLOTS, dtype=np.int64)
        self.best = np.array([math.inf, math.inf])
        self.starts[0] = self.ends[0] = root
        self.cells[0] = bounds
        self.counts[NODES] = 1
        self.counts[WITNESSES] = 1  # cells
        self.counts[BEST_NODE] = -1

    def reserve(self, more: int) -> None:
        """Room for ``more`` samples and ``2 · more`` cells."""
        for names, needed in ((("starts", "ends", "parent", "branch", "controls", "steps", "selected", "cell_of"),
                               int(self.counts[NODES]) + more),
                              (("cells", "children"), int(self.counts[WITNESSES]) + 2 * more)):
            capacity = len(getattr(self, names[0]))
            if needed <= capacity:
                continue
            grown = max(needed, 2 * capacity)
            for name in names:
                old = getattr(self, name)
                new = np.full((grown, *old.shape[1:]), -1 if name in ("parent", "children") else 0, dtype=old.dtype)
                new[:capacity] = old
                setattr(self, name, new)

    def segments(self, node: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The (start state, control, steps) of each segment driven from the root to ``node``'s end."""
        chain = []
        while node > 0:
            chain.append(node)
            node = int(self.parent[node])
        chain.reverse()
        starts, controls, steps = [], [], []
        for i, sample in enumerate(chain):
            count = int(self.steps[sample]) if i + 1 == len(chain) else int(self.branch[chain[i + 1]])
            if count > 0:
                starts.append(self.starts[sample])
                controls.append(self.controls[sample])
                steps.append(count)
        dim, control_dim = self.starts.shape[1], self.controls.shape[1]
        return (np.array(starts).reshape(-1, dim), np.array(controls).reshape(-1, control_dim),
                np.array(steps, dtype=np.int64))


class FpPdst(Planner):
    """PDST with forward propagation (see the module doc).

    Args:
        goal_bias: probability of extending the sample that ends nearest the goal.
        propagation_step_size: s per propagation step (Bench-MR: 0.1).
        min_control_duration, max_control_duration: a control's duration in propagation steps (Bench-MR: 2, 10).
        max_iterations: stop after this many iterations (0: only the time limit or a solution stops it).
        sampler: ``uniform`` only (PDST draws no states, see the module doc); ``halton`` is refused.
    """

    name = "fp_pdst"
    backend = PROPAGATION

    def __init__(self, goal_bias: float = 0.05, propagation_step_size: float = 0.1, min_control_duration: int = 2,
                 max_control_duration: int = 10, max_iterations: int = 0, sampler: str = "uniform",
                 name: str | None = None) -> None:
        self.name = name or self.name
        self.sampler = check_sampler(self.name, sampler)
        if self.sampler != "uniform":
            raise ValueError(f"planner {self.name}: sampler {sampler!r} is not possible: PDST draws no states (it "
                             "selects samples by its subdivision's priority and propagates random controls), so "
                             "only sampler=uniform")
        self.goal_bias, self.max_iterations = check_search_limits(self.name, goal_bias, max_iterations)
        self.propagation_step_size, self.min_control_duration, self.max_control_duration = check_durations(
            self.name, propagation_step_size, min_control_duration, max_control_duration)
        self.last_tree: PdstTree | None = None

    def check_compatible(self, steer: SteerFunction) -> None:
        propagation_model(steer, self.name)

    def parameters(self) -> dict[str, Any]:
        return {"goal_bias": self.goal_bias, "propagation_step_size": self.propagation_step_size,
                "min_control_duration": self.min_control_duration,
                "max_control_duration": self.max_control_duration, "max_iterations": self.max_iterations,
                "sampler": self.sampler}

    def solve(self, problem: Problem) -> PlanResult:
        model = propagation_model(problem.steer, self.name)
        scenario = problem.scenario
        kernel = model.kernel()
        collision = problem.checker.kernel(problem.motion.margin)  # the motion check's margin: a free verdict
        core = specialized(collision.pose_free)
        settings = PropagationSettings(self.propagation_step_size, self.min_control_duration,
                                       self.max_control_duration, problem.motion_check_step,
                                       problem.rotation_radius)
        env = scenario.environment.bounds
        box = (env.x_min, env.y_min, env.x_max, env.y_max)
        root = model.initial_state(np.asarray(scenario.start, dtype=float))
        goal = model.initial_state(np.asarray(scenario.goal, dtype=float))
        tolerance = scenario.goal_tolerance

        def batch(tree: PdstTree, count: int) -> None:
            core.pdst_batch(count, kernel.kind, kernel.params, kernel.integration_step, kernel.control_low,
                            kernel.control_high, goal, tolerance.position, tolerance.heading, self.goal_bias,
                            settings.propagation_step_size, settings.min_control_duration,
                            settings.max_control_duration, collision.args, settings.check_step,
                            settings.rotation_radius, tree.starts, tree.ends, tree.parent, tree.branch,
                            tree.controls, tree.steps, tree.selected, tree.cell_of, tree.cells, tree.children,
                            tree.counts, tree.best)

        batch(PdstTree(root, model.control_dim, box, capacity=4), 1)  # compile (or load) before the clock
        seed_random(problem.seed)
        tree = PdstTree(root, model.control_dim, box)
        cycles.calibrate()  # once per process (the parent's rate is inherited)
        started = time.perf_counter()
        while int(tree.counts[BEST_NODE]) < 0:
            count = BATCH_ITERATIONS
            if self.max_iterations:
                count = min(count, self.max_iterations - int(tree.counts[ITERATIONS]))
                if count <= 0:
                    break
            tree.reserve(count)
            batch(tree, count)
            if time.perf_counter() - started >= problem.time_limit:
                break
        planning_time = time.perf_counter() - started
        self.last_tree = tree
        best = int(tree.counts[BEST_NODE])
        status: PlanStatus = "exact" if best >= 0 else "approximate"
        node = best if best >= 0 else int(tree.counts[CLOSEST_NODE])
        message = (f"{int(tree.counts[ITERATIONS])} iterations, {int(tree.counts[NODES])} samples, "
                   f"{int(tree.counts[WITNESSES])} cells")
        collision_time, steer_time = measured_times(tree.counts)
        common: dict[str, Any] = dict(planning_time_s=planning_time, nodes=int(tree.counts[NODES]),
                                      collision_checks=int(tree.counts[TESTED]),
                                      steer_calls=int(tree.counts[PROPAGATIONS]), parameters=self.parameters(),
                                      collision_time_s=collision_time, steer_time_s=steer_time)
        starts, controls, steps = tree.segments(node)
        if len(steps) == 0:
            return PlanResult(status="failed", message=message + "; no propagation left the start", **common)
        if status == "approximate":
            message += f"; approximate solution, {float(tree.best[1]):.4g} from the goal (‖Δp‖ + 0.5·|Δθ|)"
        path, rows = trajectory_of(model, settings, starts, controls, steps)
        length = float(np.sum(np.hypot(*np.diff(path.poses[:, :2], axis=0).T)))
        return PlanResult(status=status, path=path, cost=length, controls=rows, message=message, **common)


def _warm_up() -> None:
    """One iteration on each warm-up problem (compiles or loads :func:`~benchmr.planners.fp_core.pdst_batch`)."""
    for problem in warm_problems():
        FpPdst(max_iterations=1).solve(problem)


PROPAGATION.serves(_warm_up)
