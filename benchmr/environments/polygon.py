"""Polygon worlds: exact collision of points and footprint polygons with simple (possibly non-convex) obstacles.

Conventions (units: metres and radians, y up):

* Obstacles are simple polygons (no self-intersection; convex or not; they may overlap one another), stored
  counter-clockwise. They are used exactly as given: unlike Bench-MR, a non-convex obstacle is not replaced by
  its convex hull.
* A **point** is free iff it lies in the closed bounds box and strictly outside every obstacle.
* A **footprint** (any simple polygon) is free iff all its vertices lie in the closed bounds box and it shares
  no point with any obstacle: no edge of it touches or crosses an obstacle edge, it lies inside no obstacle
  and no obstacle lies inside it. Touching counts as a collision (the sets are closed, as shapely's
  ``intersects``); for random poses that boundary case has probability zero.
* ``clearance`` is the exact Euclidean distance from a point to the nearest obstacle (0 inside one); the
  bounds are not obstacles for it.

The collision index and its numba kernels live in :mod:`benchmr.collision.polygon`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from benchmr.collision.polygon import PolygonCollisionChecker, PolygonIndex
from benchmr.environments.base import Bounds, Environment, parse_bounds
from benchmr.geometry import Pose, parse_pose

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from benchmr.robots import Robot


def _counter_clockwise(points: np.ndarray) -> np.ndarray:
    x, y = points[:, 0], points[:, 1]
    signed_area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    return points if signed_area > 0 else points[::-1].copy()


def validate_obstacles(obstacles: Sequence[Any], where: str) -> list[np.ndarray]:
    """Check and normalise obstacles: each a simple polygon of >= 3 finite ``[x, y]`` vertices (m).

    Returns contiguous counter-clockwise ``(K, 2)`` arrays without a repeated closing vertex. Raises
    ``ValueError`` naming ``where`` and the obstacle's index.
    """
    result = []
    for index, obstacle in enumerate(obstacles):
        try:
            points = np.array(obstacle, dtype=float)
        except (TypeError, ValueError) as error:
            raise ValueError(f"{where}: obstacle {index} is not a list of [x, y] vertices ({error})") from error
        if points.ndim != 2 or points.shape[1] != 2 or len(points) < 3:
            raise ValueError(f"{where}: obstacle {index} must be a list of >= 3 [x, y] vertices, got {points.shape}")
        if not np.all(np.isfinite(points)):
            raise ValueError(f"{where}: obstacle {index} has a vertex that is not finite")
        if np.all(points[-1] == points[0]):
            points = points[:-1]
        polygon = shapely.Polygon(points)
        if not polygon.is_valid or polygon.area <= 0:
            reason = shapely.is_valid_reason(polygon)
            raise ValueError(f"{where}: obstacle {index} is not a simple polygon of positive area ({reason})")
        result.append(np.ascontiguousarray(_counter_clockwise(points)))
    return result


class PolygonEnvironment(Environment):
    """A world of polygonal obstacles (m) inside an axis-aligned bounds box.

    Args:
        obstacles: simple polygons, each a list of ``[x, y]`` vertices (m); non-convex shapes are kept exact.
        bounds: ``[x_min, y_min, x_max, y_max]`` (m); ``None``: the bounding box of all obstacle vertices.
        start, goal: default poses ``[x, y, yaw]`` (m, m, rad).
        resolution: the world's characteristic length (m), 0.2 as Bench-MR's ``unit()`` for polygon mazes;
            it sets the motion-check step (half of it) and the dense re-check step (a tenth).
        index_cell_size: cell size (m) of the collision index; ``None``: chosen from the obstacles' edges
            (about the mean edge length, at least ``resolution``, at most 256² cells).
        name: the public name.
    """

    kind = "polygon"

    def __init__(
        self,
        obstacles: Sequence[Any],
        bounds: Sequence[float] | Bounds | None = None,
        start: Sequence[float] | Pose | None = None,
        goal: Sequence[float] | Pose | None = None,
        resolution: float = 0.2,
        index_cell_size: float | None = None,
        name: str = "polygon",
    ) -> None:
        self.name = name
        self.obstacles = validate_obstacles(obstacles, f"env {name!r}")
        given = parse_bounds(bounds, f"env {name!r}: bounds")
        if given is None:
            if not self.obstacles:
                raise ValueError(f"env {name!r}: without obstacles the bounds must be given")
            vertices = np.vstack(self.obstacles)
            lo, hi = vertices.min(axis=0), vertices.max(axis=0)
            given = Bounds(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
        self._bounds = given
        if not (isinstance(resolution, int | float) and resolution > 0 and math.isfinite(resolution)):
            raise ValueError(f"env {name!r}: resolution must be a positive number of metres, got {resolution!r}")
        self._resolution = float(resolution)
        self.start = parse_pose(start, f"env {name!r}: start")
        self.goal = parse_pose(goal, f"env {name!r}: goal")
        if index_cell_size is not None and not (
            isinstance(index_cell_size, int | float) and index_cell_size > 0 and math.isfinite(index_cell_size)
        ):
            raise ValueError(
                f"env {name!r}: index_cell_size must be a positive number of metres or null, got {index_cell_size!r}"
            )
        self.index_cell_size = float(index_cell_size) if index_cell_size is not None else self._auto_cell_size()

    def _auto_cell_size(self) -> float:
        b = self._bounds
        lengths = [np.hypot(*np.diff(np.vstack([p, p[:1]]), axis=0).T) for p in self.obstacles]
        mean_edge = float(np.concatenate(lengths).mean()) if lengths else max(b.width, b.height)
        floor = max(b.width, b.height) / 256.0
        return max(mean_edge, self._resolution, floor)

    @property
    def bounds(self) -> Bounds:
        return self._bounds

    @property
    def resolution(self) -> float:
        return self._resolution

    @property
    def parameters(self) -> dict[str, Any]:
        """The constructor's scalar parameters, for :meth:`describe` (subclasses add theirs)."""
        return {"resolution": self._resolution, "index_cell_size": self.index_cell_size}

    @cached_property
    def index(self) -> PolygonIndex:
        """The collision index (built on first use)."""
        return PolygonIndex.build(self.obstacles, self._bounds, self.index_cell_size)

    @cached_property
    def _tree(self) -> shapely.STRtree:
        return shapely.STRtree([shapely.Polygon(p) for p in self.obstacles])

    @cached_property
    def obstacle_union(self) -> shapely.Geometry:
        """The union of all obstacles as one shapely geometry."""
        return shapely.union_all([shapely.Polygon(p) for p in self.obstacles])

    def start_goal(self, robot: Robot) -> tuple[Pose, Pose]:
        if self.start is None or self.goal is None:
            raise ValueError(f"env {self.name!r}: no default start and goal poses (give 'start' and 'goal')")
        return self.start, self.goal

    def collision_checker(self, robot: Robot) -> PolygonCollisionChecker:
        return PolygonCollisionChecker(self.index, robot.footprint)

    def clearance(self, xy: np.ndarray) -> np.ndarray:
        """Exact distance (m) from each ``(N, 2)`` point to the nearest obstacle, 0 inside; ``inf`` if none."""
        points = np.asarray(xy, dtype=float)
        if points.ndim == 1 and points.shape == (2,):
            points = points[None, :]
        if points.ndim != 2 or points.shape[1] != 2:
            raise ValueError(f"clearance: expected an (N, 2) array of points, got shape {points.shape}")
        result = np.full(len(points), np.inf)
        if not self.obstacles or len(points) == 0:
            return result
        finite = np.all(np.isfinite(points), axis=1)
        result[~finite] = np.nan
        indices, distances = self._tree.query_nearest(shapely.points(points[finite]), return_distance=True)
        selected = np.flatnonzero(finite)
        result[selected[indices[0]]] = distances
        return result

    def draw(self, ax: Axes) -> None:
        from matplotlib.collections import PolyCollection
        from matplotlib.patches import Rectangle

        b = self._bounds
        ax.add_patch(Rectangle((b.x_min, b.y_min), b.width, b.height, fill=False, edgecolor="0.6", lw=0.8))
        ax.add_collection(PolyCollection(self.obstacles, facecolors="0.75", edgecolors="0.3", linewidths=0.6))
        ax.set_xlim(b.x_min, b.x_max)
        ax.set_ylim(b.y_min, b.y_max)
        ax.set_aspect("equal")

    def obstacle_fraction(self) -> float:
        """Fraction of the bounds box covered by obstacles."""
        if not self.obstacles:
            return 0.0
        b = self._bounds
        box = shapely.box(b.x_min, b.y_min, b.x_max, b.y_max)
        return float(self.obstacle_union.intersection(box).area / box.area)

    def describe(self) -> dict[str, Any]:
        b = self._bounds
        return {
            "kind": self.kind,
            "name": self.name,
            "bounds_m": [b.x_min, b.y_min, b.x_max, b.y_max],
            "width_m": b.width,
            "height_m": b.height,
            "obstacle_count": len(self.obstacles),
            "vertex_count": int(sum(len(p) for p in self.obstacles)),
            "obstacle_fraction": self.obstacle_fraction(),
            "parameters": dict(self.parameters),
        }
