"""The one motion check of a problem: the steer function's curve between two poses, sampled with the
rotation-aware spacing of the dense re-check, each pose tested for collision with an inflated footprint; counted
and timed.

Spacing rule (shared with :meth:`benchmr.steering.base.SteerFunction.curve` and the dense re-check): consecutive
poses differ by at most ``step`` metres of arc length plus ``rotation_radius`` (the footprint's circumscribed
radius, m) × heading change (rad), so no point of the robot moves more than ``step`` between two tested poses.
Margin rule (:mod:`benchmr.collision.base`): every pose of the curve, the start and the end included, is tested
with the footprint inflated by ``margin`` = :func:`~benchmr.collision.base.motion_check_margin` (half the step,
which covers the robot between the tested poses, plus the dense re-check's own half step), in order, up to the
first collision. So a motion called free has no point of any intermediate pose within the re-check's margin of an
obstacle, and the dense re-check of a path made of such motions passes.

Every backend counts the same things here: ``steer_calls`` (one per curve computed), ``steer_time_s``,
``collision_checks`` (one per pose tested) and ``collision_time_s``. Native planners call
:func:`compiled_motion_free` from compiled code; the counters then come back from the planner.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
from numba import njit

from benchmr.collision.base import CollisionChecker, CollisionKernel, motion_check_margin
from benchmr.steering.base import CompiledSteer, SteerFunction


@dataclass
class Counters:
    """Effort of a planner or smoother: collision checks (single poses) and steer-function calls, with times (s).

    ``steer_measured`` is false when steering happened where it cannot be counted (inside a C++ library).
    """

    collision_checks: int = 0
    collision_time_s: float = 0.0
    steer_calls: int = 0
    steer_time_s: float = 0.0
    steer_measured: bool = True

    def __add__(self, other: Counters) -> Counters:
        return Counters(self.collision_checks + other.collision_checks,
                        self.collision_time_s + other.collision_time_s,
                        self.steer_calls + other.steer_calls, self.steer_time_s + other.steer_time_s,
                        self.steer_measured and other.steer_measured)


@cache
def first_collision_kernel(pose_free: Any) -> Any:  # a numba dispatcher is hashable
    """A compiled ``(poses f8[:, >=3], start, args) -> index`` of the first colliding pose from ``start`` on, or −1.

    One specialisation per collision kernel, compiled once per process (the parent compiles it before forking
    the run's child, which inherits it).
    """

    @njit
    def first_collision(poses: np.ndarray, start: int, args: tuple) -> int:
        for i in range(start, poses.shape[0]):
            if not pose_free(poses[i, 0], poses[i, 1], poses[i, 2], *args):
                return i
        return -1

    return first_collision


@njit
def compiled_motion_free(sample: Any, steer_params: np.ndarray, pose_free: Any, collision_args: tuple,
                         a: np.ndarray, b: np.ndarray, step: float, rotation_radius: float) -> tuple[bool, int]:
    """The motion check for compiled callers: ``(free, poses tested)`` for the curve a→b (see the module doc);
    ``collision_args`` are those of the kernel made for the motion margin (``checker.kernel(margin)``)."""
    poses = sample(a, b, step, rotation_radius, steer_params)
    for i in range(poses.shape[0]):
        if not pose_free(poses[i, 0], poses[i, 1], poses[i, 2], *collision_args):
            return False, i + 1
    return True, poses.shape[0]


class MotionChecker:
    """The counted motion check of one problem.

    Args:
        steer: the steer function whose curves join the poses; a :class:`CompiledSteer` is sampled by its kernel,
            any other through its Python ``curve``.
        checker: the collision test; its compiled kernel tests the poses when it has one.
        step: the largest rotation-aware step between tested poses (m).
        rotation_radius: the footprint's circumscribed radius (m); 0 for a point robot.
        dense_check_step: the dense re-check's step (m); the margin is
            ``motion_check_margin(step, dense_check_step)`` (with 0, half the step: the curve itself is free).
    """

    def __init__(self, steer: SteerFunction, checker: CollisionChecker, step: float, rotation_radius: float,
                 dense_check_step: float = 0.0) -> None:
        if not step > 0:
            raise ValueError(f"motion check: step must be > 0 m, got {step!r}")
        self.steer = steer
        self.checker = checker
        self.step = float(step)
        self.rotation_radius = float(rotation_radius)
        self.margin = motion_check_margin(self.step, dense_check_step)
        self.counters = Counters()
        self._steer_kernel = steer.kernel() if isinstance(steer, CompiledSteer) else None
        self.kernel: CollisionKernel | None
        try:
            self.kernel = kernel = checker.kernel(self.margin)
        except NotImplementedError:
            self.kernel = kernel = None
        self._collision_args = kernel.args if kernel is not None else None
        self._first_collision = first_collision_kernel(kernel.pose_free) if kernel is not None else None

    def warm_up(self, pose: np.ndarray) -> None:
        """Compile (or load) every kernel a run calls: the steer function's three, the collision test's two and
        the motion check's, on a motion of zero length. A parent that warms up before forking spares each child
        the loading (about 25 ms a run). The counters stay at zero."""
        self.is_free(pose, pose)
        self.steer.distance(pose, pose)
        self.steer.interpolate(pose, pose, np.array([0.0, 1.0]))
        self.checker.are_free(np.asarray(pose, dtype=float).reshape(1, 3))
        self.reset()

    def reset(self) -> None:
        self.counters = Counters()

    def curve(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """The curve a→b as ``(K, 3)`` poses at the check spacing, counted as one steer call."""
        started = time.perf_counter()
        if self._steer_kernel is not None:
            kernel = self._steer_kernel
            poses = kernel.sample(a, b, self.step, self.rotation_radius, kernel.params)
        else:
            poses = self.steer.curve(a, b, self.step, self.rotation_radius)
        counters = self.counters
        counters.steer_time_s += time.perf_counter() - started
        counters.steer_calls += 1
        return poses

    def is_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether the steer function's curve from pose ``a`` to pose ``b`` is free with the margin: every
        pose, ``a`` and ``b`` included, is tested (see the module doc)."""
        poses = self.curve(a, b)
        started = time.perf_counter()
        if self._first_collision is not None:
            first = self._first_collision(poses, 0, self._collision_args)
            tested = len(poses) if first < 0 else first + 1
        else:
            free = self.checker.are_free(np.ascontiguousarray(poses[:, :3]), self.margin)
            blocked = np.flatnonzero(~free)
            first = int(blocked[0]) if len(blocked) else -1
            tested = len(poses)
        counters = self.counters
        counters.collision_time_s += time.perf_counter() - started
        counters.collision_checks += tested
        return first < 0

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        """The steer function's distance a→b (m), counted as one steer call."""
        started = time.perf_counter()
        if self._steer_kernel is not None:
            kernel = self._steer_kernel
            value = float(kernel.distance(a, b, kernel.params))
        else:
            value = float(self.steer.distance(a, b))
        counters = self.counters
        counters.steer_time_s += time.perf_counter() - started
        counters.steer_calls += 1
        return value
