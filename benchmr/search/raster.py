"""Conservative occupancy rasters of any environment, for search on a grid of its own resolution and origin.

A raster cell is a square of edge ``cell`` (m) centred on a grid point ``origin + (i, j)·cell``. It is blocked
when its interior meets an obstacle's interior (an occupied grid cell, an obstacle polygon) or reaches outside
the environment's bounds. A shape that only meets unblocked cells is therefore collision free under the
environment's exact rules; a raster aligned with a grid environment's own cells is exactly its occupancy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from benchmr.environments.base import Environment
from benchmr.environments.grid import GridEnvironment

_EPS = 1e-9


@dataclass(frozen=True, eq=False)
class Raster:
    """``blocked`` ``(ny, nx)`` (row j at y = origin_y + j·cell), ``origin`` the centre (m) of cell (0, 0)."""

    blocked: np.ndarray
    origin_x: float
    origin_y: float
    cell: float

    @property
    def shape(self) -> tuple[int, int]:
        return int(self.blocked.shape[0]), int(self.blocked.shape[1])

    def index(self, x: float, y: float) -> tuple[int, int]:
        """``(column, row)`` of the cell whose centre is nearest to (x, y)."""
        return (round((x - self.origin_x) / self.cell), round((y - self.origin_y) / self.cell))

    def centre(self, column: int, row: int) -> tuple[float, float]:
        return (self.origin_x + column * self.cell, self.origin_y + row * self.cell)


def anchored_raster(environment: Environment, anchor_x: float, anchor_y: float, cell: float) -> Raster:
    """The raster of ``environment`` with a cell centred on (``anchor_x``, ``anchor_y``), covering its bounds."""
    bounds = environment.bounds
    first_x = anchor_x - cell * math.floor((anchor_x - bounds.x_min) / cell + _EPS)
    first_y = anchor_y - cell * math.floor((anchor_y - bounds.y_min) / cell + _EPS)
    nx = math.floor((bounds.x_max - first_x) / cell + _EPS) + 1
    ny = math.floor((bounds.y_max - first_y) / cell + _EPS) + 1
    centres_x = first_x + cell * np.arange(nx)
    centres_y = first_y + cell * np.arange(ny)
    half = cell / 2.0
    outside_x = (centres_x - half < bounds.x_min - _EPS) | (centres_x + half > bounds.x_max + _EPS)
    outside_y = (centres_y - half < bounds.y_min - _EPS) | (centres_y + half > bounds.y_max + _EPS)
    blocked = outside_y[:, None] | outside_x[None, :]
    if isinstance(environment, GridEnvironment):
        blocked |= _grid_blocked(environment, centres_x, centres_y, half)
    else:
        blocked |= _polygon_blocked(environment, centres_x, centres_y, half)
    return Raster(np.ascontiguousarray(blocked), float(first_x), float(first_y), float(cell))


def _cell_ranges(centres: np.ndarray, half: float, size: float, count: int) -> tuple[np.ndarray, np.ndarray]:
    """For boxes ``[c − half, c + half]``: the first and one-past-last grid cell whose interior they meet."""
    low = np.floor((centres - half) / size + _EPS).astype(np.int64)
    high = np.ceil((centres + half) / size - _EPS).astype(np.int64)
    return np.clip(low, 0, count), np.clip(high, 0, count)


def _grid_blocked(grid: GridEnvironment, centres_x: np.ndarray, centres_y: np.ndarray, half: float) -> np.ndarray:
    occupied = np.asarray(grid.occupied, dtype=np.int64)
    summed = np.zeros((occupied.shape[0] + 1, occupied.shape[1] + 1), dtype=np.int64)
    summed[1:, 1:] = occupied.cumsum(axis=0).cumsum(axis=1)
    col_lo, col_hi = _cell_ranges(centres_x, half, grid.cell_size, grid.width_cells)
    row_lo, row_hi = _cell_ranges(centres_y, half, grid.cell_size, grid.height_cells)
    count = (summed[row_hi][:, col_hi] - summed[row_lo][:, col_hi] - summed[row_hi][:, col_lo]
             + summed[row_lo][:, col_lo])
    return count > 0


def _polygon_blocked(environment: Environment, centres_x: np.ndarray, centres_y: np.ndarray,
                     half: float) -> np.ndarray:
    obstacles = [shapely.Polygon(p) for p in getattr(environment, "obstacles", [])]
    blocked = np.zeros((len(centres_y), len(centres_x)), dtype=bool)
    if not obstacles:
        return blocked
    tree = shapely.STRtree(obstacles)
    xs, ys = np.meshgrid(centres_x, centres_y)
    shrink = half - 1e-7
    boxes = shapely.box(xs.ravel() - shrink, ys.ravel() - shrink, xs.ravel() + shrink, ys.ravel() + shrink)
    hits = tree.query(boxes, predicate="intersects")[0]
    blocked.ravel()[np.unique(hits)] = True
    return blocked
