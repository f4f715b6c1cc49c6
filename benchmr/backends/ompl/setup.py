"""OMPL glue for the planners and smoothers: seeding, a SimpleSetup from a Problem, path conversion.

Every function here creates OMPL objects and must run only inside the run's child process (see
``benchmr.isolation``), after :func:`seed_ompl`. Nothing here is created at import time.

OMPL samples states and searches nearest neighbours in the space of the steer function's nearest metric; every
motion is checked through the bridge (:class:`~benchmr.backends.ompl.bridge.SteerMotionValidator`): the steer
function's own curve, sampled by its compiled kernel with the rotation-aware spacing of the dense re-check, tested
by the collision kernel, counted by the problem's motion checker. So the planners' checks and the dense re-check
sample the same poses at the default step, and collision checks and steering are counted as in every backend.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from benchmr.backends.ompl.bridge import SteerMotionValidator
from benchmr.backends.ompl.objectives import ompl_objective
from benchmr.backends.ompl.steering import get_pose, set_pose, state_space
from benchmr.core.problem import Problem
from benchmr.steering.base import NearestMetric

#: OMPL console log levels by name
LOG_LEVELS = ("debug", "info", "warn", "error", "none")


def seed_ompl(seed: int, log_level: str = "warn") -> int:
    """Seed OMPL's global random generator with ``seed + 1`` and set OMPL's console log level.

    Call it at the start of each run, in the run's process, before the run creates any OMPL object. OMPL cannot
    use the seed 0 (it silently picks a time-based seed instead), hence the offset: benchmr seeds start at 0.
    OMPL's ``RNG::setSeed`` re-seeds the generator that seeds every later ``RNG`` even after generation started
    (it then only logs "Random number generation already started", silenced here), so a process that ran other
    runs plans exactly as a fresh one (tests/test_run_reuse.py checks it for every OMPL planner); ``getSeed``
    keeps reporting the process's first seed. Returns the seed. Raises ``RuntimeError`` if OMPL's generator had
    started in this process before its first seeding (seeds would have no effect), ``ValueError`` for a negative
    seed or an unknown level.
    """
    global _first_seed
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed_ompl: the seed must be an integer >= 0, got {seed!r}")
    if log_level not in LOG_LEVELS:
        raise ValueError(f"seed_ompl: unknown log_level {log_level!r}; expected one of {', '.join(LOG_LEVELS)}")
    ompl_seed = int(seed) + 1
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(ompl_seed)
    ou.setLogLevel(getattr(ou, f"LOG_{log_level.upper()}"))
    if _first_seed is None:
        _first_seed = ompl_seed
    if ou.RNG.getSeed() != _first_seed:
        raise RuntimeError(
            f"seed_ompl: OMPL's random generator had already started in this process (seed "
            f"{ou.RNG.getSeed()}), so seed {seed} cannot take effect; create OMPL objects only in the run's "
            "child process, after seed_ompl"
        )
    return ompl_seed


#: the seed this process first gave OMPL (what ``RNG::getSeed`` reports from then on)
_first_seed: int | None = None


@dataclass(eq=False)
class OmplSetup:
    """The OMPL objects of one problem: keep this alive while any of them is used."""

    simple_setup: Any
    space: Any
    space_information: Any
    objective: Any
    motion_validator: Any  # the bridge's validator
    metric: NearestMetric


def make_setup(problem: Problem, who: str) -> OmplSetup:
    """A SimpleSetup for ``problem``: the space of the steer function's nearest metric with the environment's
    bounds, the problem's validity test, its motion check, start, goal (threshold = the goal tolerance's
    position, m) and objective. ``who`` names the caller in error messages. The setup is not yet ``setup()``.
    """
    steer = problem.steer
    metric = steer.nearest_metric
    space = state_space(steer, problem.scenario.environment.bounds)
    simple_setup = og.SimpleSetup(space)
    is_free = problem.checker.is_free

    def is_valid(state: Any) -> bool:
        return is_free(state.getX(), state.getY(), state.getYaw())

    simple_setup.setStateValidityChecker(is_valid)
    space_information = simple_setup.getSpaceInformation()
    validator = SteerMotionValidator(space_information, problem.motion)
    space_information.setMotionValidator(validator)
    # OMPL's own resolution now only spaces the states some planners add along motions (RRT's intermediate states)
    space_information.setStateValidityCheckingResolution(
        resolution_fraction(problem.motion_check_step, space.getMaximumExtent(), who))
    scenario = problem.scenario
    simple_setup.setStartAndGoalStates(
        set_pose(space.allocState(), np.asarray(scenario.start, dtype=float)),
        set_pose(space.allocState(), np.asarray(scenario.goal, dtype=float)),
        float(scenario.goal_tolerance.position),
    )
    objective = ompl_objective(problem, space_information, who)
    simple_setup.setOptimizationObjective(objective)
    return OmplSetup(simple_setup, space, space_information, objective, validator, metric)


def resolution_fraction(step: float, maximum_extent: float, who: str) -> float:
    """OMPL's validity-checking resolution for a motion-check ``step`` (m of state-space distance).

    OMPL expresses it as a fraction of the space's maximum extent (the bounds' diagonal plus 0.5·π for SE2).
    """
    if not (math.isfinite(step) and step > 0):
        raise ValueError(f"{who}: motion_check_step must be a finite number > 0 (m), got {step!r}")
    fraction = step / maximum_extent
    if fraction > 1.0:
        raise ValueError(
            f"{who}: motion_check_step {step} m exceeds the state space's maximum extent {maximum_extent:.3f} m"
        )
    return fraction


def path_to_array(path: Any) -> np.ndarray:
    """The states of an OMPL ``PathGeometric`` as an ``(N, 3)`` array (m, m, rad), yaw in [-pi, pi)."""
    states = [get_pose(state) for state in path.getStates()]
    return np.array(states, dtype=float).reshape(-1, 3)


def array_to_path(setup: OmplSetup, waypoints: np.ndarray) -> Any:
    """An OMPL ``PathGeometric`` through ``waypoints`` (an ``(N, 3)`` array), in ``setup``'s space."""
    path = og.PathGeometric(setup.space_information)
    state = setup.space.allocState()
    for pose in np.asarray(waypoints, dtype=float):
        path.append(set_pose(state, pose))  # append copies the state
    return path


def planner_data_vertices(setup: OmplSetup, planner: Any) -> int:
    """The number of vertices in ``planner``'s graph or tree."""
    data = ob.PlannerData(setup.space_information)
    planner.getPlannerData(data)
    return int(data.numVertices())
