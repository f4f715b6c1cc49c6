"""The planning core's motion check: the steer function's curve, rotation-aware spacing, counted."""

from __future__ import annotations

import numpy as np
import pytest

from benchmr.core.motion import MotionChecker, compiled_motion_free
from benchmr.environments.grid import GridEnvironment
from benchmr.robots import point_robot, polygon_robot
from benchmr.steering.base import max_step
from benchmr.steering.linear import LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

CAR = [[2.125, 1.215], [-2.125, 1.215], [-2.125, -1.215], [2.125, -1.215]]


def wall_grid() -> GridEnvironment:
    occupied = np.zeros((30, 30), dtype=bool)
    occupied[:, 15] = True  # a wall across the map at x in [15, 16)
    occupied[0:3, 15] = False  # with a gap at the bottom
    return GridEnvironment(occupied)


def test_a_motion_through_a_wall_collides_and_one_beside_it_is_free() -> None:
    grid = wall_grid()
    motion = MotionChecker(ReedsSheppSteer(2.0), grid.collision_checker(point_robot()), 0.1, 0.0)
    assert not motion.is_free(np.array([5.0, 10.0, 0.0]), np.array([25.0, 10.0, 0.0]))
    assert motion.is_free(np.array([5.0, 1.5, 0.0]), np.array([25.0, 1.5, 0.0]))
    counters = motion.counters
    assert counters.steer_calls == 2 and counters.collision_checks > 200
    assert counters.steer_time_s > 0 and counters.collision_time_s > 0


def test_the_checks_stop_at_the_first_collision_and_count_what_was_tested() -> None:
    grid = wall_grid()
    motion = MotionChecker(ReedsSheppSteer(2.0), grid.collision_checker(point_robot()), 0.1, 0.0)
    motion.is_free(np.array([5.0, 10.0, 0.0]), np.array([25.0, 10.0, 0.0]))
    # x from 5.0 (the start is tested too) to 15.0: the 101st pose is the first in the wall
    assert motion.counters.collision_checks == 101


def test_the_footprint_turning_in_place_is_checked_at_its_corners() -> None:
    # a car whose centre stays put while its heading turns: only rotation-aware spacing samples enough poses
    grid = wall_grid()
    car = polygon_robot("car", CAR)
    radius = car.circumscribed_radius
    steer = ReedsSheppSteer(4.0)
    motion = MotionChecker(steer, grid.collision_checker(car), 0.1, radius)
    a, b = np.array([12.5, 10.0, 0.0]), np.array([12.6, 10.0, 0.1])
    curve = motion.curve(a, b)
    assert max_step(curve, radius) <= 0.1 + 1e-12
    assert len(curve) > len(steer.curve(a, b, 0.1, 0.0))


def test_compiled_callers_get_the_same_answer_and_count() -> None:
    grid = wall_grid()
    checker = grid.collision_checker(point_robot())
    steer = ReedsSheppSteer(2.0)
    motion = MotionChecker(steer, checker, 0.1, 0.0)
    kernel, collision = steer.kernel(), checker.kernel(motion.margin)
    for a, b in [((5.0, 10.0, 0.0), (25.0, 10.0, 0.0)), ((5.0, 1.5, 0.0), (25.0, 1.5, 0.0))]:
        a_, b_ = np.array(a), np.array(b)
        before = motion.counters.collision_checks
        free = motion.is_free(a_, b_)
        compiled, tested = compiled_motion_free(kernel.sample, kernel.params, collision.pose_free, collision.args,
                                                a_, b_, 0.1, 0.0)
        assert compiled == free and tested == motion.counters.collision_checks - before


def test_a_motion_clipping_a_corner_between_its_tested_poses_is_not_free() -> None:
    # one occupied cell [10, 11] x [10, 11]; the segment cuts its corner (10, 11) by 2.5 cm and no pose tested
    # 0.5 m apart lands in the cut: the margin (half a step plus the re-check's) must catch it
    occupied = np.zeros((30, 30), dtype=bool)
    occupied[10, 10] = True
    checker = GridEnvironment(occupied).collision_checker(point_robot())
    steer = LinearSteer()
    a, b = np.array([9.2, 10.175, np.pi / 4]), np.array([12.2, 13.175, np.pi / 4])  # on y = x + 0.975
    curve = steer.curve(a, b, 0.5, 0.0)
    assert checker.are_free(curve).all()  # the samples alone miss the cut
    motion = MotionChecker(steer, checker, 0.5, 0.0, dense_check_step=0.1)
    assert motion.margin == pytest.approx(0.3)
    assert not motion.is_free(a, b)
    # far enough from the corner (more than the margin) the same motion is free
    lifted = np.array([0.0, 0.45, 0.0])
    assert motion.is_free(a + lifted, b + lifted)


def test_a_checker_without_a_kernel_falls_back_to_its_batched_test() -> None:
    grid = wall_grid()
    checker = grid.collision_checker(point_robot())

    class PythonOnly(type(checker)):  # type: ignore[misc]
        def kernel(self, margin=0.0):  # type: ignore[no-untyped-def]
            raise NotImplementedError

    python_only = PythonOnly(grid)
    motion = MotionChecker(ReedsSheppSteer(2.0), python_only, 0.1, 0.0)
    assert not motion.is_free(np.array([5.0, 10.0, 0.0]), np.array([25.0, 10.0, 0.0]))
    with pytest.raises(ValueError, match="step must be > 0"):
        MotionChecker(ReedsSheppSteer(2.0), checker, 0.0, 0.0)
