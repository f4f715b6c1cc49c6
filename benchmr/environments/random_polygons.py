"""Random polygon worlds ("asteroid fields"): random convex obstacles on a jittered lattice or scattered uniformly.

Each obstacle is Bench-MR's ``PolygonMazeGenerator.create_convex``: ``num_points`` points drawn from N(0, 1)²,
scaled by (``std_width``, ``std_height``), each coordinate pushed away from 0 by (``min_width``,
``min_height``) with its sign, and their convex hull, centred on a lattice site plus N(0, ``jitter``²) noise
(Bench-MR's notebook: sites every 15 m over [0, 100)², jitter 5 m) or on a uniform random point of the bounds.
Every candidate is kept with probability ``density``; all random draws are made whatever that outcome, so a
lower density removes obstacles from the same field rather than drawing a new one.

The start and goal are kept free: every obstacle closer than ``keep_free_radius`` (m) to the start's or the
goal's position is removed. Any robot whose circumscribed radius (the largest distance from its body origin
to its footprint) is at most ``keep_free_radius`` is therefore free at both, whatever its heading, if its
footprint lies in the bounds there; the default 3 m covers the car (2.30 m) and the warehouse robot (2.32 m).
Units: metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely
from scipy.spatial import ConvexHull

from benchmr.environments.base import parse_bounds
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.geometry import parse_pose

PLACEMENTS = ("lattice", "uniform")


def create_convex(
    rng: np.random.Generator,
    num_points: int = 10,
    min_width: float = 0.5,
    min_height: float = 0.5,
    std_width: float = 2.0,
    std_height: float = 2.0,
) -> np.ndarray:
    """Bench-MR's random convex polygon about the origin: the counter-clockwise hull vertices, ``(K, 2)`` in m."""
    points = rng.standard_normal((num_points, 2))
    points *= np.array([std_width, std_height])
    points += np.sign(points) * np.array([min_width, min_height])
    hull = ConvexHull(points)
    return points[hull.vertices]


def _positive(value: object, key: str, name: str, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"env {name!r}: {key} must be a finite number, got {value!r}")
    if value < 0 or (value == 0 and not allow_zero):
        relation = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"env {name!r}: {key} must be {relation}, got {value!r}")
    return float(value)


def _count(value: object, key: str, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise ValueError(f"env {name!r}: {key} must be an integer >= {minimum}, got {value!r}")
    return int(value)


class RandomPolygonWorld(PolygonEnvironment):
    """A seeded field of random convex obstacles with free start and goal.

    Args:
        seed: the generator's seed (a non-negative integer; ``${seed}`` in the YAML).
        bounds: ``[x_min, y_min, x_max, y_max]`` (m).
        placement: ``"lattice"`` (sites every ``spacing`` m from the lower-left corner, jittered) or
            ``"uniform"`` (``count`` centres drawn uniformly in the bounds).
        spacing: lattice step (m).
        jitter: standard deviation (m) of each lattice site's offset, in x and in y.
        count: number of candidate obstacles for the uniform placement.
        density: probability (0-1] that each candidate obstacle is kept.
        num_points, min_width, min_height, std_width, std_height: shape of each obstacle (see
            :func:`create_convex`; m).
        start, goal: ``[x, y, yaw]`` (m, m, rad).
        keep_free_radius: obstacles closer than this (m) to the start or goal position are removed.
        resolution, index_cell_size: as :class:`~benchmr.environments.polygon.PolygonEnvironment`.
        name: the public name.
    """

    def __init__(
        self,
        seed: int,
        bounds: Sequence[float] = (0.0, 0.0, 100.0, 100.0),
        placement: str = "lattice",
        spacing: float = 15.0,
        jitter: float = 5.0,
        count: int = 40,
        density: float = 1.0,
        num_points: int = 10,
        min_width: float = 0.5,
        min_height: float = 0.5,
        std_width: float = 2.0,
        std_height: float = 2.0,
        start: Sequence[float] = (10.0, 10.0, math.pi / 4),
        goal: Sequence[float] = (90.0, 82.0, math.pi / 4),
        keep_free_radius: float = 3.0,
        resolution: float = 0.2,
        index_cell_size: float | None = None,
        name: str = "random_polygons",
    ) -> None:
        seed = _count(seed, "seed", name, 0)
        box = parse_bounds(bounds, f"env {name!r}: bounds")
        assert box is not None
        if placement not in PLACEMENTS:
            raise ValueError(f"env {name!r}: placement must be one of {', '.join(PLACEMENTS)}, got {placement!r}")
        spacing = _positive(spacing, "spacing", name)
        jitter = _positive(jitter, "jitter", name, allow_zero=True)
        count = _count(count, "count", name, 0)
        density = _positive(density, "density", name, allow_zero=True)
        if density > 1:
            raise ValueError(f"env {name!r}: density must be in [0, 1], got {density!r}")
        num_points = _count(num_points, "num_points", name, 3)
        shape = {
            "min_width": _positive(min_width, "min_width", name, allow_zero=True),
            "min_height": _positive(min_height, "min_height", name, allow_zero=True),
            "std_width": _positive(std_width, "std_width", name),
            "std_height": _positive(std_height, "std_height", name),
        }
        keep_free_radius = _positive(keep_free_radius, "keep_free_radius", name, allow_zero=True)
        start_pose, goal_pose = parse_pose(start, f"env {name!r}: start"), parse_pose(goal, f"env {name!r}: goal")
        assert start_pose is not None and goal_pose is not None

        rng = np.random.default_rng(seed)
        if placement == "lattice":
            xs = np.arange(box.x_min, box.x_max, spacing)
            ys = np.arange(box.y_min, box.y_max, spacing)
            sites = np.array([(x, y) for y in ys for x in xs], dtype=float).reshape(-1, 2)
        else:
            sites = np.column_stack(
                [rng.uniform(box.x_min, box.x_max, count), rng.uniform(box.y_min, box.y_max, count)]
            )
        kept_free = [shapely.Point(start_pose.x, start_pose.y), shapely.Point(goal_pose.x, goal_pose.y)]
        obstacles = []
        self.removed_near_start_goal = 0
        for site in sites:
            offset = rng.normal(0.0, jitter, 2) if placement == "lattice" else np.zeros(2)
            polygon = create_convex(rng, num_points, **shape) + site + offset
            if rng.random() >= density:
                continue
            outline = shapely.Polygon(polygon)
            if any(outline.distance(point) < keep_free_radius for point in kept_free):
                self.removed_near_start_goal += 1
                continue
            obstacles.append(polygon)

        super().__init__(
            obstacles,
            bounds=box,
            start=start_pose,
            goal=goal_pose,
            resolution=resolution,
            index_cell_size=index_cell_size,
            name=name,
        )
        self._parameters: dict[str, Any] = {
            "seed": seed,
            "placement": placement,
            "spacing": spacing,
            "jitter": jitter,
            "count": count,
            "density": density,
            "num_points": num_points,
            **shape,
            "keep_free_radius": keep_free_radius,
        }

    @property
    def parameters(self) -> dict[str, Any]:
        return {**self._parameters, "removed_near_start_goal": self.removed_near_start_goal, **super().parameters}
