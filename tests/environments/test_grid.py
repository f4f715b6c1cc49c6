"""GridEnvironment: validation, exact point and footprint collision, distance field and clearance."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest
import shapely

from benchmr.environments.base import Bounds
from benchmr.environments.grid import GridEnvironment, GridFootprintChecker, GridPointChecker
from benchmr.environments.random_indoor import RandomIndoorGrid
from benchmr.geometry import Pose
from benchmr.robots import Robot, polygon_robot

matplotlib.use("Agg")


def square_robot(half: float) -> Robot:
    return polygon_robot("square", [[-half, -half], [half, -half], [half, half], [-half, half]])


def one_obstacle(width: int = 12, height: int = 12, cell: tuple[int, int] = (5, 5)) -> GridEnvironment:
    """A grid of 1 m cells with one occupied cell at (column, row)."""
    occupied = np.zeros((height, width), dtype=bool)
    occupied[cell[1], cell[0]] = True
    return GridEnvironment(occupied)


# -- construction -----------------------------------------------------------------------------------------


def test_bounds_describe_and_image() -> None:
    occupied = np.zeros((4, 6), dtype=bool)
    occupied[0, :] = True
    env = GridEnvironment(occupied, cell_size=0.5, name="strip", parameters={"a": 1})
    assert env.kind == "grid"
    assert env.resolution == 0.5
    assert env.bounds == Bounds(0.0, 0.0, 3.0, 2.0)
    image, bounds = env.occupancy_image()
    assert image.shape == (4, 6) and image[0].all() and not image[1:].any()
    assert bounds == env.bounds
    assert env.describe() == {
        "kind": "grid",
        "name": "strip",
        "width_cells": 6,
        "height_cells": 4,
        "cell_size_m": 0.5,
        "width_m": 3.0,
        "height_m": 2.0,
        "obstacle_fraction": 0.25,
        "parameters": {"a": 1},
    }


def test_integer_occupancy_is_accepted_and_copied() -> None:
    source = np.array([[0, 1], [2, 0]])
    env = GridEnvironment(source)
    source[0, 0] = 1
    assert env.occupied.dtype == np.bool_
    assert env.occupied.tolist() == [[False, True], [True, False]]


@pytest.mark.parametrize(
    ("occupied", "cell_size", "message"),
    [
        (np.zeros(5, dtype=bool), 1.0, "2-D"),
        (np.zeros((0, 3), dtype=bool), 1.0, "empty"),
        (np.zeros((3, 3), dtype=bool), 0.0, "cell_size"),
        (np.zeros((3, 3), dtype=bool), -1.0, "cell_size"),
        (np.zeros((3, 3), dtype=bool), math.nan, "cell_size"),
        (np.zeros((3, 3), dtype=bool), None, "cell_size"),
        (np.zeros((3, 3), dtype=bool), "1.0", "cell_size"),
        (np.array([["a", "b"]]), 1.0, "boolean"),
    ],
)
def test_bad_input_is_rejected(occupied: np.ndarray, cell_size: float, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        GridEnvironment(occupied, cell_size=cell_size)


def test_start_goal_needs_both(point: Robot) -> None:
    with pytest.raises(ValueError, match=r"env\.start and env\.goal"):
        GridEnvironment(np.zeros((3, 3), dtype=bool), start=[0.5, 0.5, 0.0]).start_goal(point)
    env = GridEnvironment(np.zeros((3, 3), dtype=bool), start=[0.5, 0.5, 0.1], goal=(2.5, 2.5))
    assert env.start_goal(point) == (Pose(0.5, 0.5, 0.1), Pose(2.5, 2.5, 0.0))
    with pytest.raises(ValueError, match=r"env\.goal"):
        GridEnvironment(np.zeros((3, 3), dtype=bool), goal=[1.0, 2.0, 3.0, 4.0])


def test_collision_checker_kind(point: Robot, car: Robot) -> None:
    env = one_obstacle()
    assert isinstance(env.collision_checker(point), GridPointChecker)
    assert isinstance(env.collision_checker(car), GridFootprintChecker)


def test_draw_puts_obstacles_dark_in_world_coordinates() -> None:
    import matplotlib.pyplot as plt

    env = GridEnvironment(np.eye(3, dtype=bool), cell_size=2.0)
    figure, ax = plt.subplots()
    try:
        env.draw(ax)
        image = ax.get_images()[0]
        assert tuple(image.get_extent()) == (0.0, 6.0, 0.0, 6.0)
        assert image.origin == "lower"
        rgba = image.to_rgba(image.get_array())
        assert rgba[0, 0, 0] < rgba[0, 1, 0]  # an obstacle is darker than free space
    finally:
        plt.close(figure)


# -- point collision --------------------------------------------------------------------------------------


def test_point_at_cell_edges_and_outside(point: Robot) -> None:
    occupied = np.zeros((3, 4), dtype=bool)
    occupied[1, 2] = True  # column 2, row 1: [1.0, 1.5) × [0.5, 1.0) with 0.5 m cells
    checker = GridEnvironment(occupied, cell_size=0.5).collision_checker(point)
    assert not checker.is_free(1.0, 0.5, 0.0)  # the lower-left corner belongs to the cell
    assert not checker.is_free(1.49, 0.99, 0.0)
    assert checker.is_free(1.5, 0.75, 0.0)  # the right edge belongs to the next cell
    assert checker.is_free(1.2, 1.0, 0.0)  # the top edge belongs to the cell above
    assert checker.is_free(0.99999, 0.7, 0.0)
    assert checker.is_free(0.0, 0.0, 0.0)
    assert checker.is_free(1.9999, 1.4999, 0.0)
    for x, y in [(-1e-9, 0.2), (0.2, -1e-9), (2.0, 0.2), (0.2, 1.5), (math.nan, 0.2), (0.2, math.inf)]:
        assert not checker.is_free(x, y, 0.0), (x, y)
    assert checker.checks == 13
    assert checker.check_time_s > 0.0
    checker.reset_counters()
    assert checker.checks == 0


def test_are_free_matches_is_free(point: Robot, car: Robot) -> None:
    rng = np.random.default_rng(3)
    env = GridEnvironment(rng.random((20, 25)) < 0.04, cell_size=0.8)
    states = np.column_stack(
        [rng.uniform(-1, 21, 2000), rng.uniform(-1, 17, 2000), rng.uniform(-math.pi, math.pi, 2000)]
    )
    for robot in (point, car):
        checker = env.collision_checker(robot)
        vectorised = checker.are_free(states)
        assert vectorised.dtype == np.bool_ and vectorised.shape == (2000,)
        single = np.array([checker.is_free(*state) for state in states.tolist()])
        np.testing.assert_array_equal(vectorised, single)
        assert 0.1 < vectorised.mean() < 0.9
        assert checker.are_free(np.zeros((0, 3))).shape == (0,)
        with pytest.raises(ValueError, match="x, y, yaw"):
            checker.are_free(np.zeros((4, 2)))


# -- footprint collision ----------------------------------------------------------------------------------


@pytest.mark.parametrize("yaw", [0.0, 0.3, 1.1, 2.0, -2.6, 3.0])
def test_rotated_footprint_touching_a_cell_by_its_corner(yaw: float) -> None:
    """A rotated square whose extreme vertex towards (1, 1) sits at the occupied cell's corner (5, 5)."""
    env = one_obstacle()
    robot = square_robot(1.0)
    assert robot.footprint is not None
    checker = env.collision_checker(robot)
    c, s = math.cos(yaw), math.sin(yaw)
    world = robot.footprint @ np.array([[c, -s], [s, c]]).T
    vertex = world[np.argmax(world.sum(axis=1))]  # the whole square lies in x + y <= that vertex's x + y
    for gap, free in [(1e-7, True), (-1e-7, False)]:
        centre = np.array([5.0, 5.0]) - gap - vertex
        assert checker.is_free(centre[0], centre[1], yaw) is free, (yaw, gap)


@pytest.mark.parametrize("yaw", [math.pi / 4, 3 * math.pi / 4, -math.pi / 4, -3 * math.pi / 4])
def test_rotated_vertex_poking_into_each_cell_side(yaw: float) -> None:
    """A diamond (a square at 45°) pokes a vertex into the middle of each side of the occupied cell [5, 6]²."""
    env = one_obstacle()
    checker = env.collision_checker(square_robot(1.0))
    reach = math.sqrt(2.0)  # centre-to-vertex distance; at these yaws the vertices point along the axes
    for gap, free in [(1e-7, True), (-1e-7, False)]:
        centres = [
            (5.0 - gap - reach, 5.5),
            (6.0 + gap + reach, 5.5),
            (5.5, 5.0 - gap - reach),
            (5.5, 6.0 + gap + reach),
        ]
        for cx, cy in centres:
            assert checker.is_free(cx, cy, yaw) is free, (cx, cy, gap, yaw)


def test_edge_crossing_without_vertices_inside() -> None:
    """A thin bar crosses an occupied cell: no bar vertex in the cell, no cell corner in the bar."""
    env = one_obstacle()
    bar = polygon_robot("bar", [[-2.0, -0.1], [2.0, -0.1], [2.0, 0.1], [-2.0, 0.1]])
    checker = env.collision_checker(bar)
    assert not checker.is_free(5.5, 5.5, 0.0)
    assert not checker.is_free(5.5, 5.5, math.pi / 2)
    assert not checker.is_free(5.5, 5.5, 0.7)
    assert checker.is_free(5.5, 4.9 - 1e-7, 0.0)  # the bar's top edge just below the cell
    assert not checker.is_free(5.5, 4.9 + 1e-7, 0.0)
    assert checker.is_free(5.5, 4.9, 0.0)  # touching along the edge only: free


def test_footprint_covering_a_cell_entirely() -> None:
    env = one_obstacle()
    checker = env.collision_checker(square_robot(2.0))
    assert not checker.is_free(4.0, 4.0, 0.0)  # cell [5, 6]² inside [2, 6]², touching the corner (6, 6)
    assert not checker.is_free(5.5, 5.5, 0.4)
    assert checker.is_free(3.0, 3.0, 0.0)  # [1, 5]² touches the cell at the point (5, 5) only


def test_exact_diagonal_contact_at_a_cell_corner_is_free() -> None:
    """A triangle's hypotenuse x + y = 10 passes exactly through the corner (5, 5) of the occupied cell."""
    env = one_obstacle()
    checker = env.collision_checker(polygon_robot("triangle", [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]))
    assert checker.is_free(4.0, 4.0, 0.0)
    assert not checker.is_free(4.0, 4.0 + 1e-9, 0.0)


def test_footprint_spanning_a_free_gap(car: Robot) -> None:
    """Walls at columns 2 and 6 leave a gap of 3 m, [3, 6) in x; a 2.43 m wide car fits, a 3.2 m one does not."""
    occupied = np.zeros((20, 9), dtype=bool)
    occupied[:, 2] = occupied[:, 6] = True
    env = GridEnvironment(occupied)
    checker = env.collision_checker(car)
    assert checker.is_free(4.5, 10.0, math.pi / 2)
    assert checker.is_free(4.5, 10.0, -math.pi / 2)
    assert not checker.is_free(4.5, 10.0, 0.0)
    assert checker.is_free(3.0 + 1.215, 10.0, math.pi / 2)  # touching the left wall: free
    assert not checker.is_free(3.0 + 1.215 - 1e-6, 10.0, math.pi / 2)
    exact = env.collision_checker(square_robot(1.5))  # exactly as wide as the gap
    assert exact.is_free(4.5, 10.0, 0.0)
    assert not exact.is_free(4.5 + 1e-6, 10.0, 0.0)
    assert not env.collision_checker(square_robot(1.6)).is_free(4.5, 10.0, 0.0)


def test_non_convex_footprint_around_an_obstacle() -> None:
    """A U-shaped footprint whose notch holds the occupied cell is free; its convex hull would not be."""
    env = one_obstacle()
    u_shape = polygon_robot(
        "u",
        [[-2, -2], [2, -2], [2, 2], [0.7, 2], [0.7, -0.7], [-0.7, -0.7], [-0.7, 2], [-2, 2]],
    )
    checker = env.collision_checker(u_shape)
    assert checker.is_free(5.5, 5.0, 0.0)  # notch (4.8, 6.2) × (4.3, 7]: holds [5, 6]²
    assert not checker.is_free(5.5, 5.0, math.pi)  # turned over, the base covers the cell
    assert not checker.is_free(6.3, 5.0, 0.0)  # shifted right: the left arm overlaps
    hull = env.collision_checker(polygon_robot("hull", [[-2, -2], [2, -2], [2, 2], [-2, 2]]))
    assert not hull.is_free(5.5, 5.0, 0.0)


def test_footprint_must_stay_inside_the_map(car: Robot) -> None:
    env = GridEnvironment(np.zeros((10, 10), dtype=bool))
    checker = env.collision_checker(car)
    assert checker.is_free(2.125, 1.215, 0.0)  # touching the lower-left map corner
    assert not checker.is_free(2.125 - 1e-6, 5.0, 0.0)
    assert not checker.is_free(5.0, 10.0 - 1.215 + 1e-6, 0.0)
    assert not checker.is_free(5.0, 5.0, math.nan)
    # the body origin may lie outside the map when the footprint does not contain it
    offset = polygon_robot("offset", [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]])
    assert env.collision_checker(offset).is_free(-0.5, -0.5, 0.0)


def test_bad_footprint_is_rejected() -> None:
    env = one_obstacle()
    with pytest.raises(ValueError, match="footprint"):
        GridFootprintChecker(env, np.zeros((2, 2)))
    with pytest.raises(ValueError, match="finite"):
        GridFootprintChecker(env, np.array([[0.0, 0.0], [1.0, 0.0], [math.nan, 1.0]]))


def _shapely_free(env: GridEnvironment, footprint: np.ndarray, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Reference answer: vertices in the closed map box and no overlap of positive area with occupied cells.

    Returns (free, overlap area in m²)."""
    c, s = np.cos(states[:, 2]), np.sin(states[:, 2])
    xs = states[:, None, 0] + c[:, None] * footprint[None, :, 0] - s[:, None] * footprint[None, :, 1]
    ys = states[:, None, 1] + s[:, None] * footprint[None, :, 0] + c[:, None] * footprint[None, :, 1]
    b = env.bounds
    inside = np.all((xs >= b.x_min) & (xs <= b.x_max) & (ys >= b.y_min) & (ys <= b.y_max), axis=1)
    rows, cols = np.nonzero(env.occupied)
    cs = env.cell_size
    obstacles = shapely.union_all(shapely.box(cols * cs, rows * cs, (cols + 1) * cs, (rows + 1) * cs))
    polygons = shapely.polygons(np.stack([xs, ys], axis=-1))
    area = shapely.area(shapely.intersection(polygons, obstacles))
    return inside & (area <= 0.0), area


def _test_map(kind: str) -> GridEnvironment:
    """A 30 × 30 map of 0.7 m cells: scattered obstacle cells, or open rooms (corridors 7 cells wide)."""
    if kind == "scattered":
        return GridEnvironment(np.random.default_rng(11).random((30, 30)) < 0.04, cell_size=0.7)
    return RandomIndoorGrid(width=30, height=30, cell_size=0.7, corridor_radius=3, branches=12, seed=2)


@pytest.mark.parametrize("kind", ["scattered", "rooms"])
@pytest.mark.parametrize("shape", ["car", "non_convex"])
def test_footprint_agrees_with_shapely(car: Robot, shape: str, kind: str) -> None:
    env = _test_map(kind)
    arrow = polygon_robot("arrow", [[-1.0, -0.8], [1.6, 0.0], [-1.0, 0.8], [-0.3, 0.0]])
    robot = car if shape == "car" else arrow
    assert robot.footprint is not None
    rng = np.random.default_rng(12)
    states = np.column_stack(
        [rng.uniform(-0.5, 21.5, 4000), rng.uniform(-0.5, 21.5, 4000), rng.uniform(-math.pi, math.pi, 4000)]
    )
    expected, area = _shapely_free(env, robot.footprint, states)
    checker = env.collision_checker(robot)
    for got in (checker.are_free(states), np.array([checker.is_free(*state) for state in states.tolist()])):
        disagree = got != expected
        # only slivers of (numerically) zero area may go either way
        assert not np.any(disagree & (area > 1e-9)), states[disagree & (area > 1e-9)][:5]
        assert disagree.sum() <= 2
        assert 0.1 < got.mean() < 0.9


# -- distance field and clearance -------------------------------------------------------------------------


def test_distance_field_matches_brute_force() -> None:
    rng = np.random.default_rng(5)
    occupied = rng.random((9, 12)) < 0.2
    env = GridEnvironment(occupied, cell_size=0.5)
    rows, cols = np.nonzero(occupied)
    expected = np.empty(occupied.shape)
    for j in range(occupied.shape[0]):
        for i in range(occupied.shape[1]):
            expected[j, i] = 0.5 * np.min(np.hypot(cols - i, rows - j))
    np.testing.assert_allclose(env.distance_field, expected, atol=1e-12)
    assert env.distance_field is env.distance_field  # cached
    assert not env.distance_field.flags.writeable


def test_outside_of_map_is_free_for_the_distance_field() -> None:
    env = one_obstacle(width=4, height=1, cell=(0, 0))
    np.testing.assert_allclose(env.distance_field, [[0.0, 1.0, 2.0, 3.0]])


def test_no_obstacle_gives_infinite_clearance() -> None:
    env = GridEnvironment(np.zeros((3, 4), dtype=bool))
    assert np.all(np.isinf(env.distance_field))
    assert np.all(np.isinf(env.clearance(np.array([[0.2, 0.3], [3.9, 2.9]]))))


def test_clearance_is_bilinear_between_cell_centres() -> None:
    occupied = np.zeros((3, 3), dtype=bool)
    occupied[1, 1] = True
    env = GridEnvironment(occupied, cell_size=2.0)  # field: 0 at the centre, 2 at the sides, 2√2 at corners
    r2 = 2.0 * math.sqrt(2.0)
    points = np.array(
        [
            [1.0, 1.0],  # centre of cell (0, 0)
            [3.0, 3.0],  # centre of the obstacle
            [2.0, 1.0],  # halfway between the centres of cells (0, 0) and (1, 0)
            [2.0, 2.0],  # the middle of four centres
            [1.5, 2.5],  # a quarter of the way from (0, 0)'s centre in x, three quarters in y
            [-5.0, -5.0],  # clamped to cell (0, 0)
            [9.0, 3.0],  # clamped to the right column
        ]
    )
    expected = [
        r2,
        0.0,
        (r2 + 2.0) / 2,
        (r2 + 2.0 + 2.0 + 0.0) / 4,
        0.25 * 0.75 * r2 + 0.75 * 0.75 * 2.0 + 0.25 * 0.25 * 2.0 + 0.75 * 0.25 * 0.0,
        r2,
        2.0,
    ]
    np.testing.assert_allclose(env.clearance(points), expected, atol=1e-12)
    np.testing.assert_allclose(env.clearance(np.array([1.0, 1.0])), [r2])
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        env.clearance(np.zeros((3, 3)))


def test_clearance_on_a_single_row_and_column() -> None:
    env = GridEnvironment(np.array([[True, False, False]]))
    np.testing.assert_allclose(env.clearance(np.array([[2.0, 0.5], [1.5, 0.0], [9.0, 9.0]])), [1.5, 1.0, 2.0])


def test_the_last_robots_collision_checker_is_reused() -> None:
    """Choosing the start and goal and the scenario share one checker (packing the distance field once)."""
    from benchmr.environments.grid import GridEnvironment
    from benchmr.robots import Robot

    occupied = np.zeros((10, 12), dtype=bool)
    occupied[4, 3:9] = True
    grid = GridEnvironment(occupied, 0.5)
    car = Robot("box", footprint=np.array([[-0.4, -0.2], [0.4, -0.2], [0.4, 0.2], [-0.4, 0.2]]))
    point = Robot("point")
    checker = grid.collision_checker(car)
    assert grid.collision_checker(car) is checker
    assert grid.collision_checker(point) is not checker
    reused = grid.collision_checker(car)
    assert not reused.is_free(3.0, 2.25, 0.0) and reused.is_free(1.0, 1.0, 0.0)
