"""OmplPlanner: every planner × OMPL steer function on a small easy map, seeding, anytime progress, parameters.

Every test that touches OMPL runs it in a forked child (``run_isolated``), so a crash cannot take pytest down and
the pytest process never creates an OMPL object (a child could then not be seeded).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from limits import CHILD_HARD_LIMIT_S, OVERRUN_S, UNREACHED_LIMIT_S
from omegaconf import OmegaConf
from omegaconf.errors import ConfigKeyError

from benchmr.backends.ompl.planners import OMPL_PLANNERS, REVERSE_EDGE_PLANNERS, OmplPlanner, declared_parameters
from benchmr.backends.ompl.setup import seed_ompl
from benchmr.components import build
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.isolation import run_isolated
from benchmr.objectives.path_length import PathLength
from benchmr.planners.base import PlanResult, Problem
from benchmr.robots import Robot, point_robot, polygon_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import SteerFunction
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

CONF = Path(__file__).resolve().parents[3] / "conf"
START = Pose(5.0, 5.0, 0.0)
GOAL = Pose(35.0, 35.0, math.pi / 2)
TOLERANCE = GoalTolerance(position=0.1, heading=0.1)
PLANNING_STEP = 0.05  # m between OMPL's motion checks: half the dense re-check step, so clipped corners are rare
DENSE_STEP = 0.1  # m
STEERS: dict[str, Callable[[], SteerFunction]] = {
    "linear": LinearSteer,
    "dubins": lambda: DubinsSteer(4.0),
    "reeds_shepp": lambda: ReedsSheppSteer(4.0),
}
CAR = [[2.125, 1.215], [-2.125, 1.215], [-2.125, -1.215], [2.125, -1.215]]


def easy_map() -> GridEnvironment:
    """40 m × 40 m, one 6 m × 16 m block in the middle; start bottom left, goal top right."""
    occupied = np.zeros((40, 40), dtype=bool)
    occupied[12:28, 17:23] = True
    return GridEnvironment(occupied, cell_size=1.0, start=list(START), goal=list(GOAL))


def scenario_for(robot: Robot | None = None, environment: GridEnvironment | None = None) -> Scenario:
    return Scenario(environment or easy_map(), robot or point_robot(), START, GOAL, TOLERANCE)


def plan_in_child(planner: OmplPlanner, steer: SteerFunction, scenario: Scenario, objective: PathLength,
                  time_limit: float, seed: int = 3) -> tuple[PlanResult, np.ndarray]:
    """Seed OMPL and solve in a forked child; return the result and the path densified at DENSE_STEP."""

    def target() -> tuple[PlanResult, np.ndarray]:
        seed_ompl(seed)
        problem = Problem(scenario, steer, scenario.collision_checker, objective, time_limit, PLANNING_STEP, seed)
        result = planner.solve(problem)
        dense = steer.densify(result.waypoints, DENSE_STEP, scenario.robot.circumscribed_radius)
        return result, dense

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "ok", outcome.message
    assert outcome.value is not None
    return outcome.value


def assert_valid_path(result: PlanResult, dense: np.ndarray, scenario: Scenario) -> None:
    """The path starts at the start, is collision free when densified, and an exact one ends at the goal."""
    assert result.waypoints.shape[1] == 3 and len(result.waypoints) >= 2
    assert np.all((result.waypoints[:, 2] >= -math.pi) & (result.waypoints[:, 2] < math.pi))
    np.testing.assert_allclose(result.waypoints[0], list(scenario.start), atol=1e-9)
    assert bool(np.all(scenario.collision_checker.are_free(dense))), "the densified path collides"
    if result.status == "exact":
        end = result.waypoints[-1]
        assert math.hypot(end[0] - scenario.goal.x, end[1] - scenario.goal.y) <= TOLERANCE.position + 1e-9


def combinations() -> list[tuple[str, str]]:
    return [(planner, steer) for planner in OMPL_PLANNERS for steer in STEERS]


@pytest.mark.parametrize(("ompl_name", "steer_name"), combinations())
def test_every_planner_with_every_steer_function(ompl_name: str, steer_name: str) -> None:
    steer = STEERS[steer_name]()
    planner = OmplPlanner(ompl_name, {"num_samples": 200} if ompl_name in ("FMT", "BFMT") else {})
    if steer_name == "dubins" and ompl_name in REVERSE_EDGE_PLANNERS:
        with pytest.raises(ValueError, match=rf"{ompl_name}.*forward-only steer function 'dubins'.*RRTConnect"):
            planner.check_compatible(steer)
        return
    planner.check_compatible(steer)
    scenario = scenario_for()
    time_limit = 0.5
    result, dense = plan_in_child(planner, steer, scenario, PathLength(stop_at_first_solution=True), time_limit)
    slow = ompl_name == "FMT" and steer_name == "dubins"  # FMT with Dubins rarely finishes (wheel notes §2)
    if not slow:
        # Anything but an exact path is acceptable only when the planner ran out of time (a loaded machine).
        assert result.status == "exact" or result.planning_time_s >= time_limit * 0.98, result.message
    if result.status == "failed":
        assert result.waypoints.shape == (0, 3) and result.cost is None
        return
    assert_valid_path(result, dense, scenario)
    assert result.cost is not None and result.cost > 0
    assert result.nodes is not None and result.nodes >= 2
    assert result.collision_checks is not None and result.collision_checks > 0
    # the bridge: every motion along the steer function's kernel, counted
    assert result.steer_calls is not None and result.steer_calls > 0 and result.steer_time_s is not None
    assert result.nearest_metric == steer.nearest_metric.describe()
    assert set(result.parameters) == set(declared_parameters(ompl_name))
    assert result.planning_time_s < time_limit + OVERRUN_S


def test_car_footprint_path_is_collision_free() -> None:
    scenario = scenario_for(polygon_robot("car", CAR))
    result, dense = plan_in_child(OmplPlanner("RRTConnect"), ReedsSheppSteer(4.0), scenario,
                                  PathLength(stop_at_first_solution=True), UNREACHED_LIMIT_S)
    assert result.status == "exact", result.message
    assert_valid_path(result, dense, scenario)


def test_same_seed_gives_the_same_path_and_another_seed_another() -> None:
    scenario = scenario_for()
    runs = {seed: plan_in_child(OmplPlanner("RRT"), ReedsSheppSteer(4.0), scenario,
                                PathLength(stop_at_first_solution=True), UNREACHED_LIMIT_S, seed=seed)[0]
            for seed in (7, 8)}
    again = plan_in_child(OmplPlanner("RRT"), ReedsSheppSteer(4.0), scenario,
                          PathLength(stop_at_first_solution=True), UNREACHED_LIMIT_S, seed=7)[0]
    assert runs[7].status == again.status == "exact"
    np.testing.assert_array_equal(runs[7].waypoints, again.waypoints)
    assert runs[7].nodes == again.nodes
    assert runs[7].waypoints.shape != runs[8].waypoints.shape or not np.array_equal(runs[7].waypoints,
                                                                                      runs[8].waypoints)


def test_anytime_progress_of_rrt_star_uses_the_whole_time_limit() -> None:
    time_limit = 1.5
    result, _ = plan_in_child(OmplPlanner("RRTstar"), ReedsSheppSteer(4.0), scenario_for(), PathLength(),
                              time_limit)
    assert result.status == "exact"
    assert time_limit <= result.planning_time_s < time_limit + OVERRUN_S
    times = [t for t, _ in result.progress]
    costs = [c for _, c in result.progress]
    assert len(result.progress) >= 3
    improvements = costs[:-1]  # the last entry is the final cost at the end of the solve
    assert all(b < a for a, b in itertools.pairwise(improvements)), "one entry per improvement, none repeated"
    assert times == sorted(times)
    assert times[0] < time_limit / 2, "the first solution is stamped when it was found"
    assert all(b <= a + 1e-9 for a, b in itertools.pairwise(costs)), "the best cost never rises"
    assert result.progress[-1] == (result.planning_time_s, result.cost)
    assert all(math.isfinite(c) for c in costs)


@pytest.mark.parametrize("ompl_name", ["PRM", "PRMstar", "BITstar"])
def test_roadmap_and_batch_planners_stop_at_the_time_limit(ompl_name: str) -> None:
    """PRM/PRMstar run a second C++ thread: they must neither deadlock nor overrun (C++ timed condition)."""
    time_limit = 1.0
    result, dense = plan_in_child(OmplPlanner(ompl_name), ReedsSheppSteer(4.0), scenario_for(), PathLength(),
                                  time_limit)
    assert time_limit * 0.98 <= result.planning_time_s < time_limit + OVERRUN_S
    assert result.status == "exact"
    assert_valid_path(result, dense, scenario_for())
    if ompl_name == "PRM":
        assert result.progress == []  # not an optimizing planner
    elif ompl_name == "PRMstar":
        assert result.progress == [(result.planning_time_s, result.cost)]  # its best cost is not bound
    else:
        assert len(result.progress) >= 2


def test_cost_threshold_stops_early_only_when_reached() -> None:
    scenario = scenario_for()
    loose, _ = plan_in_child(OmplPlanner("RRTstar"), ReedsSheppSteer(4.0), scenario,
                             PathLength(cost_threshold=1000.0), UNREACHED_LIMIT_S)
    tight, _ = plan_in_child(OmplPlanner("RRTstar"), ReedsSheppSteer(4.0), scenario,
                             PathLength(cost_threshold=1.0), 1.0)
    assert loose.status == "exact" and loose.planning_time_s < UNREACHED_LIMIT_S / 4
    assert tight.status == "exact" and tight.planning_time_s >= 1.0 * 0.98


def test_parameters_are_set_and_read_back() -> None:
    planner = OmplPlanner("RRT", {"range": 5.0, "goal_bias": 0.2, "intermediate_states": False})
    assert planner.changed_params() == {"range": 5.0, "goal_bias": 0.2}
    result, _ = plan_in_child(planner, LinearSteer(), scenario_for(), PathLength(), 1.0)
    assert result.parameters == {"range": 5.0, "goal_bias": 0.2, "intermediate_states": False}
    automatic, _ = plan_in_child(OmplPlanner("RRTstar"), LinearSteer(), scenario_for(),
                                 PathLength(stop_at_first_solution=True), 1.0)
    # range 0 means "chosen at setup": 0.2 × the maximum extent (the diagonal plus 0.5·π for SO(2))
    assert automatic.parameters["range"] == pytest.approx(0.2 * (math.hypot(40, 40) + 0.5 * math.pi), rel=1e-4)
    assert automatic.parameters["use_k_nearest"] is True


def test_unreachable_goal_gives_an_approximate_path() -> None:
    occupied = np.zeros((40, 40), dtype=bool)
    occupied[30:40, 30:40] = True
    occupied[31:39, 31:39] = False  # a walled room around the goal
    scenario = scenario_for(environment=GridEnvironment(occupied, 1.0, list(START), list(GOAL)))
    result, dense = plan_in_child(OmplPlanner("RRT"), ReedsSheppSteer(4.0), scenario, PathLength(), 0.3)
    assert result.status == "approximate"
    assert "approximate solution" in result.message
    assert_valid_path(result, dense, scenario)


def test_unknown_parameter_lists_the_valid_ones() -> None:
    with pytest.raises(ValueError, match=r"planner RRT: unknown parameter 'rang'; valid parameters: goal_bias, "
                                         r"intermediate_states, range"):
        OmplPlanner("RRT", {"rang": 1.0})
    with pytest.raises(ValueError, match=r"PRMstar: unknown parameter 'k'.*none"):
        OmplPlanner("PRMstar", {"k": 3})


@pytest.mark.parametrize(("ompl_name", "params", "expected"), [
    ("RRT", {"range": "2.5"}, r"'range' must be a finite number, got '2.5'"),
    ("RRT", {"range": math.inf}, r"'range' must be a finite number"),
    ("RRT", {"intermediate_states": 1}, r"'intermediate_states' must be true or false, got 1"),
    ("FMT", {"num_samples": 2.5}, r"'num_samples' must be an integer >= 0, got 2.5"),
    ("FMT", {"num_samples": True}, r"'num_samples' must be an integer"),
    ("BFMT", {"balanced": True}, r"'balanced' cannot be changed: the ompl wheel binds no setter"),
])
def test_bad_parameter_values_are_refused(ompl_name: str, params: dict[str, Any], expected: str) -> None:
    with pytest.raises(ValueError, match=expected):
        OmplPlanner(ompl_name, params)


def test_unknown_and_broken_planners_are_refused() -> None:
    with pytest.raises(ValueError, match=r"AORRTC is refused: it segfaults"):
        OmplPlanner("AORRTC")
    with pytest.raises(ValueError, match=r"unknown OMPL planner 'RRTsharp'; expected one of RRT, RRTConnect"):
        OmplPlanner("RRTsharp")


def planner_yamls() -> list[Path]:
    return sorted((CONF / "planner").glob("*.yaml"))


def test_there_is_one_yaml_per_ompl_planner() -> None:
    names = {OmegaConf.load(path).get("ompl_name") for path in planner_yamls()}
    assert set(OMPL_PLANNERS) <= names


@pytest.mark.parametrize("path", planner_yamls(), ids=lambda p: p.stem)
def test_planner_yaml_lists_every_declared_parameter_at_its_default(path: Path) -> None:
    node = OmegaConf.load(path)
    if node.get("_target_") != "benchmr.backends.ompl.planners.OmplPlanner":
        pytest.skip("not an OMPL planner")
    planner = build(node, "planner", path.stem)
    assert isinstance(planner, OmplPlanner) and planner.name == path.stem
    declared = declared_parameters(planner.ompl_name)
    params = OmegaConf.to_container(node.params)
    assert isinstance(params, dict) and set(params) == set(declared)
    for key, value in params.items():
        assert type(value).__name__ == declared[key].kind and value == declared[key].default, key
    assert planner.changed_params() == {}
    OmegaConf.set_struct(node, True)
    with pytest.raises(ConfigKeyError):
        OmegaConf.merge(node, OmegaConf.from_dotlist(["params.rang=1"]))


def test_dependent_parameters_are_set_whatever_their_order() -> None:
    """BITstar takes just-in-time sampling only once use_k_nearest is off, which sorts after it."""
    planner = OmplPlanner("BITstar", {"use_just_in_time_sampling": True, "use_k_nearest": False})
    result, _ = plan_in_child(planner, LinearSteer(), scenario_for(), PathLength(stop_at_first_solution=True), 1.0)
    assert result.parameters["use_just_in_time_sampling"] is True
    assert result.parameters["use_k_nearest"] is False


def test_parameters_ompl_refuses_fail_the_run() -> None:
    planner = OmplPlanner("BITstar", {"use_just_in_time_sampling": True})  # refused with k-nearest, the default
    scenario = scenario_for()

    def target() -> PlanResult:
        seed_ompl(1, "none")
        return planner.solve(Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 0.2,
                                     PLANNING_STEP, 1))

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "error"
    assert "OMPL did not accept use_just_in_time_sampling=True (it holds False)" in outcome.message
