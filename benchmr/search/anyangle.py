"""8-connected A* and any-angle Theta* (Nash et al. 2007) on a raster, for a robot of a given radius.

Coordinates are in cells: the centre of cell ``(column i, row j)`` is the point ``(i, j)`` and the cell is the
closed box ``[i − ½, i + ½] × [j − ½, j + ½]``. A straight segment is free for a robot of radius ``r`` (cells,
its circumscribed radius: a footprint at any heading lies in that disc) when every cell whose box comes within
``r`` of the segment, in the max norm (a conservative superset of the Euclidean ``r``), is free; a cell is a
usable vertex when a turn in place there is free (the segment of length 0). With ``r = 0`` a diagonal move is
blocked by either orthogonal neighbour (no corner cutting), as the Moving AI benchmark defines its optimal
lengths.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.planners import cycles
from benchmr.search.heap import heap_grown, heap_pop, heap_push

_SQRT2 = math.sqrt(2.0)
_MOVES = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=np.int64)


@njit(cache=True)
def segment_free(free: np.ndarray, x0: float, y0: float, x1: float, y1: float, radius: float) -> bool:
    """Whether every cell within ``radius`` (max norm) of the segment (x0, y0)–(x1, y1) is free (cells)."""
    ny, nx = free.shape
    if x1 < x0:
        x0, y0, x1, y1 = x1, y1, x0, y0
    first = math.ceil(x0 - radius - 0.5 - 1e-12)
    last = math.floor(x1 + radius + 0.5 + 1e-12)
    for column in range(first, last + 1):
        lo = max(x0, column - 0.5 - radius)
        hi = min(x1, column + 0.5 + radius)
        if lo > hi + 1e-12:
            continue
        if x1 - x0 > 1e-12:
            ya = y0 + (y1 - y0) * (lo - x0) / (x1 - x0)
            yb = y0 + (y1 - y0) * (hi - x0) / (x1 - x0)
        else:
            ya, yb = y0, y1
        y_lo, y_hi = min(ya, yb) - radius, max(ya, yb) + radius
        for row in range(math.ceil(y_lo - 0.5 - 1e-12), math.floor(y_hi + 0.5 + 1e-12) + 1):
            if column < 0 or row < 0 or column >= nx or row >= ny or free[row, column] == 0:
                return False
    return True


@njit(cache=True)
def _vertex_ok(free: np.ndarray, cell: int, radius: float, usable: np.ndarray, counters: np.ndarray) -> bool:
    known = usable[cell]
    if known != 0:
        return known == 1
    nx = free.shape[1]
    row = cell // nx
    column = cell - row * nx
    began = cycles.ticks()
    counters[1] += 1
    ok = segment_free(free, float(column), float(row), float(column), float(row), radius)
    usable[cell] = 1 if ok else 2
    counters[2] += cycles.ticks() - began
    return ok


@njit(cache=True)
def grid_search(free: np.ndarray, start: int, goal: int, radius: float, any_angle: bool,
                counters: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A* (``any_angle`` False, octile heuristic) or Theta* (True, Euclidean heuristic) from cell ``start`` to
    ``goal`` (flat indices ``row·nx + column``). Returns (g in cells, parents); ``counters`` gets
    [expansions, segment checks, time-stamp counter ticks in those checks] (:mod:`benchmr.planners.cycles`)."""
    ny, nx = free.shape
    cells = ny * nx
    g = np.full(cells, np.inf)
    parent = np.full(cells, -1, dtype=np.int64)
    closed = np.zeros(cells, dtype=np.bool_)
    usable = np.zeros(cells, dtype=np.uint8)
    keys = np.empty(1024)
    items = np.empty(1024, dtype=np.int64)
    goal_row = goal // nx
    goal_column = goal - goal_row * nx
    g[start] = 0.0
    parent[start] = start
    size = heap_push(keys, items, 0, 0.0, start)
    while size > 0:
        _, s, size = heap_pop(keys, items, size)
        if closed[s]:
            continue
        if s == goal:
            break
        closed[s] = True
        counters[0] += 1
        row = s // nx
        column = s - row * nx
        ps = parent[s]
        p_row = ps // nx
        p_column = ps - p_row * nx
        for m in range(8):
            t_column = column + _MOVES[m, 0]
            t_row = row + _MOVES[m, 1]
            if t_column < 0 or t_row < 0 or t_column >= nx or t_row >= ny:
                continue
            t = t_row * nx + t_column
            if closed[t] or free[t_row, t_column] == 0 or not _vertex_ok(free, t, radius, usable, counters):
                continue
            candidate = np.inf
            via = -1
            if any_angle and ps != s:
                began = cycles.ticks()
                counters[1] += 1
                sight = segment_free(free, float(p_column), float(p_row), float(t_column), float(t_row), radius)
                counters[2] += cycles.ticks() - began
                if sight:
                    candidate = g[ps] + math.hypot(t_column - p_column, t_row - p_row)
                    via = ps
            if via < 0:
                began = cycles.ticks()
                counters[1] += 1
                passable = segment_free(free, float(column), float(row), float(t_column), float(t_row), radius)
                counters[2] += cycles.ticks() - began
                if not passable:
                    continue
                candidate = g[s] + (_SQRT2 if m >= 4 else 1.0)
                via = s
            if candidate < g[t]:
                g[t] = candidate
                parent[t] = via
                d_column = abs(t_column - goal_column)
                d_row = abs(t_row - goal_row)
                if any_angle:
                    estimate = math.hypot(d_column, d_row)
                else:
                    estimate = max(d_column, d_row) + (_SQRT2 - 1.0) * min(d_column, d_row)
                if size == keys.size:
                    keys, items = heap_grown(keys, items)
                size = heap_push(keys, items, size, candidate + estimate, t)
    return g, parent
