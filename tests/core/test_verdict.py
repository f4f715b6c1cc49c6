"""A free verdict is a guarantee: the inflated collision tests against shapely's distances, and the ``collision_free``
re-check and the motion check against an exact swept-area test on random paths near obstacles."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from benchmr.bench.verdict import STEERS, cases
from benchmr.collision.base import motion_check_margin, sweep_margin
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.robots import point_robot, polygon_robot

SQUARE = [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]
L_SHAPE = [[0.4, 0.0], [0.4, 0.3], [-0.2, 0.3], [-0.2, -0.3], [0.0, -0.3], [0.0, 0.0]]  # not convex


def test_the_margins_follow_the_rule() -> None:
    assert sweep_margin(0.1) == pytest.approx(0.05)
    assert motion_check_margin(0.5, 0.1) == pytest.approx(0.3)  # half its own step plus the re-check's


def test_a_point_near_a_cell_is_free_only_beyond_the_margin() -> None:
    occupied = np.zeros((20, 20), dtype=bool)
    occupied[10, 10] = True  # the square [10, 11] x [10, 11]
    checker = GridEnvironment(occupied).collision_checker(point_robot())
    poses = np.array([[9.96, 10.5, 0.0], [9.94, 10.5, 0.0],  # 0.04 and 0.06 m beside an edge
                      [9.97, 9.97, 0.0], [9.96, 9.96, 0.0],  # 0.042 and 0.057 m from a corner
                      [0.04, 5.0, 0.0], [0.06, 5.0, 0.0]])  # 0.04 and 0.06 m inside the map's edge
    assert checker.are_free(poses, 0.05).tolist() == [False, True, False, True, False, True]
    assert checker.are_free(poses).all()
    kernel = checker.kernel(0.05)
    assert [kernel.pose_free(*p, *kernel.args) for p in poses] == [False, True, False, True, False, True]
    with pytest.raises(ValueError, match="collision margin"):
        checker.are_free(poses, -0.1)


def _grid_truth(grid: GridEnvironment, footprint: np.ndarray | None, poses: np.ndarray, margin: float) -> list[bool]:
    rows, columns = np.nonzero(grid.occupied)
    cells = shapely.union_all(shapely.box(columns, rows, columns + 1.0, rows + 1.0))
    box = shapely.box(margin, margin, grid.width_cells - margin, grid.height_cells - margin)
    truth = []
    for x, y, yaw in poses:
        if footprint is None:
            shape = shapely.Point(x, y)
        else:
            c, s = np.cos(yaw), np.sin(yaw)
            shape = shapely.Polygon(np.column_stack([x + c * footprint[:, 0] - s * footprint[:, 1],
                                                     y + s * footprint[:, 0] + c * footprint[:, 1]]))
        truth.append(bool(box.covers(shape) and shapely.distance(shape, cells) >= margin))
    return truth


@pytest.mark.parametrize("footprint", [None, SQUARE, L_SHAPE])
def test_the_inflated_grid_test_is_the_exact_distance_rule(footprint: list[list[float]] | None) -> None:
    generator = np.random.default_rng(3)
    occupied = generator.random((12, 12)) < 0.15
    grid = GridEnvironment(occupied)
    robot = point_robot() if footprint is None else polygon_robot("shape", footprint)
    checker = grid.collision_checker(robot)
    poses = np.column_stack([generator.uniform(0, 12, 3000), generator.uniform(0, 12, 3000),
                             generator.uniform(-np.pi, np.pi, 3000)])
    shape = None if footprint is None else np.asarray(footprint)
    for margin in (0.05, 0.3):
        found = checker.are_free(poses, margin)
        truth = _grid_truth(grid, shape, poses, margin)
        assert 0 < sum(truth) < len(truth)
        assert found.tolist() == truth


@pytest.mark.parametrize("footprint", [None, SQUARE, L_SHAPE])
def test_the_inflated_polygon_test_is_the_exact_distance_rule(footprint: list[list[float]] | None) -> None:
    obstacles = [[[2, 2], [5, 2], [5, 3], [3, 3], [3, 6], [2, 6]], [[6, 6], [8, 7], [7, 9]]]  # one not convex
    world = PolygonEnvironment(obstacles, bounds=[0, 0, 10, 10])
    robot = point_robot() if footprint is None else polygon_robot("shape", footprint)
    checker = world.collision_checker(robot)
    generator = np.random.default_rng(4)
    poses = np.column_stack([generator.uniform(0, 10, 3000), generator.uniform(0, 10, 3000),
                             generator.uniform(-np.pi, np.pi, 3000)])
    union = shapely.union_all([shapely.Polygon(p) for p in obstacles])
    for margin in (0.02, 0.3):
        box = shapely.box(margin, margin, 10 - margin, 10 - margin)
        truth = []
        for x, y, yaw in poses:
            shape = shapely.Point(x, y) if footprint is None else shapely.Polygon(robot.footprint_at(x, y, yaw))
            truth.append(bool(box.covers(shape) and shapely.distance(shape, union) > margin))
        assert 0 < sum(truth) < len(truth)
        assert checker.are_free(poses, margin).tolist() == truth


def test_no_path_called_free_collides() -> None:
    """~300 random paths near obstacles: grid and polygon worlds, point and car, every steer function."""
    built = cases()
    assert {case.label.rsplit("/", 1)[1] for case in built} == set(STEERS)
    total = None
    for case in built:
        row = case.tally(11)
        assert row.paths == 11, case.label
        total = row if total is None else total + row
    assert total is not None and total.paths >= 300
    assert total.colliding > 20 and total.verdict_free > 100  # near obstacles: both kinds are many
    assert total.verdict_free_but_collides == 0
    assert total.motion_free_but_collides == 0
    assert total.motion_free_but_verdict_rejects == 0
