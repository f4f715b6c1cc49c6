"""GRIPS: gradient-informed path smoothing (Heiden, Palmieri, Koenig, Arras & Sukhatme, ICRA 2018).

The published algorithm, with the steer function of the run joining consecutive nodes:

1. **Gradient descent** (``gradient_descent_rounds`` rounds): every inner node moves along the gradient of the
   distance field, ``p += eta · ∇d(p) / max(d(p), 0.1 m)`` (away from obstacles, larger steps near them; Bench-MR's
   step rule), a move kept only where the moved pose is free; ``eta`` shrinks by ``eta_discount`` each round. The
   inner nodes' headings are then re-estimated from their neighbours (:func:`_update_headings`, a change kept only
   if both adjacent steered segments stay free). Then **node insertion**: every steered segment that collides gets
   a new node at its free pose of least clearance that lies at least ``min_node_distance`` (m, along the curve)
   from both ends, so that the next round pushes the curve away from the obstacle there.
2. **Pruning** (until the node count stops changing, at most ``max_pruning_rounds`` rounds): the irremovable nodes
   are found (node i is irremovable when the segment from the last irremovable node to node i + 1 collides; the
   first and last always are); between consecutive irremovable nodes the shortest chain of collision-free steered
   segments (steer distance) replaces the nodes in between.

What Bench-MR's version got wrong and this one does not: the start and goal poses, headings included, are never
changed; nodes are inserted (Bench-MR's steered points held only the segment ends, so it never inserted one); the
pruning weighs each edge by its steered length (Bench-MR's check of an empty path made every edge free with
weight 0); the distance field exists on polygon worlds too. Guarantees: the returned path is collision free (every
segment re-checked with the problem's motion check) unless the input was not and GRIPS could not repair it, and
it is never longer (Euclidean length of its steered curves) than the input: otherwise the input is returned and
the message says why. The message reports the inserted nodes and the pruning rounds.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np

from benchmr.geometry import as_path, wrap_angle
from benchmr.planners.base import Problem
from benchmr.smoothers.base import Smoother, SmoothResult

#: smallest distance (m) the gradient step divides by (Bench-MR's)
MIN_DISTANCE = 0.1


class GripsSmoother(Smoother):
    """GRIPS with Bench-MR's parameter names and defaults.

    Args:
        min_node_distance: an inserted node lies at least this far (m, along the steered curve) from both ends.
        eta: the first gradient step's scale (m²: the step is eta·∇d/d).
        eta_discount: factor applied to ``eta`` after every round, in (0, 1].
        gradient_descent_rounds: rounds of gradient descent and node insertion.
        max_pruning_rounds: the most pruning rounds; pruning stops earlier once the node count stops changing.
    """

    name = "grips"

    def __init__(self, min_node_distance: float = 3.0, eta: float = 0.9, eta_discount: float = 0.8,
                 gradient_descent_rounds: int = 5, max_pruning_rounds: int = 100) -> None:
        for key, value in (("min_node_distance", min_node_distance), ("eta", eta)):
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
                raise ValueError(f"smoother grips: {key} must be a finite number >= 0, got {value!r}")
        if isinstance(eta_discount, bool) or not isinstance(eta_discount, int | float) or not 0 < eta_discount <= 1:
            raise ValueError(f"smoother grips: eta_discount must be a number in (0, 1], got {eta_discount!r}")
        for key, count in (("gradient_descent_rounds", gradient_descent_rounds),
                           ("max_pruning_rounds", max_pruning_rounds)):
            if isinstance(count, bool) or not isinstance(count, int) or count < 0:
                raise ValueError(f"smoother grips: {key} must be an integer >= 0, got {count!r}")
        self.min_node_distance = float(min_node_distance)
        self.eta = float(eta)
        self.eta_discount = float(eta_discount)
        self.gradient_descent_rounds = int(gradient_descent_rounds)
        self.max_pruning_rounds = int(max_pruning_rounds)

    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        """Smooth ``waypoints`` (start and goal kept exactly); the time (s) and counters cover the whole run."""
        original = as_path(waypoints).copy()
        if len(original) < 2:
            return SmoothResult(original, 0.0, "grips: fewer than two waypoints, nothing to smooth")
        problem.reset_counters()
        started = time.perf_counter()
        run = _Run(problem, self)
        path, inserted, rounds, converged = run.smooth(original.copy())
        elapsed = time.perf_counter() - started
        before, after = run.length(original), run.length(path)
        input_free, output_free = run.path_free(original), run.path_free(path)
        report = (f"grips: {len(original)} -> {len(path)} nodes, inserted nodes {inserted}, pruning rounds {rounds}"
                  f"{'' if converged else ' (max_pruning_rounds reached)'}, length {before:.4g} -> {after:.4g} m")
        counters = problem.counters()
        if not output_free:
            kept = "the input (it collides too)" if not input_free else "the input"
            return SmoothResult(original, elapsed, f"{report}; FAILED: the smoothed path collides, returned {kept}",
                                counters)
        if after > before * (1 + 1e-9) and input_free:
            return SmoothResult(original, elapsed, f"{report}; no improvement: the smoothed path is longer, "
                                "returned the input", counters)
        return SmoothResult(path, elapsed, f"{report}; collision free", counters)


class _Run:
    """One GRIPS run on one problem: the counted checks and the distance field it uses."""

    def __init__(self, problem: Problem, parameters: GripsSmoother) -> None:
        self.problem = problem
        self.p = parameters
        self.motion = problem.motion
        self.environment = problem.scenario.environment
        self.h = max(float(self.environment.resolution) * 0.5, 1e-3)  # central-difference step (m)

    # --- measures ----------------------------------------------------------------------------------------

    def clearance(self, xy: np.ndarray) -> np.ndarray:
        return np.asarray(self.environment.clearance(np.ascontiguousarray(np.atleast_2d(xy)[:, :2])), dtype=float)

    def gradient(self, x: float, y: float) -> np.ndarray:
        h = self.h
        values = self.clearance(np.array([[x + h, y], [x - h, y], [x, y + h], [x, y - h]]))
        if not np.all(np.isfinite(values)):
            return np.zeros(2)
        return np.array([values[0] - values[1], values[2] - values[3]]) / (2 * h)

    def segment_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        return self.motion.is_free(a, b)

    def path_free(self, path: np.ndarray) -> bool:
        if not self.problem.checker.is_free(*path[0]):
            return False
        return all(self.segment_free(path[i], path[i + 1]) for i in range(len(path) - 1))

    def length(self, path: np.ndarray) -> float:
        """Euclidean length (m) of the steered curves through ``path``."""
        total = 0.0
        for i in range(len(path) - 1):
            curve = self.motion.curve(path[i], path[i + 1])
            total += float(np.sum(np.hypot(*np.diff(curve[:, :2], axis=0).T)))
        return total

    # --- the algorithm -----------------------------------------------------------------------------------

    def smooth(self, path: np.ndarray) -> tuple[np.ndarray, int, int, bool]:
        """(smoothed path, inserted nodes, pruning rounds, pruning converged)."""
        inserted = 0
        eta = self.p.eta
        path = self._update_headings(path)
        for _ in range(self.p.gradient_descent_rounds):
            for i in range(1, len(path) - 1):
                x, y, yaw = path[i]
                distance = float(self.clearance(np.array([x, y]))[0])
                if not math.isfinite(distance):
                    continue
                step = eta * self.gradient(x, y) / max(distance, MIN_DISTANCE)
                moved = np.array([x + step[0], y + step[1], yaw])
                if self.problem.checker.is_free(*moved):
                    path[i] = moved
            eta *= self.p.eta_discount
            path = self._update_headings(path)
            path, added = self._insert_nodes(path)
            inserted += added
            if added:
                path = self._update_headings(path)
        rounds = 0
        converged = False
        while rounds < self.p.max_pruning_rounds:
            rounds += 1
            pruned = self._prune(path)
            if len(pruned) == len(path):
                path = pruned
                converged = True
                break
            path = pruned
        return path, inserted, rounds, converged or self.p.max_pruning_rounds == 0

    def _update_headings(self, path: np.ndarray) -> np.ndarray:
        """Each inner node's heading becomes the mean direction of its two adjacent chords (turned by π where the
        node was driven backwards), kept only if both adjacent steered segments stay free. Ends never change."""
        for i in range(1, len(path) - 1):
            before, after = path[i] - path[i - 1], path[i + 1] - path[i]
            if np.hypot(*before[:2]) == 0 or np.hypot(*after[:2]) == 0:
                continue
            incoming, outgoing = math.atan2(before[1], before[0]), math.atan2(after[1], after[0])
            heading = incoming + 0.5 * wrap_angle(outgoing - incoming)
            if abs(wrap_angle(heading - path[i, 2])) > math.pi / 2:
                heading += math.pi  # the node is driven backwards: keep its direction of travel
            candidate = path[i].copy()
            candidate[2] = wrap_angle(heading)
            if self.segment_free(path[i - 1], candidate) and self.segment_free(candidate, path[i + 1]):
                path[i] = candidate
        return path

    def _insert_nodes(self, path: np.ndarray) -> tuple[np.ndarray, int]:
        """A node on every colliding segment, at its free pose of least clearance ``min_node_distance`` from both
        ends (along the curve); returns the new path and the number of nodes inserted."""
        nodes = [path[0]]
        added = 0
        for i in range(len(path) - 1):
            a, b = path[i], path[i + 1]
            if not self.segment_free(a, b):
                curve = self.motion.curve(a, b)[:, :3]
                arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(curve[:, :2], axis=0).T))])
                inner = (arc >= self.p.min_node_distance) & (arc <= arc[-1] - self.p.min_node_distance)
                candidates = np.flatnonzero(inner & self.problem.checker.are_free(np.ascontiguousarray(curve)))
                if len(candidates):
                    clearance = self.clearance(curve[candidates, :2])
                    nodes.append(curve[candidates[int(np.argmin(clearance))]].copy())
                    added += 1
            nodes.append(b)
        return np.array(nodes), added

    def _prune(self, path: np.ndarray) -> np.ndarray:
        """One pruning round: shortest collision-free chains between consecutive irremovable nodes."""
        count = len(path)
        irremovable = [0]
        for i in range(1, count - 1):
            if not self.segment_free(path[irremovable[-1]], path[i + 1]):
                irremovable.append(i)
        irremovable.append(count - 1)
        kept: list[int] = [0]
        for first, last in itertools.pairwise(irremovable):
            kept.extend(self._shortest_chain(path, first, last)[1:])
        return path[kept]

    def _shortest_chain(self, path: np.ndarray, first: int, last: int) -> list[int]:
        """Indices first..last of the shortest chain of free segments (steer distance) between them, in order;
        the original chain when no free one exists (a colliding input segment)."""
        best = {first: 0.0}
        parent: dict[int, int] = {}
        for v in range(first + 1, last + 1):
            for u in range(first, v):
                if u not in best:
                    continue
                cost = best[u] + self.motion.distance(path[u], path[v])
                if cost < best.get(v, math.inf) and self.segment_free(path[u], path[v]):
                    best[v] = cost
                    parent[v] = u
        if last not in best:
            return list(range(first, last + 1))
        chain = [last]
        while chain[-1] != first:
            chain.append(parent[chain[-1]])
        return chain[::-1]
