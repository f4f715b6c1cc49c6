"""Grid planners: A* equals the Moving AI optimal lengths with a point robot; Theta* is never longer than A*;
both give headings along the path, start and end exactly and re-check collision free (point and footprint)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lattice.scenarios import problem_of

from benchmr.data_files import DATA_DIR
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.moving_ai import MovingAiGrid, read_scenarios
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.planners.grid import GridSearchPlanner, travel_poses
from benchmr.robots import Robot, point_robot
from benchmr.scenario import GoalTolerance, Pose, Scenario
from benchmr.steering.linear import LinearSteer

MAPS = [("Berlin_0_256", 12), ("Denver_1_256", 12), ("Boston_1_1024", 4)]
ASTAR = GridSearchPlanner("astar")
THETASTAR = GridSearchPlanner("thetastar", any_angle=True)


def rows_of(name: str, count: int) -> list[int]:
    rows = len(read_scenarios(DATA_DIR / "moving_ai_scenarios" / f"{name}.map.scen"))
    return sorted(set(np.linspace(0, rows - 1, count).astype(int).tolist()))


def length(poses: np.ndarray) -> float:
    return float(np.sum(np.hypot(np.diff(poses[:, 0]), np.diff(poses[:, 1]))))


def assert_valid(result, scenario: Scenario) -> None:
    poses = result.path.poses
    assert result.status == "exact"
    assert poses[0] == pytest.approx(np.asarray(scenario.start, dtype=float))
    assert poses[-1] == pytest.approx(np.asarray(scenario.goal, dtype=float))
    dense = result.path.densify(LinearSteer(), 0.05, scenario.robot.circumscribed_radius)
    assert scenario.collision_checker.are_free(dense).all()
    steps = np.diff(poses[:, :2], axis=0)
    moving = np.hypot(steps[:, 0], steps[:, 1]) > 1e-9
    # on every straight segment the heading is the direction of travel
    travel = np.arctan2(steps[moving, 1], steps[moving, 0])
    assert np.allclose(np.cos(poses[:-1][moving, 2] - travel), 1.0)
    assert np.allclose(np.cos(poses[1:][moving, 2] - travel), 1.0)


@pytest.mark.parametrize(("name", "count"), MAPS)
def test_astar_equals_the_scenario_files_optimal_length_and_thetastar_is_never_longer(name: str,
                                                                                         count: int) -> None:
    for row in rows_of(name, count):
        environment = MovingAiGrid(map=f"{name}.map", scenario=row)
        start, goal = environment.start_goal(point_robot())
        scenario = Scenario(environment, point_robot(), start, goal, GoalTolerance())
        a = ASTAR.solve(problem_of(scenario, 30.0))
        assert environment.reference_length is not None
        assert length(a.path.poses) == pytest.approx(environment.reference_length, abs=1e-6), f"{name} row {row}"
        assert_valid(a, scenario)
        t = THETASTAR.solve(problem_of(scenario, 30.0))
        assert length(t.path.poses) <= length(a.path.poses) + 1e-9, f"{name} row {row}"
        assert_valid(t, scenario)
        assert a.nodes and a.nodes > 0 and t.collision_checks and t.collision_checks > 0


def test_thetastar_goes_straight_across_an_empty_map() -> None:
    grid = GridEnvironment(np.zeros((10, 10), dtype=bool))
    scenario = Scenario(grid, point_robot(), Pose(0.5, 0.5, 0.0), Pose(7.5, 3.5, 0.0), GoalTolerance())
    result = THETASTAR.solve(problem_of(scenario))
    assert length(result.path.poses) == pytest.approx(math.hypot(7, 3))
    assert ASTAR.solve(problem_of(scenario)).cost == pytest.approx(4 + 3 * math.sqrt(2))


@pytest.mark.parametrize("planner", [ASTAR, THETASTAR], ids=["astar", "thetastar"])
def test_a_footprint_keeps_its_circumscribed_disc_clear(planner: GridSearchPlanner) -> None:
    occupied = np.zeros((20, 20), dtype=bool)
    occupied[0:14, 8:10] = True
    box = Robot("box", footprint=np.array([[-0.9, -0.5], [1.2, -0.5], [1.2, 0.5], [-0.9, 0.5]]))
    scenario = Scenario(GridEnvironment(occupied), box, Pose(3.5, 3.5, 0.0), Pose(15.5, 3.5, 0.0),
                        GoalTolerance())
    result = planner.solve(problem_of(scenario))
    assert_valid(result, scenario)
    assert result.path.poses[:, 1].max() > 14.0 + box.circumscribed_radius - 0.5


@pytest.mark.parametrize("planner", [ASTAR, THETASTAR], ids=["astar", "thetastar"])
def test_polygon_worlds_are_searched_on_their_raster(planner: GridSearchPlanner) -> None:
    world = PolygonEnvironment([[[3, 0], [4, 0], [4, 6], [3, 6]]], bounds=[0, 0, 8, 8], resolution=0.25)
    scenario = Scenario(world, point_robot(), Pose(1.0, 1.0, 0.0), Pose(7.0, 1.0, 0.0), GoalTolerance())
    result = planner.solve(problem_of(scenario))
    assert_valid(result, scenario)


def test_a_walled_off_goal_fails_cleanly() -> None:
    occupied = np.zeros((6, 6), dtype=bool)
    occupied[:, 3] = True
    scenario = Scenario(GridEnvironment(occupied), point_robot(), Pose(0.5, 0.5, 0.0), Pose(5.5, 0.5, 0.0),
                        GoalTolerance())
    result = ASTAR.solve(problem_of(scenario))
    assert result.status == "failed" and "no path" in result.message


def test_travel_poses_turn_in_place_at_each_vertex() -> None:
    poses = travel_poses(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), 0.5, 2.0)
    assert poses.tolist() == [[0, 0, 0.5], [0, 0, 0], [1, 0, 0], [1, 0, math.pi / 2], [1, 1, math.pi / 2],
                              [1, 1, 2.0]]
