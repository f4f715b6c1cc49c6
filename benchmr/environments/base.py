"""The environment interface: the world a robot plans in, and the collision test derived from it.

Units: metres and radians. The world frame has x to the right and y up.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from benchmr.collision.base import CollisionChecker
from benchmr.geometry import Pose

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from benchmr.robots import Robot


@dataclass(frozen=True)
class Bounds:
    """An axis-aligned box in metres."""

    x_min: float
    y_min: float
    x_max: float
    y_max: float

    @property
    def width(self) -> float:
        return self.x_max - self.x_min

    @property
    def height(self) -> float:
        return self.y_max - self.y_min


def parse_bounds(value: Sequence[float] | Bounds | None, key: str) -> Bounds | None:
    """Parse optional bounds ``[x_min, y_min, x_max, y_max]`` (m); raise ``ValueError`` naming ``key``."""
    if value is None or isinstance(value, Bounds):
        return value
    try:
        numbers = [float(v) for v in value]
    except (TypeError, ValueError) as error:
        raise ValueError(f"{key}: expected [x_min, y_min, x_max, y_max] in metres, got {value!r}") from error
    if len(numbers) != 4 or not all(math.isfinite(v) for v in numbers):
        raise ValueError(f"{key}: expected [x_min, y_min, x_max, y_max] of four finite numbers, got {value!r}")
    if not (numbers[0] < numbers[2] and numbers[1] < numbers[3]):
        raise ValueError(f"{key}: needs x_min < x_max and y_min < y_max, got {value!r}")
    return Bounds(*numbers)


class Environment(ABC):
    """A navigation environment: obstacles, bounds, a distance field and default start/goal poses."""

    #: the kind of world, e.g. ``"grid"`` or ``"polygon"``
    kind: str = "abstract"
    #: a known optimal path length (m) for the default start/goal, e.g. from a Moving AI scenario file
    reference_length: float | None = None
    #: how the world's frame relates to its source file, said when a pose lies outside the bounds (e.g. an SVG's
    #: flipped y); empty when there is nothing to add
    frame_note: str = ""

    @property
    @abstractmethod
    def bounds(self) -> Bounds:
        """The region a robot may occupy (m)."""

    @property
    @abstractmethod
    def resolution(self) -> float:
        """The environment's characteristic length (m): the cell size of a grid."""

    @property
    def motion_check_step(self) -> float:
        """Default spacing (m) of the planners' motion validation: half the resolution (grids use less)."""
        return 0.5 * self.resolution

    @property
    def dense_check_step(self) -> float:
        """Spacing (m) of the dense re-check of every reported path: a tenth of a cell; its margin (the footprint's
        inflation, :func:`benchmr.collision.base.sweep_margin`) is half of it."""
        return 0.1 * self.resolution

    @abstractmethod
    def start_goal(self, robot: Robot) -> tuple[Pose, Pose]:
        """The default start and goal poses of this environment (chosen as Bench-MR does)."""

    @abstractmethod
    def collision_checker(self, robot: Robot) -> CollisionChecker:
        """The exact collision test of ``robot`` in this environment."""

    @abstractmethod
    def clearance(self, xy: np.ndarray) -> np.ndarray:
        """Distance (m) from each point of an ``(N, 2)`` array to the nearest obstacle; 0 inside obstacles."""

    @abstractmethod
    def draw(self, ax: Axes) -> None:
        """Draw the obstacles onto a matplotlib axes, in world coordinates."""

    @abstractmethod
    def describe(self) -> dict[str, Any]:
        """Plain-data summary for the record: kind, size (m and cells), obstacle fraction, parameters."""

    def occupancy_image(self) -> tuple[np.ndarray, Bounds] | None:
        """A boolean occupancy image (row 0 at y_min) and its extent, for grids; ``None`` otherwise."""
        return None
