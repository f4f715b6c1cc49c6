"""Compiled searches over an (x, y, heading) lattice (see :mod:`benchmr.lattice.lattice` for its arrays).

Every search works on the same flat arrays: ``g`` (cost from the search's root, ms) and ``parent_primitive``
(the primitive that reached a state, which also gives its parent; −1 at a root), a validity cache per (cell,
primitive) and counters ``[expansions, collision checks, collision ticks]``. A primitive is applicable when every
cell of its swept set is free; each first evaluation of a (cell, primitive) pair counts as one collision check (a
swept-footprint lookup), timed with the time-stamp counter (:mod:`benchmr.planners.cycles`), later ones read the
cache (not counted, not timed).

The searches run in bounded slices (``budget`` expansions per call) so that the Python caller can stop them at
its deadline and record each solution's time; all their state lives in the arrays they are given and return.
ARA* (Likhachev, Gordon and Thrun 2003) and AD* (Likhachev et al. 2005) share :func:`ara_improve`: AD* searches
backward, from the goal states to the start, over predecessors. ANA* (van den Berg et al. 2011) is
:func:`ana_improve`, shared MHA* (Aine et al. 2016) :func:`mha_search`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from benchmr.planners import cycles
from benchmr.search.heap import heap_grown, heap_pop, heap_push

# status codes returned by the slices
SOLVED = 0  # the iteration ended (its solution is final for the current ε, or the open list is exhausted)
BUDGET = 1  # the slice's expansion budget is spent; call again to continue
IMPROVED = 2  # ANA*: a better solution was found


@njit(cache=True)
def _applicable(ix: int, iy: int, primitive: int, free: np.ndarray, swept_start: np.ndarray,
                swept: np.ndarray, cache: np.ndarray, primitives: int, counters: np.ndarray) -> bool:
    """Whether ``primitive`` applied at cell (ix, iy) sweeps free cells only (cached per cell and primitive)."""
    ny, nx = free.shape
    key = (iy * nx + ix) * primitives + primitive
    known = cache[key]
    if known != 0:
        return known == 1
    began = cycles.ticks()
    counters[1] += 1
    ok = True
    for k in range(swept_start[primitive], swept_start[primitive + 1]):
        cx = ix + swept[k, 0]
        cy = iy + swept[k, 1]
        if cx < 0 or cy < 0 or cx >= nx or cy >= ny or free[cy, cx] == 0:
            ok = False
            break
    cache[key] = 1 if ok else 2
    counters[2] += cycles.ticks() - began
    return ok


@njit(cache=True)
def ara_improve(eps: float, budget: int, forward: bool, g: np.ndarray,
                parent_primitive: np.ndarray, closed: np.ndarray, iteration: int, incons_flag: np.ndarray,
                incons: np.ndarray, n_incons: int, keys: np.ndarray, items: np.ndarray, size: int,
                h: np.ndarray, target: np.ndarray, best: int, free: np.ndarray, dx: np.ndarray, dy: np.ndarray,
                start_heading: np.ndarray, end_heading: np.ndarray, cost: np.ndarray,
                swept_start: np.ndarray, swept: np.ndarray, by_ptr: np.ndarray, by_ids: np.ndarray,
                cache: np.ndarray, counters: np.ndarray
                ) -> tuple[int, int, np.ndarray, np.ndarray, int, np.ndarray, int]:
    """One slice of ARA*'s ImprovePath with inflation ``eps``.

    ``forward``: successors by the primitives starting at a state's heading (``by_ptr``/``by_ids`` indexed by
    start heading); else predecessors by the primitives ending at it (indexed by end heading). ``target`` marks
    the states that end the search (goal states forward, the start backward) and ``best`` is the best of them
    reached so far (−1: none). ``h`` is per cell (``cell = state // headings``). ``counters``: [expansions,
    collision checks, collision ticks]. Returns (status, heap size, keys, items, incons count, incons, best).
    """
    ny, nx = free.shape
    headings = by_ptr.size - 1
    primitives = cost.size
    spent = 0
    while size > 0:
        if best >= 0 and g[best] <= keys[0]:
            return SOLVED, size, keys, items, n_incons, incons, best
        if spent >= budget:
            return BUDGET, size, keys, items, n_incons, incons, best
        _, s, size = heap_pop(keys, items, size)
        if closed[s] == iteration:
            continue
        closed[s] = iteration
        spent += 1
        counters[0] += 1
        cell = s // headings
        heading = s - cell * headings
        iy = cell // nx
        ix = cell - iy * nx
        for k in range(by_ptr[heading], by_ptr[heading + 1]):
            p = by_ids[k]
            if forward:
                if not _applicable(ix, iy, p, free, swept_start, swept, cache, primitives, counters):
                    continue
                tx, ty, th = ix + dx[p], iy + dy[p], end_heading[p]
            else:
                tx, ty, th = ix - dx[p], iy - dy[p], start_heading[p]
                if tx < 0 or ty < 0 or tx >= nx or ty >= ny:
                    continue
                if not _applicable(tx, ty, p, free, swept_start, swept, cache, primitives, counters):
                    continue
            t = (ty * nx + tx) * headings + th
            candidate = g[s] + cost[p]
            if candidate < g[t]:
                g[t] = candidate
                parent_primitive[t] = p
                if target[t] and (best < 0 or candidate < g[best]):
                    best = t
                if closed[t] == iteration:
                    if not incons_flag[t]:
                        incons_flag[t] = True
                        if n_incons == incons.size:
                            grown = np.empty(2 * incons.size, dtype=np.int64)
                            grown[:n_incons] = incons[:n_incons]
                            incons = grown
                        incons[n_incons] = t
                        n_incons += 1
                else:
                    if size == keys.size:
                        keys, items = heap_grown(keys, items)
                    size = heap_push(keys, items, size, candidate + eps * h[t // headings], t)
    return SOLVED, size, keys, items, n_incons, incons, best


@njit(cache=True)
def ara_reopen(eps: float, g: np.ndarray, closed: np.ndarray, iteration: int, incons_flag: np.ndarray,
               incons: np.ndarray, n_incons: int, keys: np.ndarray, items: np.ndarray, size: int, h: np.ndarray,
               headings: int) -> tuple[np.ndarray, np.ndarray, int]:
    """ARA*'s step between iterations: OPEN ∪ INCONS, keyed with the new ``eps`` (``iteration`` is the new one,
    so every state may be expanded again). Returns the new heap (keys, items, size)."""
    old_items = items[:size].copy()
    capacity = max(1024, 2 * (size + n_incons))
    new_keys = np.empty(capacity)
    new_items = np.empty(capacity, dtype=np.int64)
    new_size = 0
    for k in range(size):
        s = old_items[k]
        if closed[s] != iteration - 1:
            new_size = heap_push(new_keys, new_items, new_size, g[s] + eps * h[s // headings], s)
    for k in range(n_incons):
        s = incons[k]
        incons_flag[s] = False
        new_size = heap_push(new_keys, new_items, new_size, g[s] + eps * h[s // headings], s)
    return new_keys, new_items, new_size


@njit(cache=True)
def _ana_key(g: float, h: float, best_cost: float) -> float:
    """ANA*'s priority as a min-heap key: −e(s) = −(G − g)/h; with no solution yet (G = ∞), greedy on h."""
    if best_cost == np.inf:
        return h
    if h <= 0.0:
        return -np.inf
    return -(best_cost - g) / h


@njit(cache=True)
def ana_improve(budget: int, g: np.ndarray, parent_primitive: np.ndarray,
                queued: np.ndarray, keys: np.ndarray, items: np.ndarray, size: int, h: np.ndarray,
                target: np.ndarray, best: int, best_cost: float, free: np.ndarray, dx: np.ndarray,
                dy: np.ndarray, end_heading: np.ndarray, cost: np.ndarray, swept_start: np.ndarray,
                swept: np.ndarray, by_ptr: np.ndarray, by_ids: np.ndarray, cache: np.ndarray,
                counters: np.ndarray, bound: np.ndarray) -> tuple[int, int, np.ndarray, np.ndarray, int]:
    """One slice of ANA*'s ImproveSolution (forward). Returns (status, size, keys, items, best): ``IMPROVED``
    with the new solution's goal state, ``SOLVED`` when the open list is exhausted (the best solution is then
    optimal). ``bound[0]`` holds E, the current suboptimality bound."""
    nx = free.shape[1]
    headings = by_ptr.size - 1
    primitives = cost.size
    spent = 0
    while size > 0:
        if spent >= budget:
            return BUDGET, size, keys, items, best
        key, s, size = heap_pop(keys, items, size)
        if not queued[s] or key != _ana_key(g[s], h[s // headings], best_cost):
            continue
        queued[s] = False
        if best_cost < np.inf and g[s] + h[s // headings] >= best_cost:
            continue
        if best_cost < np.inf and -key < bound[0]:
            bound[0] = -key
        if target[s]:
            return IMPROVED, size, keys, items, s
        spent += 1
        counters[0] += 1
        cell = s // headings
        heading = s - cell * headings
        iy = cell // nx
        ix = cell - iy * nx
        for k in range(by_ptr[heading], by_ptr[heading + 1]):
            p = by_ids[k]
            if not _applicable(ix, iy, p, free, swept_start, swept, cache, primitives, counters):
                continue
            t = ((iy + dy[p]) * nx + ix + dx[p]) * headings + end_heading[p]
            candidate = g[s] + cost[p]
            if candidate < g[t]:
                g[t] = candidate
                parent_primitive[t] = p
                if candidate + h[t // headings] < best_cost:
                    queued[t] = True
                    if size == keys.size:
                        keys, items = heap_grown(keys, items)
                    size = heap_push(keys, items, size, _ana_key(candidate, h[t // headings], best_cost), t)
    return SOLVED, size, keys, items, best


@njit(cache=True)
def ana_rekey(g: np.ndarray, queued: np.ndarray, keys: np.ndarray, items: np.ndarray, size: int,
              h: np.ndarray, best_cost: float, headings: int) -> tuple[np.ndarray, np.ndarray, int]:
    """After a new solution of cost ``best_cost``: every queued state keyed anew, those with g + h ≥ G pruned."""
    old_items = items[:size].copy()
    new_keys = np.empty(max(1024, size))
    new_items = np.empty(max(1024, size), dtype=np.int64)
    new_size = 0
    for k in range(size):
        s = old_items[k]
        if not queued[s]:
            continue
        queued[s] = False  # pushed once below, then marked again
        hs = h[s // headings]
        if g[s] + hs < best_cost:
            new_size = heap_push(new_keys, new_items, new_size, _ana_key(g[s], hs, best_cost), s)
    for k in range(new_size):
        queued[new_items[k]] = True
    return new_keys, new_items, new_size


@njit(cache=True)
def mha_search(budget: int, w1: float, w2: float, g: np.ndarray,
               parent_primitive: np.ndarray, closed_anchor: np.ndarray, closed_inadmissible: np.ndarray,
               keys0: np.ndarray, items0: np.ndarray, size0: int, keys1: np.ndarray, items1: np.ndarray,
               size1: int, h0: np.ndarray, h1: np.ndarray, target: np.ndarray, best: int, free: np.ndarray,
               dx: np.ndarray, dy: np.ndarray, end_heading: np.ndarray, cost: np.ndarray,
               swept_start: np.ndarray, swept: np.ndarray, by_ptr: np.ndarray, by_ids: np.ndarray,
               cache: np.ndarray, counters: np.ndarray
               ) -> tuple[int, int, np.ndarray, np.ndarray, int, np.ndarray, np.ndarray, int]:
    """One slice of shared MHA* with an anchor (``h0``, admissible) and one inadmissible heuristic ``h1``;
    keys g + w1·h, the inadmissible queue is used while its minimum is ≤ w2 × the anchor's. The solution's cost
    is at most w1·w2 × optimal. Returns (status, size0, keys0, items0, size1, keys1, items1, best)."""
    nx = free.shape[1]
    headings = by_ptr.size - 1
    primitives = cost.size
    spent = 0
    while True:
        while size0 > 0 and closed_anchor[items0[0]]:
            _, _, size0 = heap_pop(keys0, items0, size0)
        while size1 > 0 and (closed_inadmissible[items1[0]] or closed_anchor[items1[0]]):
            _, _, size1 = heap_pop(keys1, items1, size1)
        if size0 == 0:
            return SOLVED, size0, keys0, items0, size1, keys1, items1, best
        if spent >= budget:
            return BUDGET, size0, keys0, items0, size1, keys1, items1, best
        use_inadmissible = size1 > 0 and keys1[0] <= w2 * keys0[0]
        if use_inadmissible:
            if best >= 0 and g[best] <= keys1[0]:
                return SOLVED, size0, keys0, items0, size1, keys1, items1, best
            _, s, size1 = heap_pop(keys1, items1, size1)
            closed_inadmissible[s] = True
        else:
            if best >= 0 and g[best] <= keys0[0]:
                return SOLVED, size0, keys0, items0, size1, keys1, items1, best
            _, s, size0 = heap_pop(keys0, items0, size0)
            closed_anchor[s] = True
        spent += 1
        counters[0] += 1
        cell = s // headings
        heading = s - cell * headings
        iy = cell // nx
        ix = cell - iy * nx
        for k in range(by_ptr[heading], by_ptr[heading + 1]):
            p = by_ids[k]
            if not _applicable(ix, iy, p, free, swept_start, swept, cache, primitives, counters):
                continue
            t = ((iy + dy[p]) * nx + ix + dx[p]) * headings + end_heading[p]
            candidate = g[s] + cost[p]
            if candidate < g[t]:
                g[t] = candidate
                parent_primitive[t] = p
                if target[t] and (best < 0 or candidate < g[best]):
                    best = t
                tc = t // headings
                if not closed_anchor[t]:
                    if size0 == keys0.size:
                        keys0, items0 = heap_grown(keys0, items0)
                    size0 = heap_push(keys0, items0, size0, candidate + w1 * h0[tc], t)
                    if not closed_inadmissible[t]:
                        if size1 == keys1.size:
                            keys1, items1 = heap_grown(keys1, items1)
                        size1 = heap_push(keys1, items1, size1, candidate + w1 * h1[tc], t)


@njit(cache=True)
def cell_dijkstra(free: np.ndarray, sources: np.ndarray, dx: np.ndarray, dy: np.ndarray, cost: np.ndarray,
                  swept_start: np.ndarray, swept: np.ndarray, stop_cell: int = -1,
                  stop_factor: float = np.inf) -> np.ndarray:
    """Cost-to-go (``(ny, nx)``, inf where unreachable) to the nearest of the ``sources`` cells (flat indices)
    over moves ``(dx, dy)`` of cost ``cost`` that are usable from a cell when all cells of their swept set are
    free: a backward multi-source Dijkstra over a graph of cells.

    Once ``stop_cell`` is settled at distance d, the search stops beyond ``stop_factor``·d and every cell not
    settled by then gets that cap (a lower bound of its distance, so the result stays admissible and
    consistent as a heuristic)."""
    ny, nx = free.shape
    cells = ny * nx
    distance = np.full(cells, np.inf)
    done = np.zeros(cells, dtype=np.bool_)
    keys = np.empty(1024)
    items = np.empty(1024, dtype=np.int64)
    size = 0
    for source in sources:
        distance[source] = 0.0
        if size == keys.size:
            keys, items = heap_grown(keys, items)
        size = heap_push(keys, items, size, 0.0, source)
    limit = np.inf
    while size > 0:
        d, c, size = heap_pop(keys, items, size)
        if done[c]:
            continue
        if d > limit:
            for k in range(cells):
                if not done[k]:
                    distance[k] = limit
            break
        done[c] = True
        if c == stop_cell:
            limit = stop_factor * d
        cy = c // nx
        cx = c - cy * nx
        for p in range(cost.size):
            qx = cx - dx[p]
            qy = cy - dy[p]
            if qx < 0 or qy < 0 or qx >= nx or qy >= ny:
                continue
            q = qy * nx + qx
            candidate = d + cost[p]
            if done[q] or candidate >= distance[q]:
                continue
            ok = True
            for k in range(swept_start[p], swept_start[p + 1]):
                sx = qx + swept[k, 0]
                sy = qy + swept[k, 1]
                if sx < 0 or sy < 0 or sx >= nx or sy >= ny or free[sy, sx] == 0:
                    ok = False
                    break
            if ok:
                distance[q] = candidate
                if size == keys.size:
                    keys, items = heap_grown(keys, items)
                size = heap_push(keys, items, size, candidate, q)
    return distance.reshape((ny, nx))


@njit(cache=True)
def dijkstra_lattice(free: np.ndarray, start: int, dx: np.ndarray, dy: np.ndarray, end_heading: np.ndarray,
                     cost: np.ndarray, swept_start: np.ndarray, swept: np.ndarray, by_ptr: np.ndarray,
                     by_ids: np.ndarray) -> np.ndarray:
    """Plain Dijkstra over the lattice from ``start``: the optimal cost (ms) of every state (a reference)."""
    ny, nx = free.shape
    headings = by_ptr.size - 1
    g = np.full(ny * nx * headings, np.inf)
    done = np.zeros(g.size, dtype=np.bool_)
    cache = np.zeros(ny * nx * cost.size, dtype=np.uint8)
    counters = np.zeros(3, dtype=np.int64)
    keys = np.empty(1024)
    items = np.empty(1024, dtype=np.int64)
    g[start] = 0.0
    size = heap_push(keys, items, 0, 0.0, start)
    while size > 0:
        d, s, size = heap_pop(keys, items, size)
        if done[s]:
            continue
        done[s] = True
        cell = s // headings
        heading = s - cell * headings
        iy = cell // nx
        ix = cell - iy * nx
        for k in range(by_ptr[heading], by_ptr[heading + 1]):
            p = by_ids[k]
            if not _applicable(ix, iy, p, free, swept_start, swept, cache, cost.size, counters):
                continue
            t = ((iy + dy[p]) * nx + ix + dx[p]) * headings + end_heading[p]
            if d + cost[p] < g[t]:
                g[t] = d + cost[p]
                if size == keys.size:
                    keys, items = heap_grown(keys, items)
                size = heap_push(keys, items, size, g[t], t)
    return g
