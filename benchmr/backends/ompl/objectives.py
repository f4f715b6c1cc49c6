"""benchmr's objectives as OMPL objectives: each objective class maps to a translator here.

A translator gets the OMPL SpaceInformation, the problem's motion checker and the steer function's nearest
metric. Path length uses OMPL's own C++ ``PathLengthOptimizationObjective`` where the OMPL space's distance *is*
the steer function's (exact metric: fast), and the bridge's steer-length objective (Python) otherwise.
Clearance, curvature and weighted sums are Python objectives
(:mod:`benchmr.backends.ompl.python_objectives`) measured along the steer function's own curves; PRM and PRM*
solve with them with Python's lock released (:mod:`benchmr.backends.ompl.release`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from ompl import base as ob

from benchmr.backends.ompl.bridge import SteerLengthObjective
from benchmr.backends.ompl.python_objectives import AdditiveCurveObjective, ClearanceObjective, weights_of
from benchmr.core.problem import Problem
from benchmr.objectives.base import Objective
from benchmr.objectives.clearance import MaxMinClearance
from benchmr.objectives.curvature import MinCurvature
from benchmr.objectives.path_length import PathLength
from benchmr.objectives.weighted_sum import WeightedSum

#: planners that call the objective from a second C++ thread: with a Python objective they deadlock (measured)
#: unless they solve with Python's lock released (benchmr.backends.ompl.release), which the planners do
PYTHON_OBJECTIVE_DEADLOCKS = frozenset({"PRM", "PRMstar"})

Translator = Callable[[Objective, Any, Problem], Any]


def cost_threshold(objective: Objective) -> float:
    """The OMPL cost threshold for ``objective``: an optimizing planner stops once its best cost beats it.

    OMPL's test is strict (cost < threshold), so a configured threshold ``c`` becomes the next float above
    ``c`` to give benchmr's "at or below". ``stop_at_first_solution`` gives +inf (any solution satisfies it);
    ``cost_threshold=None`` gives 0, which no path length can beat, so the planner uses its whole time limit.
    """
    if objective.stop_at_first_solution:
        return math.inf
    if objective.cost_threshold is None:
        return 0.0
    return math.nextafter(float(objective.cost_threshold), math.inf)


def _path_length(objective: Objective, space_information: Any, problem: Problem) -> Any:
    threshold = cost_threshold(objective)
    if problem.steer.nearest_metric.exact:
        translated = ob.PathLengthOptimizationObjective(space_information)
        translated.setCostThreshold(ob.Cost(threshold))
        return translated
    return SteerLengthObjective(space_information, problem.motion, threshold)


def _clearance(objective: Objective, space_information: Any, problem: Problem) -> Any:
    assert isinstance(objective, MaxMinClearance)
    return ClearanceObjective(space_information, problem.motion, objective)


def _additive(objective: Objective, space_information: Any, problem: Problem) -> Any:
    return AdditiveCurveObjective(space_information, problem.motion, weights_of(objective),
                                  cost_threshold(objective))


#: objective class -> its translator (looked up along the class's MRO, so subclasses inherit it)
TRANSLATORS: dict[type[Objective], Translator] = {
    PathLength: _path_length, MaxMinClearance: _clearance, MinCurvature: _additive, WeightedSum: _additive,
}


def is_python_objective(problem: Problem) -> bool:
    """Whether the OMPL objective of ``problem`` runs Python callbacks (see :data:`PYTHON_OBJECTIVE_DEADLOCKS`)."""
    return not (isinstance(problem.objective, PathLength) and problem.steer.nearest_metric.exact)


def ompl_objective(problem: Problem, space_information: Any, who: str) -> Any:
    """The OMPL objective for ``problem.objective``; ``ValueError`` naming ``who`` when there is none."""
    for cls in type(problem.objective).__mro__:
        translator = TRANSLATORS.get(cls)
        if translator is not None:
            return translator(problem.objective, space_information, problem)
    raise ValueError(
        f"{who}: objective {problem.objective.name!r} has no OMPL counterpart; OMPL planners support "
        f"{', '.join(sorted(cls.__name__ for cls in TRANSLATORS))}"
    )
