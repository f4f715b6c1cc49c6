"""The collision-checker interface and its compiled form.

A checker tests robot poses against one environment for one robot (units: metres and radians). Besides its
Python methods it exposes a :class:`CollisionKernel`: numba functions and the arrays they read, so that compiled
code (native planners, the planning core's motion check) tests poses without calling Python.

**Margins: a free verdict over a curve.** A test with ``margin`` m > 0 calls a pose free only when the footprint
inflated by m (every point within m of it; a disc of radius m for a point robot) stays inside the bounds and off
every obstacle (on a grid: the footprint's distance to every occupied cell square is at least m; in a polygon
world: more than m). Along a curve sampled so that no point of the footprint moves more than ``step`` (m) between
consecutive poses (the rotation-aware spacing: arc length + circumscribed radius × heading change), every
intermediate pose lies within ``step / 2`` of a sampled one, so testing *every* sampled pose, the first and last
included, with ``margin >= step / 2`` (:func:`sweep_margin`) guarantees that no point of any intermediate pose
touches an obstacle: a free verdict covers the swept area, not only the samples. The planners' motion check adds
the dense re-check's own margin (:func:`motion_check_margin`), so a curve it accepts keeps at least that margin
everywhere and passes the re-check.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from typing import Any, NamedTuple

import numpy as np


def checked_margin(margin: float) -> float:
    """``margin`` (m) as a float, or ``ValueError`` unless it is a finite length >= 0."""
    value = float(margin)
    if not (value >= 0.0 and math.isfinite(value)):
        raise ValueError(f"collision margin: expected a finite length >= 0 m, got {margin!r}")
    return value


def sweep_margin(step: float) -> float:
    """The margin (m) that makes pose tests at most ``step`` (m, rotation-aware) apart cover the curve between them."""
    return 0.5 * float(step)


def motion_check_margin(step: float, dense_check_step: float) -> float:
    """The planners' margin (m): their own spacing's sweep margin plus the dense re-check's, so that a motion they
    accept (tested ``step`` m apart) keeps ``sweep_margin(dense_check_step)`` everywhere and the re-check passes."""
    return sweep_margin(step) + sweep_margin(dense_check_step)


class CollisionKernel(NamedTuple):
    """A collision test as numba functions over arrays.

    Attributes:
        pose_free: ``@njit (x m, y m, yaw rad, *args) -> bool``, whether the robot at the pose is free.
        poses_free: ``@njit (states f8[:, 3], *args) -> bool[:]``, the batched form.
        args: what both functions read after the pose: the packed map and footprint, then the margin (m) the
            kernel was made for (see :meth:`CollisionChecker.kernel`).
    """

    pose_free: Any
    poses_free: Any
    args: tuple[Any, ...]


class CollisionChecker(ABC):
    """Tests robot poses against one environment for one robot.

    A pose is free when the robot (a point or its footprint polygon placed at the pose) lies inside the
    environment's bounds and touches no obstacle. ``checks`` and ``check_time_s`` count the single-pose
    tests made through :meth:`is_free` (the planners' calls), so a run can report its collision time.
    """

    def __init__(self) -> None:
        self.checks = 0
        self.check_time_s = 0.0

    @abstractmethod
    def _is_free(self, x: float, y: float, yaw: float) -> bool:
        """Whether the robot at (x m, y m, yaw rad) is collision free."""

    @abstractmethod
    def are_free(self, states: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Vectorised test of an ``(N, 3)`` array of poses with the footprint inflated by ``margin`` (m, see the
        module doc); returns an ``(N,)`` bool array. Not counted."""

    def is_free(self, x: float, y: float, yaw: float) -> bool:
        """Counted and timed single-pose test; returns a Python ``bool``."""
        start = time.perf_counter()
        free = bool(self._is_free(x, y, yaw))
        self.check_time_s += time.perf_counter() - start
        self.checks += 1
        return free

    def reset_counters(self) -> None:
        self.checks = 0
        self.check_time_s = 0.0

    def kernel(self, margin: float = 0.0) -> CollisionKernel:
        """The compiled form of this test with the footprint inflated by ``margin`` (m), for native planners and
        the planning core's motion check (which asks for :func:`motion_check_margin`).

        Every checker that plans must provide one; a checker used only to evaluate paths (``are_free``) need not.
        """
        raise NotImplementedError(
            f"collision checker {type(self).__name__} has no compiled kernel (a CollisionKernel of numba "
            "functions): planning needs one"
        )
