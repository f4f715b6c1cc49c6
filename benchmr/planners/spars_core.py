"""The compiled core of benchmr's sparse roadmap spanners SPARS and SPARS2 (see :mod:`benchmr.planners.spars`).

As :mod:`benchmr.planners.rrt_core`, the steer and collision kernels are this module's globals ``DISTANCE``,
``INTERPOLATE``, ``SAMPLE`` and ``POSE_FREE``, imported by name, so that
:func:`benchmr.planners.spars.specialized_spars_core` can write a copy of this file per (steer, collision) pair
(numba caches a function across processes only when the functions it calls are globals). As shipped:
straight-line steering and the point robot on a grid.

The roadmaps are undirected graphs held in arrays: per node a pose and the head of a linked list of edge ends
(``to``, ``weight``: the steer distance from the node to ``to``, ``next``); a union-find over the sparse nodes
gives their connected components. The arrays start small and double at the top of an iteration when less than a
reserve is left. An edge a–b is added only when the motion a→b is free and, for a steer function whose curve b→a
is not the reversed curve a→b (``symmetric`` false: Dubins, CC-Dubins, POSQ), b→a too, so every edge can be
driven either way; the roadmap distance of two poses is then the larger of the two steer distances.
Units: metres, radians.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.typed import Dict

from benchmr.collision.grid import _point_pose_free as POSE_FREE
from benchmr.planners import cycles
from benchmr.planners.density_core import draw_near
from benchmr.planners.rrt_core import draw_pose
from benchmr.steering.linear import linear_distance as DISTANCE
from benchmr.steering.linear import linear_interpolate as INTERPOLATE  # noqa: F401 - a kernel slot of the copies
from benchmr.steering.linear import linear_sample as SAMPLE

# counters[...] slots filled by the compiled loop
(SPARSE_NODES, SPARSE_EDGES, DENSE_NODES, DENSE_EDGES, TESTED, STEER_CALLS, STEER_TICKS, COLLISION_TICKS,
 ITERATIONS, SAMPLES, FAILURES, MOTIONS, STOP, CONNECTED_TICKS, COVERAGE, CONNECTIVITY, INTERFACE, QUALITY,
 CONNECTED_ITERATION) = range(19)
N_COUNTERS = 19
#: why the loop stopped (counters[STOP])
STOP_FAILURES, STOP_TIME, STOP_CONNECTED, STOP_FULL, STOP_ITERATIONS = 1, 2, 3, 4, 5
#: node kinds (OMPL's GuardType)
START, GOAL, COVERAGE_GUARD, CONNECTIVITY_GUARD, INTERFACE_GUARD, QUALITY_GUARD = 0, 1, 2, 3, 4, 5
#: the arrays' first capacity; a node store grows when fewer than NODE_RESERVE rows are left
FIRST_CAPACITY, NODE_RESERVE = 256, 64
#: attempts at a valid state near a sample (SPARS2's findCloseRepresentatives; OMPL tries until the time limit)
NEAR_ATTEMPTS = 100
#: SPARS2: samples near each sample for its close representatives (OMPL: 2 × the state dimension, 3)
NEAR_SAMPLES = 6

_KEY = types.UniTuple(types.int64, 3)


@njit(cache=True)
def _distance(a: np.ndarray, b: np.ndarray, params: np.ndarray, symmetric: bool, counters: np.ndarray) -> float:
    """The roadmap distance of ``a`` and ``b`` (m): the steer distance a→b, and for an asymmetric steer function
    the larger of a→b and b→a; counted and timed."""
    started = cycles.ticks()
    value = DISTANCE(a, b, params)
    counters[STEER_CALLS] += 1
    if not symmetric:
        value = max(value, DISTANCE(b, a, params))
        counters[STEER_CALLS] += 1
    counters[STEER_TICKS] += cycles.ticks() - started
    return value


@njit(cache=True)
def _one_way(steer_params: np.ndarray, collision_args: tuple, a: np.ndarray, b: np.ndarray, step: float,
             rotation_radius: float, counters: np.ndarray) -> bool:
    """The planning core's motion check a→b (as ``compiled_motion_free``), counted and timed."""
    started = cycles.ticks()
    poses = SAMPLE(a, b, step, rotation_radius, steer_params)
    middle = cycles.ticks()
    counters[STEER_TICKS] += middle - started
    counters[STEER_CALLS] += 1
    counters[MOTIONS] += 1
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
def _free(steer_params: np.ndarray, collision_args: tuple, a: np.ndarray, b: np.ndarray, step: float,
          rotation_radius: float, symmetric: bool, counters: np.ndarray) -> bool:
    """Whether the edge a–b can be driven: the motion a→b is free and (asymmetric steer functions) b→a too."""
    if not _one_way(steer_params, collision_args, a, b, step, rotation_radius, counters):
        return False
    return symmetric or _one_way(steer_params, collision_args, b, a, step, rotation_radius, counters)


@njit(cache=True)
def _pose_free(collision_args: tuple, pose: np.ndarray, counters: np.ndarray) -> bool:
    started = cycles.ticks()
    free = POSE_FREE(pose[0], pose[1], pose[2], *collision_args)
    counters[COLLISION_TICKS] += cycles.ticks() - started
    counters[TESTED] += 1
    return free


# --- growable arrays -------------------------------------------------------------------------------------------

@njit(cache=True)
def _rows(a: np.ndarray, size: int) -> np.ndarray:
    out = np.empty((size, a.shape[1]), dtype=a.dtype)
    out[: a.shape[0]] = a
    return out


@njit(cache=True)
def _ints(a: np.ndarray, size: int, fill: int) -> np.ndarray:
    out = np.full(size, fill, dtype=np.int64)
    out[: a.shape[0]] = a
    return out


@njit(cache=True)
def _floats(a: np.ndarray, size: int) -> np.ndarray:
    out = np.zeros(size)
    out[: a.shape[0]] = a
    return out


# --- graphs ----------------------------------------------------------------------------------------------------

@njit(cache=True)
def has_edge(u: int, v: int, head: np.ndarray, to: np.ndarray, nxt: np.ndarray) -> bool:
    """Whether the graph holds the edge u–v."""
    e = head[u]
    while e >= 0:
        if to[e] == v:
            return True
        e = nxt[e]
    return False


@njit(cache=True)
def _link(u: int, v: int, w_uv: float, w_vu: float, n_ends: int, head: np.ndarray, to: np.ndarray,
          weight: np.ndarray, nxt: np.ndarray) -> int:
    """Add the edge u–v (two edge ends, the capacity checked by the caller); returns the new number of ends."""
    to[n_ends] = v
    weight[n_ends] = w_uv
    nxt[n_ends] = head[u]
    head[u] = n_ends
    to[n_ends + 1] = u
    weight[n_ends + 1] = w_vu
    nxt[n_ends + 1] = head[v]
    head[v] = n_ends + 1
    return n_ends + 2


@njit(cache=True)
def find(uf: np.ndarray, a: int) -> int:
    """The root of ``a``'s component in the union-find ``uf`` (paths halved)."""
    while uf[a] != a:
        uf[a] = uf[uf[a]]
        a = uf[a]
    return a


@njit(cache=True)
def _near(poses: np.ndarray, count: int, q: np.ndarray, radius: float, params: np.ndarray, symmetric: bool,
          counters: np.ndarray) -> tuple:
    """The nodes among the first ``count`` within roadmap distance ``radius`` (m) of ``q``, nearest first:
    (indices, distances). A node whose planar distance reaches the radius is skipped without a steer distance
    (every steer distance is the length of a curve, never shorter than the straight line)."""
    found = np.empty(16, dtype=np.int64)
    dists = np.empty(16)
    size = 0
    for n in range(count):
        if math.hypot(poses[n, 0] - q[0], poses[n, 1] - q[1]) > radius:
            continue
        d = _distance(q, poses[n], params, symmetric, counters)
        if d <= radius:
            if size == found.shape[0]:
                found = _ints(found, 2 * size, -1)
                dists = _floats(dists, 2 * size)
            found[size] = n
            dists[size] = d
            size += 1
    order = np.argsort(dists[:size], kind="mergesort")
    return found[:size][order], dists[:size][order]


@njit(cache=True)
def _k_nearest(poses: np.ndarray, count: int, q: np.ndarray, k: int, params: np.ndarray, symmetric: bool,
               counters: np.ndarray) -> np.ndarray:
    """The (at most) ``k`` of the first ``count`` nodes nearest to ``q`` by roadmap distance, nearest first."""
    k = min(k, count)
    if k <= 0:
        return np.empty(0, dtype=np.int64)
    found = np.full(k, -1, dtype=np.int64)
    dists = np.full(k, np.inf)
    size = 0
    for n in range(count):
        bound = dists[k - 1] if size == k else math.inf
        if math.hypot(poses[n, 0] - q[0], poses[n, 1] - q[1]) >= bound:
            continue
        d = _distance(q, poses[n], params, symmetric, counters)
        if d < bound:
            m = size if size < k else k - 1
            while m > 0 and dists[m - 1] > d:
                dists[m] = dists[m - 1]
                found[m] = found[m - 1]
                m -= 1
            dists[m] = d
            found[m] = n
            if size < k:
                size += 1
    return found[:size]


@njit(cache=True)
def _heap_push(keys: np.ndarray, items: np.ndarray, size: int, key: float, item: int) -> tuple:
    """Push onto a binary min-heap (grown when full); returns (keys, items, size)."""
    if size == keys.shape[0]:
        keys = _floats(keys, 2 * size)
        items = _ints(items, 2 * size, -1)
    i = size
    keys[i] = key
    items[i] = item
    while i > 0:
        up = (i - 1) // 2
        if keys[up] <= keys[i]:
            break
        keys[up], keys[i] = keys[i], keys[up]
        items[up], items[i] = items[i], items[up]
        i = up
    return keys, items, size + 1


@njit(cache=True)
def _heap_pop(keys: np.ndarray, items: np.ndarray, size: int) -> int:
    """Remove the least key of a heap of ``size``; returns the new size."""
    size -= 1
    keys[0] = keys[size]
    items[0] = items[size]
    i = 0
    while True:
        left, smallest = 2 * i + 1, i
        if left < size and keys[left] < keys[smallest]:
            smallest = left
        if left + 1 < size and keys[left + 1] < keys[smallest]:
            smallest = left + 1
        if smallest == i:
            return size
        keys[smallest], keys[i] = keys[i], keys[smallest]
        items[smallest], items[i] = items[i], items[smallest]
        i = smallest


@njit(cache=True)
def shortest_path(source: int, target: np.ndarray, count: int, head: np.ndarray, to: np.ndarray,
                  weight: np.ndarray, nxt: np.ndarray) -> tuple:
    """Dijkstra from ``source`` over a graph of ``count`` nodes until a node with ``target[node]`` is settled:
    (that node or -1, its distance in m, the predecessors)."""
    dist = np.full(count, np.inf)
    prev = np.full(count, -1, dtype=np.int64)
    done = np.zeros(count, dtype=np.bool_)
    keys = np.empty(64)
    items = np.empty(64, dtype=np.int64)
    dist[source] = 0.0
    keys, items, size = _heap_push(keys, items, 0, 0.0, source)
    while size > 0:
        u = items[0]
        du = keys[0]
        size = _heap_pop(keys, items, size)
        if done[u] or du > dist[u]:
            continue
        done[u] = True
        if target[u]:
            return u, du, prev
        e = head[u]
        while e >= 0:
            v = to[e]
            alt = du + weight[e]
            if alt < dist[v]:
                dist[v] = alt
                prev[v] = u
                keys, items, size = _heap_push(keys, items, size, alt, v)
            e = nxt[e]
    return -1, math.inf, prev


@njit(cache=True)
def _reduced(chain: np.ndarray, steer_params: np.ndarray, collision_args: tuple, step: float,
             rotation_radius: float, symmetric: bool, counters: np.ndarray) -> np.ndarray:
    """The indices of the rows of ``chain`` (poses whose consecutive edges are free) kept by a greedy shortcut:
    from each kept pose, the farthest later pose whose edge is free (the path simplifier's ``reduceVertices``,
    deterministic)."""
    m = chain.shape[0]
    kept = np.empty(m, dtype=np.int64)
    n = 0
    i = 0
    kept[n] = 0
    n += 1
    while i < m - 1:
        j = m - 1
        while j > i + 1 and not _free(steer_params, collision_args, chain[i], chain[j], step, rotation_radius,
                                      symmetric, counters):
            j -= 1
        kept[n] = j
        n += 1
        i = j
    return kept[:n]


@njit(cache=True)
def build(steer_params: np.ndarray, collision_args: tuple, symmetric: bool, start: np.ndarray, goal: np.ndarray,
          bounds: np.ndarray, step: float, rotation_radius: float, dense: bool, sparse_delta: float,
          dense_delta: float, stretch: float, max_failures: int, limit_ticks: int, max_iterations: int,
          max_nodes: int, stop_at_connection: bool, seed: int, halton: bool, halton_offset: int,
          counters: np.ndarray) -> tuple:
    """Grow SPARS's (``dense``) or SPARS2's roadmap from ``start`` and ``goal`` (its first two sparse nodes) until
    ``max_failures`` consecutive samples add nothing, ``limit_ticks`` pass, ``max_iterations`` (when > 0) are done,
    the sparse graph holds ``max_nodes``, or (``stop_at_connection``) start and goal are connected.

    Returns ``(sparse poses, kinds, head, to, weight, next, dense poses, dense head, dense to, dense weight, dense
    next, representatives)`` (the dense arrays empty for SPARS2).
    """
    np.random.seed(seed)
    began = cycles.ticks()
    e_const = math.e + math.e / 3.0  # OMPL's KStarStrategy: k = (e + e/d) log n, d = 3
    # sparse graph
    cap = FIRST_CAPACITY
    sp = np.empty((cap, 3))
    kind = np.zeros(cap, dtype=np.int64)
    shead = np.full(cap, -1, dtype=np.int64)
    uf = np.arange(cap)
    epoch = np.zeros(cap, dtype=np.int64)
    ecap = 4 * FIRST_CAPACITY
    sto = np.empty(ecap, dtype=np.int64)
    sw = np.empty(ecap)
    snext = np.empty(ecap, dtype=np.int64)
    ns = 0
    ne = 0
    # dense graph (SPARS): poses, edges, representative and the doubly linked list of each representative's nodes
    dcap = FIRST_CAPACITY if dense else 1
    dp = np.empty((dcap, 3))
    dhead = np.full(dcap, -1, dtype=np.int64)
    rep = np.full(dcap, -1, dtype=np.int64)
    rnext = np.full(dcap, -1, dtype=np.int64)
    rprev = np.full(dcap, -1, dtype=np.int64)
    rep_head = np.full(cap, -1, dtype=np.int64)
    decap = 16 * FIRST_CAPACITY if dense else 2
    dto = np.empty(decap, dtype=np.int64)
    dw = np.empty(decap)
    dnext = np.empty(decap, dtype=np.int64)
    nd = 0
    nde = 0
    # SPARS2's interface data: (v, r, r') with r < r' -> slot; per slot [point A, sigma A, point B, sigma B] and
    # [has A, has B, epoch of v when written] (a new guard within Δ of v abandons v's data: OMPL's abandonLists)
    slots = Dict.empty(key_type=_KEY, value_type=types.int64)
    ipts = np.empty((64, 12))
    iflags = np.zeros((64, 3), dtype=np.int64)
    n_slots = 0

    q = np.empty(3)
    near_q = np.empty(3)
    iterations = 0
    samples = 0
    failures = 0
    stop = 0
    counters[CONNECTED_ITERATION] = -1
    pending = 2  # start and goal are added first, as OMPL's solve() adds them as guards
    while True:
        # room for one iteration's additions
        if ns + NODE_RESERVE + 8 * NEAR_SAMPLES >= cap:
            new_cap = 2 * cap
            sp = _rows(sp, new_cap)
            kind = _ints(kind, new_cap, 0)
            shead = _ints(shead, new_cap, -1)
            grown = np.arange(new_cap)
            grown[:cap] = uf
            uf = grown
            epoch = _ints(epoch, new_cap, 0)
            rep_head = _ints(rep_head, new_cap, -1)
            cap = new_cap
        if ne + 2 * (ns + NODE_RESERVE) + 64 >= ecap:
            ecap = max(2 * ecap, ne + 4 * (ns + NODE_RESERVE))
            sto = _ints(sto, ecap, -1)
            sw = _floats(sw, ecap)
            snext = _ints(snext, ecap, -1)
        if dense and nd + 2 >= dcap:
            dcap *= 2
            dp = _rows(dp, dcap)
            dhead = _ints(dhead, dcap, -1)
            rep = _ints(rep, dcap, -1)
            rnext = _ints(rnext, dcap, -1)
            rprev = _ints(rprev, dcap, -1)
        k = int(math.ceil(e_const * math.log(nd + 1.0))) + 1  # noqa: RUF046 - numba's ceil is a float
        if dense and nde + 2 * k + 8 >= decap:
            decap = max(2 * decap, nde + 4 * k + 16)
            dto = _ints(dto, decap, -1)
            dw = _floats(dw, decap)
            dnext = _ints(dnext, decap, -1)

        if pending == 0:
            if stop_at_connection and find(uf, 0) == find(uf, 1):
                stop = STOP_CONNECTED
                break
            if failures >= max_failures:
                stop = STOP_FAILURES
                break
            if cycles.ticks() - began >= limit_ticks:
                stop = STOP_TIME
                break
            if max_iterations > 0 and iterations >= max_iterations:
                stop = STOP_ITERATIONS
                break
            if ns + NODE_RESERVE > max_nodes:
                stop = STOP_FULL
                break
            iterations += 1
            if not dense:
                failures += 1  # SPARStwo counts every iteration a failure until something is added
            # a valid state sample
            found = False
            while not found:
                samples += 1
                draw_pose(q, bounds, halton, halton_offset + samples)
                found = _pose_free(collision_args, q, counters)
                if not found and cycles.ticks() - began >= limit_ticks:
                    break
            if not found:
                continue
            guard_kind = -1
        else:
            q[:] = start if pending == 2 else goal
            guard_kind = START if pending == 2 else GOAL
            pending -= 1

        # SPARS: the sample joins the dense graph (its k nearest milestones, KStarStrategy), with a representative
        qd = -1
        if dense:
            neighbours = _k_nearest(dp, nd, q, k, steer_params, symmetric, counters)
            qd = nd
            nd += 1
            dp[qd] = q
            dhead[qd] = -1
            for n in neighbours:
                if _free(steer_params, collision_args, q, dp[n], step, rotation_radius, symmetric, counters):
                    nde = _link(qd, n, _distance(q, dp[n], steer_params, True, counters),
                                _distance(dp[n], q, steer_params, True, counters), nde, dhead, dto, dw, dnext)
            _set_rep(qd, _representative(dp[qd], sp, ns, sparse_delta, steer_params, collision_args, step,
                                         rotation_radius, symmetric, counters),
                     rep, rnext, rprev, rep_head)

        # the sparse neighbourhood: nodes within Δ, and those of them the sample sees
        graph, _ = _near(sp, ns, q, sparse_delta, steer_params, symmetric, counters)
        visible = np.empty(graph.shape[0], dtype=np.int64)
        n_visible = 0
        if guard_kind < 0:
            for n in graph:
                if _free(steer_params, collision_args, q, sp[n], step, rotation_radius, symmetric, counters):
                    visible[n_visible] = n
                    n_visible += 1
        visible = visible[:n_visible]

        added = -1
        if guard_kind >= 0 or n_visible == 0:
            # coverage (start and goal: always)
            added = ns
            ns = _add_guard(q, COVERAGE_GUARD if guard_kind < 0 else guard_kind, ns, sp, kind, shead, uf, epoch,
                            sparse_delta, steer_params, symmetric, counters)
            if guard_kind < 0:
                counters[COVERAGE] += 1
        else:
            # connectivity: visible neighbours in different components
            links = np.empty(2 * n_visible * n_visible, dtype=np.int64)
            n_links = 0
            for i in range(n_visible):
                for j in range(i + 1, n_visible):
                    if find(uf, visible[i]) != find(uf, visible[j]):
                        links[n_links] = visible[i]
                        links[n_links + 1] = visible[j]
                        n_links += 2
            if n_links > 0:
                added = ns
                ns = _add_guard(q, CONNECTIVITY_GUARD, ns, sp, kind, shead, uf, epoch, sparse_delta, steer_params,
                                symmetric, counters)
                counters[CONNECTIVITY] += 1
                for i in range(n_links):
                    link = links[i]
                    if not has_edge(added, link, shead, sto, snext) and find(uf, link) != find(uf, added):
                        ne = _connect(added, link, ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
            elif (n_visible > 1 and graph[0] == visible[0] and graph[1] == visible[1]
                  and not has_edge(visible[0], visible[1], shead, sto, snext)):
                # interface: the two nearest nodes see the sample but share no edge
                if _free(steer_params, collision_args, sp[visible[0]], sp[visible[1]], step, rotation_radius,
                         symmetric, counters):
                    ne = _connect(visible[0], visible[1], ne, sp, shead, sto, sw, snext, uf, steer_params,
                                  counters)
                    failures = 0
                else:
                    added = ns
                    ns = _add_guard(q, INTERFACE_GUARD, ns, sp, kind, shead, uf, epoch, sparse_delta,
                                    steer_params, symmetric, counters)
                    ne = _connect(added, visible[0], ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
                    ne = _connect(added, visible[1], ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
                counters[INTERFACE] += 1
            elif dense:
                # quality (SPARS): the sample's dense neighbours within δ of another representative
                before = counters[QUALITY]
                ns, ne = _spars_quality(qd, dp, dhead, dto, dw, dnext, nd, rep, rnext, rep_head, sp, kind, shead,
                                        sto, sw, snext, uf, epoch, ns, ne, cap, ecap, dense_delta, sparse_delta,
                                        stretch, steer_params, collision_args, step, rotation_radius, symmetric,
                                        counters)
                if counters[QUALITY] == before:
                    failures += 1
                else:
                    failures = 0  # a path joined the spanner (OMPL's addPathToSpanner resets the failures)
            else:
                # quality (SPARS2): the interface points near the sample, then the spanner test of its
                # representative and of its close representatives
                v = visible[0]
                close = np.full(NEAR_SAMPLES, -1, dtype=np.int64)
                close_at = np.empty((NEAR_SAMPLES, 3))
                n_close = 0
                for _i in range(NEAR_SAMPLES):
                    got = False
                    for _a in range(NEAR_ATTEMPTS):
                        draw_near(near_q, q, dense_delta, bounds, False, 0)
                        if (_pose_free(collision_args, near_q, counters)
                                and _distance(q, near_q, steer_params, symmetric, counters) <= dense_delta
                                and _free(steer_params, collision_args, q, near_q, step, rotation_radius, symmetric,
                                          counters)):
                            got = True
                            break
                    if not got:
                        break
                    r = _representative(near_q, sp, ns, sparse_delta, steer_params, collision_args, step,
                                        rotation_radius, symmetric, counters)
                    if r < 0:
                        added = ns
                        ns = _add_guard(near_q, COVERAGE_GUARD, ns, sp, kind, shead, uf, epoch, sparse_delta,
                                        steer_params, symmetric, counters)
                        counters[COVERAGE] += 1
                        n_close = 0
                        break
                    if r != v:
                        fresh = True
                        for c in range(n_close):
                            if close[c] == r:
                                fresh = False
                        if fresh:
                            close[n_close] = r
                            close_at[n_close] = near_q
                            n_close += 1
                for c in range(n_close):
                    n_slots, ipts, iflags = _update_pair_points(v, q, close[c], close_at[c], slots, n_slots, ipts,
                                                                iflags, epoch, shead, sto, snext, sp, steer_params,
                                                                symmetric, counters)
                    n_slots, ipts, iflags = _update_pair_points(close[c], close_at[c], v, q, slots, n_slots, ipts,
                                                                iflags, epoch, shead, sto, snext, sp, steer_params,
                                                                symmetric, counters)
                for c in range(-1, n_close):
                    if ns + NODE_RESERVE >= cap or ne + 2 * (ns + NODE_RESERVE) >= ecap:
                        break
                    who = v if c < 0 else close[c]
                    ns, ne = _spars2_quality(who, slots, ipts, iflags, epoch, sp, kind, shead, sto, sw, snext, uf,
                                             ns, ne, cap, ecap, sparse_delta, stretch, steer_params, collision_args,
                                             step, rotation_radius, symmetric, counters)
        # a new sparse node resets the failures (OMPL's addGuard) and, with the dense graph, changes the
        # representatives of the dense nodes within Δ + δ of it
        if ns > counters[SPARSE_NODES]:
            failures = 0
            if dense:
                for g in range(counters[SPARSE_NODES], ns):
                    _update_representatives(g, dp, nd, sp, ns, rep, rnext, rprev, rep_head, sparse_delta,
                                            dense_delta, steer_params, collision_args, step, rotation_radius,
                                            symmetric, counters)
            counters[SPARSE_NODES] = ns
        if counters[CONNECTED_ITERATION] < 0 and ns > 1 and find(uf, 0) == find(uf, 1):
            counters[CONNECTED_ITERATION] = iterations
            counters[CONNECTED_TICKS] = cycles.ticks() - began
    counters[SPARSE_NODES] = ns
    counters[SPARSE_EDGES] = ne // 2
    counters[DENSE_NODES] = nd
    counters[DENSE_EDGES] = nde // 2
    counters[ITERATIONS] = iterations
    counters[SAMPLES] = samples
    counters[FAILURES] = failures
    counters[STOP] = stop
    return (sp[:ns].copy(), kind[:ns].copy(), shead[:ns].copy(), sto[:ne].copy(), sw[:ne].copy(),
            snext[:ne].copy(), dp[:nd].copy(), dhead[:nd].copy(), dto[:nde].copy(), dw[:nde].copy(),
            dnext[:nde].copy(), rep[:nd].copy())


@njit(cache=True)
def _add_guard(pose: np.ndarray, guard: int, ns: int, sp: np.ndarray, kind: np.ndarray, shead: np.ndarray,
               uf: np.ndarray, epoch: np.ndarray, sparse_delta: float, params: np.ndarray, symmetric: bool,
               counters: np.ndarray) -> int:
    """Add a sparse node (capacity checked by the caller): its own component, no edges; the interface data of the
    nodes within Δ of it are abandoned (their epoch advances). Returns the new node count."""
    near, _ = _near(sp, ns, pose, sparse_delta, params, symmetric, counters)
    for n in near:
        epoch[n] += 1
    sp[ns] = pose
    kind[ns] = guard
    shead[ns] = -1
    uf[ns] = ns
    epoch[ns] = 0
    return ns + 1


@njit(cache=True)
def _connect(u: int, v: int, ne: int, sp: np.ndarray, shead: np.ndarray, sto: np.ndarray, sw: np.ndarray,
             snext: np.ndarray, uf: np.ndarray, params: np.ndarray, counters: np.ndarray) -> int:
    """Add the sparse edge u–v (its motion already found free), weighted by the steer distance each way, and
    join the components; returns the new number of edge ends."""
    if u == v or has_edge(u, v, shead, sto, snext):
        return ne
    ne = _link(u, v, _distance(sp[u], sp[v], params, True, counters), _distance(sp[v], sp[u], params, True, counters),
               ne, shead, sto, sw, snext)
    a, b = find(uf, u), find(uf, v)
    if a != b:
        uf[max(a, b)] = min(a, b)
    return ne


@njit(cache=True)
def _representative(pose: np.ndarray, sp: np.ndarray, ns: int, sparse_delta: float, steer_params: np.ndarray,
                    collision_args: tuple, step: float, rotation_radius: float, symmetric: bool,
                    counters: np.ndarray) -> int:
    """The nearest sparse node within Δ that ``pose`` sees (OMPL's findGraphRepresentative), or -1."""
    near, _ = _near(sp, ns, pose, sparse_delta, steer_params, symmetric, counters)
    for n in near:
        if _free(steer_params, collision_args, pose, sp[n], step, rotation_radius, symmetric, counters):
            return n
    return -1


@njit(cache=True)
def _set_rep(d: int, r: int, rep: np.ndarray, rnext: np.ndarray, rprev: np.ndarray, rep_head: np.ndarray) -> None:
    """Make ``r`` (or none, -1) the representative of dense node ``d``, keeping each representative's list."""
    old = rep[d]
    if old >= 0:
        if rprev[d] >= 0:
            rnext[rprev[d]] = rnext[d]
        else:
            rep_head[old] = rnext[d]
        if rnext[d] >= 0:
            rprev[rnext[d]] = rprev[d]
    rep[d] = r
    rprev[d] = -1
    rnext[d] = -1
    if r >= 0:
        rnext[d] = rep_head[r]
        if rep_head[r] >= 0:
            rprev[rep_head[r]] = d
        rep_head[r] = d


@njit(cache=True)
def _update_representatives(g: int, dp: np.ndarray, nd: int, sp: np.ndarray, ns: int, rep: np.ndarray,
                            rnext: np.ndarray, rprev: np.ndarray, rep_head: np.ndarray, sparse_delta: float,
                            dense_delta: float, steer_params: np.ndarray, collision_args: tuple, step: float,
                            rotation_radius: float, symmetric: bool, counters: np.ndarray) -> None:
    """SPARS: the dense nodes within Δ + δ of the new sparse node ``g`` take their representative anew (a node that
    sees none keeps its old one, as OMPL's calculateRepresentative)."""
    near, _ = _near(dp, nd, sp[g], sparse_delta + dense_delta, steer_params, symmetric, counters)
    for d in near:
        r = _representative(dp[d], sp, ns, sparse_delta, steer_params, collision_args, step, rotation_radius,
                            symmetric, counters)
        if r >= 0 and r != rep[d]:
            _set_rep(d, r, rep, rnext, rprev, rep_head)


@njit(cache=True)
def _interface_neighbour(d: int, other: int, dhead: np.ndarray, dto: np.ndarray, dw: np.ndarray,
                         dnext: np.ndarray, rep: np.ndarray, dense_delta: float) -> int:
    """A dense neighbour of ``d`` within δ whose representative is ``other`` (-1 when none)."""
    e = dhead[d]
    while e >= 0:
        n = dto[e]
        if rep[n] == other and dw[e] < dense_delta:
            return n
        e = dnext[e]
    return -1


@njit(cache=True)
def _on_interface(v: int, other: int, dhead: np.ndarray, dto: np.ndarray, dw: np.ndarray, dnext: np.ndarray,
                  rep: np.ndarray, rnext: np.ndarray, rep_head: np.ndarray, dense_delta: float,
                  marks: np.ndarray) -> int:
    """Mark (in ``marks``) the dense nodes of representative ``v`` with a neighbour of representative ``other``
    within δ (OMPL's interface list of v for ``other``); returns how many."""
    count = 0
    d = rep_head[v]
    while d >= 0:
        if _interface_neighbour(d, other, dhead, dto, dw, dnext, rep, dense_delta) >= 0:
            marks[d] = True
            count += 1
        d = rnext[d]
    return count


@njit(cache=True)
def _has_interface(v: int, other: int, dhead: np.ndarray, dto: np.ndarray, dw: np.ndarray, dnext: np.ndarray,
                   rep: np.ndarray, rnext: np.ndarray, rep_head: np.ndarray, dense_delta: float) -> bool:
    """Whether a dense node of representative ``v`` has a neighbour of representative ``other`` within δ."""
    d = rep_head[v]
    while d >= 0:
        if _interface_neighbour(d, other, dhead, dto, dw, dnext, rep, dense_delta) >= 0:
            return True
        d = rnext[d]
    return False


@njit(cache=True)
def _vpp(v: int, vp: int, shead: np.ndarray, sto: np.ndarray, snext: np.ndarray) -> np.ndarray:
    """The sparse neighbours of ``v`` other than ``vp`` that share no edge with ``vp`` (OMPL's computeVPP)."""
    out = np.empty(16, dtype=np.int64)
    n = 0
    e = shead[v]
    while e >= 0:
        c = sto[e]
        if c != vp and not has_edge(c, vp, shead, sto, snext):
            if n == out.shape[0]:
                out = _ints(out, 2 * n, -1)
            out[n] = c
            n += 1
        e = snext[e]
    return out[:n]


@njit(cache=True)
def _spars_quality(qd: int, dp: np.ndarray, dhead: np.ndarray, dto: np.ndarray, dw: np.ndarray, dnext: np.ndarray,
                   nd: int, rep: np.ndarray, rnext: np.ndarray, rep_head: np.ndarray, sp: np.ndarray,
                   kind: np.ndarray, shead: np.ndarray, sto: np.ndarray, sw: np.ndarray, snext: np.ndarray,
                   uf: np.ndarray, epoch: np.ndarray, ns: int, ne: int, cap: int, ecap: int, dense_delta: float,
                   sparse_delta: float, stretch: float, steer_params: np.ndarray, collision_args: tuple,
                   step: float, rotation_radius: float, symmetric: bool, counters: np.ndarray) -> tuple:
    """SPARS's quality criterion (checkAddPath) for dense node ``qd`` on an interface: for each representative v'
    of its interface neighbours and each v'' adjacent to its representative v but not to v', when the longest
    roadmap detour s_max (the mean of d(x, v) + d(v, v') over v'' and v's common neighbours x on an interface
    with v'') exceeds stretch × the shortest dense path from qd to an interface node of v for v'', that dense path
    (plus the interface neighbours at its ends), shortcut, joins v' and v'' in the sparse graph. Returns (ns, ne)."""
    v = rep[qd]
    if v < 0:
        return ns, ne
    reps = np.empty(16, dtype=np.int64)
    n_reps = 0
    e = dhead[qd]
    while e >= 0:
        n = dto[e]
        r = rep[n]
        if r >= 0 and r != v and dw[e] < dense_delta:
            fresh = True
            for i in range(n_reps):
                if reps[i] == r:
                    fresh = False
            if fresh and n_reps < reps.shape[0]:
                reps[n_reps] = r
                n_reps += 1
        e = dnext[e]
    if n_reps == 0:
        return ns, ne
    marks = np.zeros(nd, dtype=np.bool_)
    for i in range(n_reps):
        vp = reps[i]
        for vpp in _vpp(v, vp, shead, sto, snext):
            s_max = 0.0
            d_v_vp = _distance(sp[v], sp[vp], steer_params, symmetric, counters)
            e = shead[vpp]
            while e >= 0:
                x = sto[e]
                if (x != v and has_edge(x, v, shead, sto, snext) and not has_edge(x, vp, shead, sto, snext)
                        and _has_interface(vpp, x, dhead, dto, dw, dnext, rep, rnext, rep_head, dense_delta)):
                    s_max = max(s_max, (_distance(sp[x], sp[v], steer_params, symmetric, counters) + d_v_vp) / 2.0)
                e = snext[e]
            s_max = max(s_max, (_distance(sp[vpp], sp[v], steer_params, symmetric, counters) + d_v_vp) / 2.0)
            marks[:] = False
            if _on_interface(v, vpp, dhead, dto, dw, dnext, rep, rnext, rep_head, dense_delta, marks) == 0:
                continue
            best, d_min, prev = shortest_path(qd, marks, nd, dhead, dto, dw, dnext)
            if best < 0 or not s_max > stretch * d_min:
                continue
            na = _interface_neighbour(qd, vp, dhead, dto, dw, dnext, rep, dense_delta)
            nb = _interface_neighbour(best, vpp, dhead, dto, dw, dnext, rep, dense_delta)
            if na < 0 or nb < 0:
                continue
            length = 1
            n = best
            while n != qd:
                length += 1
                n = prev[n]
            chain = np.empty((length + 4, 3))
            chain[0] = sp[vp]
            chain[1] = dp[na]
            n = best
            for j in range(length - 1, -1, -1):
                chain[2 + j] = dp[n]
                n = prev[n] if n != qd else n
            chain[length + 2] = dp[nb]
            chain[length + 3] = sp[vpp]
            kept = _reduced(chain, steer_params, collision_args, step, rotation_radius, symmetric, counters)
            if kept.shape[0] + ns + 1 >= cap or ne + 2 * (kept.shape[0] + 1) >= ecap:
                return ns, ne
            prior = vp
            for j in range(1, kept.shape[0] - 1):
                g = ns
                ns = _add_guard(chain[kept[j]], QUALITY_GUARD, ns, sp, kind, shead, uf, epoch, sparse_delta,
                                steer_params, symmetric, counters)
                ne = _connect(prior, g, ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
                prior = g
            ne = _connect(prior, vpp, ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
            counters[QUALITY] += 1
            return ns, ne
    return ns, ne


@njit(cache=True)
def _slot_of(v: int, a: int, b: int, slots: Dict, iflags: np.ndarray, epoch: np.ndarray) -> int:
    """The current interface-data slot of (v, {a, b}), or -1 (none, or abandoned since it was written)."""
    key = (v, min(a, b), max(a, b))
    if key not in slots:
        return -1
    s = slots[key]
    return s if iflags[s, 2] == epoch[v] else -1


@njit(cache=True)
def _update_pair_points(v: int, q: np.ndarray, r: int, s: np.ndarray, slots: Dict, n_slots: int,
                        ipts: np.ndarray, iflags: np.ndarray, epoch: np.ndarray, shead: np.ndarray,
                        sto: np.ndarray, snext: np.ndarray, sp: np.ndarray, params: np.ndarray, symmetric: bool,
                        counters: np.ndarray) -> tuple:
    """SPARS2's updatePairPoints: for each r' adjacent to ``v`` (not r, not adjacent to r), offer the point ``q``
    (seen by v) with its witness ``s`` (seen by r) as v's interface point towards r for the pair (r, r'): kept
    when the slot is empty or q is nearer to the other side's point (distanceCheck). Returns (n_slots, ipts,
    iflags)."""
    for rp in _vpp(v, r, shead, sto, snext):
        key = (v, min(r, rp), max(r, rp))
        s_i = _slot_of(v, r, rp, slots, iflags, epoch)
        if s_i < 0:
            if key in slots:
                s_i = slots[key]
            else:
                if n_slots == ipts.shape[0]:
                    ipts = _rows(ipts, 2 * n_slots)
                    grown = np.zeros((2 * n_slots, 3), dtype=np.int64)
                    grown[:n_slots] = iflags
                    iflags = grown
                s_i = n_slots
                slots[key] = s_i
                n_slots += 1
            iflags[s_i, 0] = 0
            iflags[s_i, 1] = 0
            iflags[s_i, 2] = epoch[v]
        side = 0 if r < rp else 1  # side A (columns 0-5) represents the smaller index
        other = 1 - side
        take = iflags[s_i, side] == 0
        if not take and iflags[s_i, other] == 1:
            o = ipts[s_i, 6 * other: 6 * other + 3]
            mine = ipts[s_i, 6 * side: 6 * side + 3]
            take = _distance(q, o, params, symmetric, counters) < _distance(mine, o, params, symmetric, counters)
        if take:
            ipts[s_i, 6 * side: 6 * side + 3] = q
            ipts[s_i, 6 * side + 3: 6 * side + 6] = s
            iflags[s_i, side] = 1
    return n_slots, ipts, iflags


@njit(cache=True)
def _spars2_quality(v: int, slots: Dict, ipts: np.ndarray, iflags: np.ndarray, epoch: np.ndarray,
                    sp: np.ndarray, kind: np.ndarray, shead: np.ndarray, sto: np.ndarray, sw: np.ndarray,
                    snext: np.ndarray, uf: np.ndarray, ns: int, ne: int, cap: int, ecap: int, sparse_delta: float,
                    stretch: float, steer_params: np.ndarray, collision_args: tuple, step: float,
                    rotation_radius: float, symmetric: bool, counters: np.ndarray) -> tuple:
    """SPARS2's checkAddPath(v): for each neighbour r of ``v`` and each r' adjacent to v but not to r, when the
    longest detour through v, max over x of (d(r, v) + d(v, x)) / 2 (x: r' and the common neighbours of v and r'
    with an interface point of v towards r'), exceeds stretch × the distance of v's interface points of (r, r'),
    r and r' are joined: directly when the motion is free, else through the path r, σ_r, p_r, v, p_r', σ_r', r'
    (shortcut; its kept interior poses become quality guards). Stops after the first neighbour r that adds.
    Returns (ns, ne)."""
    e_r = shead[v]
    while e_r >= 0:
        r = sto[e_r]
        e_r = snext[e_r]
        added = False
        d_rv = _distance(sp[r], sp[v], steer_params, symmetric, counters)
        for rp in _vpp(v, r, shead, sto, snext):
            rm = (d_rv + _distance(sp[v], sp[rp], steer_params, symmetric, counters)) / 2.0
            e = shead[rp]
            while e >= 0:
                cx = sto[e]
                e = snext[e]
                if cx == v or not has_edge(cx, v, shead, sto, snext) or has_edge(cx, r, shead, sto, snext):
                    continue
                s_x = _slot_of(v, rp, cx, slots, iflags, epoch)
                if s_x >= 0 and iflags[s_x, 0 if rp < cx else 1] == 1:
                    rm = max(rm, (d_rv + _distance(sp[v], sp[cx], steer_params, symmetric, counters)) / 2.0)
            s_i = _slot_of(v, r, rp, slots, iflags, epoch)
            if s_i < 0 or iflags[s_i, 0] == 0 or iflags[s_i, 1] == 0:
                continue
            d = _distance(ipts[s_i, 0:3], ipts[s_i, 6:9], steer_params, symmetric, counters)
            if not rm > stretch * d:
                continue
            added = True
            counters[QUALITY] += 1
            if _free(steer_params, collision_args, sp[r], sp[rp], step, rotation_radius, symmetric, counters):
                ne = _connect(r, rp, ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
                continue
            # the path r, sigma_r, point_r, v, point_r', sigma_r', r' (A is the smaller index's side)
            a, b = (0, 6) if r < rp else (6, 0)
            chain = np.empty((7, 3))
            chain[0] = sp[r]
            chain[1] = ipts[s_i, a + 3: a + 6]
            chain[2] = ipts[s_i, a: a + 3]
            chain[3] = sp[v]
            chain[4] = ipts[s_i, b: b + 3]
            chain[5] = ipts[s_i, b + 3: b + 6]
            chain[6] = sp[rp]
            kept = _reduced(chain, steer_params, collision_args, step, rotation_radius, symmetric, counters)
            if ns + kept.shape[0] >= cap or ne + 2 * kept.shape[0] >= ecap:
                return ns, ne
            prior = r
            for j in range(1, kept.shape[0] - 1):
                if kept[j] == 3:
                    g = v
                else:
                    g = ns
                    ns = _add_guard(chain[kept[j]], QUALITY_GUARD, ns, sp, kind, shead, uf, epoch, sparse_delta,
                                    steer_params, symmetric, counters)
                ne = _connect(prior, g, ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
                prior = g
            ne = _connect(prior, rp, ne, sp, shead, sto, sw, snext, uf, steer_params, counters)
        if added:
            return ns, ne
    return ns, ne
