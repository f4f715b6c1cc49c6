"""Problems for the forward-propagation planners' tests: the checker's trivial scenario (empty 20 m × 20 m grid)."""

from __future__ import annotations

import dataclasses

import numpy as np

from benchmr.check import trivial_scenario
from benchmr.core.problem import Problem
from benchmr.objectives.path_length import PathLength
from benchmr.planners.base import PlanResult
from benchmr.scenario import GoalTolerance
from benchmr.steering.base import SteerFunction


def trivial_problem(steer: SteerFunction, time_limit: float = 2.0, seed: int = 0, tolerance: float | None = None,
                    **objective: bool) -> Problem:
    """The trivial scenario; ``tolerance`` (m and rad) widens its 0.1 m / 0.1 rad goal region."""
    scenario = trivial_scenario()
    if tolerance is not None:
        scenario = dataclasses.replace(scenario, goal_tolerance=GoalTolerance(tolerance, tolerance))
    return Problem(scenario, steer, scenario.collision_checker, PathLength(**objective), time_limit, 0.05, seed)


def replayed_end(steer: SteerFunction, problem: Problem, result: PlanResult) -> np.ndarray:
    """The state reached by integrating the result's controls with their durations from the start."""
    model = steer.model  # type: ignore[attr-defined]
    state = model.initial_state(np.asarray(problem.scenario.start, dtype=float))
    assert result.controls is not None
    for row in result.controls:
        state = model.propagate(state, row[:-1], float(row[-1]))[-1]
    return state
