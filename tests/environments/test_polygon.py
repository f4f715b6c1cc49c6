"""Polygon worlds: exact collision (point and footprint) against shapely and analytic cases, exact clearance,
the collision index's invariance to its cell size, and the shipped SVG worlds and their poses."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
import shapely
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.environments.svg_world import SvgWorld
from benchmr.robots import Robot, point_robot, polygon_robot

# A U (non-convex: its notch x in [2, 4], y in [2, 6] is free but inside its convex hull), a square with an
# overlapping triangle, and a small square; metres.
U_SHAPE = [(0, 0), (6, 0), (6, 6), (4, 6), (4, 2), (2, 2), (2, 6), (0, 6)]
SQUARE = [(8, 0), (12, 0), (12, 4), (8, 4)]
TRIANGLE = [(10, 2), (13, 2), (11.5, 5)]
SMALL = [(10, 8), (10.2, 8), (10.2, 8.2), (10, 8.2)]
BOUNDS = (-2.0, -2.0, 14.0, 10.0)

BOX = polygon_robot("box", [[-0.5, -0.3], [0.5, -0.3], [0.5, 0.3], [-0.5, 0.3]])  # 1 m × 0.6 m
ELL = polygon_robot("ell", [[-0.6, -0.4], [0.6, -0.4], [0.6, -0.1], [-0.3, -0.1], [-0.3, 0.5], [-0.6, 0.5]])


def world(index_cell_size: float | None = None) -> PolygonEnvironment:
    return PolygonEnvironment(
        [U_SHAPE, SQUARE, TRIANGLE, SMALL], bounds=BOUNDS, index_cell_size=index_cell_size, name="test"
    )


def random_poses(count: int, bounds: tuple[float, float, float, float], seed: int, pad: float = 1.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x_min, y_min, x_max, y_max = bounds
    return np.column_stack(
        [
            rng.uniform(x_min - pad, x_max + pad, count),
            rng.uniform(y_min - pad, y_max + pad, count),
            rng.uniform(-math.pi, math.pi, count),
        ]
    )


def shapely_free(env: PolygonEnvironment, robot: Robot, poses: np.ndarray) -> np.ndarray:
    """Reference: the footprint lies in the closed bounds box and shares no point with the obstacles."""
    b = env.bounds
    box = shapely.box(b.x_min, b.y_min, b.x_max, b.y_max)
    union = shapely.union_all([shapely.Polygon(p) for p in env.obstacles])
    if robot.footprint is None:
        shapes = shapely.points(poses[:, :2])
        return shapely.covers(box, shapes) & ~shapely.intersects(union, shapes)
    shapes = shapely.polygons([robot.footprint_at(*pose) for pose in poses])
    return shapely.covers(box, shapes) & ~shapely.intersects(union, shapes)


# --- agreement with shapely -------------------------------------------------------------------------------


@pytest.mark.parametrize("robot", [point_robot(), BOX, ELL], ids=["point", "box", "non_convex_ell"])
def test_collision_agrees_with_shapely_on_random_poses(robot: Robot) -> None:
    env = world()
    poses = random_poses(4000, BOUNDS, seed=1)
    expected = shapely_free(env, robot, poses)
    checker = env.collision_checker(robot)
    got = checker.are_free(poses)
    assert got.dtype == bool and got.shape == (len(poses),)
    np.testing.assert_array_equal(got, expected)
    assert 0.2 < expected.mean() < 0.9  # both outcomes are well represented
    single = np.array([checker.is_free(*pose) for pose in poses[:500]])
    np.testing.assert_array_equal(single, expected[:500])
    assert checker.checks == 500


def test_the_u_notch_is_free_where_its_convex_hull_is_not() -> None:
    env = world()
    poses = random_poses(4000, BOUNDS, seed=2)
    hull = shapely.Polygon(U_SHAPE).convex_hull
    for robot in (point_robot(), BOX):
        free = env.collision_checker(robot).are_free(poses)
        shapes = (
            shapely.points(poses[:, :2])
            if robot.footprint is None
            else shapely.polygons([robot.footprint_at(*p) for p in poses])
        )
        in_hull_only = shapely.intersects(hull, shapes) & shapely_free(env, robot, poses)
        assert in_hull_only.sum() > 20  # Bench-MR's hull would have called all of these collisions
        assert free[in_hull_only].all()


def test_collision_agrees_with_shapely_in_a_shipped_world() -> None:
    env = SvgWorld("parking3.svg", margin=1.0)  # holds a non-convex kerb
    car = polygon_robot("car", "car.svg")
    b = env.bounds
    poses = random_poses(2000, (b.x_min, b.y_min, b.x_max, b.y_max), seed=3)
    np.testing.assert_array_equal(env.collision_checker(car).are_free(poses), shapely_free(env, car, poses))


@pytest.mark.parametrize("cell", [0.25, 1.0, 3.0, 100.0])
def test_answers_do_not_depend_on_the_index_cell_size(cell: float) -> None:
    poses = random_poses(3000, BOUNDS, seed=4)
    reference = world().collision_checker(ELL).are_free(poses)
    np.testing.assert_array_equal(world(cell).collision_checker(ELL).are_free(poses), reference)
    points = world(cell).collision_checker(point_robot()).are_free(poses)
    np.testing.assert_array_equal(points, world().collision_checker(point_robot()).are_free(poses))


# --- analytic cases -----------------------------------------------------------------------------------------


def test_point_cases() -> None:
    checker = world().collision_checker(point_robot())
    assert checker.is_free(3.0, 4.0, 0.0)  # in the U's notch
    assert not checker.is_free(1.0, 1.0, 0.0)  # in the U
    assert not checker.is_free(11.0, 3.0, 0.0)  # in the square and the triangle
    assert not checker.is_free(12.5, 2.5, 0.0)  # in the triangle only
    assert checker.is_free(7.0, 8.0, 0.0)
    assert checker.is_free(-2.0, -2.0, 0.0)  # the bounds box is closed
    assert not checker.is_free(-2.01, 0.0, 0.0)  # outside the bounds
    assert not checker.is_free(math.nan, 0.0, 0.0)


@pytest.mark.parametrize(
    ("pose", "free", "why"),
    [
        ((3.0, 4.0, 0.0), True, "inside the U's notch"),
        ((3.0, 4.0, math.pi / 2), True, "turned in the notch"),
        ((3.0, 1.5, 0.0), False, "crossing the U's floor"),
        ((9.0, 1.0, 0.3), False, "wholly inside the square: no edge crosses"),
        ((6.5, 1.0, 0.0), False, "touching the U's right side along an edge"),
        ((6.8, 1.0, 0.0), True, "0.3 m clear of the U"),
        ((-1.6, 0.0, 0.0), False, "sticking out of the bounds"),
        ((-1.5, 0.0, 0.0), True, "touching the bounds from inside"),
    ],
)
def test_footprint_cases(pose: tuple[float, float, float], free: bool, why: str) -> None:
    assert world().collision_checker(BOX).is_free(*pose) is free, why


def test_an_obstacle_inside_the_footprint_is_a_collision() -> None:
    wide = polygon_robot("wide", [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    checker = world().collision_checker(wide)
    assert not checker.is_free(10.1, 8.1, 0.2)  # the small square lies wholly inside, no edge crosses
    assert checker.is_free(7.0, 8.0, 0.0)


# --- clearance -----------------------------------------------------------------------------------------------


def _brute_force_clearance(points: np.ndarray, obstacles: list[np.ndarray]) -> np.ndarray:
    """Distance to the nearest edge, 0 inside (crossing-number test), by plain numpy over every edge."""
    best = np.full(len(points), np.inf)
    inside = np.zeros(len(points), dtype=bool)
    for polygon in obstacles:
        a, b = polygon, np.roll(polygon, -1, axis=0)
        d = b - a
        t = np.clip(((points[:, None, :] - a) * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
        nearest = a + t[..., None] * d
        best = np.minimum(best, np.hypot(*(points[:, None, :] - nearest).transpose(2, 0, 1)).min(axis=1))
        crosses = ((a[:, 1] > points[:, None, 1]) != (b[:, 1] > points[:, None, 1])) & (
            points[:, None, 0] < a[:, 0] + (points[:, None, 1] - a[:, 1]) * d[:, 0] / np.where(d[:, 1] == 0, 1, d[:, 1])
        )
        inside |= crosses.sum(axis=1) % 2 == 1
    return np.where(inside, 0.0, best)


def test_clearance_exact() -> None:
    env = world()
    np.testing.assert_allclose(
        env.clearance(np.array([[3.0, 5.0], [1.0, 1.0], [-1.0, -1.0], [7.0, 3.0]])), [1.0, 0.0, math.sqrt(2.0), 1.0]
    )
    points = random_poses(3000, BOUNDS, seed=5)[:, :2]
    got = env.clearance(points)
    np.testing.assert_allclose(got, _brute_force_clearance(points, env.obstacles), atol=1e-9)
    union = shapely.union_all([shapely.Polygon(p) for p in env.obstacles])
    np.testing.assert_allclose(got, shapely.distance(union, shapely.points(points)), atol=1e-9)
    free = env.collision_checker(point_robot()).are_free(np.column_stack([points, np.zeros(len(points))]))
    inside_bounds = (np.abs(points[:, 0] - 6) <= 8) & (np.abs(points[:, 1] - 4) <= 6)
    assert np.all(got[inside_bounds & ~free] == 0.0) and np.all(got[free] > 0.0)


def test_clearance_input_checks() -> None:
    env = world()
    assert env.clearance(np.zeros((0, 2))).shape == (0,)
    assert env.clearance(np.array([3.0, 5.0])).shape == (1,)
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        env.clearance(np.zeros((3, 3)))
    empty = PolygonEnvironment([], bounds=BOUNDS)
    assert np.isinf(empty.clearance(np.ones((2, 2)))).all()
    assert empty.collision_checker(BOX).is_free(0.0, 0.0, 1.0)


# --- construction, description, drawing ------------------------------------------------------------------


def test_bad_obstacles_and_parameters_are_named() -> None:
    with pytest.raises(ValueError, match=r"env 'bad': obstacle 1 is not a simple polygon.*Self-intersection"):
        PolygonEnvironment([SQUARE, [(0, 0), (1, 1), (1, 0), (0, 1)]], name="bad")
    with pytest.raises(ValueError, match="obstacle 0 must be a list of >= 3"):
        PolygonEnvironment([[(0, 0), (1, 1)]], name="bad")
    with pytest.raises(ValueError, match="without obstacles the bounds must be given"):
        PolygonEnvironment([], name="bad")
    with pytest.raises(ValueError, match="bounds: needs x_min < x_max"):
        PolygonEnvironment([SQUARE], bounds=[1, 0, 0, 1], name="bad")
    with pytest.raises(ValueError, match="start: expected"):
        PolygonEnvironment([SQUARE], start=[1, 2, 3, 4], name="bad")
    with pytest.raises(ValueError, match="no default start and goal"):
        PolygonEnvironment([SQUARE], name="bad").start_goal(BOX)


def test_defaults_describe_and_draw() -> None:
    env = PolygonEnvironment([U_SHAPE, SQUARE], start=[3, 4, 0], goal=[7, 5, 1], name="two")
    b = env.bounds
    assert (b.x_min, b.y_min, b.x_max, b.y_max) == (0.0, 0.0, 12.0, 6.0)  # the obstacles' bounding box
    assert env.resolution == 0.2 and env.motion_check_step == pytest.approx(0.1)
    assert env.start_goal(BOX) == ((3.0, 4.0, 0.0), (7.0, 5.0, 1.0))
    described = env.describe()
    assert described["kind"] == "polygon" and described["obstacle_count"] == 2
    assert described["obstacle_fraction"] == pytest.approx((28 + 16) / 72)
    assert described["parameters"]["resolution"] == 0.2

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots()
    env.draw(ax)
    assert len(ax.collections) == 1 and ax.get_xlim() == (0.0, 12.0)
    plt.close(figure)


# --- shipped SVG worlds ----------------------------------------------------------------------------------------

WORLDS = {
    "parking1": "car",
    "parking2": "car",
    "parking3": "car",
    "warehouse": "warehouse_robot",
    "warehouse2": "warehouse_robot",
}


def _load(group: str, name: str, **overrides: object) -> object:
    node = OmegaConf.load(CONF_DIR / group / f"{name}.yaml")
    node = OmegaConf.merge(node, overrides)
    return build(node, group, name)


@pytest.mark.parametrize("name", sorted(WORLDS))
def test_every_shipped_pose_is_free_for_the_intended_robot(name: str) -> None:
    robot = _load("robot", WORLDS[name])
    env = _load("env", name)
    assert isinstance(env, SvgWorld) and len(env.poses) == 5
    checker = env.collision_checker(robot)
    poses = np.array([pose for pair in env.poses for pose in pair])
    assert checker.are_free(poses).all(), [
        tuple(p) for p, ok in zip(poses, checker.are_free(poses), strict=True) if not ok
    ]
    assert env.clearance(poses[:, :2]).min() > 1.0  # m from the position to the nearest obstacle


def test_scenario_selects_a_pair_counted_from_zero(compose_run: Callable[..., tuple]) -> None:
    cfg, _ = compose_run("env=parking2", "env.scenario=3", "robot=car")
    env = build(cfg.env, "env", "parking2")
    assert env.start == (14.7, -11.7, 1.57) and env.goal == (2.5, -7.27, 3.14)
    assert env.describe()["parameters"]["scenario"] == 3
    assert _load("env", "parking2", scenario=-1).start == (14.7, -11.7, 1.57)


def test_out_of_range_scenario_names_the_key_and_the_range() -> None:
    with pytest.raises(ValueError, match=r"scenario 5 is out of range \(valid: -5\.\.4"):
        SvgWorld("parking1.svg", scenario=5, poses=[[[0, 0, 0], [1, 1, 0]]] * 5)
    with pytest.raises(ValueError, match="scenario 1 is out of range"):
        SvgWorld("parking1.svg", scenario=1)
    with pytest.raises(ValueError, match=r"poses\[0\]: expected the keys 'start' and 'goal'"):
        SvgWorld("parking1.svg", poses=[{"start": [0, 0, 0]}])


def test_svg_world_scaling_margin_and_overrides() -> None:
    base = SvgWorld("parking1.svg", poses=[{"start": [2, -7, 0], "goal": [9, -11, 0]}])
    scaled = SvgWorld("parking1.svg", scaling=2.0, margin=1.0, poses=[{"start": [2, -7, 0], "goal": [9, -11, 0]}])
    np.testing.assert_allclose(scaled.obstacles[0], 2.0 * base.obstacles[0])
    assert scaled.bounds.x_min == pytest.approx(2.0 * base.bounds.x_min - 1.0)
    assert scaled.start == (4.0, -14.0, 0.0)  # the drawing's poses scale with it
    explicit = SvgWorld("parking1.svg", scaling=2.0, start=[1, -1, 0.5], goal=[3, -3, 0])
    assert explicit.start == (1.0, -1.0, 0.5)  # explicit poses are world metres
    assert base.name == "parking1" and base.describe()["parameters"]["source"] == "parking1.svg"
    with pytest.raises(FileNotFoundError, match=r"no_such_world\.svg"):
        SvgWorld("no_such_world.svg")
