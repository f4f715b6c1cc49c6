"""benchmr's objectives translated to OMPL: cost thresholds, C++ path length for exact metrics, the bridge's
steer-length objective otherwise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.backends.ompl.objectives import cost_threshold, is_python_objective, ompl_objective
from benchmr.core.problem import Problem
from benchmr.environments.grid import GridEnvironment
from benchmr.isolation import run_isolated
from benchmr.objectives.base import Objective
from benchmr.objectives.path_length import PathLength
from benchmr.robots import point_robot
from benchmr.scenario import Scenario
from benchmr.steering.base import SteerFunction
from benchmr.steering.linear import LinearSteer


def problem(objective: Objective, steer: SteerFunction | None = None) -> Problem:
    grid = GridEnvironment(np.zeros((10, 10), dtype=bool), start=[1.5, 1.5, 0.0], goal=[8.5, 8.5, 0.0])
    scenario = Scenario(grid, point_robot(), *grid.start_goal(point_robot()))
    return Problem(scenario, steer or LinearSteer(), scenario.collision_checker, objective, 1.0, 0.1, 0)


def test_cost_threshold_rules() -> None:
    assert cost_threshold(PathLength()) == 0.0  # no path length is below 0: never satisfied
    assert cost_threshold(PathLength(stop_at_first_solution=True)) == math.inf
    assert cost_threshold(PathLength(cost_threshold=50.0, stop_at_first_solution=True)) == math.inf
    above = cost_threshold(PathLength(cost_threshold=50.0))
    assert above > 50.0 and math.nextafter(above, 0.0) == 50.0  # OMPL's strict "<" becomes "at or below"
    with pytest.raises(ValueError, match="cost_threshold must be >= 0 or null"):
        PathLength(cost_threshold=-1.0)


def test_ompl_objective_carries_the_threshold() -> None:
    def target() -> tuple[float, float, bool, bool]:
        from ompl import base as ob

        space_information = ob.SpaceInformation(ob.SE2StateSpace())
        objective = ompl_objective(problem(PathLength(cost_threshold=50.0)), space_information, "test")
        never = ompl_objective(problem(PathLength()), space_information, "test")
        return (objective.getCostThreshold().value(), never.getCostThreshold().value(),
                objective.isSatisfied(ob.Cost(50.0)), never.isSatisfied(ob.Cost(1e-9)))

    outcome = run_isolated(target, hard_limit_s=30.0)
    assert outcome.status == "ok", outcome.message
    threshold, never_threshold, satisfied_at_50, never_satisfied = outcome.value  # type: ignore[misc]
    assert threshold == pytest.approx(50.0) and never_threshold == 0.0
    assert satisfied_at_50 and not never_satisfied


class ApproximateLinear(LinearSteer):
    """Linear curves whose metric is declared approximate: the backend must measure the curves itself."""

    @property
    def nearest_metric(self):  # type: ignore[no-untyped-def]
        return super().nearest_metric._replace(exact=False)


def test_path_length_along_non_exact_metrics_is_measured_by_the_steer_function() -> None:
    def target() -> tuple[str, float, int]:
        from ompl import base as ob

        space_information = ob.SpaceInformation(ob.SE2StateSpace())
        task = problem(PathLength(), ApproximateLinear())
        objective = ompl_objective(task, space_information, "test")
        a, b = space_information.allocState(), space_information.allocState()
        a.setX(0.0), a.setY(0.0), a.setYaw(0.0)
        b.setX(3.0), b.setY(4.0), b.setYaw(1.0)
        return type(objective).__name__, objective.motionCost(a, b).value(), task.motion.counters.steer_calls

    name, cost, calls = run_isolated(target, hard_limit_s=30.0).value  # type: ignore[misc]
    assert name == "SteerLengthObjective"
    assert cost == pytest.approx(5.0 + 0.5 * 1.0) and calls == 1
    assert is_python_objective(problem(PathLength(), ApproximateLinear()))
    assert not is_python_objective(problem(PathLength()))
