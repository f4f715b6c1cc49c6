"""benchmr's own RRT (LaValle 1998) and RRT* (Karaman & Frazzoli 2011), compiled with numba, in which nearest
neighbours, extension and rewiring all use the steer function's own distance and curve.

Each iteration draws a pose (the goal with probability ``goal_bias``, else a state sample in the environment's
bounds and headings: uniform, or with ``sampler="halton"`` the next Halton point, Bench-MR's deterministic
sampling with an index offset from the run's seed, :mod:`benchmr.sampling.halton`), finds the node nearest to it
by the steer distance node→pose, and extends along the steer curve: the new pose is the curve's pose at
``range`` metres when the pose is farther (OMPL's rule; ``range = 0`` takes 0.2 × the bounds' diagonal, as OMPL
takes 0.2 of its space's extent). The motion is checked as the planning core checks every motion
(:mod:`benchmr.core.motion`: the curve sampled rotation-aware at the motion check step, every
pose after the first tested). RRT stops at its first node within the goal tolerance.

RRT* (k-nearest, as OMPL's default): the k = ⌈k_rrt·log n⌉ nodes nearest to the new pose, k_rrt =
``rewire_factor`` · e · (1 + 1/3), are its candidate parents, tried in order of cost through them until one's
motion is free (OMPL's delayed collision checking); then each of them is re-parented to the new node when that
makes it cheaper and the motion new→node is free, and the saving is passed down its subtree. Costs are the steer
distances (path lengths) along the tree, so the best cost never increases. It plans until the time limit (or the
objective's stop rule) and records each improvement.

The tree's arrays start at 256 nodes and double as it grows (a run pays for the nodes it adds, not for
``max_nodes``). Nearest neighbours are exact by the steer distance: the nodes sit in a bucket grid on (x, y) over
the environment's bounds (it doubles its side as the tree grows, ≤ 4 nodes a bucket on average), searched in rings
of buckets around the query until the Euclidean distance to the unvisited buckets reaches the best (k-th best)
distance found; inside, a node is skipped when a lower bound of its steer distance, max(‖Δp‖, r·|Δθ|) + w·|Δθ| (r
the turning radius of the steer function's Dubins or Reeds-Shepp nearest metric, which bounds its curvature, else
0; w its distance's heading weight), already reaches it; valid because every steer distance is the length of a
curve (plus w·|Δθ|), never shorter than the straight line. For the CC and
HC steer functions, whose Dubins or Reeds-Shepp metric of radius 1/κ is a lower bound of their length, a node
whose metric distance already reaches that best is skipped without computing its steer distance.
``steer_calls`` counts every distance, extension and curve computed; ``steer_time`` and ``collision_time`` are
measured inside the compiled loop with the time-stamp counter (:mod:`benchmr.planners.cycles`; two readings,
about 20-40 ns, per timed call), ``planning_time`` around the whole compiled call. Units: metres, radians, seconds.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import math
import os
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from benchmr.backends.base import Backend
from benchmr.collision.base import CollisionKernel
from benchmr.dynamics.steer import geometric_refusal
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.objectives.path_length import PathLength
from benchmr.planners import cycles, rrt_core
from benchmr.planners.base import Planner, PlanResult, PlanStatus, Problem, WaypointPath
from benchmr.planners.rrt_core import (
    BEST,
    COLLISION_TICKS,
    COUNTERS,
    FULL,
    ITERATIONS,
    MOTIONS,
    NODES,
    PROGRESS,
    SAMPLES,
    STEER_CALLS,
    STEER_TICKS,
    TESTED,
)
from benchmr.robots import point_robot
from benchmr.sampling import check_sampler
from benchmr.sampling.halton import seed_offset
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import CompiledSteer, SteerFunction, SteerKernel
from benchmr.steering.linear import LinearSteer

#: entries of the anytime progress kept (each an improvement of the best cost)
MAX_PROGRESS = 100_000
#: the first state samples of a solve kept in ``last_samples`` (for checks of the sampler)
RECORDED_SAMPLES = 64


class NativeBackend(Backend):
    """benchmr's compiled code; calibrates the compiled clock in the parent, so children inherit the rate.

    Args:
        planner: makes the planner whose compiled loop :meth:`prepare_problem` loads (default :class:`NativeRRT`).
    """

    name = "native"

    def __init__(self, planner: Callable[[], NativeRRT] | None = None) -> None:
        self._planner = planner

    def prepare_parent(self) -> None:
        """Calibrate the clock and compile (or load) the loop for straight-line steering and a point on a grid."""
        cycles.calibrate()
        grid = GridEnvironment(np.zeros((4, 4), dtype=bool), cell_size=1.0, start=[1.0, 1.0, 0.0],
                               goal=[3.0, 3.0, 0.0], name="warm-up")
        scenario = Scenario(grid, point_robot(), Pose(1.0, 1.0, 0.0), Pose(3.0, 3.0, 0.0), GoalTolerance(0.1, 0.1))
        self.prepare_problem(scenario, LinearSteer())

    def prepare_problem(self, scenario: Scenario, steer: SteerFunction, motion_check_step: float = 0.1) -> None:
        """Compile (or load from numba's cache) the loop for this steer function and scenario, so that the run's
        child does not: a hook for the run's parent (the first compile of a pair takes ~10-20 s)."""
        if isinstance(steer, CompiledSteer):
            problem = Problem(scenario, steer, scenario.collision_checker, PathLength(), 1.0, motion_check_step, 0)
            (self._planner or NativeRRT)().warm_up(problem)


NATIVE_CLOCK = NativeBackend()


def _sources_digest(modules: list[str]) -> str:
    """A digest of the files of ``modules`` (as numba's own cache, dependencies of those files are not tracked)."""
    digest = hashlib.sha256()
    for name in modules:
        spec = importlib.util.find_spec(name)
        origin = None if spec is None else spec.origin
        if origin and os.path.exists(origin):
            digest.update(Path(origin).read_bytes())
    return digest.hexdigest()[:16]


def _importable(function: Any) -> tuple[str, str] | None:
    """``(module, name)`` of a module-level compiled function, or None (a closure, say)."""
    module, name = getattr(function, "__module__", None), getattr(function, "__qualname__", "")
    if not module or "." in name or "<" in name:
        return None
    try:
        return (module, name) if getattr(importlib.import_module(module), name) is function else None
    except (ImportError, AttributeError):
        return None


_specialized: dict[tuple[int, ...], Any] = {}
#: an import line of ``rrt_core.py`` that names one of its kernels
_KERNEL_IMPORT = re.compile(r"^from \S+ import \S+ as (DISTANCE|INTERPOLATE|SAMPLE|POSE_FREE)\b")


def specialized_grow(steer: SteerKernel, collision: CollisionKernel) -> Any:
    """:func:`benchmr.planners.rrt_core.grow` compiled for one steer and one collision kernel, cached on disk.

    numba caches a function across processes only when the functions it calls are globals (a function passed as
    an argument is a "dynamic global"), so each (steer, collision) pair gets a copy of ``rrt_core.py`` whose two
    ``# kernels`` import lines name its kernels, in ``$XDG_CACHE_HOME/benchmr/native`` (named by the kernels and a
    digest of the sources they are compiled from, so a change of any of them makes a new copy). The first use of a
    pair compiles it (about 10 s, measured); later processes load it from numba's cache.
    """
    return specialized_core(steer, collision).grow


def specialized_core(steer: SteerKernel, collision: CollisionKernel) -> Any:
    """The module of :func:`specialized_grow` (``rrt_core`` itself for its own kernels)."""
    return specialized_module(rrt_core, ["benchmr.search.heap", "benchmr.steering.dubins",
                                         "benchmr.steering.reeds_shepp"], steer, collision,
                              spec_prefix="benchmr_native_rrt")


def specialized_module(core: ModuleType, dependencies: list[str], steer: SteerKernel, collision: CollisionKernel,
                       spec_prefix: str | None = None) -> Any:
    """A compiled core module (``rrt_core``, ``density_core``) specialised for one steer and one collision kernel,
    cached on disk: a copy of its file whose four ``# kernels`` imports name that pair's kernels, in
    ``$XDG_CACHE_HOME/benchmr/native``, named by a digest of the copy and of the sources it is compiled from
    (``core``, ``cycles``, ``halton``, ``dependencies`` and the kernels' modules); ``core`` itself for its own
    kernels."""
    functions = (steer.distance, steer.interpolate, steer.sample, collision.pose_free)
    key = (id(core), *(id(f) for f in functions))
    if key in _specialized:
        return _specialized[key]
    if functions == (core.DISTANCE, core.INTERPOLATE, core.SAMPLE, core.POSE_FREE):
        _specialized[key] = core
        return core
    names = [_importable(f) for f in functions]
    if any(name is None for name in names):
        raise ValueError("native planners need module-level compiled kernels (steer distance, interpolate, sample "
                         f"and collision pose_free); got {', '.join(repr(f) for f in functions)}")
    chosen: dict[str, tuple[str, str]] = {
        role: name for role, name in zip(("DISTANCE", "INTERPOLATE", "SAMPLE", "POSE_FREE"), names, strict=True)
        if name is not None}
    lines = []
    source_file = Path(str(core.__file__))
    for line in source_file.read_text().splitlines():
        match = _KERNEL_IMPORT.match(line)
        if match:
            origin, name = chosen[match.group(1)]
            line = f"from {origin} import {name} as {match.group(1)}"
        lines.append(line)
    source = "\n".join(lines) + "\n"
    modules = [core.__name__, "benchmr.planners.cycles", "benchmr.sampling.halton", *dependencies,
               *(m for m, _ in chosen.values())]
    tag = hashlib.sha256((source + _sources_digest(modules)).encode()).hexdigest()[:20]
    folder = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "benchmr" / "native"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{source_file.stem}_{tag}.py"
    if not path.exists():
        temporary = folder / f".{path.name}.{os.getpid()}"
        temporary.write_text(source)
        temporary.replace(path)
    spec = importlib.util.spec_from_file_location(f"{spec_prefix or 'benchmr_' + source_file.stem}_{tag}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    _specialized[key] = module
    return module


def motion_kernel(problem: Problem, who: str) -> CollisionKernel:
    """The collision kernel of ``problem``'s motion check (its footprint inflated by the motion check's margin), the
    one every native planner tests poses with, so that its motions pass the re-check as the core's do."""
    kernel = problem.motion.kernel
    if kernel is None:
        raise ValueError(f"planner {who} needs a collision checker with a compiled kernel; "
                         f"{type(problem.checker).__name__} has none")
    return kernel


def _number(value: Any, key: str, who: str, low: float, high: float = math.inf, open_low: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"planner {who}: {key} must be a finite number, got {value!r}")
    if value < low or value > high or (open_low and value == low):
        relation = ">" if open_low else ">="
        bound = f"{relation} {low:g}" + ("" if high == math.inf else f" and <= {high:g}")
        raise ValueError(f"planner {who}: {key} must be {bound}, got {value!r}")
    return float(value)


class NativeRRT(Planner):
    """benchmr's compiled RRT with any compiled steer function (see the module doc).

    Args:
        range: extension length (m, steer distance); 0: 0.2 × the diagonal of the environment's bounds.
        goal_bias: probability of drawing the goal pose.
        max_nodes: capacity of the tree; the planner stops (and says so) when it is full. The tree's arrays start
            small and double as the tree grows, so a run pays only for the nodes it adds.
        sampler: ``uniform`` or ``halton`` (the k-th state sample is the Halton point of index offset + k, the
            offset from the run's seed: :func:`benchmr.sampling.halton.seed_offset`); the goal bias stays random.
    """

    name = "native_rrt"
    optimizing = False
    backend = NATIVE_CLOCK
    star = False

    def __init__(self, range: float = 0.0, goal_bias: float = 0.05, max_nodes: int = 500_000,
                 sampler: str = "uniform") -> None:
        self.sampler = check_sampler(self.name, sampler)
        self.range = _number(range, "range", self.name, 0.0)
        self.goal_bias = _number(goal_bias, "goal_bias", self.name, 0.0, 1.0)
        if isinstance(max_nodes, bool) or not isinstance(max_nodes, int) or max_nodes < 2:
            raise ValueError(f"planner {self.name}: max_nodes must be an integer >= 2, got {max_nodes!r}")
        self.max_nodes = int(max_nodes)
        self.rewire_factor = 1.1
        #: the first :data:`RECORDED_SAMPLES` state samples of the last solve, ``(n, 3)``, in the order drawn
        self.last_samples = np.zeros((0, 3))
        #: what the compiled loop of the last solve returned: ``(poses, parent, cost, ...)``, and the index of the
        #: node its path ends at (-1: none) (for checks)
        self.last_tree: tuple = ()
        self.last_best = -1

    def check_compatible(self, steer: SteerFunction) -> None:
        refusal = geometric_refusal(steer, self.name)
        if refusal is not None:
            raise ValueError(refusal)
        if not isinstance(steer, CompiledSteer):
            raise ValueError(f"planner {self.name} needs a compiled steer function (numba kernels); "
                             f"{steer.name!r} is not one")

    def parameters(self, extension: float, seed: int) -> dict[str, Any]:
        values: dict[str, Any] = {"range": extension, "goal_bias": self.goal_bias, "max_nodes": self.max_nodes,
                                  "sampler": self.sampler}
        if self.sampler == "halton":
            values["halton_offset"] = seed_offset(seed)
        if self.star:
            values["rewire_factor"] = self.rewire_factor
        return values

    def _caller(self, problem: Problem) -> Any:
        """``call(limit_s, capacity) -> (poses, parent, cost, progress, counters, drawn)``: one compiled run on
        ``problem`` (``drawn``: its first state samples)."""
        self.check_compatible(problem.steer)
        assert isinstance(problem.steer, CompiledSteer)
        scenario = problem.scenario
        steer = problem.steer.kernel()
        collision = motion_kernel(problem, self.name)
        box = scenario.environment.bounds
        bounds = np.array([box.x_min, box.y_min, box.x_max, box.y_max], dtype=float)
        extension = self.extension(problem)
        start = np.asarray(scenario.start, dtype=float)
        goal = np.asarray(scenario.goal, dtype=float)
        tolerance = np.array([scenario.goal_tolerance.position, scenario.goal_tolerance.heading])
        objective = problem.objective
        threshold = -math.inf if objective.cost_threshold is None else float(objective.cost_threshold)
        rate = cycles.calibrate()
        core = specialized_core(steer, collision)
        metric = problem.steer.nearest_metric
        radius = float(metric.turning_radius or 0.0) if metric.kind in ("dubins", "reeds_shepp") else 0.0
        # an inexact Dubins / Reeds-Shepp metric is a lower bound of the steer distance (CC, HC): a cheap filter
        bound_kind = 0 if metric.exact or radius == 0.0 else {"dubins": 1, "reeds_shepp": 2}.get(metric.kind, 0)
        halton = self.sampler == "halton"
        offset = seed_offset(problem.seed) if halton else 0
        head = (steer.params, problem.steer.symmetric, collision.args, start, goal, bounds, tolerance,
                problem.motion_check_step, problem.rotation_radius, extension, self.goal_bias)
        nearest = (radius, float(problem.steer.heading_weight), bound_kind, np.array([radius]))

        def call(limit_s: float, capacity: int) -> tuple[np.ndarray, ...]:
            progress = np.zeros((MAX_PROGRESS if capacity > 2 else 1, 2))
            counters = np.zeros(COUNTERS, dtype=np.int64)
            drawn = np.zeros((RECORDED_SAMPLES if capacity > 2 else 0, 3))
            clock = (int(limit_s * rate), objective.stop_at_first_solution, threshold, problem.seed, halton, offset,
                     capacity, progress, counters, drawn)
            tree = self._grow(core, head, nearest, clock)
            self.last_tree = tree
            return tree[0], tree[1], tree[2], progress, counters, drawn

        return call

    def _grow(self, core: Any, head: tuple, nearest: tuple, clock: tuple) -> tuple:
        """One call of the compiled loop of ``core`` (:func:`specialized_core`): ``head`` (steer, collision,
        problem, extension, goal bias), ``nearest`` (the lower bounds' radius, heading weight and metric) and
        ``clock`` (time limit, stop rule, seed, sampler, capacity and the output arrays) as :func:`rrt_core.grow`
        takes them; returns its tree, ``(poses, parent, cost, ...)``."""
        return core.grow(*head, self.star, self.rewire_factor, *nearest, *clock)

    def extension(self, problem: Problem) -> float:
        """The extension length (m): ``range``, or 0.2 × the diagonal of the environment's bounds."""
        box = problem.scenario.environment.bounds
        return self.range or 0.2 * math.hypot(box.x_max - box.x_min, box.y_max - box.y_min)

    def _counted(self, counters: np.ndarray) -> str:
        """What this planner adds to the message's counts (``, ...``)."""
        return ""

    def warm_up(self, problem: Problem) -> None:
        """Compile (or load from numba's cache) the compiled loop for ``problem``'s kernels; plans nothing."""
        self._caller(problem)(0.0, 2)

    def solve(self, problem: Problem) -> PlanResult:
        if not (math.isfinite(problem.time_limit) and problem.time_limit > 0):
            raise ValueError(f"planner {self.name}: time_limit must be a finite number > 0 (s), got "
                             f"{problem.time_limit!r}")
        call = self._caller(problem)
        rate = cycles.calibrate()
        extension = self.extension(problem)
        call(0.0, 2)  # compile (or load from numba's cache) before the clock starts
        started = time.perf_counter()
        poses, parent, cost, progress, counters, drawn = call(problem.time_limit, self.max_nodes)
        planning_time = time.perf_counter() - started
        self.last_samples = drawn[: min(int(counters[SAMPLES]), RECORDED_SAMPLES)].copy()

        best = self.last_best = int(counters[BEST])
        status: PlanStatus = "failed"
        waypoints = np.zeros((0, 3))
        path_cost: float | None = None
        if best >= 0:
            chain = [best]
            while parent[chain[-1]] >= 0:
                chain.append(int(parent[chain[-1]]))
            waypoints = poses[chain[::-1]].copy()
            status, path_cost = "exact", float(cost[best])
        message = (f"{counters[ITERATIONS]} iterations, {counters[NODES]} nodes, {counters[SAMPLES]} state samples, "
                   f"{counters[MOTIONS]} motions checked{self._counted(counters)}")
        if self.sampler == "halton":
            message += f"; sampler halton, index offset {seed_offset(problem.seed)} (from seed {problem.seed})"
        if counters[FULL]:
            message += f"; stopped: the tree is full (max_nodes = {self.max_nodes})"
        if status == "failed":
            message += "; no node within the goal tolerance"
        history = [(float(t) / rate, float(c)) for t, c in progress[: int(counters[PROGRESS])]]
        return PlanResult(
            status=status, path=WaypointPath(waypoints), planning_time_s=planning_time, nodes=int(counters[NODES]),
            cost=path_cost, collision_checks=int(counters[TESTED]),
            collision_time_s=float(counters[COLLISION_TICKS]) / rate, steer_calls=int(counters[STEER_CALLS]),
            steer_time_s=float(counters[STEER_TICKS]) / rate, progress=history if self.optimizing else [],
            message=message, parameters=self.parameters(extension, problem.seed),
            nearest_metric=f"{problem.steer.name} distance (exact: the steer function's own)")


class NativeRRTStar(NativeRRT):
    """benchmr's compiled RRT* (k-nearest) with any compiled steer function (see the module doc).

    Args:
        range, goal_bias, max_nodes, sampler: as :class:`NativeRRT`.
        rewire_factor: scales k_rrt = rewire_factor · e · (1 + 1/3), as OMPL's ``rewire_factor``.
    """

    name = "native_rrt_star"
    optimizing = True
    star = True

    def __init__(self, range: float = 0.0, goal_bias: float = 0.05, rewire_factor: float = 1.1,
                 max_nodes: int = 500_000, sampler: str = "uniform") -> None:
        super().__init__(range, goal_bias, max_nodes, sampler)
        self.rewire_factor = _number(rewire_factor, "rewire_factor", self.name, 1.0)
