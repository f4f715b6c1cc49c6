"""CForest (Otte & Correll, "C-FOREST: Parallel shortest path planning with superlinear speedup", T-RO 2013),
native: several of benchmr's compiled RRT* trees, each in its own thread of the run's process, that share their
solutions, as OMPL's ``ompl::geometric::CForest`` with its default RRT* instances.

Each tree is :func:`benchmr.planners.rrt_core.grow_shared` (benchmr's RRT*, k-nearest, compiled with
``nogil=True``, so the threads plan in parallel). Tree 0 uses the run's seed (and Halton offset); tree i the seed
+ 7919·i. They write on a board of one slot per tree: a tree whose best cost beats every cost on the board writes
its path's states there (the root left out, at most ``shared_states``), and every other tree takes those states as
its next state samples, inserting them into its own tree by its own extension, motion check and rewiring (OMPL's
``CForestStateSampler``). With ``focus_search`` (OMPL's default, which sets RRT*'s informed sampling, pruning,
pruned measure and new-state rejection), each tree draws its state samples by rejection from the informed set of
the board's best cost c (a lower bound of start→x→goal below c, up to 100 draws per iteration), rejects new nodes
outside it, and prunes its nodes (and whole subtrees) outside it whenever c improved by more than
``prune_threshold`` since its last pruning (OMPL's ``RRTstar::pruneTree``). With ``num_threads: 1`` and
``focus_search: false`` a CForest is exactly ``native_rrt_star`` on the same seed.

The run's result is the best tree's path; the anytime progress merges the trees' improvements (time from the common
start, the least cost so far), so it never rises. Counters (nodes, collision checks, steer calls, and their times)
are the trees' sums; the times are summed over threads, so they can exceed the planning (wall) time. All threads
are joined before :meth:`CForest.solve` returns, also when one fails. Units: metres, radians, seconds.
"""

from __future__ import annotations

import os
import threading
from typing import Any

import numpy as np

from benchmr.planners import cycles
from benchmr.planners.base import PlanResult, Problem
from benchmr.planners.native_rrt import NativeBackend, NativeRRTStar, _number
from benchmr.planners.rrt_core import (
    BEST,
    FULL,
    NODES,
    PROGRESS,
    PRUNED,
    SAMPLES,
    SHARED_IN,
    SHARED_OUT,
)

#: seed of tree i: the run's seed + SEED_STRIDE · i (Halton offset: + HALTON_STRIDE · i)
SEED_STRIDE = 7919
HALTON_STRIDE = 1 << 24


def machine_cores() -> int:
    """The cores this process may run on (``os.sched_getaffinity``)."""
    return len(os.sched_getaffinity(0))


class CForest(NativeRRTStar):
    """CForest with benchmr's compiled RRT* trees, one thread each (see the module doc).

    Args:
        range, goal_bias, rewire_factor, sampler: as :class:`benchmr.planners.native_rrt.NativeRRTStar`.
        max_nodes: capacity of each tree (rows: pruned nodes keep theirs); a tree stops when it is full.
        num_threads: trees (threads); 0: one per core this process may run on (OMPL's default).
        focus_search: informed sampling, new-state rejection and pruning on the board's best cost.
        prune_threshold: prune when the best cost improved by more than this fraction (OMPL's default 0.05).
        shared_states: room of each tree's slot on the board (states of a shared path).
    """

    name = "cforest"

    def __init__(self, range: float = 0.0, goal_bias: float = 0.05, rewire_factor: float = 1.1,
                 max_nodes: int = 500_000, sampler: str = "uniform", num_threads: int = 0,
                 focus_search: bool = True, prune_threshold: float = 0.05, shared_states: int = 1024) -> None:
        super().__init__(range, goal_bias, rewire_factor, max_nodes, sampler)
        if isinstance(num_threads, bool) or not isinstance(num_threads, int) or not 0 <= num_threads <= 64:
            raise ValueError(f"planner {self.name}: num_threads must be an integer from 0 (one per core) to 64, "
                             f"got {num_threads!r}")
        if not isinstance(focus_search, bool):
            raise ValueError(f"planner {self.name}: focus_search must be true or false, got {focus_search!r}")
        if isinstance(shared_states, bool) or not isinstance(shared_states, int) or shared_states < 1:
            raise ValueError(f"planner {self.name}: shared_states must be an integer >= 1, got {shared_states!r}")
        self.num_threads = num_threads or machine_cores()
        self.focus_search = focus_search
        self.prune_threshold = _number(prune_threshold, "prune_threshold", self.name, 0.0, 1.0)
        self.shared_states = shared_states
        #: per tree of the last solve: ``(poses, parent, cost, progress, counters)`` (for checks)
        self.last_trees: list[tuple[np.ndarray, ...]] = []

    def parameters(self, extension: float, seed: int) -> dict[str, Any]:
        values = super().parameters(extension, seed)
        values.update(num_threads=self.num_threads, focus_search=self.focus_search,
                      prune_threshold=self.prune_threshold, shared_states=self.shared_states)
        return values

    def _grow(self, core: Any, head: tuple, nearest: tuple, clock: tuple) -> tuple:
        """Grow ``num_threads`` trees of ``core`` in threads sharing one board; fill ``clock``'s progress (merged),
        counters (summed; BEST: the best tree's goal node) and drawn (tree 0's); return the best tree."""
        limit, stop, threshold, seed, halton, offset, capacity, progress, counters, drawn = clock
        trees = self.num_threads if capacity > 2 else 1  # a warm-up compiles the loop on one tree
        board = core.board(trees, self.shared_states)
        origin = cycles.ticks()
        outputs: list[tuple[np.ndarray, ...] | None] = [None] * trees
        errors: list[BaseException] = []

        def plant(i: int) -> None:
            own = (np.zeros_like(progress), np.zeros_like(counters), drawn if i == 0 else np.zeros((0, 3)))
            try:
                tree = core.grow_shared(*head, self.star, self.rewire_factor, *nearest, limit, stop, threshold,
                                        (seed + SEED_STRIDE * i) % 2**32, halton, offset + HALTON_STRIDE * i,
                                        capacity, *own, i, *board, self.focus_search, self.prune_threshold,
                                        origin)
                outputs[i] = (*tree, own[0], own[1])
            except BaseException as exc:
                errors.append(exc)

        threads = [threading.Thread(target=plant, args=(i,), name=f"cforest-tree-{i}", daemon=True)
                   for i in range(1, trees)]
        try:
            for thread in threads:
                thread.start()
            plant(0)  # tree 0 in the caller's thread
        finally:
            for thread in threads:
                thread.join()
        if errors:
            raise errors[0]
        grown = [tree for tree in outputs if tree is not None]
        self.last_trees = grown
        return self._merge(grown, progress, counters)

    @staticmethod
    def _merge(grown: list[tuple[np.ndarray, ...]], progress: np.ndarray, counters: np.ndarray) -> tuple:
        """Sum the trees' counters into ``counters``, merge their progress into ``progress`` (time order, each
        entry a new least cost); return the tree whose best cost is least."""
        costs = [float(t[2][t[4][BEST]]) if t[4][BEST] >= 0 else np.inf for t in grown]
        best = int(np.argmin(costs))
        counters[:] = np.sum([t[4] for t in grown], axis=0)
        counters[BEST] = grown[best][4][BEST]
        counters[FULL] = max(int(t[4][FULL]) for t in grown)
        entries = sorted((float(row[0]), float(row[1])) for t in grown for row in t[3][: int(t[4][PROGRESS])])
        n, least = 0, np.inf
        for ticks, cost in entries:
            if cost < least and n < progress.shape[0]:
                progress[n] = (ticks, cost)
                n, least = n + 1, cost
        counters[PROGRESS] = n
        return grown[best][0], grown[best][1], grown[best][2]

    def _counted(self, counters: np.ndarray) -> str:
        return (f", {counters[PRUNED]} pruned, {counters[SHARED_OUT]} paths shared, {counters[SHARED_IN]} shared "
                f"states sampled ({len(self.last_trees)} trees)")

    def solve(self, problem: Problem) -> PlanResult:
        result = super().solve(problem)
        result.threads = self.num_threads
        result.nodes = int(sum(int(t[4][NODES]) - int(t[4][PRUNED]) for t in self.last_trees))
        self.last_samples = self.last_samples[: min(int(self.last_trees[0][4][SAMPLES]), len(self.last_samples))]
        return result


#: warms (compiles or loads) the forest's tree loop in the run's parent, as the other native planners' backends do
CForest.backend = NativeBackend(lambda: CForest(num_threads=1))
