"""benchmr's objectives translated to OMPL: cost thresholds, C++ path length for exact metrics, the bridge's
steer-length objective otherwise."""

from __future__ import annotations

import math

import numpy as np
import pytest
from limits import CHILD_HARD_LIMIT_S, UNREACHED_LIMIT_S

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

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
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

    name, cost, calls = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S).value  # type: ignore[misc]
    assert name == "SteerLengthObjective"
    assert cost == pytest.approx(5.0 + 0.5 * 1.0) and calls == 1
    assert is_python_objective(problem(PathLength(), ApproximateLinear()))
    assert not is_python_objective(problem(PathLength()))


# --- clearance, curvature and weighted sums (issue 11) -----------------------------------------------------


def block_map() -> GridEnvironment:
    """40 m × 40 m with a 10 m × 10 m block in the middle: the short way hugs a corner, the safe way does not."""
    occupied = np.zeros((40, 40), dtype=bool)
    occupied[15:25, 15:25] = True
    return GridEnvironment(occupied, start=[5.5, 5.5, 0.0], goal=[34.5, 34.5, 0.0])


def solve_seed(planner_name: str, objective: Objective, seed: int, time_limit: float = 0.5,
               steer: SteerFunction | None = None, sampler: str = "uniform",
               params: dict[str, object] | None = None) -> tuple[str, float | None, float | None, dict[str, object]]:
    """Plan on the block map in a fresh child seeded with ``seed``: (status, min clearance metric of the
    evaluated path, its objective cost as the record holds it, planner parameters)."""
    from benchmr.backends.ompl.planners import OmplPlanner, final_objective_cost
    from benchmr.backends.ompl.setup import seed_ompl
    from benchmr.core.path import WaypointPath
    from benchmr.metrics import evaluate

    environment = block_map()
    scenario = Scenario(environment, point_robot(), *environment.start_goal(point_robot()))
    chosen = steer or LinearSteer()

    def target() -> tuple[str, float | None, float | None, dict[str, object]]:
        seed_ompl(seed, "none")
        task = Problem(scenario, chosen, scenario.collision_checker, objective, time_limit, 0.1, seed)
        result = OmplPlanner(planner_name, params, sampler=sampler).solve(task)
        if len(result.waypoints) < 2:
            return result.status, None, None, dict(result.parameters)
        states = WaypointPath(result.waypoints).evaluation_states(chosen)
        clearance = evaluate(states, scenario)["min_clearance"]
        return result.status, clearance, final_objective_cost(task, result.path), {"message": result.message}

    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "ok", outcome.message
    return outcome.value  # type: ignore[return-value]


@pytest.mark.parametrize("planner_name", ["PRMstar", "PRM"])
def test_prm_solves_with_a_python_objective_instead_of_deadlocking(planner_name: str) -> None:
    from benchmr.objectives.clearance import MaxMinClearance

    status, clearance, cost, parameters = solve_seed(planner_name, MaxMinClearance(), seed=1, time_limit=2.0)
    assert status == "exact"
    assert cost == clearance  # the final cost the record's message gives is the min_clearance metric
    assert f"objective max_min_clearance optimized: final cost {cost:.6g}" in str(parameters["message"])
    assert "solved with Python's lock released" in str(parameters["message"])
    assert cost is not None and cost > 0.5


def test_clearance_objective_raises_the_median_min_clearance_over_seeds() -> None:
    """RRT* on the same eight seeds with each objective: the clearance objective's paths keep farther from the
    block (median and in most paired seeds); path length hugs its corner."""
    from benchmr.objectives.clearance import MaxMinClearance

    seeds = range(8)
    by_length = [solve_seed("RRTstar", PathLength(), seed)[1] for seed in seeds]
    by_clearance = [solve_seed("RRTstar", MaxMinClearance(), seed)[1] for seed in seeds]
    assert None not in by_length and None not in by_clearance
    assert np.median(by_clearance) > np.median(by_length) + 1.0  # type: ignore[arg-type, operator]
    assert sum(c > s for c, s in zip(by_clearance, by_length, strict=True)) >= 6  # type: ignore[operator]


def test_curvature_and_weighted_objectives_are_measured_along_the_steer_curves() -> None:
    from benchmr.objectives.curvature import MinCurvature
    from benchmr.objectives.weighted_sum import WeightedSum

    for objective in (MinCurvature(), WeightedSum({"path_length": 1.0, "min_curvature": 5.0})):
        # stopped at its first solution, not by a 0.5 s clock that a loaded machine can end before it
        status, _, cost, parameters = solve_seed("BITstar", objective, seed=2, steer=None,
                                                 time_limit=UNREACHED_LIMIT_S,
                                                 params={"stop_on_each_solution_improvement": True})
        assert status == "exact" and f"objective {objective.name} optimized" in str(parameters["message"])
        assert cost is not None and cost >= 0.0 and "OMPL's cost" in str(parameters["message"])
