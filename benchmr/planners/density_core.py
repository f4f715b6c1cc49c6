"""The compiled core of benchmr's density-guided tree planners EST, SBL and STRIDE (see :mod:`benchmr.planners.est`).

As :mod:`benchmr.planners.rrt_core`, the steer and collision kernels are this module's globals ``DISTANCE``,
``INTERPOLATE``, ``SAMPLE`` and ``POSE_FREE``, imported by name, so that
:func:`benchmr.planners.est.specialized_density_core` can write a copy of this file per (steer, collision) pair
whose four ``# kernels`` imports name that pair's kernels (numba caches a function across processes only when the
functions it calls are globals). As shipped: straight-line steering and the point robot on a grid.

Shared pieces: node arrays that start small and double as the tree grows (a run pays for the nodes it adds); the
projection of a pose onto its (x, y) cell of a grid over the environment's bounds; a Fenwick tree over the cells
whose weight is 1 / (nodes in the cell) (0 for an empty cell), from which a cell is drawn in O(log cells) time
(OMPL's ``Grid`` + ``PDF`` of ProjEST and SBL); and a GNAT (Brin 1995) with OMPL's sampler (``GNAT_SAMPLER``: a
child drawn with weight r^d / subtree size, Gipson, Moll & Kavraki 2013) for STRIDE. Units: metres, radians.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.collision.grid import _point_pose_free as POSE_FREE
from benchmr.planners import cycles
from benchmr.sampling.halton import PRIMES, radical_inverse
from benchmr.steering.linear import linear_distance as DISTANCE
from benchmr.steering.linear import linear_interpolate as INTERPOLATE
from benchmr.steering.linear import linear_sample as SAMPLE

# counters[...] slots filled by the compiled loops
# NODES: nodes added (SBL: both trees, removed ones included); TESTED: poses collision-tested; EDGES: motions
# (edges) collision-checked; BEST: the goal node (EST, STRIDE) or -1; START_SIDE / GOAL_SIDE: SBL's two nodes of
# equal pose that join its trees, or -1; REMOVED: nodes SBL removed after a lazy check failed
(NODES, TESTED, STEER_CALLS, STEER_TICKS, COLLISION_TICKS, BEST, ITERATIONS, FULL, SAMPLES, EDGES, START_SIDE,
 GOAL_SIDE, REMOVED, SOLVED_TICKS) = range(14)
N_COUNTERS = 14
#: the node arrays' first capacity (doubled whenever full)
FIRST_CAPACITY = 256


@njit(cache=True)
def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def _unit(halton: bool, index: int, dimension: int) -> float:
    if halton:
        return radical_inverse(index, PRIMES[dimension])
    return np.random.random()


@njit(cache=True)
def draw_near(query: np.ndarray, center: np.ndarray, distance: float, bounds: np.ndarray, halton: bool,
              index: int) -> None:
    """Write into ``query`` a state sample near ``center`` (OMPL's ``sampleUniformNear``): x, y uniform within
    ``distance`` (m) of the centre's, clamped to ``bounds`` ``[x_min, y_min, x_max, y_max]``; heading uniform within
    min(``distance``, π) rad of the centre's; from numba's generator, or with ``halton`` the Halton point of
    ``index`` (bases 2, 3, 5)."""
    u = _unit(halton, index, 0)
    v = _unit(halton, index, 1)
    w = _unit(halton, index, 2)
    query[0] = min(max(center[0] + (2.0 * u - 1.0) * distance, bounds[0]), bounds[2])
    query[1] = min(max(center[1] + (2.0 * v - 1.0) * distance, bounds[1]), bounds[3])
    query[2] = _wrap(center[2] + (2.0 * w - 1.0) * min(distance, math.pi))


@njit(cache=True)
def reaches_goal(pose: np.ndarray, goal: np.ndarray, position: float, heading: float) -> bool:
    """Whether ``pose`` is within ``position`` (m) and ``heading`` (rad) of ``goal``."""
    return (math.hypot(pose[0] - goal[0], pose[1] - goal[1]) <= position
            and abs(_wrap(pose[2] - goal[2])) <= heading)


@njit(cache=True)
def _check(steer_params: np.ndarray, collision_args: tuple, a: np.ndarray, b: np.ndarray, step: float,
           rotation_radius: float, counters: np.ndarray) -> tuple:
    """The planning core's motion check a→b (``compiled_motion_free``), counted and timed into ``counters``:
    (the curve's sampled poses, the index of the first colliding pose or -1 when the motion is free)."""
    started = cycles.ticks()
    poses = SAMPLE(a, b, step, rotation_radius, steer_params)
    middle = cycles.ticks()
    counters[STEER_TICKS] += middle - started
    counters[STEER_CALLS] += 1
    counters[EDGES] += 1
    hit = -1
    tested = poses.shape[0]
    for i in range(poses.shape[0]):  # every pose, the start included: the margin covers half a step each side
        if not POSE_FREE(poses[i, 0], poses[i, 1], poses[i, 2], *collision_args):
            hit = i
            tested = i + 1
            break
    counters[COLLISION_TICKS] += cycles.ticks() - middle
    counters[TESTED] += tested
    return poses, hit


@njit(cache=True)
def _motion(steer_params: np.ndarray, collision_args: tuple, a: np.ndarray, b: np.ndarray, step: float,
            rotation_radius: float, counters: np.ndarray) -> bool:
    return _check(steer_params, collision_args, a, b, step, rotation_radius, counters)[1] < 0


@njit(cache=True)
def _pose_free(collision_args: tuple, pose: np.ndarray, counters: np.ndarray) -> bool:
    started = cycles.ticks()
    free = POSE_FREE(pose[0], pose[1], pose[2], *collision_args)
    counters[COLLISION_TICKS] += cycles.ticks() - started
    counters[TESTED] += 1
    return free


@njit(cache=True)
def _distance(a: np.ndarray, b: np.ndarray, params: np.ndarray, counters: np.ndarray) -> float:
    started = cycles.ticks()
    value = DISTANCE(a, b, params)
    counters[STEER_TICKS] += cycles.ticks() - started
    counters[STEER_CALLS] += 1
    return value


@njit(cache=True)
def _along(a: np.ndarray, b: np.ndarray, fraction: float, params: np.ndarray, out: np.ndarray,
           counters: np.ndarray) -> None:
    """Write into ``out`` the pose at ``fraction`` of the steer curve a→b."""
    one = np.empty(1)
    one[0] = fraction
    started = cycles.ticks()
    out[:] = INTERPOLATE(a, b, one, params)[0]
    counters[STEER_TICKS] += cycles.ticks() - started
    counters[STEER_CALLS] += 1


# --- growable arrays -------------------------------------------------------------------------------------------

@njit(cache=True)
def _grown_f2(a: np.ndarray, size: int) -> np.ndarray:
    out = np.empty((size, a.shape[1]))
    out[: a.shape[0]] = a
    return out


@njit(cache=True)
def _grown_i2(a: np.ndarray, size: int, fill: int) -> np.ndarray:
    out = np.full((size, a.shape[1]), fill, dtype=np.int64)
    out[: a.shape[0]] = a
    return out


@njit(cache=True)
def _grown_i1(a: np.ndarray, size: int, fill: int) -> np.ndarray:
    out = np.full(size, fill, dtype=np.int64)
    out[: a.shape[0]] = a
    return out


@njit(cache=True)
def _grown_f1(a: np.ndarray, size: int, fill: float) -> np.ndarray:
    out = np.full(size, fill)
    out[: a.shape[0]] = a
    return out


# --- the projection grid and its PDF ---------------------------------------------------------------------------

@njit(cache=True)
def cell_of(pose: np.ndarray, bounds: np.ndarray, cell_size: float, nx: int, ny: int) -> int:
    """The (x, y) cell of ``pose`` (row-major index ``iy * nx + ix``; cells of ``cell_size`` m from the bounds'
    corner, clamped to the grid)."""
    ix = min(max(int((pose[0] - bounds[0]) / cell_size), 0), nx - 1)
    iy = min(max(int((pose[1] - bounds[1]) / cell_size), 0), ny - 1)
    return iy * nx + ix


@njit(cache=True)
def _fenwick_add(tree: np.ndarray, index: int, delta: float) -> None:
    i = index + 1
    while i < tree.shape[0]:
        tree[i] += delta
        i += i & (-i)


@njit(cache=True)
def _fenwick_total(tree: np.ndarray) -> float:
    i = tree.shape[0] - 1
    total = 0.0
    while i > 0:
        total += tree[i]
        i -= i & (-i)
    return total


@njit(cache=True)
def _fenwick_find(tree: np.ndarray, target: float) -> int:
    """The smallest index whose prefix sum of weights exceeds ``target`` (clamped to the last index)."""
    n = tree.shape[0] - 1
    step = 1
    while step * 2 <= n:
        step *= 2
    position = 0
    while step > 0:
        nxt = position + step
        if nxt <= n and tree[nxt] <= target:
            position = nxt
            target -= tree[nxt]
        step //= 2
    return min(position, n - 1)


@njit(cache=True)
def _set_count(counts: np.ndarray, tree: np.ndarray, cell: int, count: int) -> None:
    """Set the number of nodes in ``cell`` and its weight 1/count (0 when empty) in the Fenwick ``tree``."""
    old = 1.0 / counts[cell] if counts[cell] > 0 else 0.0
    new = 1.0 / count if count > 0 else 0.0
    counts[cell] = count
    _fenwick_add(tree, cell, new - old)


@njit(cache=True)
def _select_in_grid(counts: np.ndarray, tree: np.ndarray, head: np.ndarray, next_in_cell: np.ndarray,
                    alive: np.ndarray) -> int:
    """A node drawn as OMPL's ProjEST and SBL draw one: a cell with probability ∝ 1/(its nodes), then one of its
    (living) nodes uniformly; -1 when the grid is empty."""
    total = _fenwick_total(tree)
    if total <= 0.0:
        return -1
    cell = _fenwick_find(tree, np.random.random() * total)
    while counts[cell] == 0:  # rounding at a boundary: take the next occupied cell
        cell = (cell + 1) % counts.shape[0]
    pick = np.random.randint(0, counts[cell])
    node = head[cell]
    while node >= 0:
        if alive[node]:
            if pick == 0:
                return node
            pick -= 1
        node = next_in_cell[node]
    return -1


# --- GNAT with OMPL's density sampler (STRIDE) -----------------------------------------------------------------

@njit(cache=True)
def gnat_distance(a: np.ndarray, b: np.ndarray, projected: bool, rho: float) -> float:
    """The GNAT's metric (m): with ``projected`` the (x, y) distance, else max(‖Δp‖, rho·|Δθ|), a metric that
    bounds the Dubins / Reeds-Shepp length of turning radius ``rho`` from below."""
    planar = math.hypot(b[0] - a[0], b[1] - a[1])
    if projected:
        return planar
    return max(planar, rho * abs(_wrap(b[2] - a[2])))


@njit(cache=True)
def _gnat_new(g: int, pivot: int, degree: int, g_pivot: np.ndarray, g_degree: np.ndarray, g_nchild: np.ndarray,
              g_ndata: np.ndarray, g_minrad: np.ndarray, g_maxrad: np.ndarray, g_minrange: np.ndarray,
              g_maxrange: np.ndarray, g_subtree: np.ndarray) -> None:
    g_pivot[g] = pivot
    g_degree[g] = degree
    g_nchild[g] = 0
    g_ndata[g] = 0
    g_minrad[g] = math.inf
    g_maxrad[g] = -math.inf
    g_minrange[g, :] = math.inf
    g_maxrange[g, :] = -math.inf
    g_subtree[g] = 1


@njit(cache=True)
def _gnat_split(root: int, count: int, poses: np.ndarray, projected: bool, rho: float, min_degree: int,
                max_degree: int, max_leaf: int, g_pivot: np.ndarray, g_degree: np.ndarray, g_nchild: np.ndarray,
                g_children: np.ndarray, g_ndata: np.ndarray, g_data: np.ndarray, g_minrad: np.ndarray,
                g_maxrad: np.ndarray, g_minrange: np.ndarray, g_maxrange: np.ndarray, g_subtree: np.ndarray) -> int:
    """Split the leaf ``root`` (and any child that then needs it) as OMPL's GNAT splits: ``degree`` pivots by
    greedy k-centres, each element to its nearest pivot; returns the new number of GNAT nodes."""
    stack = np.empty(g_pivot.shape[0], dtype=np.int64)
    stack[0] = root
    top = 1
    while top > 0:
        top -= 1
        node = stack[top]
        m = g_ndata[node]
        data = g_data[node, :m].copy()
        k = min(g_degree[node], m)
        dists = np.empty((m, k))
        centers = np.empty(k, dtype=np.int64)
        nearest = np.full(m, math.inf)
        centers[0] = np.random.randint(0, m)
        found = 1
        for i in range(m):
            dists[i, 0] = gnat_distance(poses[data[i]], poses[data[centers[0]]], projected, rho)
            nearest[i] = dists[i, 0]
        while found < k:
            far = int(np.argmax(nearest))
            if nearest[far] < 1e-12:
                break
            centers[found] = far
            for i in range(m):
                dists[i, found] = gnat_distance(poses[data[i]], poses[data[far]], projected, rho)
                nearest[i] = min(nearest[i], dists[i, found])
            found += 1
        for c in range(found):
            child = count
            count += 1
            _gnat_new(child, data[centers[c]], g_degree[node], g_pivot, g_degree, g_nchild, g_ndata, g_minrad,
                      g_maxrad, g_minrange, g_maxrange, g_subtree)
            g_children[node, c] = child
        g_nchild[node] = found
        g_degree[node] = found
        for j in range(m):
            best = 0
            for i in range(1, found):
                if dists[j, i] < dists[j, best]:
                    best = i
            child = g_children[node, best]
            if j != centers[best]:
                g_data[child, g_ndata[child]] = data[j]
                g_ndata[child] += 1
                d = dists[j, best]
                g_minrad[child] = min(g_minrad[child], d)
                g_maxrad[child] = max(g_maxrad[child], d)
            for i in range(found):
                other = g_children[node, i]
                g_minrange[other, best] = min(g_minrange[other, best], dists[j, i])
                g_maxrange[other, best] = max(g_maxrange[other, best], dists[j, i])
        for c in range(found):
            child = g_children[node, c]
            g_degree[child] = min(max((found * g_ndata[child]) // m, min_degree), max_degree)
            if g_minrad[child] == math.inf:
                g_minrad[child] = 0.0
                g_maxrad[child] = 0.0
            g_subtree[child] = g_ndata[child] + 1
        g_ndata[node] = 0
        for c in range(found):
            child = g_children[node, c]
            if g_ndata[child] > max_leaf and g_ndata[child] > g_degree[child]:
                stack[top] = child
                top += 1
    return count


@njit(cache=True)
def _gnat_weight(g: int, dimension: float, g_minrange: np.ndarray, g_maxrad: np.ndarray,
                 g_subtree: np.ndarray) -> float:
    """OMPL's ``getSamplingWeight``: r^dimension / subtree size, r = max(the least positive range, max radius)."""
    least = math.inf
    for value in g_minrange[g]:
        if 0.0 < value < least:
            least = value
    radius = max(least, g_maxrad[g])
    if not math.isfinite(radius):
        radius = 1.0
    return radius ** dimension / g_subtree[g]


@njit(cache=True)
def _gnat_sample(dimension: float, g_pivot: np.ndarray, g_nchild: np.ndarray, g_children: np.ndarray,
                 g_ndata: np.ndarray, g_data: np.ndarray, g_minrange: np.ndarray, g_maxrad: np.ndarray,
                 g_subtree: np.ndarray) -> int:
    """A tree node drawn from the GNAT with probability inversely proportional to its local density (OMPL's
    ``GNAT::sample``): down from the root, an internal node's pivot with probability 1/subtree size, else a child
    with weight :func:`_gnat_weight`; in a leaf, the pivot or one of its elements uniformly."""
    g = 0
    weights = np.empty(g_children.shape[1])
    while g_nchild[g] > 0:
        if np.random.random() < 1.0 / g_subtree[g]:
            return g_pivot[g]
        total = 0.0
        for c in range(g_nchild[g]):
            weights[c] = _gnat_weight(g_children[g, c], dimension, g_minrange, g_maxrad, g_subtree)
            total += weights[c]
        target = np.random.random() * total
        chosen = g_nchild[g] - 1
        for c in range(g_nchild[g]):
            if target < weights[c]:
                chosen = c
                break
            target -= weights[c]
        g = g_children[g, chosen]
    i = np.random.randint(0, g_ndata[g] + 1)
    return g_pivot[g] if i == g_ndata[g] else g_data[g, i]


# --- EST and STRIDE --------------------------------------------------------------------------------------------

@njit(cache=True)
def expand(steer_params: np.ndarray, collision_args: tuple, start: np.ndarray, goal: np.ndarray,
           bounds: np.ndarray, tolerance: np.ndarray, step: float, rotation_radius: float, extension: float,
           goal_bias: float, cell_size: float, nx: int, ny: int, stride: bool, projected: bool, rho: float,
           degree: int, min_degree: int, max_degree: int, max_leaf: int, dimension: float,
           min_valid_fraction: float, limit_ticks: int, max_iterations: int, max_nodes: int, seed: int,
           halton: bool, halton_offset: int, counters: np.ndarray) -> tuple:
    """Grow EST's tree (``stride`` False: a node drawn by the (x, y) grid's density, OMPL's ProjEST) or STRIDE's
    (a node drawn from the GNAT's density) from ``start`` until a node reaches the goal, ``limit_ticks`` of the
    time-stamp counter or ``max_iterations`` (when > 0) have passed, or ``max_nodes`` are in the tree. Each
    iteration draws the goal (probability ``goal_bias``; the motion to it is not cut, as OMPL's EST and STRIDE
    check the whole motion to a goal sample) or a state near the drawn node (:func:`draw_near`, within
    ``extension``; the steer curve node→state cut at ``extension`` of steer distance), and adds the motion's end
    when the motion is free; STRIDE keeps, as OMPL's, the free part of a colliding motion when it is more than
    ``min_valid_fraction`` of it (ending one check pose before its last free one; re-checked as a motion of
    its own). Returns ``(poses, parent, cost)``."""
    np.random.seed(seed)
    began = cycles.ticks()
    capacity = FIRST_CAPACITY
    poses = np.empty((capacity, 3))
    parent = np.full(capacity, -1, dtype=np.int64)
    cost = np.zeros(capacity)
    next_in_cell = np.full(capacity, -1, dtype=np.int64)
    alive = np.ones(capacity, dtype=np.bool_)
    cells = nx * ny
    counts = np.zeros(cells, dtype=np.int64)
    head = np.full(cells, -1, dtype=np.int64)
    fenwick = np.zeros(cells + 1)
    width = max(max_degree, degree)
    leaf = max(max_leaf, width) + 2
    g_capacity = FIRST_CAPACITY
    g_pivot = np.full(g_capacity, -1, dtype=np.int64)
    g_degree = np.zeros(g_capacity, dtype=np.int64)
    g_nchild = np.zeros(g_capacity, dtype=np.int64)
    g_children = np.full((g_capacity, width), -1, dtype=np.int64)
    g_ndata = np.zeros(g_capacity, dtype=np.int64)
    g_data = np.full((g_capacity, leaf), -1, dtype=np.int64)
    g_minrad = np.zeros(g_capacity)
    g_maxrad = np.zeros(g_capacity)
    g_minrange = np.zeros((g_capacity, width))
    g_maxrange = np.zeros((g_capacity, width))
    g_subtree = np.zeros(g_capacity, dtype=np.int64)
    g_count = 0
    query = np.empty(3)
    new = np.empty(3)
    count = 0
    iterations = 0
    samples = 0
    best = -1
    while True:
        if count > 0:
            if best >= 0 or cycles.ticks() - began >= limit_ticks:
                break
            if max_iterations > 0 and iterations >= max_iterations:
                break
            if count >= max_nodes:
                counters[FULL] = 1
                break
            iterations += 1
            if stride:
                existing = _gnat_sample(dimension, g_pivot, g_nchild, g_children, g_ndata, g_data, g_minrange,
                                        g_maxrad, g_subtree)
            else:
                existing = _select_in_grid(counts, fenwick, head, next_in_cell, alive)
            to_goal = np.random.random() < goal_bias
            if to_goal:
                query[:] = goal
            else:
                samples += 1
                draw_near(query, poses[existing], extension, bounds, halton, halton_offset + samples)
            d = _distance(poses[existing], query, steer_params, counters)
            if not math.isfinite(d) or d <= 0.0:
                continue
            if d > extension and not to_goal:
                _along(poses[existing], query, extension / d, steer_params, new, counters)
                d = _distance(poses[existing], new, steer_params, counters)
            else:
                new[:] = query
            curve, hit = _check(steer_params, collision_args, poses[existing], new, step, rotation_radius,
                                counters)
            if hit >= 0:
                # the free part ends a step before the last free pose, so that the new node keeps a motion step
                # of clearance (a node at the obstacle's face makes later motions graze it between check poses)
                if not stride or hit < 3 or (hit - 2) / (curve.shape[0] - 1) <= min_valid_fraction:
                    continue
                new[:] = curve[hit - 2, :3]
                if not _motion(steer_params, collision_args, poses[existing], new, step, rotation_radius, counters):
                    continue
                d = _distance(poses[existing], new, steer_params, counters)
            if count == capacity:
                capacity *= 2
                poses = _grown_f2(poses, capacity)
                parent = _grown_i1(parent, capacity, -1)
                cost = _grown_f1(cost, capacity, 0.0)
                next_in_cell = _grown_i1(next_in_cell, capacity, -1)
                alive = np.ones(capacity, dtype=np.bool_)
            poses[count] = new
            parent[count] = existing
            cost[count] = cost[existing] + d
        else:
            poses[0] = start
        node = count
        count += 1
        # the density estimate learns the new node
        if stride:
            if g_count + leaf + width + 1 >= g_capacity:
                g_capacity *= 2
                g_pivot = _grown_i1(g_pivot, g_capacity, -1)
                g_degree = _grown_i1(g_degree, g_capacity, 0)
                g_nchild = _grown_i1(g_nchild, g_capacity, 0)
                g_children = _grown_i2(g_children, g_capacity, -1)
                g_ndata = _grown_i1(g_ndata, g_capacity, 0)
                g_data = _grown_i2(g_data, g_capacity, -1)
                g_minrad = _grown_f1(g_minrad, g_capacity, 0.0)
                g_maxrad = _grown_f1(g_maxrad, g_capacity, 0.0)
                g_minrange = _grown_f2(g_minrange, g_capacity)
                g_maxrange = _grown_f2(g_maxrange, g_capacity)
                g_subtree = _grown_i1(g_subtree, g_capacity, 0)
            if g_count == 0:
                _gnat_new(0, node, degree, g_pivot, g_degree, g_nchild, g_ndata, g_minrad, g_maxrad, g_minrange,
                          g_maxrange, g_subtree)
                g_count = 1
            else:
                g = 0
                while True:
                    g_subtree[g] += 1
                    if g_nchild[g] == 0:
                        g_data[g, g_ndata[g]] = node
                        g_ndata[g] += 1
                        if g_ndata[g] > max_leaf and g_ndata[g] > g_degree[g]:
                            g_count = _gnat_split(g, g_count, poses, projected, rho, min_degree, max_degree,
                                                  max_leaf, g_pivot, g_degree, g_nchild, g_children, g_ndata,
                                                  g_data, g_minrad, g_maxrad, g_minrange, g_maxrange, g_subtree)
                        break
                    best_child, best_d = 0, math.inf
                    to_pivot = np.empty(g_nchild[g])
                    for c in range(g_nchild[g]):
                        to_pivot[c] = gnat_distance(poses[node], poses[g_pivot[g_children[g, c]]], projected, rho)
                        if to_pivot[c] < best_d:
                            best_child, best_d = c, to_pivot[c]
                    for c in range(g_nchild[g]):
                        other = g_children[g, c]
                        g_minrange[other, best_child] = min(g_minrange[other, best_child], to_pivot[c])
                        g_maxrange[other, best_child] = max(g_maxrange[other, best_child], to_pivot[c])
                    g = g_children[g, best_child]
                    g_minrad[g] = min(g_minrad[g], best_d)
                    g_maxrad[g] = max(g_maxrad[g], best_d)
        else:
            cell = cell_of(poses[node], bounds, cell_size, nx, ny)
            next_in_cell[node] = head[cell]
            head[cell] = node
            _set_count(counts, fenwick, cell, counts[cell] + 1)
        if reaches_goal(poses[node], goal, tolerance[0], tolerance[1]):
            best = node
            counters[SOLVED_TICKS] = cycles.ticks() - began
    counters[NODES] = count
    counters[BEST] = best
    counters[ITERATIONS] = iterations
    counters[SAMPLES] = samples
    return poses[:count].copy(), parent[:count].copy(), cost[:count].copy()


# --- SBL -------------------------------------------------------------------------------------------------------

@njit(cache=True)
def _edge_free(node: int, poses: np.ndarray, parent: np.ndarray, tree: np.ndarray, steer_params: np.ndarray,
               collision_args: tuple, step: float, rotation_radius: float, counters: np.ndarray) -> bool:
    """Check the edge of ``node`` to its parent, in the direction the path drives it: parent→node in the start
    tree, node→parent in the goal tree."""
    p = parent[node]
    if tree[node] == 0:
        return _motion(steer_params, collision_args, poses[p], poses[node], step, rotation_radius, counters)
    return _motion(steer_params, collision_args, poses[node], poses[p], step, rotation_radius, counters)


@njit(cache=True)
def _remove_subtree(node: int, parent: np.ndarray, tree: np.ndarray, alive: np.ndarray, first_child: np.ndarray,
                    next_sibling: np.ndarray, cell: np.ndarray, counts: np.ndarray, fenwick: np.ndarray,
                    counters: np.ndarray) -> None:
    """Remove ``node`` and every node below it from its tree and its grid (SBL's ``removeMotion``)."""
    p = parent[node]
    if first_child[p] == node:
        first_child[p] = next_sibling[node]
    else:
        c = first_child[p]
        while c >= 0:
            if next_sibling[c] == node:
                next_sibling[c] = next_sibling[node]
                break
            c = next_sibling[c]
    stack = [node]
    while len(stack) > 0:
        n = stack.pop()
        alive[n] = False
        t = tree[n]
        _set_count(counts[t], fenwick[t], cell[n], counts[t, cell[n]] - 1)
        counters[REMOVED] += 1
        c = first_child[n]
        while c >= 0:
            stack.append(c)
            c = next_sibling[c]


@njit(cache=True)
def sbl(steer_params: np.ndarray, collision_args: tuple, start: np.ndarray, goal: np.ndarray, bounds: np.ndarray,
        step: float, rotation_radius: float, extension: float, cell_size: float, nx: int, ny: int,
        limit_ticks: int, max_iterations: int, max_nodes: int, seed: int, halton: bool, halton_offset: int,
        counters: np.ndarray) -> tuple:
    """SBL (Sánchez & Latombe 2003, as OMPL's SBL): a tree from ``start`` and one from ``goal``, expanded in turn.
    Each iteration draws a node of the tree by its (x, y) grid's density, a state near it (:func:`draw_near`, cut
    at ``extension`` of steer distance along the curve) and adds it when the state itself is free: the edge is not
    checked (lazy). When the new node's cell holds nodes of the other tree, one of them is drawn and joined to the
    new node; then the edges on both trees' paths to their roots are checked from the roots out, and the first that
    collides is removed with the subtree below it. Stops when both paths check free (a solution), after
    ``limit_ticks``, ``max_iterations`` (when > 0) or at ``max_nodes``. Returns ``(poses, parent, tree, valid)``;
    the path's two joining nodes are ``counters[START_SIDE]`` and ``counters[GOAL_SIDE]``."""
    np.random.seed(seed)
    began = cycles.ticks()
    capacity = FIRST_CAPACITY
    poses = np.empty((capacity, 3))
    parent = np.full(capacity, -1, dtype=np.int64)
    tree = np.zeros(capacity, dtype=np.int64)
    valid = np.zeros(capacity, dtype=np.bool_)
    alive = np.zeros(capacity, dtype=np.bool_)
    first_child = np.full(capacity, -1, dtype=np.int64)
    next_sibling = np.full(capacity, -1, dtype=np.int64)
    next_in_cell = np.full(capacity, -1, dtype=np.int64)
    cell = np.zeros(capacity, dtype=np.int64)
    cells = nx * ny
    counts = np.zeros((2, cells), dtype=np.int64)
    head = np.full((2, cells), -1, dtype=np.int64)
    fenwick = np.zeros((2, cells + 1))
    query = np.empty(3)
    new = np.empty(3)
    chain = np.empty(capacity, dtype=np.int64)
    count = 0
    iterations = 0
    samples = 0
    counters[START_SIDE] = -1
    counters[GOAL_SIDE] = -1
    while True:
        if count >= 2:
            if counters[START_SIDE] >= 0 or cycles.ticks() - began >= limit_ticks:
                break
            if max_iterations > 0 and iterations >= max_iterations:
                break
            if count + 2 > max_nodes:
                counters[FULL] = 1
                break
            t = iterations % 2
            iterations += 1
            existing = _select_in_grid(counts[t], fenwick[t], head[t], next_in_cell, alive)
            if existing < 0:
                continue
            samples += 1
            draw_near(query, poses[existing], extension, bounds, halton, halton_offset + samples)
            if t == 0:
                d = _distance(poses[existing], query, steer_params, counters)
            else:
                d = _distance(query, poses[existing], steer_params, counters)
            if not math.isfinite(d) or d <= 0.0:
                continue
            if d > extension:
                if t == 0:
                    _along(poses[existing], query, extension / d, steer_params, new, counters)
                else:
                    _along(query, poses[existing], 1.0 - extension / d, steer_params, new, counters)
            else:
                new[:] = query
            if not _pose_free(collision_args, new, counters):
                continue
            joins = 2
        else:
            t = count
            existing = -1
            new[:] = start if count == 0 else goal
            joins = 1
        # add the new node, and when its cell holds nodes of the other tree, a node joining them
        other = -1
        for j in range(joins):
            if count + 1 > capacity:
                capacity *= 2
                poses = _grown_f2(poses, capacity)
                parent = _grown_i1(parent, capacity, -1)
                tree = _grown_i1(tree, capacity, 0)
                grown = np.zeros(capacity, dtype=np.bool_)
                grown[: valid.shape[0]] = valid
                valid = grown
                grown = np.zeros(capacity, dtype=np.bool_)
                grown[: alive.shape[0]] = alive
                alive = grown
                first_child = _grown_i1(first_child, capacity, -1)
                next_sibling = _grown_i1(next_sibling, capacity, -1)
                next_in_cell = _grown_i1(next_in_cell, capacity, -1)
                cell = _grown_i1(cell, capacity, 0)
                chain = np.empty(capacity, dtype=np.int64)
            node = count
            count += 1
            if j == 0:
                poses[node] = new
            else:
                poses[node] = poses[other]
            parent[node] = existing
            tree[node] = t
            valid[node] = existing < 0
            alive[node] = True
            if existing >= 0:
                next_sibling[node] = first_child[existing]
                first_child[existing] = node
            c = cell_of(poses[node], bounds, cell_size, nx, ny)
            cell[node] = c
            next_in_cell[node] = head[t, c]
            head[t, c] = node
            _set_count(counts[t], fenwick[t], c, counts[t, c] + 1)
            if j == 0 and joins == 2:
                if counts[1 - t, c] > 0:
                    pick = np.random.randint(0, counts[1 - t, c])
                    m = head[1 - t, c]
                    while m >= 0:
                        if alive[m]:
                            if pick == 0:
                                other = m
                                break
                            pick -= 1
                        m = next_in_cell[m]
                if other < 0:
                    break
                existing = node
        if other < 0:
            continue
        # resolve the lazy edges on both paths, from the roots out
        solved = True
        for end in (count - 1, other):
            if not alive[end]:
                solved = False
                break
            length = 0
            n = end
            while n >= 0:
                chain[length] = n
                length += 1
                n = parent[n]
            for i in range(length - 1, -1, -1):
                n = chain[i]
                if valid[n]:
                    continue
                if _edge_free(n, poses, parent, tree, steer_params, collision_args, step, rotation_radius,
                              counters):
                    valid[n] = True
                else:
                    _remove_subtree(n, parent, tree, alive, first_child, next_sibling, cell, counts, fenwick,
                                    counters)
                    solved = False
                    break
            if not solved:
                break
        if solved:
            joined = count - 1
            counters[START_SIDE] = joined if t == 0 else other
            counters[GOAL_SIDE] = other if t == 0 else joined
            counters[SOLVED_TICKS] = cycles.ticks() - began
    counters[NODES] = count
    counters[ITERATIONS] = iterations
    counters[SAMPLES] = samples
    return poses[:count].copy(), parent[:count].copy(), tree[:count].copy(), valid[:count].copy()
