"""OMPL's control RRT, EST and KPIECE1 with benchmr's models (benchmr.backends.ompl.control).

Every solve runs in a forked child (``run_isolated``): the pytest process never creates an OMPL object.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from dynamics.problems import replayed_end, trivial_problem

from benchmr.backends.ompl.control import CONTROL_PARAMETERS, OmplControlPlanner
from benchmr.backends.ompl.setup import seed_ompl
from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer, PropagationSteer
from benchmr.isolation import run_isolated
from benchmr.planners.base import PlanResult
from benchmr.steering.linear import LinearSteer


def in_child(target: Callable[[], Any], seed: int = 0) -> Any:
    def body() -> Any:
        seed_ompl(seed, "error")
        return target()

    outcome = run_isolated(body, hard_limit_s=120.0)
    assert outcome.status == "ok", outcome.message
    return outcome.value


def solve(planner: OmplControlPlanner, steer: PropagationSteer, time_limit: float = 1.0, seed: int = 0,
          tolerance: float | None = 0.5) -> tuple[PlanResult, np.ndarray]:
    def target() -> tuple[PlanResult, np.ndarray]:
        problem = trivial_problem(steer, time_limit=time_limit, seed=seed, tolerance=tolerance)
        result = planner.solve(problem)
        end = replayed_end(steer, problem, result) if result.controls is not None else np.zeros(0)
        return result, end

    return in_child(target, seed)


@pytest.mark.parametrize("ompl_name", list(CONTROL_PARAMETERS))
@pytest.mark.parametrize("steer", [KinematicCarSteer(), KinematicSingleTrackSteer()], ids=lambda s: s.name)
def test_every_control_planner_plans_with_both_models(ompl_name: str, steer: PropagationSteer) -> None:
    result, end = solve(OmplControlPlanner(ompl_name), steer)
    assert result.status in ("exact", "approximate"), result.message
    problem = trivial_problem(steer, tolerance=0.5)
    poses = result.path.poses
    assert np.allclose(poses[0], problem.scenario.start)
    assert np.allclose(end[:3], poses[-1], atol=1e-9)  # the path is the integration of the recorded controls
    assert result.controls is not None
    controls, durations = result.controls[:, :-1], result.controls[:, -1]
    assert np.all(controls >= steer.model.control_low) and np.all(controls <= steer.model.control_high)
    assert np.all(durations >= 0.1 - 1e-9) and np.all(durations <= 1.0 + 1e-9)
    assert problem.scenario.collision_checker.are_free(result.path.densify(steer, 0.05, 0.0)).all()
    if result.status == "exact":
        assert problem.scenario.reaches_goal(poses[-1])
    assert result.steer_calls and result.collision_checks and result.collision_checks > result.steer_calls


def test_rrt_reaches_a_wide_goal_exactly_and_the_same_seed_gives_the_same_path() -> None:
    planner = OmplControlPlanner("RRT", {"goal_bias": 0.2})
    first, _ = solve(planner, KinematicCarSteer(), time_limit=3.0, seed=2, tolerance=1.0)
    again, _ = solve(planner, KinematicCarSteer(), time_limit=3.0, seed=2, tolerance=1.0)
    assert first.status == "exact", first.message
    assert np.array_equal(first.path.poses, again.path.poses)
    assert first.parameters["goal_bias"] == pytest.approx(0.2)


def test_bad_configuration_and_pose_to_pose_steering_are_refused_in_one_line() -> None:
    with pytest.raises(ValueError, match="SST and PDST"):
        OmplControlPlanner("SST")
    with pytest.raises(ValueError, match="no setter"):
        OmplControlPlanner("KPIECE1", {"border_fraction": 0.5})
    with pytest.raises(ValueError, match="unknown parameter"):
        OmplControlPlanner("RRT", {"range": 1.0})
    with pytest.raises(ValueError, match="steer=kinematic_car") as error:
        OmplControlPlanner("EST").check_compatible(LinearSteer())
    assert "\n" not in str(error.value)
