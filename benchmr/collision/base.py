"""The collision-checker interface and its compiled form.

A checker tests robot poses against one environment for one robot (units: metres and radians). Besides its
Python methods it exposes a :class:`CollisionKernel`: numba functions and the arrays they read, so that compiled
code (native planners, the planning core's motion check) tests poses without calling Python.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from typing import Any, NamedTuple

import numpy as np


class CollisionKernel(NamedTuple):
    """A collision test as numba functions over arrays.

    Attributes:
        pose_free: ``@njit (x m, y m, yaw rad, *args) -> bool``, whether the robot at the pose is free.
        poses_free: ``@njit (states f8[:, 3], *args) -> bool[:]``, the batched form.
        args: the arrays both functions read after the pose (the packed map and footprint).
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
    def are_free(self, states: np.ndarray) -> np.ndarray:
        """Vectorised test of an ``(N, 3)`` array of poses; returns an ``(N,)`` bool array. Not counted."""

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

    def kernel(self) -> CollisionKernel:
        """The compiled form of this test, for native planners and the planning core's motion check.

        Every checker that plans must provide one; a checker used only to evaluate paths (``are_free``) need not.
        """
        raise NotImplementedError(
            f"collision checker {type(self).__name__} has no compiled kernel (a CollisionKernel of numba "
            "functions): planning needs one"
        )
