"""Exact shortest paths on an 8-connected occupancy grid: A* with the octile heuristic between two cells, and
Dijkstra's distances from one cell to every cell (an exact heuristic for planners on the same grid).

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

from benchmr.search.heap import heap_grown, heap_pop, heap_push

_SQRT2 = math.sqrt(2.0)
# the 8 moves (row step, column step): 4 straight, then 4 diagonal
_MOVES = np.array([[-1, 0], [1, 0], [0, -1], [0, 1], [-1, -1], [-1, 1], [1, -1], [1, 1]], dtype=np.int64)


@njit(cache=True)
def _octile(row: int, col: int, goal_row: int, goal_col: int) -> float:
    d_row = abs(row - goal_row)
    d_col = abs(col - goal_col)
    return max(d_row, d_col) + (_SQRT2 - 1.0) * min(d_row, d_col)


@njit(cache=True)
def _search(
    occupied: np.ndarray,
    start: int,
    goal: int,
    corner_cutting: bool,
    moves: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """A* over cell indices ``row * W + col`` (``goal`` < 0: Dijkstra to every cell); returns (g, parents)."""
    height, width = occupied.shape
    cells = height * width
    g = np.full(cells, np.inf)
    parent = np.full(cells, -1, dtype=np.int64)
    closed = np.zeros(cells, dtype=np.bool_)
    keys = np.empty(1024)
    items = np.empty(1024, dtype=np.int64)
    informed = goal >= 0
    goal_row, goal_col = (goal // width, goal % width) if informed else (0, 0)
    g[start] = 0.0
    parent[start] = start
    first_key = _octile(start // width, start % width, goal_row, goal_col) if informed else 0.0
    size = heap_push(keys, items, 0, first_key, start)
    while size > 0:
        _, cell, size = heap_pop(keys, items, size)
        if closed[cell]:
            continue
        if cell == goal:
            return g, parent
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
                    keys, items = heap_grown(keys, items)
                estimate = _octile(next_row, next_col, goal_row, goal_col) if informed else 0.0
                size = heap_push(keys, items, size, candidate + estimate, neighbour)
    return g, parent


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
    grid = _checked_grid(occupied, "grid_astar")
    start, goal = (_cell_index(grid, cell, label, "grid_astar")
                   for label, cell in (("start_cell", start_cell), ("goal_cell", goal_cell)))
    width = grid.shape[1]
    g, parent = _search(grid, start, goal, bool(corner_cutting), _MOVES)
    length = g[goal]
    if not math.isfinite(length):
        return math.inf, np.zeros((0, 2), dtype=np.int64)
    chain = [goal]
    while chain[-1] != start:
        chain.append(int(parent[chain[-1]]))
    chain.reverse()
    flat = np.array(chain, dtype=np.int64)
    return float(length), np.stack([flat // width, flat % width], axis=1)


def grid_distances(occupied: np.ndarray, source_cell: tuple[int, int], corner_cutting: bool = False) -> np.ndarray:
    """Exact 8-connected path length (cells) from ``source_cell`` to every cell; ``inf`` where unreachable or
    blocked. On a symmetric grid this is also the cost-to-go to ``source_cell``: an admissible and consistent
    heuristic for any planner whose moves are no shorter than the grid's (lattice planners)."""
    grid = _checked_grid(occupied, "grid_distances")
    source = _cell_index(grid, source_cell, "source_cell", "grid_distances")
    g, _ = _search(grid, source, -1, bool(corner_cutting), _MOVES)
    return g.reshape(grid.shape)


def _checked_grid(occupied: np.ndarray, who: str) -> np.ndarray:
    grid = np.ascontiguousarray(np.asarray(occupied, dtype=bool))
    if grid.ndim != 2 or grid.size == 0:
        raise ValueError(f"{who}: occupied must be a non-empty 2-D array, got shape {grid.shape}")
    return grid


def _cell_index(grid: np.ndarray, cell: tuple[int, int], label: str, who: str) -> int:
    height, width = grid.shape
    row, col = (int(v) for v in cell)
    if not (0 <= row < height and 0 <= col < width):
        raise ValueError(f"{who}: {label} {(row, col)} is outside the {height} x {width} grid")
    if grid[row, col]:
        raise ValueError(f"{who}: {label} {(row, col)} is an occupied cell")
    return row * width + col
