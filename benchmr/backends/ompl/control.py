"""OMPL's control planners (``ompl.control``: RRT, EST, KPIECE1) with forward propagation of benchmr's models.

The wheel binds OMPL's control RRT, EST and KPIECE1 (SST and PDST have no constructor: benchmr's own
``fp_sst`` and ``fp_pdst`` replace them). OMPL samples the controls (uniformly inside the model's bounds, in C++)
and their durations (``min_control_duration`` to ``max_control_duration`` propagation steps of
``propagation_step_size`` s, Bench-MR's 2, 10 and 0.1 s); every propagation step goes through a Python
propagator that calls benchmr's compiled model (RK4 at the model's integration step) and tests collision along
the integrated states at ``motion_check_step`` (rotation-aware), so OMPL never keeps a step whose motion collides:
a colliding step's result is placed outside the environment, where OMPL's validity check (the problem's counted
collision checker) refuses it. The goal is the scenario's goal tolerance on the pose (a sampleable goal region).

State spaces: SE(2) for the kinematic car (as Bench-MR); for the single-track model a 5-D real vector space
(x, y, θ, v, δ; the wheel cannot build a compound SE(2) × R² state), whose Euclidean distance is what OMPL's
nearest-neighbour search uses, projected on (x, y) for EST and KPIECE1.

The path is the integrated trajectory of OMPL's control sequence, re-integrated by the same compiled kernel from
OMPL's states (never re-steered), with the controls and durations in ``PlanResult.controls``.

Effort: ``collision_time`` is OMPL's state validity checks (the counted checker) plus the propagator's collision
tests (time-stamp counter inside the compiled step); ``steer_time`` is the time in the propagator (its Python call
included) minus those tests.

Sampling: ``sampler`` takes only ``uniform`` (:data:`SAMPLER_REFUSALS` says why for each planner, as measured with
the wheel: a Python ``ValidStateSampler`` installed with ``setValidStateSamplerAllocator`` is the only sampler the
wheel lets Python replace, ompl-wheel-notes §7).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any

import numpy as np
from ompl import base as ob
from ompl import control as oc

from benchmr.backends.ompl import OmplBackend
from benchmr.backends.ompl.planners import parse_settings
from benchmr.dynamics.models import Model
from benchmr.dynamics.steer import propagation_model
from benchmr.planners.base import Planner, PlanResult, PlanStatus, Problem
from benchmr.planners.propagation import (
    COUNT_SLOTS,
    PropagationSettings,
    check_durations,
    measured_times,
    specialized,
    trajectory_of,
    warm_up_kernels,
)
from benchmr.sampling import check_sampler
from benchmr.steering.base import SteerFunction

#: the control planners the wheel constructs: each declared parameter with its OMPL default and typed setter (None:
#: the wheel binds no setter, so only the default can be used)
CONTROL_PARAMETERS: dict[str, dict[str, tuple[bool | float | int, str | None]]] = {
    "RRT": {"goal_bias": (0.05, "setGoalBias"), "intermediate_states": (False, "setIntermediateStates")},
    "EST": {"goal_bias": (0.05, None), "range": (0.0, None)},
    "KPIECE1": {"goal_bias": (0.05, None), "border_fraction": (0.8, None), "bad_score_factor": (0.45, None),
                "good_score_factor": (0.9, None), "max_close_samples": (30, None)},
}


#: why each control planner cannot take ``sampler=halton`` (measured with the wheel's ompl 2.0: a counting Python
#: valid-state sampler, 0.5 s on an empty 10 m square)
SAMPLER_REFUSALS: dict[str, str] = {
    "RRT": "control RRT draws its states from the state space's StateSampler, which the ompl wheel cannot replace "
           "(no setStateSamplerAllocator; 0 draws from a Python valid-state sampler, measured)",
    "EST": "control EST draws states from the valid-state sampler only as the target of OMPL's directed control "
           "sampler, which with one control sample draws a random control whatever the target (a sampler of other "
           "states gave the identical tree, measured), so a Halton sequence would change nothing",
    "KPIECE1": "control KPIECE1 draws no states: it selects cells of its projection's grid and propagates random "
               "controls (0 draws from a Python valid-state sampler, measured)",
}


class OmplPropagationBackend(OmplBackend):
    """The OMPL backend, which also compiles (or loads) benchmr's propagation loops in the parent process."""

    def prepare_parent(self) -> None:
        super().prepare_parent()
        warm_up_kernels()


#: the backend of the OMPL control planners
OMPL_PROPAGATION = OmplPropagationBackend()


class OmplControlPlanner(Planner):
    """An OMPL control planner with forward propagation of the steer option's model (see the module doc).

    Args:
        ompl_name: ``RRT``, ``EST`` or ``KPIECE1`` (``ompl.control``).
        params: OMPL parameters by their declared names; values other than the default need a bound setter.
        propagation_step_size: s per propagation step.
        min_control_duration, max_control_duration: a control's duration bounds, in propagation steps.
        sampler: ``uniform`` only (OMPL's own sampling); ``halton`` is refused with the reason of
            :data:`SAMPLER_REFUSALS`.
    """

    backend = OMPL_PROPAGATION

    def __init__(self, ompl_name: str, params: Mapping[str, Any] | None = None, propagation_step_size: float = 0.1,
                 min_control_duration: int = 2, max_control_duration: int = 10, sampler: str = "uniform",
                 name: str | None = None) -> None:
        if ompl_name not in CONTROL_PARAMETERS:
            raise ValueError(f"unknown OMPL control planner {ompl_name!r}; the ompl wheel constructs "
                             f"{', '.join(CONTROL_PARAMETERS)} (SST and PDST: use fp_sst and fp_pdst)")
        self.ompl_name = ompl_name
        self.name = name or f"fp_{ompl_name.lower()}"
        self.sampler = check_sampler(self.name, sampler)
        if self.sampler != "uniform":
            raise ValueError(f"planner {self.name} ({ompl_name}): sampler {sampler!r} is not possible: "
                             f"{SAMPLER_REFUSALS[ompl_name]}; only sampler=uniform")
        self.propagation_step_size, self.min_control_duration, self.max_control_duration = check_durations(
            self.name, propagation_step_size, min_control_duration, max_control_duration)
        declared = CONTROL_PARAMETERS[ompl_name]
        self.params: dict[str, Any] = {}
        for key, value in (params or {}).items():
            if key not in declared:
                raise ValueError(f"planner {self.name} ({ompl_name}): unknown parameter {key!r}; valid parameters: "
                                 f"{', '.join(sorted(declared))}")
            default, setter = declared[key]
            if isinstance(default, bool) != isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"planner {self.name}: parameter {key!r} must be a "
                                 f"{'boolean' if isinstance(default, bool) else 'number'}, got {value!r}")
            if setter is None and value != default:
                raise ValueError(f"planner {self.name}: parameter {key!r} cannot be changed: the ompl wheel binds "
                                 f"no setter for control {ompl_name}; keep its default {default!r}")
            if key == "goal_bias" and not 0.0 <= float(value) <= 1.0:
                raise ValueError(f"planner {self.name}: goal_bias must be in [0, 1], got {value!r}")
            self.params[key] = value

    def check_compatible(self, steer: SteerFunction) -> None:
        propagation_model(steer, self.name)

    def solve(self, problem: Problem) -> PlanResult:
        model = propagation_model(problem.steer, self.name)
        settings = PropagationSettings(self.propagation_step_size, self.min_control_duration,
                                       self.max_control_duration, problem.motion_check_step,
                                       problem.rotation_radius)
        if not (math.isfinite(problem.time_limit) and problem.time_limit > 0):
            raise ValueError(f"planner {self.name}: time_limit must be a finite number > 0 (s), "
                             f"got {problem.time_limit!r}")
        space, read, write = _state_space(problem, model)
        control_space = oc.RealVectorControlSpace(space, model.control_dim)
        control_bounds = ob.RealVectorBounds(model.control_dim)
        for i in range(model.control_dim):
            control_bounds.setLow(i, float(model.control_low[i]))
            control_bounds.setHigh(i, float(model.control_high[i]))
        control_space.setBounds(control_bounds)
        simple_setup = oc.SimpleSetup(control_space)
        checker = problem.checker
        simple_setup.setStateValidityChecker(lambda s: checker.is_free(*read(s)[:3]))
        propagator = _Propagator(model, settings, problem, read, write)
        simple_setup.setStatePropagator(propagator)
        information = simple_setup.getSpaceInformation()
        information.setPropagationStepSize(settings.propagation_step_size)
        information.setMinMaxControlDuration(settings.min_control_duration, settings.max_control_duration)
        start = model.initial_state(np.asarray(problem.scenario.start, dtype=float))
        goal = model.initial_state(np.asarray(problem.scenario.goal, dtype=float))
        start_state = space.allocState()
        write(start_state, start)
        simple_setup.addStartState(start_state)
        region = _GoalRegion(information, goal, problem.scenario.goal_tolerance.position,
                             problem.scenario.goal_tolerance.heading, read, write)
        simple_setup.setGoal(region)
        planner = getattr(oc, self.ompl_name)(information)
        for key, value in self.params.items():
            setter = CONTROL_PARAMETERS[self.ompl_name][key][1]
            if setter is not None:
                getattr(planner, setter)(value)
        simple_setup.setPlanner(planner)
        simple_setup.setup()
        checker.is_free(*start[:3])  # compile (or load) the kernels before the clock
        propagator(start_state, _zero_control(control_space, model), settings.propagation_step_size,
                   space.allocState())
        problem.reset_counters()
        propagator.reset()
        started = time.perf_counter()
        ompl_status = simple_setup.solve(ob.timedPlannerTerminationCondition(problem.time_limit))
        planning_time = time.perf_counter() - started
        message = f"OMPL status: {ompl_status.asString()}; {propagator.calls} propagation steps"
        data = ob.PlannerData(information)
        planner.getPlannerData(data)
        counters = problem.counters()
        inside, _ = measured_times(propagator.counts)  # the collision tests inside the propagator
        common: dict[str, Any] = dict(
            planning_time_s=planning_time, nodes=int(data.numVertices()),
            collision_checks=counters.collision_checks + propagator.tested,
            collision_time_s=counters.collision_time_s + inside,
            steer_calls=propagator.calls, steer_time_s=max(0.0, propagator.time_s - inside),
            parameters={**_read_back(planner.printSettings()), "propagation_step_size": self.propagation_step_size,
                        "min_control_duration": self.min_control_duration,
                        "max_control_duration": self.max_control_duration, "sampler": self.sampler},
            nearest_metric="se2" if model.state_dim == 3 else "euclidean in (x, y, yaw, v, delta)")
        if not simple_setup.haveSolutionPath():
            return PlanResult(status="failed", message=message, **common)
        solution = simple_setup.getSolutionPath()
        states = np.array([read(s) for s in solution.getStates()])
        controls = np.array([[c[i] for i in range(model.control_dim)] for c in solution.getControls()])
        durations = np.asarray(solution.getControlDurations(), dtype=float)
        if len(controls) == 0:
            return PlanResult(status="failed", message=message + "; the solution has no control", **common)
        steps = np.rint(durations / settings.propagation_step_size).astype(np.int64)
        path, rows = trajectory_of(model, settings, states[:-1], controls, steps)
        status: PlanStatus = "exact" if simple_setup.haveExactSolutionPath() else "approximate"
        if status == "approximate":
            gap = simple_setup.getProblemDefinition().getSolutionDifference()
            message += f"; approximate solution, {gap:.4g} from the goal (in goal tolerances)"
        length = float(np.sum(np.hypot(*np.diff(path.poses[:, :2], axis=0).T)))
        return PlanResult(status=status, path=path, cost=length, controls=rows, message=message, **common)


class _Propagator:
    """OMPL's state propagator: one propagation step of the compiled model, collision-tested densely.

    The compiled step (:mod:`benchmr.planners.fp_core`, specialized for the collision kernel) is cached on disk.
    ``time_s`` is the wall time of all calls; ``counts`` holds the compiled step's ticks of integration and of
    collision tests (:func:`~benchmr.planners.propagation.measured_times`)."""

    def __init__(self, model: Model, settings: PropagationSettings, problem: Problem, read: Any, write: Any) -> None:
        self.kernel = model.kernel()
        self.settings = settings
        collision = problem.checker.kernel(problem.motion.margin)  # the motion check's margin: a free verdict
        self.propagate_while_valid = specialized(collision.pose_free).propagate_while_valid
        self.args = collision.args
        self.read = read
        self.write = write
        self.dim = model.state_dim
        self.control_dim = model.control_dim
        bounds = problem.scenario.environment.bounds
        self.outside = bounds.x_min - 1000.0 - 10.0 * bounds.width  # where a colliding step's result goes
        self.reset()

    def reset(self) -> None:
        self.calls = 0
        self.tested = 0
        self.time_s = 0.0
        self.counts = np.zeros(COUNT_SLOTS, dtype=np.int64)

    def __call__(self, start: Any, control: Any, duration: float, result: Any) -> None:
        begun = time.perf_counter()
        kernel = self.kernel
        state = np.array(self.read(start))
        u = np.array([control[i] for i in range(self.control_dim)])
        end, valid, tested, _ = self.propagate_while_valid(
            kernel.kind, kernel.params, kernel.integration_step, state, u, 1, float(duration), self.args,
            self.settings.check_step, self.settings.rotation_radius, self.counts)
        if valid == 0:
            end = state.copy()
            end[0] = self.outside
        self.write(result, end)
        self.calls += 1
        self.tested += int(tested)
        self.time_s += time.perf_counter() - begun


class _GoalRegion(ob.GoalSampleableRegion):
    """The scenario's goal tolerance: ``distanceGoal`` = max(‖Δp‖ / position, |Δθ| / heading), threshold 1; the
    goal pose (at rest) is its one sample."""

    def __init__(self, information: Any, goal: np.ndarray, position: float, heading: float, read: Any,
                 write: Any) -> None:
        super().__init__(information)
        self.setThreshold(1.0)
        self.goal = goal
        self.position = position
        self.heading = heading
        self.read = read
        self.write = write

    def distanceGoal(self, state: Any) -> float:
        x, y, yaw = self.read(state)[:3]
        turn = abs((yaw - self.goal[2] + math.pi) % (2 * math.pi) - math.pi)
        return max(math.hypot(x - self.goal[0], y - self.goal[1]) / self.position, turn / self.heading)

    def sampleGoal(self, state: Any) -> None:
        self.write(state, self.goal)

    def maxSampleCount(self) -> int:
        return 1


def _state_space(problem: Problem, model: Model) -> tuple[Any, Any, Any]:
    """The OMPL state space of ``model`` with the environment's bounds, and its read and write functions."""
    bounds = problem.scenario.environment.bounds
    if model.state_dim == 3:
        space = ob.SE2StateSpace()
        box = ob.RealVectorBounds(2)
        box.setLow(0, bounds.x_min)
        box.setHigh(0, bounds.x_max)
        box.setLow(1, bounds.y_min)
        box.setHigh(1, bounds.y_max)
        space.setBounds(box)

        def read(state: Any) -> tuple[float, ...]:
            return state.getX(), state.getY(), state.getYaw()

        def write(state: Any, values: np.ndarray) -> None:
            state.setX(float(values[0]))
            state.setY(float(values[1]))
            state.setYaw(float(values[2]))

        return space, read, write
    from benchmr.planners.propagation import state_bounds

    low, high = state_bounds(problem, model)
    dim = model.state_dim
    space = ob.RealVectorStateSpace(dim)
    box = ob.RealVectorBounds(dim)
    for i in range(dim):
        box.setLow(i, float(low[i]))
        box.setHigh(i, float(high[i]))
    space.setBounds(box)
    space.registerDefaultProjection(ob.RealVectorOrthogonalProjectionEvaluator(space, [0, 1]))

    def read_vector(state: Any) -> tuple[float, ...]:
        return tuple(state[i] for i in range(dim))

    def write_vector(state: Any, values: np.ndarray) -> None:
        for i in range(dim):
            state[i] = float(values[i])

    return space, read_vector, write_vector


def _zero_control(control_space: Any, model: Model) -> Any:
    control = control_space.allocControl()
    for i in range(model.control_dim):
        control[i] = float(np.clip(0.0, model.control_low[i], model.control_high[i]))
    return control


def _read_back(settings: str) -> dict[str, Any]:
    values: dict[str, Any] = {}
    for key, text in parse_settings(settings).items():
        try:
            values[key] = float(text) if any(c in text for c in ".e") else int(text)
        except ValueError:
            values[key] = text
    return values
