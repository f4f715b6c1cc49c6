"""Exact shortest paths on an 8-connected occupancy grid (A* with the octile heuristic).

Moves cost 1 cell straight and sqrt(2) cells diagonally. By default a diagonal move needs both orthogonal
cells beside it to be free (no corner cutting), which is how the Moving AI benchmark defines the optimal
lengths of its ``.scen`` files; ``corner_cutting=True`` allows squeezing past a corner diagonally.

Cells are ``(row, col)`` index pairs into the ``(H, W)`` boolean ``occupied`` array (True = blocked). Lengths
are in cells: multiply by the cell size for metres.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_SQRT2 = math.sqrt(2.0)
# the 8 moves (row step, column step): 4 straight, then 4 diagonal
_MOVES = np.array([[-1, 0], [1, 0], [0, -1], [0, 1], [-1, -1], [-1, 1], [1, -1], [1, 1]], dtype=np.int64)


@njit(cache=True)
def _octile(row: int, col: int, goal_row: int, goal_col: int) -> float:
    d_row = abs(row - goal_row)
    d_col = abs(col - goal_col)
    return max(d_row, d_col) + (_SQRT2 - 1.0) * min(d_row, d_col)


@njit(cache=True)
def _heap_push(keys: np.ndarray, items: np.ndarray, size: int, key: float, item: int) -> int:
    """Push onto a binary min-heap stored in ``keys``/``items``; returns the new size."""
    position = size
    keys[position] = key
    items[position] = item
    while position > 0:
        parent = (position - 1) // 2
        if keys[parent] <= keys[position]:
            break
        keys[parent], keys[position] = keys[position], keys[parent]
        items[parent], items[position] = items[position], items[parent]
        position = parent
    return size + 1


@njit(cache=True)
def _heap_pop(keys: np.ndarray, items: np.ndarray, size: int) -> tuple[float, int, int]:
    """Pop the smallest key; returns (key, item, new size)."""
    key, item = keys[0], items[0]
    size -= 1
    keys[0] = keys[size]
    items[0] = items[size]
    position = 0
    while True:
        left = 2 * position + 1
        if left >= size:
            break
        smallest = left
        if left + 1 < size and keys[left + 1] < keys[left]:
            smallest = left + 1
        if keys[position] <= keys[smallest]:
            break
        keys[smallest], keys[position] = keys[position], keys[smallest]
        items[smallest], items[position] = items[position], items[smallest]
        position = smallest
    return key, item, size


@njit(cache=True)
def _grown(keys: np.ndarray, items: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The heap's arrays copied into arrays of twice the capacity."""
    new_keys = np.empty(2 * keys.size)
    new_items = np.empty(2 * items.size, dtype=np.int64)
    new_keys[: keys.size] = keys
    new_items[: items.size] = items
    return new_keys, new_items


@njit(cache=True)
def _astar(
    occupied: np.ndarray,
    start: int,
    goal: int,
    corner_cutting: bool,
    moves: np.ndarray,
) -> tuple[float, np.ndarray]:
    """A* over cell indices ``row * W + col``; returns (length in cells, parent array)."""
    height, width = occupied.shape
    cells = height * width
    g = np.full(cells, np.inf)
    parent = np.full(cells, -1, dtype=np.int64)
    closed = np.zeros(cells, dtype=np.bool_)
    keys = np.empty(1024)
    items = np.empty(1024, dtype=np.int64)
    goal_row, goal_col = goal // width, goal % width
    g[start] = 0.0
    parent[start] = start
    size = _heap_push(keys, items, 0, _octile(start // width, start % width, goal_row, goal_col), start)
    while size > 0:
        _, cell, size = _heap_pop(keys, items, size)
        if closed[cell]:
            continue
        if cell == goal:
            return g[goal], parent
        closed[cell] = True
        row, col = cell // width, cell % width
        for m in range(8):
            d_row, d_col = moves[m, 0], moves[m, 1]
            next_row, next_col = row + d_row, col + d_col
            if next_row < 0 or next_row >= height or next_col < 0 or next_col >= width:
                continue
            if occupied[next_row, next_col]:
                continue
            if m >= 4:
                if not corner_cutting and (occupied[row, next_col] or occupied[next_row, col]):
                    continue
                step = _SQRT2
            else:
                step = 1.0
            neighbour = next_row * width + next_col
            if closed[neighbour]:
                continue
            candidate = g[cell] + step
            if candidate < g[neighbour]:
                g[neighbour] = candidate
                parent[neighbour] = cell
                if size == keys.size:
                    keys, items = _grown(keys, items)
                size = _heap_push(
                    keys, items, size, candidate + _octile(next_row, next_col, goal_row, goal_col), neighbour
                )
    return np.inf, parent


def grid_astar(
    occupied: np.ndarray,
    start_cell: tuple[int, int],
    goal_cell: tuple[int, int],
    corner_cutting: bool = False,
) -> tuple[float, np.ndarray]:
    """Shortest 8-connected path between two free cells of ``occupied``.

    Args:
        occupied: ``(H, W)`` boolean array, True where a cell is blocked.
        start_cell, goal_cell: ``(row, col)`` indices of free cells.
        corner_cutting: allow a diagonal move past a blocked orthogonal neighbour.

    Returns:
        ``(length_in_cells, cells)``: the path length (1 per straight move, sqrt(2) per diagonal move) and the
        ``(N, 2)`` integer array of ``(row, col)`` cells from start to goal. ``(inf, empty (0, 2))`` when the
        goal cannot be reached.

    Raises ``ValueError`` if the grid is not 2-D or a cell is outside the grid or blocked.
    """
    grid = np.ascontiguousarray(np.asarray(occupied, dtype=bool))
    if grid.ndim != 2 or grid.size == 0:
        raise ValueError(f"grid_astar: occupied must be a non-empty 2-D array, got shape {grid.shape}")
    height, width = grid.shape
    indices = []
    for label, cell in (("start_cell", start_cell), ("goal_cell", goal_cell)):
        row, col = (int(v) for v in cell)
        if not (0 <= row < height and 0 <= col < width):
            raise ValueError(f"grid_astar: {label} {(row, col)} is outside the {height} x {width} grid")
        if grid[row, col]:
            raise ValueError(f"grid_astar: {label} {(row, col)} is an occupied cell")
        indices.append(row * width + col)
    start, goal = indices
    length, parent = _astar(grid, start, goal, bool(corner_cutting), _MOVES)
    if not math.isfinite(length):
        return math.inf, np.zeros((0, 2), dtype=np.int64)
    chain = [goal]
    while chain[-1] != start:
        chain.append(int(parent[chain[-1]]))
    chain.reverse()
    flat = np.array(chain, dtype=np.int64)
    return float(length), np.stack([flat // width, flat % width], axis=1)
