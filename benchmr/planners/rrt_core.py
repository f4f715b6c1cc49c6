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
from benchmr.search.heap import heap_pop, heap_push
from benchmr.steering.dubins import dubins_distance
from benchmr.steering.linear import linear_distance as DISTANCE
from benchmr.steering.linear import linear_interpolate as INTERPOLATE
from benchmr.steering.linear import linear_sample as SAMPLE
from benchmr.steering.reeds_shepp import reeds_shepp_distance

# counters[...] slots returned by the compiled loop (SAMPLES: the state samples drawn, goal-bias draws left out)
NODES, TESTED, STEER_CALLS, STEER_TICKS, COLLISION_TICKS, BEST, PROGRESS, ITERATIONS, FULL, SAMPLES = range(10)
# further slots of SST and RRT#: motions (edges) checked, SST's active nodes and witnesses, RRT#'s graph edges
MOTIONS, ACTIVE, WITNESSES, EDGES = range(10, 14)
# the profile of RRT*'s loop (:func:`grow`): ticks in neighbour queries (nearest and k-nearest, their steer distances
# included), the steer distances those queries computed, ticks in passing cost changes down rewired subtrees
NEAR_TICKS, NEAR_MEASURED, SUBTREE_TICKS = range(14, 17)
# draws that coincide with a node already in the tree (RRT, RRT*, RRT#: a goal draw once the goal pose is in the
# tree), which add no node: a copy of a node would only crowd the k nearest of every later node near it
DUPLICATES = 17
# CForest's (grow_shared): nodes pruned, shared states taken as samples, paths this tree shared
PRUNED, SHARED_IN, SHARED_OUT = range(18, 21)
#: the length of ``counters``
COUNTERS = 21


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
    """A lower bound (m) of the steer distance a→b: max(‖Δp‖, radius·|Δθ|, :func:`lateral_bound`) +
    heading_weight·|Δθ|, with ``radius`` the smallest turning radius of the curves (0 when unbounded) and |Δθ| the
    wrapped heading change."""
    turn = abs(_wrap(b[2] - a[2]))
    dx, dy = b[0] - a[0], b[1] - a[1]
    bound = max(math.hypot(dx, dy), radius * turn)
    if radius > 0.0:
        # the offset of each end from the other's heading line (m)
        offset = max(abs(dy * math.cos(a[2]) - dx * math.sin(a[2])), abs(dy * math.cos(b[2]) - dx * math.sin(b[2])))
        bound = max(bound, lateral_bound(offset, radius))
    return bound + heading_weight * turn


@njit(cache=True)
def lateral_bound(offset: float, radius: float) -> float:
    """The shortest length (m) of a curve of curvature at most 1/``radius`` (m; cusps allowed) that ends ``offset``
    (m) away from its start's heading line: the heading turns at most s/radius in a length s, so the offset grows
    at most by sin(min(s/radius, π/2)) per metre, which gives radius·acos(1 − offset/radius) up to offset = radius
    and offset + (π/2 − 1)·radius beyond."""
    if offset <= radius:
        return radius * math.acos(1.0 - offset / radius)
    return offset + (0.5 * math.pi - 1.0) * radius


@njit(cache=True)
def metric_bound(kind: int, a: np.ndarray, b: np.ndarray, metric_params: np.ndarray) -> float:
    """The nearest metric's distance a→b (m) when it bounds the steer distance from below (``kind`` 1: Dubins,
    2: Reeds-Shepp, of radius ``metric_params[0]``); 0 for ``kind`` 0."""
    if kind == 1:
        return dubins_distance(a, b, metric_params)
    if kind == 2:
        return reeds_shepp_distance(a, b, metric_params)
    return 0.0


#: the first side of the bucket grid (cells per side) and the largest; the grid doubles its side when the nodes
#: outnumber MAX_PER_CELL per cell
FIRST_SIDE, LAST_SIDE, MAX_PER_CELL = 4, 1024, 4
#: rows of a tree's arrays before the first doubling
FIRST_CAPACITY = 256
#: RRT*'s k-nearest search is first limited to this multiple of the previous search's k-th distance (and searched
#: again without a limit when fewer than k nodes lie below it): the limit prunes the search from its first ring
K_LIMIT_MARGIN = 1.3


@njit(cache=True)
def _cell(x: float, y: float, bounds: np.ndarray, side: int) -> int:
    """The bucket of position (x, y) (m) in a ``side`` × ``side`` grid over ``bounds``; positions outside the bounds
    fall in the nearest border bucket (clamping is 1-Lipschitz, so the ring bounds below stay lower bounds)."""
    i = int((x - bounds[0]) / (bounds[2] - bounds[0]) * side) if bounds[2] > bounds[0] else 0
    j = int((y - bounds[1]) / (bounds[3] - bounds[1]) * side) if bounds[3] > bounds[1] else 0
    return min(max(j, 0), side - 1) * side + min(max(i, 0), side - 1)


@njit(cache=True)
def index_insert(node: int, poses: np.ndarray, bounds: np.ndarray, side: int, cell_head: np.ndarray,
                 cell_next: np.ndarray) -> None:
    """Put ``node`` into its bucket (a singly linked list: ``cell_head`` per bucket, ``cell_next`` per node)."""
    c = _cell(poses[node, 0], poses[node, 1], bounds, side)
    cell_next[node] = cell_head[c]
    cell_head[c] = node


@njit(cache=True)
def index_remove(node: int, poses: np.ndarray, bounds: np.ndarray, side: int, cell_head: np.ndarray,
                 cell_next: np.ndarray) -> None:
    """Take ``node`` out of its bucket (SST's pruned and inactive nodes leave the index)."""
    c = _cell(poses[node, 0], poses[node, 1], bounds, side)
    if cell_head[c] == node:
        cell_head[c] = cell_next[node]
        return
    n = cell_head[c]
    while n >= 0:
        if cell_next[n] == node:
            cell_next[n] = cell_next[node]
            return
        n = cell_next[n]


@njit(cache=True)
def index_rebuild(poses: np.ndarray, members: np.ndarray, bounds: np.ndarray, side: int,
                  cell_next: np.ndarray) -> np.ndarray:
    """A new ``cell_head`` of a ``side`` × ``side`` grid holding the nodes ``members`` (``cell_next`` rewritten)."""
    cell_head = np.full(side * side, -1, dtype=np.int64)
    for node in members:
        index_insert(node, poses, bounds, side, cell_head, cell_next)
    return cell_head


@njit(cache=True)
def _ring_bound(query: np.ndarray, bounds: np.ndarray, side: int, ci: int, cj: int, r: int) -> float:
    """The Euclidean distance (m) from ``query`` (clamped into the bounds) to any bucket outside the block of
    buckets within Chebyshev distance ``r`` of bucket (ci, cj); inf when that block covers the grid."""
    if ci - r <= 0 and cj - r <= 0 and ci + r >= side - 1 and cj + r >= side - 1:
        return math.inf
    wx = (bounds[2] - bounds[0]) / side
    wy = (bounds[3] - bounds[1]) / side
    x = min(max(query[0], bounds[0]), bounds[2])
    y = min(max(query[1], bounds[1]), bounds[3])
    bound = math.inf
    if ci - r > 0:
        bound = min(bound, x - (bounds[0] + (ci - r) * wx))
    if ci + r < side - 1:
        bound = min(bound, bounds[0] + (ci + r + 1) * wx - x)
    if cj - r > 0:
        bound = min(bound, y - (bounds[1] + (cj - r) * wy))
    if cj + r < side - 1:
        bound = min(bound, bounds[1] + (cj + r + 1) * wy - y)
    return max(bound, 0.0)


@njit(cache=True)
def near_nodes(poses: np.ndarray, query: np.ndarray, k: int, limit: float, params: np.ndarray, radius: float,
               heading_weight: float, metric: int, metric_params: np.ndarray, bounds: np.ndarray, side: int,
               cell_head: np.ndarray, cell_next: np.ndarray, counters: np.ndarray) -> tuple:
    """The (at most) ``k`` indexed nodes nearest to ``query`` by steer distance node→query with a distance below
    ``limit`` (m; inf: no limit): (indices, distances), ascending (ties: the lower index first); exact.

    The buckets are visited in rings of growing Chebyshev radius around the query's bucket; the search stops when
    the Euclidean distance to the unvisited buckets reaches the k-th best distance found (every steer distance is
    at least the Euclidean distance of the positions). A visited node whose :func:`lower_bound` is below the k-th
    best goes into a heap of candidates; after each ring the candidates whose bound is below the ring's are
    measured, least bound first, each skipped when its bound (or :func:`metric_bound`) reaches the k-th best.
    """
    found = np.full(max(k, 0), -1, dtype=np.int64)
    dists = np.full(max(k, 0), np.inf)
    size = 0
    if k <= 0:
        return found[:0], dists[:0]
    c0 = _cell(query[0], query[1], bounds, side)
    ci, cj = c0 % side, c0 // side
    # a heap (least lower bound on top) of the visited nodes not yet measured whose bound is below the k-th best
    heap_lb = np.empty(64)
    heap_node = np.empty(64, dtype=np.int64)
    n_heap = 0
    bound = limit
    r = 0
    while True:
        for j in range(max(cj - r, 0), min(cj + r, side - 1) + 1):
            step = 1 if (j == cj - r or j == cj + r) else 2 * r  # inside the ring: smaller rings saw it
            for i in range(ci - r, ci + r + 1, max(step, 1)):
                if i < 0 or i >= side:
                    continue
                node = cell_head[j * side + i]
                while node >= 0:
                    dx, dy = query[0] - poses[node, 0], query[1] - poses[node, 1]
                    # the cheap parts of the lower bound first: distance, then the heading change
                    if dx * dx + dy * dy < bound * bound and (radius + heading_weight) * abs(
                            _wrap(query[2] - poses[node, 2])) < bound:
                        lb = lower_bound(poses[node], query, radius, heading_weight)
                        if lb < bound:
                            if n_heap == heap_lb.shape[0]:
                                heap_lb = grown_floats(heap_lb, 2 * n_heap)
                                heap_node = grown_ints(heap_node, 2 * n_heap, -1)
                            n_heap = heap_push(heap_lb, heap_node, n_heap, lb, node)
                    node = cell_next[node]
        ring = _ring_bound(query, bounds, side, ci, cj, r)
        # every node not yet visited has a lower bound >= ring: measure the candidates below it, least bound first
        while n_heap > 0 and heap_lb[0] < ring and heap_lb[0] < bound:
            node = heap_node[0]
            _, _, n_heap = heap_pop(heap_lb, heap_node, n_heap)
            if metric != 0 and metric_bound(metric, poses[node], query, metric_params) >= bound:
                continue
            d = _distance(poses[node], query, params, counters)
            if d < bound or (d == bound and size == k and node < found[k - 1]):
                m = size if size < k else k - 1
                while m > 0 and (dists[m - 1] > d or (dists[m - 1] == d and found[m - 1] > node)):
                    dists[m] = dists[m - 1]
                    found[m] = found[m - 1]
                    m -= 1
                dists[m] = d
                found[m] = node
                if size < k:
                    size += 1
                if size == k:
                    bound = dists[k - 1]
        if ring >= bound:
            break
        r += 1
    return found[:size], dists[:size]


@njit(cache=True)
def k_nearest(poses: np.ndarray, count: int, query: np.ndarray, k: int, params: np.ndarray, radius: float,
              heading_weight: float, metric: int, metric_params: np.ndarray, counters: np.ndarray) -> tuple:
    """The ``k`` of the first ``count`` nodes nearest to ``query`` by steer distance node→query: (indices,
    distances), ascending; exact (:func:`near_nodes` over a bucket grid of these nodes, built for this query)."""
    bounds = np.array([poses[:count, 0].min(), poses[:count, 1].min(), poses[:count, 0].max(),
                       poses[:count, 1].max()]) if count > 0 else np.array([0.0, 0.0, 1.0, 1.0])
    side = FIRST_SIDE
    while side < LAST_SIDE and count > MAX_PER_CELL * side * side:
        side *= 2
    cell_next = np.empty(count, dtype=np.int64)
    cell_head = index_rebuild(poses, np.arange(count), bounds, side, cell_next)
    return near_nodes(poses, query, min(k, count), math.inf, params, radius, heading_weight, metric,
                      metric_params, bounds, side, cell_head, cell_next, counters)


@njit(cache=True)
def grown_rows(a: np.ndarray, capacity: int) -> np.ndarray:
    """``a`` (n × 3 floats) copied into a larger array of ``capacity`` rows (amortised doubling)."""
    b = np.zeros((capacity, a.shape[1]))
    b[: a.shape[0]] = a
    return b


@njit(cache=True)
def grown_floats(a: np.ndarray, capacity: int) -> np.ndarray:
    b = np.zeros(capacity)
    b[: a.shape[0]] = a
    return b


@njit(cache=True)
def grown_ints(a: np.ndarray, capacity: int, fill: int) -> np.ndarray:
    b = np.full(capacity, fill, dtype=np.int64)
    b[: a.shape[0]] = a
    return b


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
def _k_nearest_guessed(poses: np.ndarray, query: np.ndarray, k: int, guess: float, params: np.ndarray, radius: float,
                       heading_weight: float, metric: int, metric_params: np.ndarray, bounds: np.ndarray, side: int,
                       cell_head: np.ndarray, cell_next: np.ndarray, counters: np.ndarray) -> tuple:
    """The ``k`` nearest indexed nodes (:func:`near_nodes`), searched first below ``guess`` (m) and again without a
    limit when fewer than k lie below it (exact either way): (indices, distances, the next search's guess,
    :data:`K_LIMIT_MARGIN` × the k-th distance)."""
    found, dists = near_nodes(poses, query, k, guess, params, radius, heading_weight, metric, metric_params, bounds,
                              side, cell_head, cell_next, counters)
    if found.shape[0] < k:
        found, dists = near_nodes(poses, query, k, math.inf, params, radius, heading_weight, metric, metric_params,
                                  bounds, side, cell_head, cell_next, counters)
    return found, dists, K_LIMIT_MARGIN * dists[-1] if dists.shape[0] > 0 else math.inf


@njit(cache=True)
def _done(began: int, limit_ticks: int, solved_enough: bool, count: int, capacity: int, max_nodes: int,
          counters: np.ndarray) -> bool:
    """Whether a tree's loop stops: its time is up, its solution suffices, or it is full (``counters[FULL]`` set)."""
    if cycles.ticks() - began >= limit_ticks or solved_enough:
        return True
    if count >= capacity >= max_nodes:
        counters[FULL] = 1
        return True
    return False


@njit(cache=True)
def _sample(query: np.ndarray, goal: np.ndarray, goal_bias: float, bounds: np.ndarray, halton: bool,
            halton_offset: int, samples: int, drawn: np.ndarray) -> int:
    """Write into ``query`` the goal (probability ``goal_bias``) or the next state sample (:func:`draw_pose`, the
    ``samples + 1``-th; kept in ``drawn`` while it has room); returns the state samples drawn so far."""
    if goal_bias > 0.0 and np.random.random() < goal_bias:
        query[:] = goal
        return samples
    samples += 1
    draw_pose(query, bounds, halton, halton_offset + samples)
    if samples <= drawn.shape[0]:
        drawn[samples - 1] = query
    return samples


@njit(cache=True)
def _towards(a: np.ndarray, b: np.ndarray, d: float, length: float, params: np.ndarray, out: np.ndarray,
             one: np.ndarray, counters: np.ndarray) -> float:
    """Write into ``out`` the end of the steer curve a→b cut at ``length`` (m; ``d`` its steer distance, b itself
    when d <= length); returns the steer distance a→out."""
    if d <= length:
        out[:] = b
        return d
    one[0] = length / d
    started = cycles.ticks()
    out[:] = INTERPOLATE(a, b, one, params)[0]
    counters[STEER_TICKS] += cycles.ticks() - started
    counters[STEER_CALLS] += 1
    return _distance(a, out, params, counters)


@njit(cache=True)
def grow(steer_params: np.ndarray, symmetric: bool, collision_args: tuple, start: np.ndarray, goal: np.ndarray,
         bounds: np.ndarray, tolerance: np.ndarray, step: float, rotation_radius: float, extension: float,
         goal_bias: float, star: bool, rewire_factor: float, radius: float, heading_weight: float, metric: int,
         metric_params: np.ndarray,
         limit_ticks: int, stop_at_first: bool, cost_threshold: float, seed: int, halton: bool, halton_offset: int,
         max_nodes: int, progress: np.ndarray, counters: np.ndarray, drawn: np.ndarray) -> tuple:
    """Grow one tree (RRT, or RRT* with ``star``) alone: :func:`grow_shared` with no board, no focus."""
    board_cost, board_states, board_count, board_version = lone_board()
    return grow_shared(steer_params, symmetric, collision_args, start, goal, bounds, tolerance, step,
                       rotation_radius, extension, goal_bias, star, rewire_factor, radius, heading_weight, metric,
                       metric_params, limit_ticks, stop_at_first, cost_threshold, seed, halton, halton_offset,
                       max_nodes, progress, counters, drawn, 0, board_cost, board_states, board_count,
                       board_version, False, 0.0, 0)


@njit(cache=True, nogil=True)
def grow_shared(steer_params: np.ndarray, symmetric: bool, collision_args: tuple, start: np.ndarray,
                goal: np.ndarray, bounds: np.ndarray, tolerance: np.ndarray, step: float, rotation_radius: float,
                extension: float, goal_bias: float, star: bool, rewire_factor: float, radius: float,
                heading_weight: float, metric: int, metric_params: np.ndarray, limit_ticks: int,
                stop_at_first: bool, cost_threshold: float, seed: int, halton: bool, halton_offset: int,
                max_nodes: int, progress: np.ndarray, counters: np.ndarray, drawn: np.ndarray, tree: int,
                board_cost: np.ndarray, board_states: np.ndarray, board_count: np.ndarray,
                board_version: np.ndarray, focus: bool, prune_threshold: float, origin: int) -> tuple:
    """Grow the tree from ``start`` until ``limit_ticks`` of the time-stamp counter have passed (or the stop rule,
    or ``max_nodes`` nodes); returns the tree ``(poses, parent, cost)`` (the first ``counters[NODES]`` rows hold
    it; the arrays start at :data:`FIRST_CAPACITY` rows and double as needed). Fills ``progress`` rows (ticks since
    the start, best cost), ``counters`` (see the slots above; BEST is the best goal node or -1) and ``drawn`` with
    the first ``len(drawn)`` state samples (:func:`draw_pose`; Halton indices ``halton_offset + 1, + 2, ...``).
    Nearest neighbours come from a bucket grid on (x, y) over ``bounds`` (:func:`near_nodes`).

    CForest (Otte & Correll 2013) shares solutions through a board of one slot per tree (``board_cost`` (T,),
    ``board_states`` (T, P, 3), ``board_count`` (T,), ``board_version`` (T,), :func:`board`): tree ``tree``
    writes its path's states (the root left out, at most P) into its slot whenever its best cost beats the
    board's (:func:`_publish`), and takes the states that other trees wrote as its next state samples
    (:func:`_take_shared`). With ``focus``, a state sample (up to :data:`FOCUS_ATTEMPTS` draws) and a new node
    (not a shared state) are rejected when :func:`solution_bound` reaches the board's best cost, and the tree is
    pruned (:func:`_prune`) when that cost improved by more than ``prune_threshold`` (a fraction) since the last
    pruning; pruned nodes keep their rows, with parent -2. ``origin``: the ticks the time limit and the progress
    count from (0: this call's start, a forest's common start otherwise)."""
    np.random.seed(seed)
    began = origin if origin > 0 else cycles.ticks()
    capacity = min(max_nodes, FIRST_CAPACITY)
    poses = np.zeros((capacity, 3))
    parent = np.full(capacity, -1, dtype=np.int64)
    cost = np.zeros(capacity)
    first_child = np.full(capacity, -1, dtype=np.int64)
    next_sibling = np.full(capacity, -1, dtype=np.int64)
    stack = np.empty(capacity, dtype=np.int64)
    goals = np.empty(capacity, dtype=np.int64)
    cell_next = np.full(capacity, -1, dtype=np.int64)
    side = FIRST_SIDE
    cell_head = np.full(side * side, -1, dtype=np.int64)
    n_goals = 0
    poses[0] = start
    parent[0] = -1
    cost[0] = 0.0
    index_insert(0, poses, bounds, side, cell_head, cell_next)
    count = 1
    best_node, best_cost = -1, math.inf
    n_progress = 0
    k_rrt = rewire_factor * math.e * (1.0 + 1.0 / 3.0)
    k_limit = math.inf
    query = np.empty(3)
    one = np.empty(1)
    iterations = 0
    samples = 0
    pending = np.zeros((board_states.shape[1], 3))  # shared states still to sample, taken from the end
    n_pending = 0
    seen = np.zeros(board_version.shape[0], dtype=np.int64)  # the version of each slot last taken
    pruned_at = math.inf  # the board's best cost at the last pruning
    if _reaches_goal(start, goal, tolerance[0], tolerance[1]):
        goals[0] = 0
        n_goals = 1
        best_node, best_cost = 0, 0.0
    while True:
        if cycles.ticks() - began >= limit_ticks:
            break
        n_pending = _take_shared(tree, board_states, board_count, board_version, seen, pending, n_pending)
        bound = min(best_cost, board_cost.min())
        if focus and bound < pruned_at and (pruned_at == math.inf
                                            or (pruned_at - bound) / pruned_at > prune_threshold):
            n_goals = _prune(bound, best_node, poses, parent, cost, first_child, next_sibling, goals, n_goals, count,
                             start, goal, tolerance, radius, heading_weight, bounds, side, cell_head, cell_next,
                             counters)
            pruned_at = bound
        if _done(began, limit_ticks, best_node >= 0 and (stop_at_first or not star or best_cost <= cost_threshold),
                 count, capacity, max_nodes, counters):
            break
        if count >= capacity:
            capacity = min(2 * capacity, max_nodes)
            poses = grown_rows(poses, capacity)
            parent = grown_ints(parent, capacity, -1)
            cost = grown_floats(cost, capacity)
            first_child = grown_ints(first_child, capacity, -1)
            next_sibling = grown_ints(next_sibling, capacity, -1)
            stack = np.empty(capacity, dtype=np.int64)
            goals = grown_ints(goals, capacity, -1)
            cell_next = grown_ints(cell_next, capacity, -1)
        if side < LAST_SIDE and count > MAX_PER_CELL * side * side:
            side *= 2
            cell_head = index_rebuild(poses, np.nonzero(parent[:count] != -2)[0], bounds, side, cell_next)
        iterations += 1
        from_board = False
        if goal_bias > 0.0 and np.random.random() < goal_bias:
            query[:] = goal
        elif n_pending > 0:
            n_pending -= 1
            query[:] = pending[n_pending]
            from_board = True
            counters[SHARED_IN] += 1
        else:
            focused = focus and bound < math.inf
            for _ in range(FOCUS_ATTEMPTS if focused else 1):
                samples = _sample(query, goal, 0.0, bounds, halton, halton_offset, samples, drawn)
                if not focused or solution_bound(query, start, goal, tolerance, radius, heading_weight) < bound:
                    focused = False
                    break
            if focused:
                continue  # no draw in the informed set
        started = cycles.ticks()
        measured = counters[STEER_CALLS]
        found, dists = near_nodes(poses, query, 1, math.inf, steer_params, radius, heading_weight, metric,
                                  metric_params, bounds, side, cell_head, cell_next, counters)
        counters[NEAR_TICKS] += cycles.ticks() - started
        counters[NEAR_MEASURED] += counters[STEER_CALLS] - measured
        if found.shape[0] == 0 or not math.isfinite(dists[0]):
            continue
        near, d = found[0], dists[0]
        if d <= 0.0:
            if not from_board:
                counters[DUPLICATES] += 1
            continue  # the tree has this state already
        new = poses[count]
        d = _towards(poses[near], query, d, extension, steer_params, new, one, counters)
        if focus and not from_board and solution_bound(new, start, goal, tolerance, radius,
                                                       heading_weight) >= bound:
            continue  # a new state that cannot improve on the best cost (a shared path's states may lie on it)
        counters[MOTIONS] += 1
        if not _motion(steer_params, collision_args, poses[near], new, step, rotation_radius, counters):
            continue
        node = count
        chosen, chosen_cost = near, cost[near] + d
        if star and count > 1:
            k = math.ceil(k_rrt * math.log(count + 1.0))
            started = cycles.ticks()
            measured = counters[STEER_CALLS]
            neighbours, dists, k_limit = _k_nearest_guessed(
                poses, new, min(k, count), k_limit, steer_params, radius, heading_weight, metric, metric_params,
                bounds, side, cell_head, cell_next, counters)
            counters[NEAR_TICKS] += cycles.ticks() - started
            counters[NEAR_MEASURED] += counters[STEER_CALLS] - measured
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
                        started = cycles.ticks()
                        _pass_down(other, delta, cost, first_child, next_sibling, stack)
                        counters[SUBTREE_TICKS] += cycles.ticks() - started
        else:
            _link(node, chosen, parent, first_child, next_sibling)
            cost[node] = chosen_cost
            count += 1
        index_insert(node, poses, bounds, side, cell_head, cell_next)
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
        if best_node >= 0 and best_cost < board_cost.min():
            _publish(tree, best_node, best_cost, poses, parent, board_cost, board_states, board_count,
                     board_version)
            counters[SHARED_OUT] += 1
    counters[NODES] = count
    counters[BEST] = best_node
    counters[PROGRESS] = n_progress
    counters[ITERATIONS] = iterations
    counters[SAMPLES] = samples
    return poses, parent, cost


#: draws of a focused state sample before the iteration gives up (OMPL's ``number_sampling_attempts``)
FOCUS_ATTEMPTS = 100


@njit(cache=True)
def lone_board() -> tuple:
    """A board of one slot and no room for states: a tree alone (:func:`grow`)."""
    return board(1, 0)


@njit(cache=True)
def board(trees: int, room: int) -> tuple:
    """CForest's board: ``(cost, states, count, version)`` of ``trees`` slots of ``room`` states each, empty."""
    return (np.full(trees, np.inf), np.zeros((trees, room, 3)), np.zeros(trees, dtype=np.int64),
            np.zeros(trees, dtype=np.int64))


@njit(cache=True)
def solution_bound(pose: np.ndarray, start: np.ndarray, goal: np.ndarray, tolerance: np.ndarray, radius: float,
                   heading_weight: float) -> float:
    """A lower bound (m) of the cost of any path from ``start`` through ``pose`` into the goal region: the
    :func:`lower_bound` start→pose plus the Euclidean distance to the goal less the position tolerance."""
    to_go = max(0.0, math.hypot(goal[0] - pose[0], goal[1] - pose[1]) - tolerance[0])
    return lower_bound(start, pose, radius, heading_weight) + to_go


@njit(cache=True)
def _publish(tree: int, best_node: int, best_cost: float, poses: np.ndarray, parent: np.ndarray,
             board_cost: np.ndarray, board_states: np.ndarray, board_count: np.ndarray,
             board_version: np.ndarray) -> None:
    """Write the path to ``best_node`` (root left out, the first P states from the root) into slot ``tree``; the
    slot's version is odd while it is written (a reader that sees it change discards what it copied)."""
    length = 0
    n = best_node
    while parent[n] >= 0:
        length += 1
        n = parent[n]
    room = board_states.shape[1]
    board_version[tree] += 1
    n = best_node
    for i in range(length - 1, -1, -1):
        if i < room:
            board_states[tree, i] = poses[n]
        n = parent[n]
    board_count[tree] = min(length, room)
    board_cost[tree] = best_cost
    board_version[tree] += 1


@njit(cache=True)
def _take_shared(tree: int, board_states: np.ndarray, board_count: np.ndarray, board_version: np.ndarray,
                 seen: np.ndarray, pending: np.ndarray, n_pending: int) -> int:
    """Copy a path another tree wrote since it was last seen into ``pending`` (replacing what was left, as OMPL's
    ``CForestStateSampler``; reversed, so that popping from the end gives the path's order); returns the number of
    pending states."""
    for j in range(board_version.shape[0]):
        version = board_version[j]
        if j == tree or version == seen[j] or version % 2 == 1:
            continue
        count = board_count[j]
        for i in range(count):
            pending[count - 1 - i] = board_states[j, i]
        if board_version[j] == version:
            seen[j] = version
            n_pending = count
    return n_pending


@njit(cache=True)
def _prune(bound: float, best_node: int, poses: np.ndarray, parent: np.ndarray, cost: np.ndarray,
           first_child: np.ndarray, next_sibling: np.ndarray, goals: np.ndarray, n_goals: int, count: int,
           start: np.ndarray, goal: np.ndarray, tolerance: np.ndarray, radius: float, heading_weight: float,
           bounds: np.ndarray, side: int, cell_head: np.ndarray, cell_next: np.ndarray,
           counters: np.ndarray) -> int:
    """Remove every node whose :func:`solution_bound` reaches ``bound`` and whose descendants all do too (OMPL's
    ``RRTstar::pruneTree``; the root and ``best_node`` stay): out of the index and the tree, parent -2. Returns the
    number of goal nodes left (``goals`` compacted)."""
    order = np.empty(count, dtype=np.int64)
    order[0] = 0
    size, head = 1, 0
    while head < size:  # breadth first from the root: parents before children
        c = first_child[order[head]]
        head += 1
        while c >= 0:
            order[size] = c
            size += 1
            c = next_sibling[c]
    keep = np.zeros(count, dtype=np.bool_)
    for o in range(size - 1, -1, -1):
        n = order[o]
        if n == 0 or n == best_node or solution_bound(poses[n], start, goal, tolerance, radius,
                                                      heading_weight) < bound:
            keep[n] = True
        if keep[n] and parent[n] >= 0:
            keep[parent[n]] = True
    for o in range(size):
        n = order[o]
        if keep[n]:
            continue
        if keep[parent[n]]:
            _unlink(n, parent, first_child, next_sibling)
        index_remove(n, poses, bounds, side, cell_head, cell_next)
        parent[n] = -2
        first_child[n] = -1
        counters[PRUNED] += 1
    kept = 0
    for i in range(n_goals):
        if parent[goals[i]] != -2:
            goals[kept] = goals[i]
            kept += 1
    return kept

@njit(cache=True)
def _best_within(poses: np.ndarray, cost: np.ndarray, query: np.ndarray, limit: float, params: np.ndarray,
                 radius: float, heading_weight: float, metric: int, metric_params: np.ndarray, bounds: np.ndarray,
                 side: int, cell_head: np.ndarray, cell_next: np.ndarray, counters: np.ndarray) -> int:
    """SST's best-first selection: the indexed node of least cost whose steer distance node→``query`` is below
    ``limit`` (m), or -1 when there is none."""
    best, best_cost = -1, math.inf
    c0 = _cell(query[0], query[1], bounds, side)
    ci, cj = c0 % side, c0 // side
    r = 0
    while True:
        for j in range(max(cj - r, 0), min(cj + r, side - 1) + 1):
            step = 1 if (j == cj - r or j == cj + r) else 2 * r
            for i in range(ci - r, ci + r + 1, max(step, 1)):
                if i < 0 or i >= side:
                    continue
                node = cell_head[j * side + i]
                while node >= 0:
                    if cost[node] < best_cost and lower_bound(poses[node], query, radius, heading_weight) < limit \
                            and (metric == 0 or metric_bound(metric, poses[node], query, metric_params) < limit) \
                            and _distance(poses[node], query, params, counters) < limit:
                        best, best_cost = node, cost[node]
                    node = cell_next[node]
        if _ring_bound(query, bounds, side, ci, cj, r) >= limit:
            break
        r += 1
    return best


@njit(cache=True)
def _record(progress: np.ndarray, n_progress: int, began: int, best_cost: float) -> int:
    if n_progress < progress.shape[0]:
        progress[n_progress, 0] = cycles.ticks() - began
        progress[n_progress, 1] = best_cost
        n_progress += 1
    return n_progress


@njit(cache=True)
def _side_for(count: int, side: int) -> int:
    """The bucket grid's side for ``count`` indexed nodes (only grows)."""
    while side < LAST_SIDE and count > MAX_PER_CELL * side * side:
        side *= 2
    return side


@njit(cache=True)
def sst_grow(steer_params: np.ndarray, symmetric: bool, collision_args: tuple, start: np.ndarray, goal: np.ndarray,
             bounds: np.ndarray, tolerance: np.ndarray, step: float, rotation_radius: float, extension: float,
             goal_bias: float, radius: float, heading_weight: float, metric: int, metric_params: np.ndarray,
             limit_ticks: int, stop_at_first: bool, cost_threshold: float, seed: int, halton: bool,
             halton_offset: int, max_nodes: int, progress: np.ndarray, counters: np.ndarray, drawn: np.ndarray,
             selection_radius: float, pruning_radius: float) -> tuple:
    """SST (Li, Littlefield & Bekris 2016) as OMPL's geometric ``SST``: each iteration selects, among the active
    nodes within ``selection_radius`` (m, steer distance) of a sample, the one of least cost (else the nearest),
    extends from it towards the sample by at most ``extension`` (m) or, with probability 1/2, towards another
    state sample by a length uniform in [0, ``extension``) (OMPL's monteCarloProp), and keeps the new node only
    when it is the
    first or a cheaper node than the representative of its witness (the nearest witness, a new one when farther
    than ``pruning_radius``); the replaced representative becomes inactive and leaves the index, and inactive
    leaves are pruned up the tree. The best goal node is kept (its path stays in the arrays). Arguments as
    :func:`grow`; returns ``(poses, parent, cost, active, witness_rep, witness_poses)`` (``active`` 1 for active
    nodes, 0 for inactive ones, 2 for pruned ones; the representative of each witness, and where it is)."""
    np.random.seed(seed)
    began = cycles.ticks()
    capacity = min(max_nodes, FIRST_CAPACITY)
    poses = np.zeros((capacity, 3))
    parent = np.full(capacity, -1, dtype=np.int64)
    cost = np.zeros(capacity)
    children = np.zeros(capacity, dtype=np.int64)
    active = np.zeros(capacity, dtype=np.int64)
    cell_next = np.full(capacity, -1, dtype=np.int64)
    side = FIRST_SIDE
    cell_head = np.full(side * side, -1, dtype=np.int64)
    w_capacity = capacity
    w_poses = np.zeros((w_capacity, 3))
    w_rep = np.full(w_capacity, -1, dtype=np.int64)
    w_next = np.full(w_capacity, -1, dtype=np.int64)
    w_side = FIRST_SIDE
    w_head = np.full(w_side * w_side, -1, dtype=np.int64)
    poses[0] = start
    active[0] = 1
    index_insert(0, poses, bounds, side, cell_head, cell_next)
    w_poses[0] = start
    w_rep[0] = 0
    index_insert(0, w_poses, bounds, w_side, w_head, w_next)
    count, n_active, n_witnesses = 1, 1, 1
    best_node, best_cost = -1, math.inf
    n_progress = 0
    query = np.empty(3)
    one = np.empty(1)
    iterations = 0
    samples = 0
    if _reaches_goal(start, goal, tolerance[0], tolerance[1]):
        best_node, best_cost = 0, 0.0
    while True:
        if _done(began, limit_ticks, best_node >= 0 and (stop_at_first or best_cost <= cost_threshold), count,
                 capacity, max_nodes, counters):
            break
        if count >= capacity:
            capacity = min(2 * capacity, max_nodes)
            poses = grown_rows(poses, capacity)
            parent = grown_ints(parent, capacity, -1)
            cost = grown_floats(cost, capacity)
            children = grown_ints(children, capacity, 0)
            active = grown_ints(active, capacity, 0)
            cell_next = grown_ints(cell_next, capacity, -1)
        if n_witnesses >= w_capacity:
            w_capacity *= 2
            w_poses = grown_rows(w_poses, w_capacity)
            w_rep = grown_ints(w_rep, w_capacity, -1)
            w_next = grown_ints(w_next, w_capacity, -1)
        if _side_for(n_active, side) != side:
            side = _side_for(n_active, side)
            cell_head = index_rebuild(poses, np.nonzero(active[:count] == 1)[0], bounds, side, cell_next)
        if _side_for(n_witnesses, w_side) != w_side:
            w_side = _side_for(n_witnesses, w_side)
            w_head = index_rebuild(w_poses, np.arange(n_witnesses), bounds, w_side, w_next)
        iterations += 1
        samples = _sample(query, goal, goal_bias, bounds, halton, halton_offset, samples, drawn)
        near = _best_within(poses, cost, query, selection_radius, steer_params, radius, heading_weight, metric,
                            metric_params, bounds, side, cell_head, cell_next, counters)
        if near < 0:
            found, dists = near_nodes(poses, query, 1, math.inf, steer_params, radius, heading_weight, metric,
                                      metric_params, bounds, side, cell_head, cell_next, counters)
            if found.shape[0] == 0:
                continue
            near = found[0]
        d = _distance(poses[near], query, steer_params, counters)
        if not math.isfinite(d):
            continue
        new = poses[count]
        # as OMPL's SST: half of the iterations extend towards the sample (cut at ``extension``), the other half
        # propagate at random (its monteCarloProp): towards a new state sample by a length uniform in [0, extension)
        length = extension
        if np.random.random() >= 0.5:
            samples = _sample(query, goal, 0.0, bounds, halton, halton_offset, samples, drawn)
            length = np.random.random() * extension
            d = _distance(poses[near], query, steer_params, counters)
            if not math.isfinite(d):
                continue
        d = _towards(poses[near], query, d, length, steer_params, new, one, counters)
        if not d > 0.0:  # a copy of the node it extends
            continue
        counters[MOTIONS] += 1
        if not _motion(steer_params, collision_args, poses[near], new, step, rotation_radius, counters):
            continue
        new_cost = cost[near] + d
        found, dists = near_nodes(w_poses, new, 1, math.inf, steer_params, radius, heading_weight, metric,
                                  metric_params, bounds, w_side, w_head, w_next, counters)
        if found.shape[0] == 0 or dists[0] > pruning_radius:
            witness = n_witnesses
            w_poses[witness] = new
            w_rep[witness] = -1
            index_insert(witness, w_poses, bounds, w_side, w_head, w_next)
            n_witnesses += 1
        else:
            witness = found[0]
        old = w_rep[witness]
        if old >= 0 and new_cost >= cost[old]:
            continue
        node = count
        parent[node] = near
        cost[node] = new_cost
        children[near] += 1
        active[node] = 1
        index_insert(node, poses, bounds, side, cell_head, cell_next)
        count += 1
        n_active += 1
        w_rep[witness] = node
        if new_cost < best_cost and _reaches_goal(new, goal, tolerance[0], tolerance[1]):
            best_node, best_cost = node, new_cost
            n_progress = _record(progress, n_progress, began, best_cost)
        if old >= 0:
            active[old] = 0
            index_remove(old, poses, bounds, side, cell_head, cell_next)
            n_active -= 1
            while old > 0 and active[old] == 0 and children[old] == 0:
                active[old] = 2
                children[parent[old]] -= 1
                old = parent[old]
    counters[NODES] = count
    counters[BEST] = best_node
    counters[PROGRESS] = n_progress
    counters[ITERATIONS] = iterations
    counters[SAMPLES] = samples
    counters[ACTIVE] = n_active
    counters[WITNESSES] = n_witnesses
    return poses, parent, cost, active[:count].copy(), w_rep[:n_witnesses].copy(), w_poses[:n_witnesses].copy()


@njit(cache=True)
def sharp_grow(steer_params: np.ndarray, symmetric: bool, collision_args: tuple, start: np.ndarray,
               goal: np.ndarray, bounds: np.ndarray, tolerance: np.ndarray, step: float, rotation_radius: float,
               extension: float, goal_bias: float, radius: float, heading_weight: float, metric: int,
               metric_params: np.ndarray, limit_ticks: int, stop_at_first: bool, cost_threshold: float, seed: int,
               halton: bool, halton_offset: int, max_nodes: int, progress: np.ndarray, counters: np.ndarray,
               drawn: np.ndarray, rewire_factor: float) -> tuple:
    """RRT# (Arslan & Tsiotras 2013) as OMPL's ``RRTsharp`` (k-nearest): each new vertex, extended from its
    nearest as RRT does, is joined by checked edges (both ways) to its k = ⌈k_rrt·log n⌉ nearest vertices; its
    one-step lookahead cost lmc is the least g(u) + c(u, v) over its in-edges. Replanning (a Dijkstra-like pass
    over the graph) then makes every promising vertex consistent (g = lmc; promising: lmc plus a lower bound of
    the cost to the goal region below the best goal cost), in order of that key. Arguments as :func:`grow`;
    returns ``(poses, parent, g)``: each vertex's cost-to-come g (inf where not yet consistent)."""
    np.random.seed(seed)
    began = cycles.ticks()
    capacity = min(max_nodes, FIRST_CAPACITY)
    poses = np.zeros((capacity, 3))
    parent = np.full(capacity, -1, dtype=np.int64)
    g = np.full(capacity, np.inf)
    lmc = np.full(capacity, np.inf)
    heuristic = np.zeros(capacity)
    is_goal = np.zeros(capacity, dtype=np.int64)
    cell_next = np.full(capacity, -1, dtype=np.int64)
    e_head = np.full(capacity, -1, dtype=np.int64)
    e_capacity = 8 * capacity
    e_next = np.full(e_capacity, -1, dtype=np.int64)
    e_to = np.zeros(e_capacity, dtype=np.int64)
    e_cost = np.zeros(e_capacity)
    n_edges = 0
    h_keys = np.zeros(capacity)
    h_items = np.zeros(capacity, dtype=np.int64)
    h_size = 0
    side = FIRST_SIDE
    cell_head = np.full(side * side, -1, dtype=np.int64)
    poses[0] = start
    g[0] = 0.0
    lmc[0] = 0.0
    index_insert(0, poses, bounds, side, cell_head, cell_next)
    count = 1
    best_node, best_cost = -1, math.inf
    n_progress = 0
    k_rrt = rewire_factor * math.e * (1.0 + 1.0 / 3.0)
    k_limit = math.inf
    query = np.empty(3)
    one = np.empty(1)
    iterations = 0
    samples = 0
    if _reaches_goal(start, goal, tolerance[0], tolerance[1]):
        is_goal[0] = 1
        best_node, best_cost = 0, 0.0
    while True:
        if _done(began, limit_ticks, best_node >= 0 and (stop_at_first or best_cost <= cost_threshold), count,
                 capacity, max_nodes, counters):
            break
        if count >= capacity:
            capacity = min(2 * capacity, max_nodes)
            poses = grown_rows(poses, capacity)
            parent = grown_ints(parent, capacity, -1)
            g = grown_floats(g, capacity)
            g[count:] = np.inf
            lmc = grown_floats(lmc, capacity)
            lmc[count:] = np.inf
            heuristic = grown_floats(heuristic, capacity)
            is_goal = grown_ints(is_goal, capacity, 0)
            cell_next = grown_ints(cell_next, capacity, -1)
            e_head = grown_ints(e_head, capacity, -1)
        if side < LAST_SIDE and count > MAX_PER_CELL * side * side:
            side = _side_for(count, side)
            cell_head = index_rebuild(poses, np.arange(count), bounds, side, cell_next)
        iterations += 1
        samples = _sample(query, goal, goal_bias, bounds, halton, halton_offset, samples, drawn)
        found, dists = near_nodes(poses, query, 1, math.inf, steer_params, radius, heading_weight, metric,
                                  metric_params, bounds, side, cell_head, cell_next, counters)
        if found.shape[0] == 0 or not math.isfinite(dists[0]):
            continue
        near, d = found[0], dists[0]
        if d <= 0.0:
            counters[DUPLICATES] += 1
            continue
        new = poses[count]
        d = _towards(poses[near], query, d, extension, steer_params, new, one, counters)
        counters[MOTIONS] += 1
        if not _motion(steer_params, collision_args, poses[near], new, step, rotation_radius, counters):
            continue
        node = count
        k = min(math.ceil(k_rrt * math.log(count + 1.0)), count)
        neighbours, dists, k_limit = _k_nearest_guessed(poses, new, k, k_limit, steer_params, radius, heading_weight,
                                                        metric, metric_params, bounds, side, cell_head, cell_next,
                                                        counters)
        if n_edges + 2 * (neighbours.shape[0] + 1) > e_capacity:
            e_capacity = 2 * e_capacity + 2 * (neighbours.shape[0] + 1)
            e_next = grown_ints(e_next, e_capacity, -1)
            e_to = grown_ints(e_to, e_capacity, 0)
            e_cost = grown_floats(e_cost, e_capacity)
        count += 1
        index_insert(node, poses, bounds, side, cell_head, cell_next)
        heuristic[node] = max(0.0, math.hypot(new[0] - goal[0], new[1] - goal[1]) - tolerance[0])
        if _reaches_goal(new, goal, tolerance[0], tolerance[1]):
            is_goal[node] = 1
        for i in range(-1, neighbours.shape[0]):
            other = near if i < 0 else neighbours[i]
            if i >= 0 and other == near:
                continue
            into = d if i < 0 else dists[i]
            if i >= 0:
                counters[MOTIONS] += 1
                if not _motion(steer_params, collision_args, poses[other], new, step, rotation_radius, counters):
                    continue
            e_to[n_edges] = node
            e_cost[n_edges] = into
            e_next[n_edges] = e_head[other]
            e_head[other] = n_edges
            n_edges += 1
            if g[other] + into < lmc[node]:
                lmc[node] = g[other] + into
                parent[node] = other
            out = into
            if not symmetric:
                out = _distance(new, poses[other], steer_params, counters)
                counters[MOTIONS] += 1
                if not (math.isfinite(out) and _motion(steer_params, collision_args, new, poses[other], step,
                                                       rotation_radius, counters)):
                    continue
            e_to[n_edges] = other
            e_cost[n_edges] = out
            e_next[n_edges] = e_head[node]
            e_head[node] = n_edges
            n_edges += 1
        if math.isfinite(lmc[node]):
            if h_size >= h_keys.shape[0]:
                h_keys = grown_floats(h_keys, 2 * h_keys.shape[0])
                h_items = grown_ints(h_items, 2 * h_items.shape[0], 0)
            h_size = heap_push(h_keys, h_items, h_size, lmc[node] + heuristic[node], node)
        # replanning: make the promising vertices consistent, least key first (never cut short by the clock, so
        # that the returned path is consistent)
        while h_size > 0 and h_keys[0] < best_cost:
            key, v = h_keys[0], h_items[0]
            _, _, h_size = heap_pop(h_keys, h_items, h_size)
            if g[v] == lmc[v] or key != lmc[v] + heuristic[v]:
                continue  # a stale entry
            g[v] = lmc[v]
            if is_goal[v] and g[v] < best_cost:
                best_node, best_cost = v, g[v]
                n_progress = _record(progress, n_progress, began, best_cost)
            e = e_head[v]
            while e >= 0:
                w = e_to[e]
                through = g[v] + e_cost[e]
                if through < lmc[w] - 1e-12 * max(1.0, through):
                    lmc[w] = through
                    parent[w] = v
                    if h_size >= h_keys.shape[0]:
                        h_keys = grown_floats(h_keys, 2 * h_keys.shape[0])
                        h_items = grown_ints(h_items, 2 * h_items.shape[0], 0)
                    h_size = heap_push(h_keys, h_items, h_size, through + heuristic[w], w)
                e = e_next[e]
    counters[NODES] = count
    counters[BEST] = best_node
    counters[PROGRESS] = n_progress
    counters[ITERATIONS] = iterations
    counters[SAMPLES] = samples
    counters[EDGES] = n_edges
    return poses, parent, g
