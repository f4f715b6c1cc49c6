"""Shared OMPL glue for the planners and smoothers: seeding, SimpleSetup from a Problem, path conversion.

Every function here creates OMPL objects and must run only inside the run's child process (see
``benchmr.isolation``), after :func:`seed_ompl`. Nothing here is created at import time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from benchmr.steering.ompl_spaces import OmplSteerFunction, get_pose, set_pose

if TYPE_CHECKING:
    from benchmr.objectives.base import Objective
    from benchmr.planners.base import Problem
    from benchmr.steering.base import SteerFunction

#: OMPL console log levels by name
LOG_LEVELS = ("debug", "info", "warn", "error", "none")


def seed_ompl(seed: int, log_level: str = "warn") -> int:
    """Seed OMPL's global random generator with ``seed + 1`` and set OMPL's console log level.

    Call it once at the start of the run's child process, before any other OMPL object exists. OMPL cannot use
    the seed 0 (it silently picks a time-based seed instead), hence the offset: benchmr seeds start at 0.
    Returns the seed OMPL reports. Raises ``RuntimeError`` if OMPL's generator had already started in this
    process (then the seed would have no effect), ``ValueError`` for a negative seed or an unknown level.
    """
    from ompl import util as ou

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


def require_ompl_steer(steer: SteerFunction, who: str) -> OmplSteerFunction:
    """``steer`` if it is backed by an OMPL state space; ``ValueError`` naming ``who`` otherwise."""
    if not isinstance(steer, OmplSteerFunction):
        raise ValueError(
            f"{who} needs a steer function backed by an OMPL state space (linear, dubins or reeds_shepp), "
            f"got {steer.name!r} ({type(steer).__name__})"
        )
    return steer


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


@dataclass(eq=False)
class OmplSetup:
    """The OMPL objects of one problem: keep this alive while any of them is used."""

    simple_setup: Any
    space: Any
    space_information: Any
    objective: Any
    steer: OmplSteerFunction


def make_setup(problem: Problem, who: str) -> OmplSetup:
    """A SimpleSetup for ``problem``: state space with the environment's bounds, the problem's validity test,
    motion-check resolution, start, goal (threshold = the goal tolerance's position, m) and objective.

    ``who`` names the caller in error messages. The setup is not yet ``setup()``.
    """
    from ompl import geometric as og

    steer = require_ompl_steer(problem.steer, who)
    space = steer.ompl_state_space(problem.scenario.environment.bounds)
    simple_setup = og.SimpleSetup(space)
    is_free = problem.checker.is_free

    def is_valid(state: Any) -> bool:
        return is_free(state.getX(), state.getY(), state.getYaw())

    simple_setup.setStateValidityChecker(is_valid)
    space_information = simple_setup.getSpaceInformation()
    space_information.setStateValidityCheckingResolution(
        resolution_fraction(problem.motion_check_step, space.getMaximumExtent(), who)
    )
    scenario = problem.scenario
    simple_setup.setStartAndGoalStates(
        set_pose(space.allocState(), np.asarray(scenario.start, dtype=float)),
        set_pose(space.allocState(), np.asarray(scenario.goal, dtype=float)),
        float(scenario.goal_tolerance.position),
    )
    make_objective = getattr(problem.objective, "ompl_objective", None)
    if make_objective is None:
        raise ValueError(
            f"{who}: objective {problem.objective.name!r} has no OMPL counterpart (an ompl_objective method); "
            "OMPL planners support objective=path_length"
        )
    objective = make_objective(space_information)
    simple_setup.setOptimizationObjective(objective)
    return OmplSetup(simple_setup, space, space_information, objective, steer)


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
    from ompl import geometric as og

    path = og.PathGeometric(setup.space_information)
    state = setup.space.allocState()
    for pose in np.asarray(waypoints, dtype=float):
        path.append(set_pose(state, pose))  # append copies the state
    return path
