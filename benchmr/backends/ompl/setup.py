"""OMPL glue for the planners and smoothers: seeding, a SimpleSetup from a Problem, path conversion.

Every function here creates OMPL objects and must run only inside the run's child process (see
``benchmr.isolation``), after :func:`seed_ompl`. Nothing here is created at import time.

Motions are checked in one of two ways, both with the rotation-aware spacing of the dense re-check:

* through the bridge (:class:`~benchmr.backends.ompl.bridge.SteerMotionValidator`): the steer function's own
  curve, sampled by its compiled kernel and tested by the collision kernel, counted by the problem's motion
  checker. Used for every steer function that is not an OMPL space itself.
* by OMPL's own ``DiscreteMotionValidator`` when the steer function *is* an OMPL space
  (:class:`~benchmr.backends.ompl.steering.OmplSteerFunction`): its resolution is set so that no point of the
  footprint moves more than ``motion_check_step`` between checks (the heading turns at most 1/r rad per metre of
  a Dubins or Reeds-Shepp curve, and at most 2 rad per unit of SE(2) distance).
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
from benchmr.backends.ompl.steering import OmplSteerFunction, get_pose, set_pose, state_space
from benchmr.core.problem import Problem
from benchmr.steering.base import NearestMetric
from benchmr.steering.linear import HEADING_WEIGHT

#: OMPL console log levels by name
LOG_LEVELS = ("debug", "info", "warn", "error", "none")


def seed_ompl(seed: int, log_level: str = "warn") -> int:
    """Seed OMPL's global random generator with ``seed + 1`` and set OMPL's console log level.

    Call it once at the start of the run's child process, before any other OMPL object exists. OMPL cannot use
    the seed 0 (it silently picks a time-based seed instead), hence the offset: benchmr seeds start at 0.
    Returns the seed OMPL reports. Raises ``RuntimeError`` if OMPL's generator had already started in this
    process (then the seed would have no effect), ``ValueError`` for a negative seed or an unknown level.
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed_ompl: the seed must be an integer >= 0, got {seed!r}")
    if log_level not in LOG_LEVELS:
        raise ValueError(f"seed_ompl: unknown log_level {log_level!r}; expected one of {', '.join(LOG_LEVELS)}")
    ou.setLogLevel(getattr(ou, f"LOG_{log_level.upper()}"))
    ompl_seed = int(seed) + 1
    ou.RNG.setSeed(ompl_seed)
    if ou.RNG.getSeed() != ompl_seed:
        raise RuntimeError(
            f"seed_ompl: OMPL's random generator had already started in this process (seed "
            f"{ou.RNG.getSeed()}), so seed {seed} cannot take effect; create OMPL objects only in the run's "
            "child process, after seed_ompl"
        )
    return ompl_seed


@dataclass(eq=False)
class OmplSetup:
    """The OMPL objects of one problem: keep this alive while any of them is used."""

    simple_setup: Any
    space: Any
    space_information: Any
    objective: Any
    motion_validator: Any  # the bridge's validator, or None when OMPL's own checks the motions
    metric: NearestMetric


def uses_bridge(problem: Problem) -> bool:
    """Whether motions are checked through the bridge (every steer function that is not an OMPL space)."""
    return not isinstance(problem.steer, OmplSteerFunction)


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
    validator = None
    if uses_bridge(problem):
        validator = SteerMotionValidator(space_information, problem.motion)
        space_information.setMotionValidator(validator)
        step = problem.motion_check_step
    else:
        step = problem.motion_check_step / rotation_factor(metric, problem.rotation_radius)
    space_information.setStateValidityCheckingResolution(resolution_fraction(step, space.getMaximumExtent(), who))
    scenario = problem.scenario
    simple_setup.setStartAndGoalStates(
        set_pose(space.allocState(), np.asarray(scenario.start, dtype=float)),
        set_pose(space.allocState(), np.asarray(scenario.goal, dtype=float)),
        float(scenario.goal_tolerance.position),
    )
    objective = ompl_objective(problem, space_information, who)
    simple_setup.setOptimizationObjective(objective)
    return OmplSetup(simple_setup, space, space_information, objective, validator, metric)


def rotation_factor(metric: NearestMetric, rotation_radius: float) -> float:
    """The most a footprint point moves (m) per unit of ``metric``'s distance along its curves.

    Dubins and Reeds-Shepp curves turn at most 1/r rad per metre, so a point at ``rotation_radius`` R moves at
    most 1 + R/r; SE(2)'s distance ‖Δp‖ + w·|Δθ| (w = 0.5 m/rad) bounds it by max(1, R/w).
    """
    if metric.kind == "se2":
        return max(1.0, rotation_radius / HEADING_WEIGHT)
    assert metric.turning_radius is not None
    return 1.0 + rotation_radius / metric.turning_radius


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
