"""Exact collision kernels of occupancy grids: a point robot and any simple footprint polygon.

The rules are those of :class:`benchmr.environments.grid.GridEnvironment` (see its module for the conventions);
this module reads a grid through the :class:`OccupancyGrid` protocol and imports nothing of the environments. With
a margin m > 0 (see :mod:`benchmr.collision.base`) a pose is free iff the footprint (or the point) lies at least m
inside the map box and at a distance of at least m from every occupied cell's closed square (exact).
The vectorised tests (``are_free``) and the footprint's exact single-pose test are numba kernels over one packed
float64 array (see :func:`_pack_model`); single-pose tests from Python first try a per-cell byte table in plain
Python (a point's occupancy; a footprint's exact quick accept and reject), which is cheaper than a numba call.
:meth:`~benchmr.collision.base.CollisionChecker.kernel` hands the numba kernels to compiled callers.
"""

from __future__ import annotations

import functools
import math
from typing import Protocol

import numpy as np
from numba import njit
from shapely.geometry import Point, Polygon

from benchmr.collision.base import CollisionChecker, CollisionKernel, checked_margin
from benchmr.collision.distance import point_box_distance, segment_box_distance
from benchmr.geometry import as_path


class OccupancyGrid(Protocol):
    """What the grid checkers read of a grid (conventions of :mod:`benchmr.environments.grid`)."""

    @property
    def occupied(self) -> np.ndarray:
        """``(H, W)`` bool, True for an obstacle; row 0 at y = 0."""

    @property
    def cell_size(self) -> float:
        """Edge of a square cell (m)."""

    @property
    def width_cells(self) -> int: ...

    @property
    def height_cells(self) -> int: ...

    @property
    def distance_field_cells(self) -> np.ndarray:
        """``(H, W)`` distance (cells) from each cell centre to the nearest occupied cell centre."""

# Layout of the packed collision model (one contiguous float64 array), offsets into it:
_WIDTH = 0  # W, cells
_HEIGHT = 1  # H, cells
_CELL_SIZE = 2  # cs, metres
_VERTICES = 3  # K, number of footprint vertices (0 for a point)
_RADIUS = 4  # circumscribed radius of the footprint about the body origin, in cells
_ORIGIN_INSIDE = 5  # 1.0 if the body origin lies strictly inside the footprint
_HEADER = 6
# then 2K footprint coordinates in cells (x0, y0, x1, y1, ...), then W·H cell distances (cells, row-major,
# index j·W + i; 0 exactly for occupied cells, >= 1 for free ones).

_HALF_DIAGONAL = math.sqrt(0.5)  # half the diagonal of a cell, in cells


# ---------------------------------------------------------------------------------------------------------
# Collision checkers
# ---------------------------------------------------------------------------------------------------------


def _pack_model(grid: OccupancyGrid, footprint: np.ndarray | None) -> np.ndarray:
    """Pack a grid's cell distances and an optional body-frame footprint (m) into one float64 array."""
    cells = grid.distance_field_cells.ravel()
    if footprint is None:
        vertices = np.zeros((0, 2))
        radius = 0.0
        origin_inside = False
    else:
        footprint = np.ascontiguousarray(footprint, dtype=float)
        vertices, radius, origin_inside = _footprint_in_cells(footprint.tobytes(), len(footprint), grid.cell_size)
    header = np.array(
        [grid.width_cells, grid.height_cells, grid.cell_size, len(vertices), radius, float(origin_inside)]
    )
    return np.ascontiguousarray(np.concatenate([header, vertices.ravel(), cells]), dtype=np.float64)


@functools.lru_cache(maxsize=16)
def _footprint_in_cells(footprint: bytes, count: int, cell_size: float) -> tuple[np.ndarray, float, bool]:
    """A footprint (the bytes of its ``(count, 2)`` float64 vertices, m) in cells: the vertices, the circumscribed
    radius about the body origin and whether the origin lies strictly inside (the same for every map of a run's
    robot and cell size, so computed once)."""
    vertices = np.frombuffer(footprint, dtype=float).reshape(count, 2) / cell_size
    vertices.setflags(write=False)
    return vertices, float(np.max(np.hypot(vertices[:, 0], vertices[:, 1]))), _strictly_inside(vertices, 0.0, 0.0)


def _strictly_inside(vertices: np.ndarray, x: float, y: float) -> bool:
    """Whether (x, y) lies strictly inside the polygon (not on or near its boundary)."""
    polygon = Polygon(vertices)
    return bool(polygon.contains(Point(x, y)) and polygon.exterior.distance(Point(x, y)) > 1e-9)


def _cell_table(values: np.ndarray) -> bytes:
    """One byte per cell, row-major with stride W + 1; the last row and column are repeated once more.

    The repetition makes an index that rounding pushed to W (or H), for a coordinate just below the map's far
    edge, read the edge cell, so the lookup needs no clamping.
    """
    padded = np.pad(np.asarray(values, dtype=np.uint8), ((0, 1), (0, 1)), mode="edge")
    return padded.tobytes()


class GridPointChecker(CollisionChecker):
    """Exact test of a point robot on a :class:`GridEnvironment`: free iff inside the map on a free cell.

    The single-pose test is a byte lookup in plain Python: numba's call overhead (~0.25 µs) is larger than the
    whole test. :meth:`are_free` is a numba loop with the same arithmetic, so both agree bit for bit.
    """

    def __init__(self, grid: OccupancyGrid) -> None:
        super().__init__()
        self.grid = grid
        self._model = _pack_model(grid, None)
        self._blocked = _cell_table(grid.occupied)
        self._stride = grid.width_cells + 1
        self._inverse_cell = 1.0 / grid.cell_size
        self._x_max = grid.width_cells * grid.cell_size
        self._y_max = grid.height_cells * grid.cell_size

    def _is_free(self, x: float, y: float, yaw: float) -> bool:
        if 0.0 <= x < self._x_max and 0.0 <= y < self._y_max:
            inverse = self._inverse_cell
            return not self._blocked[int(y * inverse) * self._stride + int(x * inverse)]
        return False

    def are_free(self, states: np.ndarray, margin: float = 0.0) -> np.ndarray:
        path = np.require(as_path(states), dtype=np.float64, requirements=["C", "W"])
        return _points_free(path, self._model, checked_margin(margin))

    def kernel(self, margin: float = 0.0) -> CollisionKernel:
        return CollisionKernel(_point_pose_free, _points_free, (self._model, checked_margin(margin)))


#: codes of the footprint checker's per-cell table
_UNDECIDED, _SAFE, _BLOCKED = 0, 1, 2


class GridFootprintChecker(CollisionChecker):
    """Exact test of a polygon footprint on a :class:`GridEnvironment`.

    The footprint (body frame, m; any simple polygon) is rotated by yaw and translated to (x, y). It is free iff
    all its vertices lie in the closed map box and its interior meets no occupied cell's interior; contact of
    zero area counts as free.

    A single-pose test first looks up the cell of (x, y) in a table: *safe* cells, where the distance field
    guarantees that the circumscribed disk of any pose in the cell stays inside the map and off every occupied
    cell, answer free; occupied cells answer in collision when the body origin lies strictly inside the
    footprint. Both answers are exact; every other pose goes to the numba kernel.
    """

    def __init__(self, grid: OccupancyGrid, footprint: np.ndarray) -> None:
        super().__init__()
        vertices = np.asarray(footprint, dtype=float)
        if vertices.ndim != 2 or vertices.shape[1] != 2 or len(vertices) < 3:
            raise ValueError(f"footprint: expected a (K >= 3, 2) array of vertices (m), got shape {vertices.shape}")
        if not np.all(np.isfinite(vertices)):
            raise ValueError("footprint: vertices must be finite numbers (m)")
        self.grid = grid
        self.footprint = vertices
        self._model = _pack_model(grid, vertices)
        radius = self._model[_RADIUS]  # cells
        height, width = grid.occupied.shape
        columns = np.arange(width)[None, :]
        rows = np.arange(height)[:, None]
        # any point p of a cell is within the half-diagonal of its centre, and any point of an occupied cell
        # within the half-diagonal of that cell's centre: the disk of radius R about p misses every occupied cell
        # if d - 2·half_diagonal >= R; the cell's whole square keeps the disk inside the map
        safe = (
            (grid.distance_field_cells - 2.0 * _HALF_DIAGONAL >= radius)
            & (columns >= radius)
            & (columns + 1 <= width - radius)
            & (rows >= radius)
            & (rows + 1 <= height - radius)
        )
        codes = np.full((height, width), _UNDECIDED, dtype=np.uint8)
        codes[safe] = _SAFE
        if self._model[_ORIGIN_INSIDE]:
            codes[grid.occupied] = _BLOCKED
        self._codes = _cell_table(codes)
        self._stride = width + 1
        self._inverse_cell = 1.0 / grid.cell_size
        self._x_max = width * grid.cell_size
        self._y_max = height * grid.cell_size

    def _is_free(self, x: float, y: float, yaw: float) -> bool:
        if 0.0 <= x < self._x_max and 0.0 <= y < self._y_max:
            inverse = self._inverse_cell
            code = self._codes[int(y * inverse) * self._stride + int(x * inverse)]
            if code == _SAFE:
                return math.isfinite(yaw)
            if code == _BLOCKED:
                return False
        return _footprint_free(x, y, yaw, self._model, 0.0)

    def are_free(self, states: np.ndarray, margin: float = 0.0) -> np.ndarray:
        path = np.require(as_path(states), dtype=np.float64, requirements=["C", "W"])
        return _footprints_free(path, self._model, checked_margin(margin))

    def kernel(self, margin: float = 0.0) -> CollisionKernel:
        return CollisionKernel(_footprint_free, _footprints_free, (self._model, checked_margin(margin)))


# ---------------------------------------------------------------------------------------------------------
# numba kernels (all geometry in cell units inside the footprint kernels)
# ---------------------------------------------------------------------------------------------------------


@njit(cache=True)
def _point_free(x: float, y: float, model: np.ndarray, margin: float) -> bool:
    """Whether the point (x m, y m) lies in the map on a free cell; with ``margin`` (m) > 0, whether the disc of
    that radius about it lies in the map box and at least ``margin`` from every occupied cell's square."""
    width = int(model[_WIDTH])
    height = int(model[_HEIGHT])
    cell_size = model[_CELL_SIZE]
    if not (x >= 0.0 and y >= 0.0 and x < width * cell_size and y < height * cell_size):
        return False
    inverse = 1.0 / cell_size
    i = min(int(x * inverse), width - 1)
    j = min(int(y * inverse), height - 1)
    offset = _HEADER + 2 * int(model[_VERTICES])
    d = model[offset + j * width + i]
    if d == 0.0:
        return False
    if margin == 0.0:
        return True
    m = margin * inverse  # cells
    px = x * inverse
    py = y * inverse
    if not (px >= m and py >= m and px <= width - m and py <= height - m):
        return False
    # any point of an occupied square is within the half-diagonal of its centre
    if d - math.hypot(px - (i + 0.5), py - (j + 0.5)) - _HALF_DIAGONAL >= m:
        return True
    for jj in range(max(math.floor(py - m), 0), min(math.ceil(py + m) - 1, height - 1) + 1):
        for ii in range(max(math.floor(px - m), 0), min(math.ceil(px + m) - 1, width - 1) + 1):
            if model[offset + jj * width + ii] == 0.0 and point_box_distance(px, py, ii, jj, ii + 1.0, jj + 1.0) < m:
                return False
    return True


@njit(cache=True)
def _point_pose_free(x: float, y: float, yaw: float, model: np.ndarray, margin: float) -> bool:
    """:func:`_point_free` with the kernel signature (the heading does not matter for a point)."""
    return _point_free(x, y, model, margin)


@njit(cache=True)
def _points_free(states: np.ndarray, model: np.ndarray, margin: float) -> np.ndarray:
    result = np.empty(states.shape[0], dtype=np.bool_)
    for n in range(states.shape[0]):
        result[n] = _point_free(states[n, 0], states[n, 1], model, margin)
    return result


@njit(cache=True)
def _segment_meets_open_box(
    ax: float, ay: float, bx: float, by: float, x0: float, y0: float, x1: float, y1: float
) -> bool:
    """Whether the closed segment a–b meets the open box (x0, x1) × (y0, y1) (Liang–Barsky, strict)."""
    t_low = -np.inf
    t_high = np.inf
    dx = bx - ax
    if dx == 0.0:
        if not (x0 < ax < x1):
            return False
    else:
        t0 = (x0 - ax) / dx
        t1 = (x1 - ax) / dx
        if t0 > t1:
            t0, t1 = t1, t0
        t_low = max(t_low, t0)
        t_high = min(t_high, t1)
    dy = by - ay
    if dy == 0.0:
        if not (y0 < ay < y1):
            return False
    else:
        t0 = (y0 - ay) / dy
        t1 = (y1 - ay) / dy
        if t0 > t1:
            t0, t1 = t1, t0
        t_low = max(t_low, t0)
        t_high = min(t_high, t1)
    return t_low < t_high and t_low < 1.0 and t_high > 0.0


@njit(cache=True)
def _footprint_free(x: float, y: float, yaw: float, model: np.ndarray, margin: float) -> bool:
    """Whether the footprint at (x m, y m, yaw rad) is inside the map and meets no occupied cell's interior; with
    ``margin`` (m) > 0, whether it lies at least ``margin`` inside the map box and from every occupied square.

    Exact for any simple polygon: its interior meets an open cell square iff one of its edges meets the open
    square, or the square's centre lies inside it; its distance to a square is its edges' least distance to it
    when the interiors do not meet.
    """
    width = int(model[_WIDTH])
    height = int(model[_HEIGHT])
    count = int(model[_VERTICES])
    cells = _HEADER + 2 * count
    inv = 1.0 / model[_CELL_SIZE]
    m = margin * inv  # cells
    px = x * inv
    py = y * inv
    c = math.cos(yaw)
    s = math.sin(yaw)
    # vertices inside the closed map box; bounding box of the footprint (cells)
    u_min = np.inf
    u_max = -np.inf
    v_min = np.inf
    v_max = -np.inf
    for k in range(count):
        bx = model[_HEADER + 2 * k]
        by = model[_HEADER + 2 * k + 1]
        u = px + c * bx - s * by
        v = py + s * bx + c * by
        if not (u >= m and v >= m and u <= width - m and v <= height - m):
            return False
        u_min = min(u_min, u)
        u_max = max(u_max, u)
        v_min = min(v_min, v)
        v_max = max(v_max, v)
    # quick accept / reject from the distance field at the pose's own cell
    if px >= 0.0 and py >= 0.0 and px < width and py < height:
        i = int(px)
        j = int(py)
        d = model[cells + j * width + i]
        if d == 0.0:
            if model[_ORIGIN_INSIDE] != 0.0:
                return False
        else:
            offset = math.hypot(px - (i + 0.5), py - (j + 0.5))
            if d - offset - _HALF_DIAGONAL >= model[_RADIUS] + m:
                return True
    i_low = max(math.floor(u_min - m), 0)
    i_high = min(math.ceil(u_max + m) - 1, width - 1)
    j_low = max(math.floor(v_min - m), 0)
    j_high = min(math.ceil(v_max + m) - 1, height - 1)
    for j in range(j_low, j_high + 1):
        for i in range(i_low, i_high + 1):
            if model[cells + j * width + i] != 0.0:
                continue
            if point_box_distance(px, py, i, j, i + 1.0, j + 1.0) > model[_RADIUS] + m:
                continue  # the footprint lies within its circumscribed radius of the pose
            cx = i + 0.5
            cy = j + 0.5
            inside = False
            bx = model[_HEADER + 2 * (count - 1)]
            by = model[_HEADER + 2 * (count - 1) + 1]
            au = px + c * bx - s * by
            av = py + s * bx + c * by
            for k in range(count):
                bx = model[_HEADER + 2 * k]
                by = model[_HEADER + 2 * k + 1]
                bu = px + c * bx - s * by
                bv = py + s * bx + c * by
                if _segment_meets_open_box(au, av, bu, bv, i, j, i + 1.0, j + 1.0):
                    return False
                if (m > 0.0 and min(au, bu) - m < i + 1.0 and max(au, bu) + m > i and min(av, bv) - m < j + 1.0
                        and max(av, bv) + m > j and segment_box_distance(au, av, bu, bv, i, j, i + 1.0, j + 1.0) < m):
                    return False
                if (av > cy) != (bv > cy) and cx < au + (cy - av) * (bu - au) / (bv - av):
                    inside = not inside
                au = bu
                av = bv
            if inside:
                return False
    return True


@njit(cache=True)
def _footprints_free(states: np.ndarray, model: np.ndarray, margin: float) -> np.ndarray:
    result = np.empty(states.shape[0], dtype=np.bool_)
    for n in range(states.shape[0]):
        result[n] = _footprint_free(states[n, 0], states[n, 1], states[n, 2], model, margin)
    return result
