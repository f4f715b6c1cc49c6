"""Occupancy grids: exact point and footprint collision, and the Euclidean distance field.

Conventions (units: metres and radians):

* ``occupied`` is a boolean array of shape ``(H, W)`` (rows, columns). Row 0 lies at y = 0 (y up);
  cell ``(row j, column i)`` is the square ``[i·cs, (i+1)·cs) × [j·cs, (j+1)·cs)`` with ``cs`` the cell
  size. The map covers ``[0, W·cs] × [0, H·cs]``.
* A **point** is free iff it lies inside the map (``0 ≤ x < W·cs``, ``0 ≤ y < H·cs``) and its cell is free.
* A **footprint** (any simple polygon, convex or not) is free iff every vertex lies inside the closed map
  box and the polygon's interior meets the interior of no occupied cell. Contact of zero area (an edge or a
  corner lying on a cell's boundary) counts as **free**, up to floating-point rounding.
* The **distance field** is the exact Euclidean distance transform: for each cell, the distance (m) from its
  centre to the centre of the nearest occupied cell, 0 in occupied cells. The outside of the map is treated
  as free for it (the map edge is not an obstacle; a border must be occupied cells). Without any occupied
  cell it is ``inf`` everywhere.

The vectorised tests (``are_free``) and the footprint's exact single-pose test are numba kernels over one
packed float64 array (see :func:`_pack_model`); single-pose tests first try a per-cell byte table in plain
Python (a point's occupancy; a footprint's exact quick accept and reject), which is cheaper than a numba call.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numba import njit
from scipy.ndimage import distance_transform_edt
from shapely.geometry import Point, Polygon

from benchmr.environments.base import Bounds, CollisionChecker, Environment
from benchmr.geometry import Pose, as_path, parse_pose

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from benchmr.robots import Robot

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


def validate_seed(seed: int, name: str) -> int:
    """Check a generator seed (a non-negative integer); raise ``ValueError`` naming env ``name`` otherwise."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"env {name!r}: seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def validate_grid_size(width: int, height: int, border: bool, name: str) -> tuple[int, int]:
    """Check a generator's grid size (cells); with a border each side needs at least 3 cells."""
    for key, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
            raise ValueError(f"env {name!r}: {key} must be a positive integer (cells), got {value!r}")
        if border and value < 3:
            raise ValueError(f"env {name!r}: {key} must be >= 3 cells with a border, got {value}")
    return int(width), int(height)


class GridEnvironment(Environment):
    """An occupancy grid with exact collision tests and a Euclidean distance field.

    Args:
        occupied: ``(H, W)`` boolean array, True for an obstacle; row 0 at y = 0.
        cell_size: edge length of a square cell (m).
        start, goal: default ``[x, y, yaw]`` poses (m, m, rad), or ``None``.
        name: the environment's public name.
        parameters: plain-data parameters recorded by :meth:`describe`.
    """

    kind = "grid"

    def __init__(
        self,
        occupied: np.ndarray,
        cell_size: float = 1.0,
        start: Sequence[float] | None = None,
        goal: Sequence[float] | None = None,
        name: str = "grid",
        parameters: dict[str, Any] | None = None,
    ) -> None:
        grid = np.asarray(occupied)
        if grid.ndim != 2:
            raise ValueError(f"env {name!r}: occupied must be a 2-D (rows, columns) array, got shape {grid.shape}")
        if grid.size == 0:
            raise ValueError(f"env {name!r}: occupied must not be empty, got shape {grid.shape}")
        if grid.dtype != np.bool_:
            if not np.issubdtype(grid.dtype, np.number):
                raise ValueError(f"env {name!r}: occupied must be a boolean array, got dtype {grid.dtype}")
            grid = grid != 0
        if isinstance(cell_size, bool) or not isinstance(cell_size, int | float | np.integer | np.floating):
            raise ValueError(f"env {name!r}: cell_size must be a finite number > 0 (m), got {cell_size!r}")
        cell_size = float(cell_size)
        if not (math.isfinite(cell_size) and cell_size > 0):
            raise ValueError(f"env {name!r}: cell_size must be a finite number > 0 (m), got {cell_size}")
        self.occupied: np.ndarray = np.ascontiguousarray(grid, dtype=bool).copy()
        self.occupied.setflags(write=False)
        self.cell_size = cell_size
        self.name = name
        self.parameters = dict(parameters or {})
        self._start = parse_pose(start, "env.start")
        self._goal = parse_pose(goal, "env.goal")

    # -- geometry ---------------------------------------------------------------------------------------
    @property
    def width_cells(self) -> int:
        return int(self.occupied.shape[1])

    @property
    def height_cells(self) -> int:
        return int(self.occupied.shape[0])

    @property
    def bounds(self) -> Bounds:
        return Bounds(0.0, 0.0, self.width_cells * self.cell_size, self.height_cells * self.cell_size)

    @property
    def resolution(self) -> float:
        return self.cell_size

    @property
    def motion_check_step(self) -> float:
        """Default spacing (m) of the planners' motion checks on grids: a tenth of a cell.

        At half a cell, a motion passing a single occupied cell can clip its corner between two checks: on
        50 × 50 random outdoor grids (point robot, Reeds-Shepp, 20 seeds) only 35 % of RRT's and RRT*'s paths
        survived the dense re-check; at a tenth of a cell 95 % did (``motion_check_step=0.5`` to compare).
        """
        return 0.1 * self.cell_size

    def cell_centre(self, column: int, row: int) -> tuple[float, float]:
        """The centre (m) of the cell at ``(column, row)``."""
        return ((column + 0.5) * self.cell_size, (row + 0.5) * self.cell_size)

    # -- start and goal ---------------------------------------------------------------------------------
    def start_goal(self, robot: Robot) -> tuple[Pose, Pose]:
        """The given start and goal; generators override this with their own defaults."""
        if self._start is None or self._goal is None:
            raise ValueError(
                f"env {self.name!r}: env.start and env.goal must be given as [x, y, yaw] (m, m, rad); "
                f"got start={self._start}, goal={self._goal}"
            )
        return self._start, self._goal

    # -- distances --------------------------------------------------------------------------------------
    @cached_property
    def distance_field_cells(self) -> np.ndarray:
        """``(H, W)`` distance (cells) from each cell centre to the nearest occupied cell centre; read-only."""
        if not self.occupied.any():
            field = np.full(self.occupied.shape, np.inf)
        else:
            field = distance_transform_edt(~self.occupied)
        field = np.ascontiguousarray(field, dtype=float)
        field.setflags(write=False)
        return field

    @cached_property
    def distance_field(self) -> np.ndarray:
        """``(H, W)`` distance (m) from each cell centre to the nearest occupied cell centre; read-only."""
        field = self.distance_field_cells * self.cell_size
        field.setflags(write=False)
        return field

    def clearance(self, xy: np.ndarray) -> np.ndarray:
        """Bilinear interpolation (m) of the distance field, sampled at cell centres, at ``(N, 2)`` points.

        Points beyond the outermost cell centres take the value of the nearest border cells (clamped).
        Inside an obstacle near a free cell the interpolated value is positive, as in Bench-MR.
        """
        points = np.asarray(xy, dtype=float)
        if points.ndim == 1 and points.shape == (2,):
            points = points[None, :]
        if points.ndim != 2 or points.shape[1] != 2:
            raise ValueError(f"clearance: expected an (N, 2) array of x, y (m), got shape {points.shape}")
        field = self.distance_field
        if not self.occupied.any():
            return np.full(len(points), np.inf)
        height, width = field.shape
        u = np.clip(points[:, 0] / self.cell_size - 0.5, 0.0, width - 1.0)
        v = np.clip(points[:, 1] / self.cell_size - 0.5, 0.0, height - 1.0)
        i0 = np.minimum(np.floor(u).astype(np.intp), max(width - 2, 0))
        j0 = np.minimum(np.floor(v).astype(np.intp), max(height - 2, 0))
        i1 = np.minimum(i0 + 1, width - 1)
        j1 = np.minimum(j0 + 1, height - 1)
        fu = u - i0
        fv = v - j0
        bottom = field[j0, i0] * (1.0 - fu) + field[j0, i1] * fu
        top = field[j1, i0] * (1.0 - fu) + field[j1, i1] * fu
        return bottom * (1.0 - fv) + top * fv

    # -- collision --------------------------------------------------------------------------------------
    def collision_checker(self, robot: Robot) -> CollisionChecker:
        if robot.footprint is None:
            return GridPointChecker(self)
        return GridFootprintChecker(self, robot.footprint)

    # -- output -----------------------------------------------------------------------------------------
    def occupancy_image(self) -> tuple[np.ndarray, Bounds]:
        return self.occupied, self.bounds

    def draw(self, ax: Axes) -> None:
        """Draw the grid (obstacles dark) in world coordinates (m)."""
        b = self.bounds
        ax.imshow(
            self.occupied.astype(np.uint8),
            origin="lower",
            extent=(b.x_min, b.x_max, b.y_min, b.y_max),
            cmap="Greys",
            vmin=0,
            vmax=1,
            interpolation="nearest",
        )
        ax.set_xlim(b.x_min, b.x_max)
        ax.set_ylim(b.y_min, b.y_max)
        ax.set_aspect("equal")

    def describe(self) -> dict[str, Any]:
        b = self.bounds
        return {
            "kind": self.kind,
            "name": self.name,
            "width_cells": self.width_cells,
            "height_cells": self.height_cells,
            "cell_size_m": self.cell_size,
            "width_m": b.width,
            "height_m": b.height,
            "obstacle_fraction": float(self.occupied.mean()),
            "parameters": dict(self.parameters),
        }


# ---------------------------------------------------------------------------------------------------------
# Collision checkers
# ---------------------------------------------------------------------------------------------------------


def _pack_model(grid: GridEnvironment, footprint: np.ndarray | None) -> np.ndarray:
    """Pack a grid's cell distances and an optional body-frame footprint (m) into one float64 array."""
    cells = grid.distance_field_cells.ravel()
    if footprint is None:
        vertices = np.zeros((0, 2))
        radius = 0.0
        origin_inside = False
    else:
        vertices = np.asarray(footprint, dtype=float) / grid.cell_size
        radius = float(np.max(np.hypot(vertices[:, 0], vertices[:, 1])))
        origin_inside = _strictly_inside(vertices, 0.0, 0.0)
    header = np.array(
        [grid.width_cells, grid.height_cells, grid.cell_size, len(vertices), radius, float(origin_inside)]
    )
    return np.ascontiguousarray(np.concatenate([header, vertices.ravel(), cells]), dtype=np.float64)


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

    def __init__(self, grid: GridEnvironment) -> None:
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

    def are_free(self, states: np.ndarray) -> np.ndarray:
        path = np.require(as_path(states), dtype=np.float64, requirements=["C", "W"])
        return _points_free(path, self._model)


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

    def __init__(self, grid: GridEnvironment, footprint: np.ndarray) -> None:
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
        return _footprint_free(x, y, yaw, self._model)

    def are_free(self, states: np.ndarray) -> np.ndarray:
        path = np.require(as_path(states), dtype=np.float64, requirements=["C", "W"])
        return _footprints_free(path, self._model)


# ---------------------------------------------------------------------------------------------------------
# numba kernels (all geometry in cell units inside the footprint kernels)
# ---------------------------------------------------------------------------------------------------------


@njit(cache=True)
def _point_free(x: float, y: float, model: np.ndarray) -> bool:
    """Whether the point (x m, y m) lies in the map on a free cell."""
    width = int(model[_WIDTH])
    height = int(model[_HEIGHT])
    cell_size = model[_CELL_SIZE]
    if not (x >= 0.0 and y >= 0.0 and x < width * cell_size and y < height * cell_size):
        return False
    inverse = 1.0 / cell_size
    i = min(int(x * inverse), width - 1)
    j = min(int(y * inverse), height - 1)
    offset = _HEADER + 2 * int(model[_VERTICES])
    return model[offset + j * width + i] != 0.0


@njit(cache=True)
def _points_free(states: np.ndarray, model: np.ndarray) -> np.ndarray:
    result = np.empty(states.shape[0], dtype=np.bool_)
    for n in range(states.shape[0]):
        result[n] = _point_free(states[n, 0], states[n, 1], model)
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
def _footprint_free(x: float, y: float, yaw: float, model: np.ndarray) -> bool:
    """Whether the footprint at (x m, y m, yaw rad) is inside the map and meets no occupied cell's interior.

    Exact for any simple polygon: its interior meets an open cell square iff one of its edges meets the open
    square, or the square's centre lies inside it.
    """
    width = int(model[_WIDTH])
    height = int(model[_HEIGHT])
    count = int(model[_VERTICES])
    cells = _HEADER + 2 * count
    inv = 1.0 / model[_CELL_SIZE]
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
        if not (u >= 0.0 and v >= 0.0 and u <= width and v <= height):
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
            if d - offset - _HALF_DIAGONAL >= model[_RADIUS]:
                return True
    i_low = max(math.floor(u_min), 0)
    i_high = min(math.ceil(u_max) - 1, width - 1)
    j_low = max(math.floor(v_min), 0)
    j_high = min(math.ceil(v_max) - 1, height - 1)
    for j in range(j_low, j_high + 1):
        for i in range(i_low, i_high + 1):
            if model[cells + j * width + i] != 0.0:
                continue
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
                if (av > cy) != (bv > cy) and cx < au + (cy - av) * (bu - au) / (bv - av):
                    inside = not inside
                au = bu
                av = bv
            if inside:
                return False
    return True


@njit(cache=True)
def _footprints_free(states: np.ndarray, model: np.ndarray) -> np.ndarray:
    result = np.empty(states.shape[0], dtype=np.bool_)
    for n in range(states.shape[0]):
        result[n] = _footprint_free(states[n, 0], states[n, 1], states[n, 2], model)
    return result
