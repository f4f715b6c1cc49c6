"""What benchmr's forward-propagation planners share: the collision-checked propagation of one control, the
random draws, the goal test and the extraction of a path as the integrated :class:`Trajectory`, all compiled.

Units: metres, radians, seconds. A control is applied for an integer number of *propagation steps*
(``propagation_step_size`` s each, OMPL's name); each propagation step is integrated with RK4 in equal steps of at
most the model's integration step (:mod:`benchmr.dynamics.integrate`). Collision is tested at every integrated
state and, between consecutive integrated states, at straight-line samples so that no point of the robot moves
more than ``motion_check_step`` between two tested poses (the rotation-aware rule of :mod:`benchmr.core.motion`).
A propagation stops at its first propagation step that collides and keeps the valid steps before it, as OMPL's
``propagateWhileValid`` does.

Effort: each propagation step is integrated first, then tested; the time-stamp counter's ticks of the two parts
(:mod:`benchmr.planners.cycles`, three readings a step) give the planners' ``steer_time`` (integration) and
``collision_time`` (:func:`measured_times`). Warm-ups: :data:`PROPAGATION` loads the propagation step's kernels,
then each planner's own loop, registered by the planner's module (this module imports no planner).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import math
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from numba import njit

from benchmr.backends.base import WarmedBackend
from benchmr.core.path import Trajectory
from benchmr.core.problem import Problem
from benchmr.dynamics.equations import bound, wrap
from benchmr.dynamics.integrate import rk4_step, state_distance, step_count
from benchmr.dynamics.models import Model, ModelKernel
from benchmr.planners import cycles
from benchmr.sampling.halton import PRIMES, radical_inverse

#: planner iterations between two looks at the clock (each iteration takes microseconds)
BATCH_ITERATIONS = 256
#: ``counts[...]`` slots shared between Python and the compiled loops (SAMPLES: state samples drawn, goal-bias
#: draws left out; STEER_TICKS, COLLISION_TICKS: time-stamp counter ticks spent integrating and testing collision,
#: :mod:`benchmr.planners.cycles`)
NODES, WITNESSES, TESTED, PROPAGATIONS, BEST_NODE, CLOSEST_NODE, ITERATIONS, SAMPLES, STEER_TICKS, COLLISION_TICKS \
    = range(10)
#: the length of a ``counts`` array
COUNT_SLOTS = 10
#: the first state samples of a solve kept for checks of the sampler
RECORDED_SAMPLES = 64


@njit(cache=True)
def edge_states(kind: int, params: np.ndarray, integration_step: float, state: np.ndarray,
                control: np.ndarray, steps: int, propagation_step: float) -> np.ndarray:
    """Every integrated state of ``steps`` propagation steps from ``state``, row 0 included: the same arithmetic
    as :func:`propagate_while_valid`, so the last row equals its end state exactly."""
    sub = step_count(propagation_step, integration_step)
    dt = propagation_step / sub
    out = np.empty((steps * sub + 1, state.shape[0]))
    out[0] = state
    current = state.copy()
    row = 1
    for _ in range(steps):
        for _ in range(sub):
            current = rk4_step(kind, current, control, dt, params)
            bound(kind, current, params)
            out[row] = current
            row += 1
    return out


@njit(cache=True)
def grid_cell(state: np.ndarray, grid: np.ndarray) -> int:
    """The cell of ``state``'s position in a uniform grid ``[x0, y0, cell m, nx, ny]`` (clamped to the grid)."""
    nx = int(grid[3])
    ny = int(grid[4])
    ix = min(max(int((state[0] - grid[0]) / grid[2]), 0), nx - 1)
    iy = min(max(int((state[1] - grid[1]) / grid[2]), 0), ny - 1)
    return iy * nx + ix


@njit(cache=True)
def grid_insert(head: np.ndarray, following: np.ndarray, index: int, cell: int) -> None:
    """Put item ``index`` into ``cell``'s list (lists are ``head[cell]`` -> ``following[item]`` -> ... -> -1)."""
    following[index] = head[cell]
    head[cell] = index


@njit(cache=True)
def grid_nearest(query: np.ndarray, grid: np.ndarray, head: np.ndarray, following: np.ndarray,
                 states: np.ndarray, usable: np.ndarray) -> tuple[int, float]:
    """The usable item nearest to ``query`` in the state metric, ``(index, distance)`` (-1 when there is none).

    Exact: rings of cells around the query's cell are scanned until the planar distance to the next ring, a
    lower bound of the state metric, exceeds the best distance found.
    """
    nx = int(grid[3])
    ny = int(grid[4])
    cell = grid_cell(query, grid)
    cx = cell % nx
    cy = cell // nx
    best = -1
    best_distance = math.inf
    for ring in range(max(nx, ny) + 1):
        if best >= 0 and (ring - 1) * grid[2] > best_distance:
            break
        for iy in range(cy - ring, cy + ring + 1):
            if iy < 0 or iy >= ny:
                continue
            edge = iy == cy - ring or iy == cy + ring
            ix = cx - ring
            while ix <= cx + ring:
                if 0 <= ix < nx:
                    item = head[iy * nx + ix]
                    while item >= 0:
                        if usable[item]:
                            distance = state_distance(states[item], query)
                            if distance < best_distance:
                                best = item
                                best_distance = distance
                        item = following[item]
                ix += 1 if edge or ring == 0 else 2 * ring
    return best, best_distance


@njit(cache=True)
def grid_cheapest_within(query: np.ndarray, radius: float, grid: np.ndarray, head: np.ndarray,
                         following: np.ndarray, states: np.ndarray, usable: np.ndarray, cost: np.ndarray) -> int:
    """The usable item of least ``cost`` within ``radius`` (state metric) of ``query``; -1 when there is none."""
    nx = int(grid[3])
    low = np.array([query[0] - radius, query[1] - radius])
    high = np.array([query[0] + radius, query[1] + radius])
    first = grid_cell(low, grid)
    last = grid_cell(high, grid)
    best = -1
    best_cost = math.inf
    for iy in range(first // nx, last // nx + 1):
        for ix in range(first % nx, last % nx + 1):
            item = head[iy * nx + ix]
            while item >= 0:
                if usable[item] and cost[item] < best_cost and state_distance(states[item], query) <= radius:
                    best = item
                    best_cost = cost[item]
                item = following[item]
    return best


def make_grid(problem: Problem, cells: int = 64) -> np.ndarray:
    """A grid ``[x0, y0, cell m, nx, ny]`` over the environment, about ``cells`` cells along its longer side."""
    bounds = problem.scenario.environment.bounds
    size = max(bounds.width, bounds.height) / cells
    nx = max(1, math.ceil(bounds.width / size))
    ny = max(1, math.ceil(bounds.height / size))
    return np.array([bounds.x_min, bounds.y_min, size, nx, ny], dtype=float)


@njit(cache=True)
def seed_random(seed: int) -> None:
    """Seed the compiled code's random generator (numba's own, separate from numpy's in Python)."""
    np.random.seed(seed)


@njit(cache=True)
def sample_state(low: np.ndarray, high: np.ndarray, halton: bool, index: int) -> np.ndarray:
    """A state sample inside the box ``[low, high]`` (the heading's bounds are [-π, π)): uniform from numba's
    generator, or with ``halton`` the Halton point of ``index`` in the first primes (2, 3, 5 for x, y, heading;
    7, 11 for the single-track's v and δ), :mod:`benchmr.sampling.halton`."""
    out = np.empty(low.shape[0])
    for i in range(low.shape[0]):
        if halton:
            out[i] = low[i] + radical_inverse(index, PRIMES[i]) * (high[i] - low[i])
        else:
            out[i] = np.random.uniform(low[i], high[i])
    return out


@njit(cache=True)
def sample_control(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """A control drawn uniformly inside its bounds (OMPL's RealVectorControlUniformSampler)."""
    out = np.empty(low.shape[0])
    for i in range(low.shape[0]):
        out[i] = np.random.uniform(low[i], high[i])
    return out


@njit(cache=True)
def sample_steps(min_steps: int, max_steps: int) -> int:
    """A control duration in propagation steps, uniform in [min_steps, max_steps] (OMPL's sampleStepCount)."""
    return np.random.randint(min_steps, max_steps + 1)


@njit(cache=True)
def reaches_goal(state: np.ndarray, goal: np.ndarray, position_tolerance: float, heading_tolerance: float) -> bool:
    """The scenario's goal test on the pose part of ``state`` (as :meth:`Scenario.reaches_goal`)."""
    return (math.hypot(state[0] - goal[0], state[1] - goal[1]) <= position_tolerance
            and abs(wrap(state[2] - goal[2])) <= heading_tolerance)


@njit(cache=True)
def goal_gap(state: np.ndarray, goal: np.ndarray) -> float:
    """How far ``state``'s pose is from the goal pose: ‖Δp‖ + 0.5·|Δθ| (m), for approximate solutions."""
    return math.hypot(state[0] - goal[0], state[1] - goal[1]) + 0.5 * abs(wrap(state[2] - goal[2]))


@dataclass(frozen=True)
class PropagationSettings:
    """OMPL's control-planning settings (``SpaceInformation``) and benchmr's checking, for one problem.

    Attributes:
        propagation_step_size: s per propagation step.
        min_control_duration, max_control_duration: bounds of a control's duration, in propagation steps.
        check_step: ``motion_check_step`` (m); rotation_radius: the robot's circumscribed radius (m).
    """

    propagation_step_size: float
    min_control_duration: int
    max_control_duration: int
    check_step: float
    rotation_radius: float


def check_durations(planner: str, propagation_step_size: float, min_control_duration: int,
                    max_control_duration: int) -> tuple[float, int, int]:
    """The propagation settings (s, steps, steps), or a ValueError of one line naming the parameter."""
    if not (math.isfinite(propagation_step_size) and propagation_step_size > 0):
        raise ValueError(f"planner {planner}: propagation_step_size must be a number > 0 (s), "
                         f"got {propagation_step_size!r}")
    for key, value in (("min_control_duration", min_control_duration), ("max_control_duration",
                                                                        max_control_duration)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"planner {planner}: {key} must be an integer >= 1 (propagation steps), got {value!r}")
    if min_control_duration > max_control_duration:
        raise ValueError(f"planner {planner}: min_control_duration {min_control_duration} exceeds "
                         f"max_control_duration {max_control_duration}")
    return float(propagation_step_size), int(min_control_duration), int(max_control_duration)


def check_search_limits(planner: str, goal_bias: float, max_iterations: int) -> tuple[float, int]:
    """benchmr's propagation planners' ``goal_bias`` (a probability) and ``max_iterations`` (0: only the time
    limit stops the search), or a ValueError of one line naming the parameter."""
    if isinstance(goal_bias, bool) or not isinstance(goal_bias, int | float) or not 0.0 <= goal_bias <= 1.0:
        raise ValueError(f"planner {planner}: goal_bias must be in [0, 1], got {goal_bias!r}")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) or max_iterations < 0:
        raise ValueError(f"planner {planner}: max_iterations must be an integer >= 0, got {max_iterations!r}")
    return float(goal_bias), int(max_iterations)


def state_bounds(problem: Problem, model: Model) -> tuple[np.ndarray, np.ndarray]:
    """The box states are sampled in: the environment's bounds, θ in [-π, π), further components in their
    bounds (the single-track's v and δ)."""
    bounds = problem.scenario.environment.bounds
    low = [bounds.x_min, bounds.y_min, -math.pi]
    high = [bounds.x_max, bounds.y_max, math.pi]
    extra = model.kernel().params
    for i in range(3, model.state_dim):  # the single-track's params: [L, v_min, v_max, δ_min, δ_max]
        low.append(float(extra[1 + 2 * (i - 3)]))
        high.append(float(extra[2 + 2 * (i - 3)]))
    return np.array(low), np.array(high)


def measured_times(counts: np.ndarray) -> tuple[float, float]:
    """``(collision time s, steer time s)`` (the steer time is the integration's) of a ``counts`` array, from its
    time-stamp counter ticks (:data:`COLLISION_TICKS`, :data:`STEER_TICKS`) at the calibrated rate."""
    rate = cycles.calibrate()
    return float(counts[COLLISION_TICKS]) / rate, float(counts[STEER_TICKS]) / rate


def trajectory_of(model: Model, settings: PropagationSettings, starts: np.ndarray, controls: np.ndarray,
                  steps: np.ndarray) -> tuple[Trajectory, np.ndarray]:
    """The integrated trajectory of a control sequence from ``starts[0]``, and the controls with durations.

    ``starts`` are the states each control begins at (the tree's nodes along the path), ``controls`` ``(K, m)``
    and ``steps`` ``(K,)`` the controls and their durations in propagation steps. Returns the
    :class:`Trajectory` (poses at every integration step, directions from the sign of v) and the ``(K, m + 1)``
    rows ``[u_1, ..., u_m, duration s]``.
    """
    kernel: ModelKernel = model.kernel()
    pieces: list[np.ndarray] = []
    directions: list[np.ndarray] = []
    for start, control, count in zip(starts, controls, steps, strict=True):
        states = np.asarray(edge_states(kernel.kind, kernel.params, kernel.integration_step,
                                        np.ascontiguousarray(start), np.ascontiguousarray(control), int(count),
                                        settings.propagation_step_size))
        speeds = model.speeds(states[1:], control)
        pieces.append(states[1:] if pieces else states)
        signs = np.where(speeds < 0.0, -1.0, 1.0)
        directions.append(signs if directions else np.concatenate([signs[:1], signs]))
    if not pieces:
        start = np.asarray(starts[0]) if len(starts) else np.zeros(3)
        return Trajectory(start[:3].reshape(1, 3)), np.zeros((0, model.control_dim + 1))
    states = np.concatenate(pieces)
    durations = np.asarray(steps, dtype=float) * settings.propagation_step_size
    rows = np.column_stack([np.asarray(controls, dtype=float), durations])
    return Trajectory(states[:, :3], np.concatenate(directions)), rows


_SPECIALIZED: dict[int, ModuleType] = {}
#: the sources the copies are compiled from: a change in any of them makes new copies
_SOURCES = ("planners/fp_core.py", "planners/propagation.py", "planners/cycles.py", "dynamics", "collision",
            "geometry.py", "sampling")
_KERNEL_LINE = re.compile(r"^from \S+ import \S+ as POSE_FREE  # kernel$")


def _sources_digest() -> str:
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for name in _SOURCES:
        path = root / name
        for file in sorted(path.rglob("*.py")) if path.is_dir() else [path]:
            digest.update(file.name.encode())
            digest.update(file.read_bytes())
    return digest.hexdigest()[:16]


def specialized(pose_free: Any) -> ModuleType:
    """:mod:`benchmr.planners.fp_core` compiled for the collision kernel ``pose_free``, cached on disk.

    The copy lives in ``$XDG_CACHE_HOME/benchmr/propagation``, named by the kernel and a digest of the sources it is
    compiled from. The first use of a kernel compiles it (seconds); later processes load it from numba's cache.
    ``pose_free`` must be a module-level compiled function (``ValueError`` otherwise).
    """
    if id(pose_free) in _SPECIALIZED:
        return _SPECIALIZED[id(pose_free)]
    module_name, name = getattr(pose_free, "__module__", None), getattr(pose_free, "__qualname__", "")
    try:
        importable = bool(module_name) and "." not in name and "<" not in name and \
            getattr(importlib.import_module(str(module_name)), name) is pose_free
    except (ImportError, AttributeError):
        importable = False
    if not importable:
        raise ValueError(f"forward-propagation planners need a module-level compiled collision kernel; got "
                         f"{pose_free!r}")
    lines = []
    for line in Path(__file__).with_name("fp_core.py").read_text().splitlines():
        lines.append(f"from {module_name} import {name} as POSE_FREE  # kernel" if _KERNEL_LINE.match(line) else line)
    source = "\n".join(lines) + "\n"
    tag = hashlib.sha256((source + _sources_digest()).encode()).hexdigest()[:20]
    folder = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "benchmr" / "propagation"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"fp_core_{tag}.py"
    if not path.exists():
        temporary = folder / f".{path.name}.{os.getpid()}"
        temporary.write_text(source)
        temporary.replace(path)
    spec = importlib.util.spec_from_file_location(f"benchmr_fp_core_{tag}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # numba's cache finds the module of what it loads by this name
    spec.loader.exec_module(module)
    _SPECIALIZED[id(pose_free)] = module
    return module


def warm_scenarios() -> list[Any]:
    """The tiny scenarios the propagation loops are warmed on, one per shipped collision kernel: the grid's point
    and footprint tests and the polygon world's (built once per process)."""
    global _SCENARIOS
    if _SCENARIOS is None:
        from benchmr.check import trivial_scenario
        from benchmr.environments.polygon import PolygonEnvironment
        from benchmr.geometry import Pose
        from benchmr.robots import point_robot, polygon_robot
        from benchmr.scenario import GoalTolerance, Scenario

        square = [[[8.0, 8.0], [9.0, 8.0], [9.0, 9.0], [8.0, 9.0]]]
        world = PolygonEnvironment(square, bounds=[0.0, 0.0, 20.0, 20.0], start=[3.0, 3.0, 0.0],
                                   goal=[15.0, 14.0, 0.0])
        car = polygon_robot("car", [[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]])
        _SCENARIOS = [trivial_scenario(point_robot()), trivial_scenario(car),
                      Scenario(world, car, Pose(3.0, 3.0, 0.0), Pose(15.0, 14.0, 0.0), GoalTolerance(0.1, 0.1))]
    return _SCENARIOS


_SCENARIOS: list[Any] | None = None


def warm_problems() -> list[Problem]:
    """One problem per warm-up scenario (:func:`warm_scenarios`) and model (the car and the single track)."""
    from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer
    from benchmr.objectives.path_length import PathLength

    return [Problem(scenario, steer, scenario.collision_checker, PathLength(), 1.0, 0.1, 0)
            for scenario in warm_scenarios() for steer in (KinematicCarSteer(), KinematicSingleTrackSteer())]


def warm_up_kernels() -> None:
    """Calibrate the compiled clock (:mod:`benchmr.planners.cycles`) and compile (first time on a machine) or load
    the propagation step for every shipped collision kernel and both models, in the parent process, so that no
    run's child compiles them under its hard time limit (and children inherit the clock's rate). Idempotent and
    cheap after the first call of a process (the specialised modules are kept)."""
    global _WARM
    if _WARM:
        return
    cycles.calibrate()
    states = {3: np.array([[3.0, 3.0, 0.0]]), 5: np.array([[3.0, 3.0, 0.0, 0.0, 0.0]])}
    for scenario in warm_scenarios():
        kernel = scenario.collision_checker.kernel()
        core = specialized(kernel.pose_free)
        for dim, kind, params in ((3, 0, np.array([1.1])), (5, 1, np.array([1.1, -1.5, 1.5, -1.5, 1.5]))):
            state = states[dim]
            control = np.array([[1.0, 0.1]])
            counts = np.zeros(COUNT_SLOTS, dtype=np.int64)
            core.propagate_while_valid(kind, params, 0.01, state[0], control[0], 1, 0.1, kernel.args, 0.1, 0.0,
                                       counts)
            core.checked_steps(kind, params, 0.01, state, control, 0.1, kernel.args, 0.1, 0.0, counts)
    _WARM = True


_WARM = False

#: the backend of fp_sst and fp_pdst: the propagation step's kernels, then each planner's own warm-up (registered
#: by its module, :meth:`~benchmr.backends.base.WarmedBackend.serves`)
PROPAGATION = WarmedBackend(warm_up_kernels)
