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

The collision checkers and their numba kernels live in :mod:`benchmr.collision.grid`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from benchmr.collision.base import CollisionChecker
from benchmr.collision.grid import GridFootprintChecker, GridPointChecker
from benchmr.environments.base import Bounds, Environment
from benchmr.environments.distance import distance_field
from benchmr.geometry import Pose, parse_pose

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from benchmr.robots import Robot

__all__ = ["GridEnvironment", "GridFootprintChecker", "GridPointChecker", "validate_grid_size", "validate_seed"]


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

        The motion check's margin is half of it plus the re-check's (:func:`benchmr.collision.base.
        motion_check_margin`): 0.1 cell here, 0.3 cell at half a cell, so the spacing keeps narrow passages open.
        (Before the margin, at half a cell only 35 % of RRT's and RRT*'s paths on 50 × 50 random outdoor grids
        survived the dense re-check, 95 % at a tenth of a cell.)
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
        field = distance_field(self.occupied)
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
        """The exact test of ``robot`` here; the last robot's checker is kept (choosing the start and goal and
        the scenario then share one: building one packs the whole distance field)."""
        last = getattr(self, "_last_checker", None)
        if last is not None and last[0] is robot:
            return last[1]
        checker: CollisionChecker
        checker = GridPointChecker(self) if robot.footprint is None else GridFootprintChecker(self, robot.footprint)
        self._last_checker = (robot, checker)
        return checker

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
