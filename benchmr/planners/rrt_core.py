"""The compiled core of benchmr's native RRT and RRT* (see :mod:`benchmr.planners.native_rrt`).

The steer and collision kernels are this module's globals ``DISTANCE``, ``INTERPOLATE``, ``SAMPLE`` and
``POSE_FREE``, imported by name (``... as DISTANCE`` and so on): numba caches a function across processes only when
the functions it calls are globals, not arguments. :func:`benchmr.planners.native_rrt.specialized_grow` writes a
copy of this file whose four imports name another pair's kernels, so each (steer, collision) pair is
compiled once and then loaded from numba's cache. As shipped, the kernels are straight-line steering and the point
robot on a grid.

A state sample (every draw but the goal bias's) is uniform from numba's generator, or with ``halton`` the Halton
point of index ``halton_offset + k`` for the k-th state sample (k = 1, 2, ...; bases 2, 3, 5 for x, y and heading,
:mod:`benchmr.sampling.halton`), scaled to the same bounds and headings.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.collision.grid import _point_pose_free as POSE_FREE
from benchmr.planners import cycles
from benchmr.sampling.halton import PRIMES, radical_inverse
from benchmr.steering.dubins import dubins_distance
from benchmr.steering.linear import linear_distance as DISTANCE
from benchmr.steering.linear import linear_interpolate as INTERPOLATE
from benchmr.steering.linear import linear_sample as SAMPLE
from benchmr.steering.reeds_shepp import reeds_shepp_distance

# counters[...] slots returned by the compiled loop (SAMPLES: the state samples drawn, goal-bias draws left out)
NODES, TESTED, STEER_CALLS, STEER_TICKS, COLLISION_TICKS, BEST, PROGRESS, ITERATIONS, FULL, SAMPLES = range(10)


@njit(cache=True)
def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def draw_pose(query: np.ndarray, bounds: np.ndarray, halton: bool, index: int) -> None:
    """Write a state sample into ``query``: x, y in ``bounds`` ``[x_min, y_min, x_max, y_max]`` (m), heading in
    [-π, π) (rad); uniform from numba's generator, or with ``halton`` the Halton point of ``index`` (bases 2, 3, 5)."""
    if halton:
        u = radical_inverse(index, PRIMES[0])
        v = radical_inverse(index, PRIMES[1])
        w = radical_inverse(index, PRIMES[2])
    else:
        u = np.random.random()
        v = np.random.random()
        w = np.random.random()
    query[0] = bounds[0] + u * (bounds[2] - bounds[0])
    query[1] = bounds[1] + v * (bounds[3] - bounds[1])
    query[2] = -math.pi + w * 2.0 * math.pi


@njit(cache=True)
def _motion(steer_params: np.ndarray, collision_args: tuple, a: np.ndarray, b: np.ndarray, step: float,
            rotation_radius: float, counters: np.ndarray) -> bool:
    """The planning core's motion check (as ``compiled_motion_free``), counted and timed into ``counters``."""
    started = cycles.ticks()
    poses = SAMPLE(a, b, step, rotation_radius, steer_params)
    middle = cycles.ticks()
    counters[STEER_TICKS] += middle - started
    counters[STEER_CALLS] += 1
    free = True
    tested = poses.shape[0]
    for i in range(poses.shape[0]):  # every pose, the start included: the margin covers half a step each side
        if not POSE_FREE(poses[i, 0], poses[i, 1], poses[i, 2], *collision_args):
            free = False
            tested = i + 1
            break
    counters[COLLISION_TICKS] += cycles.ticks() - middle
    counters[TESTED] += tested
    return free


@njit(cache=True)
def _distance(a: np.ndarray, b: np.ndarray, params: np.ndarray, counters: np.ndarray) -> float:
    started = cycles.ticks()
    value = DISTANCE(a, b, params)
    counters[STEER_TICKS] += cycles.ticks() - started
    counters[STEER_CALLS] += 1
    return value


@njit(cache=True)
def lower_bound(a: np.ndarray, b: np.ndarray, radius: float, heading_weight: float) -> float:
    """A lower bound (m) of the steer distance a→b: max(‖Δp‖, radius·|Δθ|) + heading_weight·|Δθ|, with ``radius``
    the smallest turning radius of the curves (0 when unbounded) and |Δθ| the wrapped heading change."""
    turn = abs(_wrap(b[2] - a[2]))
    return max(math.hypot(b[0] - a[0], b[1] - a[1]), radius * turn) + heading_weight * turn


@njit(cache=True)
def metric_bound(kind: int, a: np.ndarray, b: np.ndarray, metric_params: np.ndarray) -> float:
    """The nearest metric's distance a→b (m) when it bounds the steer distance from below (``kind`` 1: Dubins,
    2: Reeds-Shepp, of radius ``metric_params[0]``); 0 for ``kind`` 0."""
    if kind == 1:
        return dubins_distance(a, b, metric_params)
    if kind == 2:
        return reeds_shepp_distance(a, b, metric_params)
    return 0.0


@njit(cache=True)
def k_nearest(poses: np.ndarray, count: int, query: np.ndarray, k: int, params: np.ndarray, radius: float,
              heading_weight: float, metric: int, metric_params: np.ndarray, bounds: np.ndarray,
              counters: np.ndarray) -> tuple:
    """The ``k`` nodes nearest to ``query`` by steer distance node→query: (indices, distances), ascending; exact.

    Nodes are visited in order of :func:`lower_bound` (``bounds`` is scratch space of at least ``count``) and the
    search stops once the bound reaches the k-th best distance found; a node whose :func:`metric_bound` already
    reaches it is skipped without computing its steer distance.
    """
    k = min(k, count)
    for i in range(count):
        bounds[i] = lower_bound(poses[i], query, radius, heading_weight)
    order = np.argsort(bounds[:count])
    found = np.full(k, -1, dtype=np.int64)
    dists = np.full(k, np.inf)
    size = 0
    for i in order:
        bound = dists[k - 1] if size == k else math.inf
        if bounds[i] >= bound:
            break
        if metric != 0 and metric_bound(metric, poses[i], query, metric_params) >= bound:
            continue
        d = _distance(poses[i], query, params, counters)
        if d >= bound:
            continue
        j = size if size < k else k - 1
        while j > 0 and dists[j - 1] > d:
            dists[j] = dists[j - 1]
            found[j] = found[j - 1]
            j -= 1
        dists[j] = d
        found[j] = i
        if size < k:
            size += 1
    return found[:size], dists[:size]


@njit(cache=True)
def _reaches_goal(pose: np.ndarray, goal: np.ndarray, position: float, heading: float) -> bool:
    return (math.hypot(pose[0] - goal[0], pose[1] - goal[1]) <= position
            and abs(_wrap(pose[2] - goal[2])) <= heading)


@njit(cache=True)
def _unlink(node: int, parent: np.ndarray, first_child: np.ndarray, next_sibling: np.ndarray) -> None:
    p = parent[node]
    if first_child[p] == node:
        first_child[p] = next_sibling[node]
        return
    c = first_child[p]
    while c >= 0:
        if next_sibling[c] == node:
            next_sibling[c] = next_sibling[node]
            return
        c = next_sibling[c]


@njit(cache=True)
def _link(node: int, p: int, parent: np.ndarray, first_child: np.ndarray, next_sibling: np.ndarray) -> None:
    parent[node] = p
    next_sibling[node] = first_child[p]
    first_child[p] = node


@njit(cache=True)
def _pass_down(node: int, delta: float, cost: np.ndarray, first_child: np.ndarray, next_sibling: np.ndarray,
               stack: np.ndarray) -> None:
    """Add ``delta`` to the cost of every node below ``node``."""
    top = 0
    c = first_child[node]
    while c >= 0:
        stack[top] = c
        top += 1
        c = next_sibling[c]
    while top > 0:
        top -= 1
        n = stack[top]
        cost[n] += delta
        c = first_child[n]
        while c >= 0:
            stack[top] = c
            top += 1
            c = next_sibling[c]


@njit(cache=True)
def grow(steer_params: np.ndarray, symmetric: bool, collision_args: tuple, start: np.ndarray, goal: np.ndarray,
         bounds: np.ndarray, tolerance: np.ndarray, step: float, rotation_radius: float, extension: float,
         goal_bias: float, star: bool, rewire_factor: float, radius: float, heading_weight: float, metric: int,
         metric_params: np.ndarray,
         limit_ticks: int, stop_at_first: bool, cost_threshold: float, seed: int, halton: bool, halton_offset: int,
         poses: np.ndarray, parent: np.ndarray, cost: np.ndarray, progress: np.ndarray, counters: np.ndarray,
         drawn: np.ndarray) -> None:
    """Grow the tree from ``start`` until ``limit_ticks`` of the time-stamp counter have passed (or the stop rule,
    or the arrays are full). Fills ``poses``/``parent``/``cost`` (the tree), ``progress`` rows (ticks since the
    start, best cost), ``counters`` (see the slots above; BEST is the best goal node or -1) and ``drawn`` with the
    first ``len(drawn)`` state samples (:func:`draw_pose`; Halton indices ``halton_offset + 1, + 2, ...``)."""
    np.random.seed(seed)
    began = cycles.ticks()
    capacity = poses.shape[0]
    first_child = np.full(capacity, -1, dtype=np.int64)
    next_sibling = np.full(capacity, -1, dtype=np.int64)
    stack = np.empty(capacity, dtype=np.int64)
    scratch = np.empty(capacity)
    goals = np.empty(capacity, dtype=np.int64)
    n_goals = 0
    poses[0] = start
    parent[0] = -1
    cost[0] = 0.0
    count = 1
    best_node, best_cost = -1, math.inf
    n_progress = 0
    k_rrt = rewire_factor * math.e * (1.0 + 1.0 / 3.0)
    query = np.empty(3)
    one = np.empty(1)
    iterations = 0
    samples = 0
    if _reaches_goal(start, goal, tolerance[0], tolerance[1]):
        goals[0] = 0
        n_goals = 1
        best_node, best_cost = 0, 0.0
    while True:
        if cycles.ticks() - began >= limit_ticks:
            break
        if best_node >= 0 and (stop_at_first or not star or best_cost <= cost_threshold):
            break
        if count >= capacity:
            counters[FULL] = 1
            break
        iterations += 1
        if np.random.random() < goal_bias:
            query[:] = goal
        else:
            samples += 1
            draw_pose(query, bounds, halton, halton_offset + samples)
            if samples <= drawn.shape[0]:
                drawn[samples - 1] = query
        found, dists = k_nearest(poses, count, query, 1, steer_params, radius, heading_weight, metric,
                                 metric_params, scratch, counters)
        if found.shape[0] == 0 or not math.isfinite(dists[0]):
            continue
        near, d = found[0], dists[0]
        new = poses[count]
        if d > extension:
            one[0] = extension / d
            started = cycles.ticks()
            new[:] = INTERPOLATE(poses[near], query, one, steer_params)[0]
            counters[STEER_TICKS] += cycles.ticks() - started
            counters[STEER_CALLS] += 1
            d = _distance(poses[near], new, steer_params, counters)
        else:
            new[:] = query
        if not _motion(steer_params, collision_args, poses[near], new, step, rotation_radius,
                       counters):
            continue
        node = count
        chosen, chosen_cost = near, cost[near] + d
        if star and count > 1:
            k = math.ceil(k_rrt * math.log(count + 1.0))
            neighbours, dists = k_nearest(poses, count, new, k, steer_params, radius, heading_weight, metric,
                                          metric_params, scratch, counters)
            through = np.empty(neighbours.shape[0])
            for i in range(neighbours.shape[0]):
                through[i] = cost[neighbours[i]] + dists[i]
            order = np.argsort(through)
            for i in order:
                candidate = neighbours[i]
                if through[i] >= chosen_cost or candidate == near:
                    break
                if _motion(steer_params, collision_args, poses[candidate], new, step,
                           rotation_radius, counters):
                    chosen, chosen_cost = candidate, through[i]
                    break
            _link(node, chosen, parent, first_child, next_sibling)
            cost[node] = chosen_cost
            count += 1
            for i in range(neighbours.shape[0]):
                other = neighbours[i]
                if other == chosen:
                    continue
                back = dists[i] if symmetric else _distance(new, poses[other], steer_params, counters)
                candidate_cost = chosen_cost + back
                if candidate_cost < cost[other] - 1e-9 * max(1.0, cost[other]) and _motion(
                        steer_params, collision_args, new, poses[other], step, rotation_radius, counters):
                        delta = candidate_cost - cost[other]
                        _unlink(other, parent, first_child, next_sibling)
                        _link(other, node, parent, first_child, next_sibling)
                        cost[other] = candidate_cost
                        _pass_down(other, delta, cost, first_child, next_sibling, stack)
        else:
            _link(node, chosen, parent, first_child, next_sibling)
            cost[node] = chosen_cost
            count += 1
        if _reaches_goal(new, goal, tolerance[0], tolerance[1]):
            goals[n_goals] = node
            n_goals += 1
        for i in range(n_goals):
            g = goals[i]
            if cost[g] < best_cost:
                best_node, best_cost = g, cost[g]
                if n_progress < progress.shape[0]:
                    progress[n_progress, 0] = cycles.ticks() - began
                    progress[n_progress, 1] = best_cost
                    n_progress += 1
    counters[NODES] = count
    counters[BEST] = best_node
    counters[PROGRESS] = n_progress
    counters[ITERATIONS] = iterations
    counters[SAMPLES] = samples
