"""The random outdoor and indoor grid generators, and their config files."""

from __future__ import annotations

import inspect
import math
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf
from scipy.ndimage import binary_opening

from benchmr.components import CONF_DIR, build
from benchmr.environments.random_indoor import RandomIndoorGrid
from benchmr.environments.random_outdoor import RandomOutdoorGrid
from benchmr.geometry import Pose, wrap_angle
from benchmr.robots import Robot

# -- outdoor ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("width", "height", "ratio", "border"),
    [(50, 50, 0.1, True), (100, 100, 0.03, True), (37, 23, 0.25, True), (20, 30, 0.5, False), (10, 10, 1.0, True)],
)
def test_outdoor_obstacle_ratio_is_met(width: int, height: int, ratio: float, border: bool) -> None:
    env = RandomOutdoorGrid(width=width, height=height, obstacle_ratio=ratio, border=border, seed=4)
    occupied = env.occupied
    assert occupied.shape == (height, width)
    if border:
        assert occupied[0].all() and occupied[-1].all() and occupied[:, 0].all() and occupied[:, -1].all()
        interior = occupied[1:-1, 1:-1]
    else:
        interior = occupied
    assert abs(interior.sum() - ratio * interior.size) <= 0.5
    assert env.describe()["parameters"]["obstacle_ratio"] == ratio


def test_outdoor_without_obstacles_has_only_the_border() -> None:
    env = RandomOutdoorGrid(obstacle_ratio=0.0, seed=2)
    assert env.occupied.sum() == 2 * 50 + 2 * 48


def test_outdoor_same_seed_same_grid() -> None:
    first, again, other = (RandomOutdoorGrid(seed=s) for s in (7, 7, 8))
    np.testing.assert_array_equal(first.occupied, again.occupied)
    assert not np.array_equal(first.occupied, other.occupied)


def _box_has_free_cell(env: RandomOutdoorGrid, robot: Robot, columns: range, rows: range, yaw: float) -> bool:
    checker = env.collision_checker(robot)
    return any(checker.is_free(i + 0.5, j + 0.5, yaw) for i in columns for j in rows)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5, 6, 7, 8])
def test_outdoor_start_goal_in_their_boxes_and_free(seed: int, point: Robot, car: Robot) -> None:
    env = RandomOutdoorGrid(seed=seed, start_yaw=0.5, goal_yaw=-1.0)
    lower, upper = range(0, 7), range(43, 50)  # the W/8 boxes of a 50-cell map, in cells
    for robot in (point, car):
        start, goal = env.start_goal(robot)
        checker = env.collision_checker(robot)
        # free whenever a free cell exists in the box (for the point it always does)
        assert checker.is_free(*start) == _box_has_free_cell(env, robot, lower, lower, 0.5), (seed, robot.name)
        assert checker.is_free(*goal) == _box_has_free_cell(env, robot, upper, upper, -1.0), (seed, robot.name)
        assert robot is car or (checker.is_free(*start) and checker.is_free(*goal))
        assert (start.yaw, goal.yaw) == (0.5, -1.0)
        assert 0.0 < start.x < 7.0 and 0.0 < start.y < 7.0
        assert 43.0 < goal.x < 50.0 and 43.0 < goal.y < 50.0
        assert (start.x % 1.0, start.y % 1.0, goal.x % 1.0, goal.y % 1.0) == (0.5, 0.5, 0.5, 0.5)
        assert env.start_goal(robot) == (start, goal)  # the draws do not depend on earlier calls


def test_outdoor_car_start_goal_free_on_a_sparse_map(car: Robot) -> None:
    for seed in range(1, 6):
        env = RandomOutdoorGrid(seed=seed, obstacle_ratio=0.03)
        checker = env.collision_checker(car)
        start, goal = env.start_goal(car)
        assert checker.is_free(*start) and checker.is_free(*goal), seed


def test_outdoor_overrides_and_hopeless_maps(point: Robot) -> None:
    env = RandomOutdoorGrid(seed=1, start=[10.0, 12.0, 0.25])
    start, goal = env.start_goal(point)
    assert start == Pose(10.0, 12.0, 0.25)
    assert goal.x > 43.0
    full = RandomOutdoorGrid(width=16, height=16, obstacle_ratio=1.0, seed=1)
    start, goal = full.start_goal(point)  # nothing is free: the last draw comes back, to be reported invalid
    checker = full.collision_checker(point)
    assert not checker.is_free(*start) and not checker.is_free(*goal)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"obstacle_ratio": 1.5}, "obstacle_ratio"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"width": 2}, "width"),
        ({"height": 0, "border": False}, "height"),
        ({"cell_size": 0.0}, "cell_size"),
        ({"start_yaw": math.inf}, "start_yaw"),
        ({"goal": [1.0]}, "env.goal"),
        ({"start": "abc"}, "env.start"),
    ],
)
def test_outdoor_bad_parameters(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        RandomOutdoorGrid(**kwargs)


# -- indoor -----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("width", "height", "radius", "branches", "seed"),
    [(50, 50, 5, 50, 1), (100, 100, 3, 100, 2), (150, 150, 8, 100, 3), (60, 40, 0, 30, 4), (23, 31, 2, 10, 5)],
)
def test_indoor_corridors_are_wide_enough(width: int, height: int, radius: int, branches: int, seed: int) -> None:
    env = RandomIndoorGrid(width=width, height=height, corridor_radius=radius, branches=branches, seed=seed)
    free = ~env.occupied
    span = 2 * radius + 1
    assert len(env.corridors) == branches
    carved = np.zeros_like(free)
    for i_min, j_min, i_max, j_max in env.corridors:
        assert i_max - i_min + 1 >= span and j_max - j_min + 1 >= span
        assert i_min >= 1 and i_max <= width - 2 and j_min >= 1 and j_max <= height - 2  # inside the border
        carved[j_min : j_max + 1, i_min : i_max + 1] = True
    np.testing.assert_array_equal(carved, free)
    # every free cell lies in a free span × span square: opening with that square changes nothing
    np.testing.assert_array_equal(binary_opening(free, structure=np.ones((span, span), dtype=bool)), free)
    assert env.occupied[0].all() and env.occupied[-1].all() and env.occupied[:, 0].all()
    # and the nodes sit in the middle of their corridors
    distance_cells = env.distance_field_cells
    for x, y, _ in env.nodes:
        assert distance_cells[int(y), int(x)] >= radius + 1


def test_indoor_same_seed_same_grid() -> None:
    first, again, other = (RandomIndoorGrid(seed=s) for s in (3, 3, 4))
    np.testing.assert_array_equal(first.occupied, again.occupied)
    np.testing.assert_array_equal(first.nodes, again.nodes)
    assert not np.array_equal(first.occupied, other.occupied)


def _farthest_pair_as_bench_mr(env: RandomIndoorGrid, robot: Robot) -> tuple[Pose, Pose]:
    """Bench-MR's double loop over nodes, keeping the first strictly larger distance, free poses only."""
    checker = env.collision_checker(robot)
    best = 0.0
    pair = (Pose(0, 0, 0), Pose(0, 0, 0))
    for x, y, yaw in env.nodes:
        start = Pose(x, y, wrap_angle(yaw - math.pi))
        if not checker.is_free(*start):
            continue
        for qx, qy, qyaw in env.nodes:
            goal = Pose(qx, qy, wrap_angle(qyaw))
            if not checker.is_free(*goal):
                continue
            distance = math.hypot(qx - x, qy - y)
            if distance > best:
                best, pair = distance, (start, goal)
    return pair


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5, 6])
def test_indoor_start_goal_is_the_farthest_free_pair(seed: int, point: Robot, car: Robot) -> None:
    env = RandomIndoorGrid(width=100, height=100, corridor_radius=3, branches=100, seed=seed)
    for robot in (point, car):
        start, goal = env.start_goal(robot)
        assert (start, goal) == _farthest_pair_as_bench_mr(env, robot)
        checker = env.collision_checker(robot)
        assert checker.is_free(*start) and checker.is_free(*goal)
        node_yaws = {(x, y): yaw for x, y, yaw in env.nodes}
        assert math.isclose(start.yaw, wrap_angle(node_yaws[(start.x, start.y)] - math.pi))
        assert start.x % 1.0 == 0.5 and goal.y % 1.0 == 0.5


def test_indoor_overrides(point: Robot) -> None:
    env = RandomIndoorGrid(seed=1, start=[25.5, 25.5, 0.0], goal=[30.5, 25.5, 1.0])
    assert env.start_goal(point) == (Pose(25.5, 25.5, 0.0), Pose(30.5, 25.5, 1.0))
    assert env.describe()["parameters"]["goal"] == [30.5, 25.5, 1.0]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"corridor_radius": 24}, "corridor of radius 24"),
        ({"corridor_radius": -1}, "corridor_radius"),
        ({"corridor_radius": 2.5}, "corridor_radius"),
        ({"branches": 0}, "branches"),
        ({"seed": "a"}, "seed"),
        ({"width": 2}, "width"),
        ({"goal": [0.0, None]}, "env.goal"),
    ],
)
def test_indoor_bad_parameters(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        RandomIndoorGrid(**kwargs)


# -- config files -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "cls"), [("random_outdoor", RandomOutdoorGrid), ("random_indoor", RandomIndoorGrid)])
def test_config_lists_every_parameter_with_its_default(name: str, cls: type) -> None:
    path = Path(CONF_DIR) / "env" / f"{name}.yaml"
    node = OmegaConf.load(path)
    raw = OmegaConf.to_container(node, resolve=False)
    assert isinstance(raw, dict)
    assert raw.pop("_target_") == f"{cls.__module__}.{cls.__name__}"
    assert raw.pop("seed") == "${seed}"
    defaults = {key: p.default for key, p in inspect.signature(cls).parameters.items() if key not in ("seed", "name")}
    assert raw == defaults
    root = OmegaConf.create({"seed": 12, "env": node})
    env = build(root.env, "env", name)
    assert isinstance(env, cls)
    assert env.describe()["parameters"]["seed"] == 12
    np.testing.assert_array_equal(env.occupied, cls(seed=12).occupied)


def test_point_robot_config() -> None:
    node = OmegaConf.load(Path(CONF_DIR) / "robot" / "point.yaml")
    robot = build(node, "robot", "point")
    assert robot.is_point and robot.name == "point"
    assert (robot.turning_radius, robot.wheelbase) == (4.0, 1.1)
