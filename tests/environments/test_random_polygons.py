"""Random polygon worlds: Bench-MR's convex obstacles, placement, seeding, density and free start/goal."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hydra.utils import instantiate
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.environments.random_polygons import RandomPolygonWorld, create_convex
from benchmr.robots import polygon_robot


def test_create_convex_follows_bench_mr() -> None:
    rng = np.random.default_rng(0)
    for _ in range(50):
        polygon = create_convex(rng, num_points=10, min_width=0.5, min_height=1.0, std_width=2.0, std_height=0.5)
        shape = shapely.Polygon(polygon)
        assert 3 <= len(polygon) <= 10 and shape.is_valid
        assert shape.convex_hull.area == pytest.approx(shape.area)  # convex
        # every drawn point is pushed out of the (min_width, min_height) box about the centre
        assert np.all(np.abs(polygon[:, 0]) >= 0.5) and np.all(np.abs(polygon[:, 1]) >= 1.0)
        x, y = polygon[:, 0], polygon[:, 1]
        assert np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0  # counter-clockwise


def test_same_seed_same_world_other_seed_other_world() -> None:
    first, again, other = RandomPolygonWorld(seed=7), RandomPolygonWorld(seed=7), RandomPolygonWorld(seed=8)
    assert len(first.obstacles) == len(again.obstacles)
    for a, b in zip(first.obstacles, again.obstacles, strict=True):
        np.testing.assert_array_equal(a, b)
    assert len(first.obstacles) != len(other.obstacles) or any(
        a.shape != b.shape or not np.allclose(a, b) for a, b in zip(first.obstacles, other.obstacles, strict=True)
    )


def test_lattice_and_uniform_counts() -> None:
    lattice = RandomPolygonWorld(seed=1, keep_free_radius=0.0)
    assert len(lattice.obstacles) == 7 * 7  # sites 0, 15, ..., 90 in x and y, as Bench-MR's notebook
    uniform = RandomPolygonWorld(seed=1, placement="uniform", count=25, keep_free_radius=0.0)
    assert len(uniform.obstacles) == 25
    centres = np.array([p.mean(axis=0) for p in uniform.obstacles])
    assert np.all((centres > -5) & (centres < 105))


def test_density_thins_the_same_field() -> None:
    full = RandomPolygonWorld(seed=3, keep_free_radius=0.0)
    half = RandomPolygonWorld(seed=3, density=0.5, keep_free_radius=0.0)
    assert 10 < len(half.obstacles) < 40
    full_keys = {p.tobytes() for p in full.obstacles}
    assert all(p.tobytes() in full_keys for p in half.obstacles)
    assert RandomPolygonWorld(seed=3, density=0.0).obstacles == []


@pytest.mark.parametrize("placement", ["lattice", "uniform"])
def test_start_and_goal_are_free_for_both_shipped_robots(placement: str) -> None:
    robots = [polygon_robot("car", "car.svg"), polygon_robot("warehouse_robot", "warehouse_robot.svg")]
    assert max(r.circumscribed_radius for r in robots) <= 3.0
    removed = 0
    for seed in range(25):
        env = RandomPolygonWorld(seed=seed, placement=placement, count=80, jitter=6.0)
        removed += env.removed_near_start_goal
        start, goal = env.start_goal(robots[0])
        assert env.clearance(np.array([start[:2], goal[:2]])).min() >= 3.0
        for robot in robots:
            for yaw in np.linspace(-math.pi, math.pi, 9):
                poses = np.array([[start.x, start.y, yaw], [goal.x, goal.y, yaw]])
                assert env.collision_checker(robot).are_free(poses).all()
    assert removed > 0  # the rule was exercised


def test_defaults_match_the_notebook_example() -> None:
    env = RandomPolygonWorld(seed=0)
    b = env.bounds
    assert (b.x_min, b.y_min, b.x_max, b.y_max) == (0.0, 0.0, 100.0, 100.0)
    assert env.start == (10.0, 10.0, math.pi / 4) and env.goal == (90.0, 82.0, math.pi / 4)
    described = env.describe()
    assert described["kind"] == "polygon" and described["parameters"]["seed"] == 0
    assert 0.02 < described["obstacle_fraction"] < 0.3


def test_bad_parameters_are_named() -> None:
    with pytest.raises(ValueError, match="placement must be one of lattice, uniform"):
        RandomPolygonWorld(seed=0, placement="grid")
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        RandomPolygonWorld(seed=-1)
    with pytest.raises(ValueError, match=r"density must be in \[0, 1\]"):
        RandomPolygonWorld(seed=0, density=1.5)
    with pytest.raises(ValueError, match="spacing must be > 0"):
        RandomPolygonWorld(seed=0, spacing=0.0)
    with pytest.raises(ValueError, match="num_points must be an integer >= 3"):
        RandomPolygonWorld(seed=0, num_points=2)


def test_config_builds_with_the_run_seed() -> None:
    root = OmegaConf.create({"seed": 5, "env": OmegaConf.load(CONF_DIR / "env" / "random_polygons.yaml")})
    env = build(root.env, "env", "random_polygons")
    assert isinstance(env, RandomPolygonWorld) and env.describe()["parameters"]["seed"] == 5
    same = instantiate(root.env, _convert_="all")
    assert len(same.obstacles) == len(env.obstacles)
