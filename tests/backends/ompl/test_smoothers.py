"""OMPL PathSimplifier smoothers on RRT paths: never longer (shortcutting ones), collision free, ends kept.

Everything that touches OMPL runs in a forked child, so this pytest process never creates an OMPL object.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from limits import CHILD_HARD_LIMIT_S
from omegaconf import OmegaConf

from benchmr.backends.ompl.planners import OmplPlanner
from benchmr.backends.ompl.setup import seed_ompl
from benchmr.backends.ompl.smoothers import (
    BSplineSmoother,
    OmplSmoother,
    ReduceVerticesSmoother,
    ShortcutSmoother,
    SimplifyMaxSmoother,
)
from benchmr.components import CONF_DIR, build
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.isolation import run_isolated
from benchmr.objectives.path_length import PathLength
from benchmr.planners.base import Problem
from benchmr.robots import point_robot, polygon_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.smoothers.base import Smoother
from benchmr.smoothers.none import NoSmoother
from benchmr.steering.base import SteerFunction
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

START = Pose(5.0, 5.0, 0.0)
GOAL = Pose(35.0, 35.0, math.pi / 2)
PLANNING_STEP = 0.05  # m
DENSE_STEP = 0.1  # m
STEERS: dict[str, Callable[[], SteerFunction]] = {
    "linear": LinearSteer,
    "dubins": lambda: DubinsSteer(4.0),
    "reeds_shepp": lambda: ReedsSheppSteer(4.0),
}
SHORTENING: list[Callable[[], OmplSmoother]] = [ShortcutSmoother, ReduceVerticesSmoother, SimplifyMaxSmoother]
CAR = [[2.125, 1.215], [-2.125, 1.215], [-2.125, -1.215], [2.125, -1.215]]


def scenario_for(car: bool = False) -> Scenario:
    occupied = np.zeros((40, 40), dtype=bool)
    occupied[12:28, 17:23] = True
    environment = GridEnvironment(occupied, cell_size=1.0, start=list(START), goal=list(GOAL))
    robot = polygon_robot("car", CAR) if car else point_robot()
    return Scenario(environment, robot, START, GOAL, GoalTolerance(0.1, 0.1))


def smooth_in_child(steer: SteerFunction, smoothers: list[Smoother], scenario: Scenario) -> dict[str, Any]:
    """Plan a jagged RRT path (range 4 m), then apply every smoother to it; lengths are state-space lengths."""

    def target() -> dict[str, Any]:
        seed_ompl(11, "error")
        problem = Problem(scenario, steer, scenario.collision_checker, PathLength(stop_at_first_solution=True),
                          2.0, PLANNING_STEP, 11)
        plan = OmplPlanner("RRT", {"range": 4.0}).solve(problem)
        assert plan.status == "exact", plan.message
        out: dict[str, Any] = {"raw": plan.waypoints, "raw_length": length(steer, plan.waypoints)}
        for smoother in smoothers:
            problem.checker.reset_counters()
            result = smoother.smooth(plan.waypoints, problem)
            out[smoother.name] = {
                "result": result,
                "length": length(steer, result.waypoints),
                "dense": steer.densify(result.waypoints, DENSE_STEP, scenario.robot.circumscribed_radius),
                "checks": problem.checker.checks,
            }
        return out

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "ok", outcome.message
    assert outcome.value is not None
    return outcome.value


def length(steer: SteerFunction, waypoints: np.ndarray) -> float:
    return float(sum(steer.distance(a, b) for a, b in itertools.pairwise(waypoints)))


@pytest.mark.parametrize("steer_name", list(STEERS))
def test_smoothers_keep_the_path_valid_and_shortcuts_never_lengthen_it(steer_name: str) -> None:
    steer = STEERS[steer_name]()
    scenario = scenario_for()
    smoothers: list[Smoother] = [make() for make in SHORTENING] + [BSplineSmoother()]
    out = smooth_in_child(steer, smoothers, scenario)
    assert len(out["raw"]) >= 5  # a jagged input, so there is something to shorten
    for smoother in smoothers:
        entry = out[smoother.name]
        result = entry["result"]
        assert "re-validated with path.check(): valid" in result.message, result.message
        assert result.smoothing_time_s > 0
        assert entry["checks"] > 0  # the operation's collision checks, counted by the problem's checker
        np.testing.assert_allclose(result.waypoints[0], out["raw"][0], atol=1e-9)
        np.testing.assert_allclose(result.waypoints[-1], out["raw"][-1], atol=1e-9)
        assert bool(np.all(scenario.collision_checker.are_free(entry["dense"]))), smoother.name
        assert np.all((result.waypoints[:, 2] >= -math.pi) & (result.waypoints[:, 2] < math.pi))
        if not isinstance(smoother, BSplineSmoother):
            assert entry["length"] <= out["raw_length"] + 1e-9, smoother.name
    assert out["shortcut"]["length"] < out["raw_length"]  # it does shorten a jagged path
    assert out["simplify_max"]["length"] < out["raw_length"]
    assert len(out["reduce_vertices"]["result"].waypoints) < len(out["raw"])
    assert len(out["bspline"]["result"].waypoints) > len(out["raw"])  # B-splines subdivide


def test_car_footprint_shortcut_stays_collision_free() -> None:
    scenario = scenario_for(car=True)
    out = smooth_in_child(ReedsSheppSteer(4.0), [ShortcutSmoother()], scenario)
    assert "path.check(): valid" in out["shortcut"]["result"].message
    assert bool(np.all(scenario.collision_checker.are_free(out["shortcut"]["dense"])))
    assert out["shortcut"]["length"] <= out["raw_length"] + 1e-9


def test_short_paths_are_returned_unchanged_without_ompl() -> None:
    scenario = scenario_for()
    problem = Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 1.0, PLANNING_STEP, 0)
    for waypoints in (np.zeros((0, 3)), np.array([[1.0, 2.0, 0.5]])):
        result = ShortcutSmoother().smooth(waypoints, problem)
        np.testing.assert_array_equal(result.waypoints, waypoints.reshape(-1, 3))
        assert result.smoothing_time_s == 0.0 and "nothing to smooth" in result.message


def test_none_smoother_returns_a_copy_in_no_time() -> None:
    scenario = scenario_for()
    problem = Problem(scenario, LinearSteer(), scenario.collision_checker, PathLength(), 1.0, PLANNING_STEP, 0)
    waypoints = np.array([[5.0, 5.0, 0.0], [10.0, 6.0, 0.3], [35.0, 35.0, 1.5]])
    result = NoSmoother().smooth(waypoints, problem)
    np.testing.assert_array_equal(result.waypoints, waypoints)
    assert result.waypoints is not waypoints and result.smoothing_time_s == 0.0
    assert scenario.collision_checker.checks == 0


@pytest.mark.parametrize(("make", "expected"), [
    (lambda: ShortcutSmoother(max_steps=-1), r"smoother shortcut: max_steps must be an integer >= 0"),
    (lambda: ShortcutSmoother(range_ratio=1.5), r"smoother shortcut: range_ratio must be a number in \[0, 1.0\]"),
    (lambda: ReduceVerticesSmoother(max_empty_steps=2.5), r"max_empty_steps must be an integer >= 0"),
    (lambda: BSplineSmoother(min_change=-0.1), r"smoother bspline: min_change must be a number in \[0, inf\]"),
    (lambda: BSplineSmoother(max_steps=True), r"max_steps must be an integer"),
])
def test_bad_parameters_are_refused(make: Callable[[], Smoother], expected: str) -> None:
    with pytest.raises(ValueError, match=expected):
        make()


@pytest.mark.parametrize("name", ["none", "shortcut", "simplify_max", "bspline", "reduce_vertices"])
def test_smoother_yaml_builds_with_bench_mr_defaults(name: str) -> None:
    smoother = build(OmegaConf.load(CONF_DIR / "smoother" / f"{name}.yaml"), "smoother", name)
    assert isinstance(smoother, Smoother) and smoother.name == name
    defaults = {
        "shortcut": {"max_steps": 0, "max_empty_steps": 0, "range_ratio": 0.33, "snap_to_vertex": 0.005},
        "bspline": {"max_steps": 5, "min_change": 0.005},
        "reduce_vertices": {"max_steps": 0, "max_empty_steps": 0, "range_ratio": 0.33},
    }.get(name, {})
    assert {key: getattr(smoother, key) for key in defaults} == defaults
