"""CHOMP on the distance field: the cost falls over the iterations, ends stay, obstacles are pushed away."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.core.problem import Problem
from benchmr.environments.base import Environment
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.metrics.formulas import densify_straight
from benchmr.objectives.path_length import PathLength
from benchmr.robots import Robot, point_robot, polygon_robot
from benchmr.scenario import Scenario
from benchmr.smoothers.chomp import (
    ChompCost,
    ChompSmoother,
    ClearanceLattice,
    body_circles,
    resample_by_arc_length,
    with_headings,
)
from benchmr.steering.linear import LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

START, GOAL = [2.0, 10.0, 0.0], [38.0, 10.0, 0.0]


def grid() -> GridEnvironment:
    occupied = np.zeros((20, 40), dtype=bool)
    occupied[0:8, 18:22] = True  # a block just below the straight line y = 10
    return GridEnvironment(occupied, start=START, goal=GOAL)


def polygons() -> PolygonEnvironment:
    return PolygonEnvironment([[[18, 0], [22, 0], [22, 8], [18, 8]]], bounds=[0, 0, 40, 20], start=START, goal=GOAL)


def problem(environment: Environment) -> Problem:
    scenario = Scenario(environment, point_robot(), *environment.start_goal(point_robot()))
    return Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 1.0, 0.1, 0)


@pytest.mark.parametrize("environment", [grid(), polygons()], ids=["grid", "polygon"])
def test_cost_decreases_and_the_path_moves_away_from_the_obstacle(environment: Environment) -> None:
    task = problem(environment)
    wiggly = np.array([START, [10.0, 12.0, 0.0], [20.0, 9.0, 0.0], [30.0, 11.0, 0.0], GOAL])
    chomp = ChompSmoother()
    result = chomp.smooth(wiggly, task)
    costs = np.array(chomp.costs)
    assert len(costs) > 5 and np.all(np.diff(costs) < 0)  # strictly decreasing over the iterations
    assert costs[-1] < 0.8 * costs[0]
    poses = result.waypoints
    assert len(poses) == 102
    assert np.array_equal(poses[0], wiggly[0]) and np.array_equal(poses[-1], wiggly[-1])
    before = float(np.min(environment.clearance(resample_by_arc_length(LinearSteer().densify(wiggly, 0.05)[:, :2],
                                                                          102))))
    after = float(np.min(environment.clearance(poses[:, :2])))
    assert after > before + 0.2  # pushed away from the block below
    assert "iterations" in result.message and "collision free" in result.message


def test_headings_follow_the_path() -> None:
    t = np.linspace(0.0, math.pi / 2, 50)
    xy = np.column_stack([10 * np.sin(t), 10 * (1 - np.cos(t))])
    poses = with_headings(xy, 0.0, math.pi / 2)
    assert poses[0, 2] == 0.0 and poses[-1, 2] == math.pi / 2
    assert np.allclose(poses[1:-1, 2], t[1:-1], atol=0.01)


def test_bad_parameters_name_the_key() -> None:
    with pytest.raises(ValueError, match="nodes must be an integer >= 1"):
        ChompSmoother(nodes=0)
    with pytest.raises(ValueError, match="epsilon must be > 0"):
        ChompSmoother(epsilon=0.0)
    with pytest.raises(ValueError, match="circles must be an integer >= 1"):
        ChompSmoother(circles=0)


def test_yaml_has_bench_mr_parameters() -> None:
    smoother = build(OmegaConf.load(CONF_DIR / "smoother" / "chomp.yaml"), "smoother", "chomp")
    assert isinstance(smoother, ChompSmoother)
    assert (smoother.nodes, smoother.alpha, smoother.epsilon, smoother.gamma, smoother.error_tolerance,
            smoother.max_iterations) == (100, 0.05, 4.0, 0.8, 1e-6, 1500)
    assert (smoother.circles, smoother.check_every) == (4, 10)


# -- the body: circles covering the footprint, their cost through the pose, the car on parking1 ----------------------

CAR = polygon_robot("car", "car.svg")
#: a non-convex, off-centre footprint (an L), longer along y
ELL = np.array([[-0.4, -1.0], [0.9, -1.0], [0.9, -0.3], [0.2, -0.3], [0.2, 2.2], [-0.4, 2.2]])


@pytest.mark.parametrize("footprint", [CAR.footprint, ELL], ids=["car", "L"])
@pytest.mark.parametrize("count", [1, 2, 4, 7])
def test_the_circles_contain_the_footprint(footprint: np.ndarray, count: int) -> None:
    body = body_circles(footprint, count)
    assert len(body.radii) == count and np.all(body.radii > 0)
    segments = 64  # a polygon with this many sides circumscribing each circle contains the circle
    disks = [shapely.Point(c).buffer(r / math.cos(math.pi / (4 * segments)), quad_segs=segments)
             for c, r in zip(body.centres, body.radii, strict=True)]
    polygon = shapely.Polygon(footprint)
    assert polygon.difference(shapely.union_all(disks)).area < 1e-12 * polygon.area
    # independently: every point of a fine sample of the footprint lies in some circle
    x_min, y_min, x_max, y_max = polygon.bounds
    xs, ys = np.meshgrid(np.linspace(x_min, x_max, 120), np.linspace(y_min, y_max, 120))
    points = np.column_stack([xs.ravel(), ys.ravel()])
    points = points[shapely.contains_xy(polygon, points[:, 0], points[:, 1])]
    gaps = np.hypot(*(points[:, None, :] - body.centres[None]).transpose(2, 0, 1)) - body.radii
    assert np.all(gaps.min(axis=1) <= 1e-12)
    # a covering by more circles is tighter: the circles' area shrinks towards the footprint's
    assert np.sum(np.pi * body.radii**2) >= polygon.area


def test_more_circles_cover_the_car_more_tightly() -> None:
    overhang = [float(np.max(body_circles(CAR.footprint, n).radii)) - 1.21693 for n in (1, 2, 4, 8)]
    assert overhang == sorted(overhang, reverse=True) and overhang[2] < 0.12


def test_a_point_robot_is_one_circle_of_radius_zero() -> None:
    body = body_circles(None, 4)
    assert body.centres.tolist() == [[0.0, 0.0]] and body.radii.tolist() == [0.0]


def disk_field() -> ClearanceLattice:
    """The distance (m) to a disk of radius 1.5 m about (5, 1), sampled every 0.1 m."""
    xs, ys = np.meshgrid(np.arange(-5.0, 20.0, 0.1), np.arange(-5.0, 10.0, 0.1))
    return ClearanceLattice(np.ascontiguousarray(np.hypot(xs - 5.0, ys - 1.0) - 1.5), (-5.0, -5.0), 0.1)


def test_the_lattice_passes_through_its_samples_and_is_smooth_between() -> None:
    field = disk_field()
    assert field(np.array([[5.0, 3.0], [7.5, 1.0]])) == pytest.approx([0.5, 1.0], abs=1e-12)
    # between samples the bicubic interpolant of a smooth function is close to it
    rng = np.random.default_rng(1)
    points = rng.uniform([0.0, 3.0], [10.0, 8.0], size=(200, 2))
    assert np.allclose(field(points), np.hypot(points[:, 0] - 5.0, points[:, 1] - 1.0) - 1.5, atol=1e-4)


def paths() -> list[np.ndarray]:
    rng = np.random.default_rng(0)
    wiggly = np.column_stack([np.linspace(0.0, 10.0, 12), rng.normal(0.0, 0.5, 12) + 3.0])
    # forward along y = 3 to x = 6, then reversing up to the left: a cusp at (6, 3)
    cusp = np.column_stack([np.r_[np.linspace(0.0, 6.0, 7), np.linspace(5.5, 3.0, 6)],
                            np.r_[np.full(7, 3.0), np.linspace(3.3, 5.0, 6)]])
    return [wiggly, cusp]


@pytest.mark.parametrize("robot", [CAR, point_robot()], ids=["car", "point"])
@pytest.mark.parametrize("which", [0, 1], ids=["wiggly", "cusp"])
def test_the_gradient_is_the_cost_s_derivative(robot: Robot, which: int) -> None:
    xi = paths()[which]
    cost = ChompCost(ChompSmoother(), disk_field(), body_circles(robot.footprint, 4), 0.3, -0.2)
    analytic = cost.gradient(xi)
    numeric = np.zeros_like(analytic)
    e = 1e-6
    for i in range(1, len(xi) - 1):
        for axis in range(2):
            plus, minus = xi.copy(), xi.copy()
            plus[i, axis] += e
            minus[i, axis] -= e
            numeric[i - 1, axis] = (cost.total(plus) - cost.total(minus)) / (2 * e)
    assert np.max(np.abs(numeric)) > 1.0  # the obstacle is near: the test sees its term
    assert np.max(np.abs(analytic - numeric)) < 1e-6 * np.max(np.abs(numeric))


def test_headings_stay_with_the_body_through_a_cusp() -> None:
    poses = with_headings(paths()[1], 0.0, math.radians(-34.0))
    # forward along +x, then backing up towards the upper left: the nose keeps pointing down-right
    assert np.allclose(poses[1:6, 2], 0.0, atol=1e-12)
    assert np.allclose(poses[8:-1, 2], math.atan2(-(5.0 - 3.3), 2.5), atol=1e-9)  # 5 -> 3 m along x
    assert -0.6 < poses[6, 2] < 0.0 and -0.6 < poses[7, 2] < 0.0  # the cusp and the next pose: in between


#: RRT's waypoints (Reeds-Shepp, seed 2) for parking1's pair 4: lane end -> slot A, nose in
PARKING_WAYPOINTS = np.array([[16.0, -7.27, 3.14], [10.996091, -9.587326, -2.605283],
                              [8.796492, -11.240706, -1.208357], [9.0, -11.72, -1.58]])


def swept_footprints_collide(environment: PolygonEnvironment, poses: np.ndarray) -> bool:
    """Independent re-check (shapely): the car's footprint at poses 0.01 m (and 0.005 rad) apart meets an obstacle."""
    dense = densify_straight(poses, 0.01, rotation_radius=CAR.circumscribed_radius)
    bodies = shapely.polygons([CAR.footprint_at(*pose) for pose in dense])
    return bool(np.any(shapely.area(shapely.intersection(bodies, environment.obstacle_union)) > 1e-9))


def test_the_car_on_parking1_is_smoothed_collision_free_where_the_point_version_collides() -> None:
    environment = build(OmegaConf.merge(OmegaConf.load(CONF_DIR / "env" / "parking1.yaml"), {"scenario": 4}),
                        "env", "parking1")
    steer = ReedsSheppSteer(turning_radius=4.0)
    start, goal = environment.start_goal(CAR)
    assert np.allclose(PARKING_WAYPOINTS[[0, -1]], [list(start), list(goal)])
    assert not swept_footprints_collide(environment, steer.densify(PARKING_WAYPOINTS, 0.01))  # the input is free

    def smoothed(robot: Robot) -> tuple[np.ndarray, str]:
        scenario = Scenario(environment, robot, start, goal)
        task = Problem(scenario, steer, scenario.collision_checker, PathLength(), 1.0, 0.1, 0)
        result = ChompSmoother().smooth(PARKING_WAYPOINTS, task)
        return result.waypoints, result.message

    as_point, _ = smoothed(point_robot())
    assert swept_footprints_collide(environment, as_point)  # CHOMP blind to the body drives the car into a car
    with_body, message = smoothed(CAR)
    assert "circle(s)" in message and "collision free when joined" in message and "optimum collides" not in message
    assert not swept_footprints_collide(environment, with_body)
    assert np.allclose(with_body[[0, -1]], PARKING_WAYPOINTS[[0, -1]], rtol=0.0, atol=1e-12)
    length = float(np.sum(np.hypot(*np.diff(with_body[:, :2], axis=0).T)))
    assert length < float(np.sum(np.hypot(*np.diff(steer.densify(PARKING_WAYPOINTS, 0.01)[:, :2], axis=0).T)))
