"""One benchmark run, from a resolved config to a record: the whole data flow in one place.

    validate values → compose scenario (cached) → warm kernels → fork: build components, check them, plan,
    smooth, evaluate → write record

The parent validates the run's values, composes the scenario (environment, robot, start and goal; reused while
its config stays the same), builds the steer function and lets the backends prepare the process (imports,
compiled kernels), but creates no planning-library object. Everything else runs in one forked child
(:mod:`benchmr.isolation`) under one hard wall-clock limit until the planner returns and a post-processing limit
after it, with a memory limit: building the planner, smoother and objective, their compatibility check, planning
(each backend is prepared first: OMPL is seeded before any OMPL object exists, so (scenario, planner, seed) is
reproducible), validating the planner's result, smoothing and evaluating. A crash, a hang or a memory hog becomes
a record instead of taking the caller down. Paths are densified, re-checked and evaluated by their kind
(:mod:`benchmr.core.path`).
"""

from __future__ import annotations

import contextlib
import importlib
import json
import math
import os
import re
import signal
import time
from collections.abc import Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, cast

import numpy as np
from omegaconf import DictConfig, OmegaConf

from benchmr import metrics
from benchmr.backends.base import Backend
from benchmr.collision.base import motion_check_margin, sweep_margin
from benchmr.components import GROUPS, ConfigError, build, prepare
from benchmr.core.motion import Counters, MotionChecker
from benchmr.core.path import Path as PlannedPath
from benchmr.core.path import Trajectory, WaypointPath, edge_records
from benchmr.geometry import Pose
from benchmr.inputs import run_inputs
from benchmr.isolation import (
    ExpectedError,
    Runner,
    capped_memory_limit,
    inherited_memory_limit,
    mark_planned,
    run_isolated,
    send_note,
)
from benchmr.objectives.base import Objective
from benchmr.planners.base import Planner, PlanResult, Problem
from benchmr.records import (
    SCHEMA_VERSION,
    empty_metrics,
    path_array,
    path_record,
    provenance,
    rows_of_paths,
    run_id,
    to_plain,
    write_record,
)
from benchmr.robots import Robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.smoothers.base import Smoother
from benchmr.steering.base import SteerFunction

#: config keys that control how a run is executed but not what it computes: left out of the run id
RUN_CONTROL_KEYS = ("control", "report", "show", "claims")


@dataclass
class Components:
    """The components of one run, built from the config in the parent process (no OMPL objects yet)."""

    planner: Planner
    steer: SteerFunction
    smoother: Smoother
    objective: Objective

    @property
    def backends(self) -> list[Backend]:
        """The distinct backends of the planner and the smoother, each prepared once per process."""
        unique: dict[int, Backend] = {}
        for backend in (self.planner.backend, self.smoother.backend):
            unique.setdefault(id(backend), backend)
        return list(unique.values())


@dataclass
class PathVariant:
    """One path (raw or smoothed) as it leaves the child: plain arrays and numbers only."""

    path: PlannedPath
    trajectory: np.ndarray  # the states the metrics are evaluated on (resampled as Bench-MR does, by kind)
    dense: np.ndarray  # sampled at most dense_check_step apart, for the collision re-check
    counters: Counters | None
    smoothing_time: float | None = None
    message: str = ""
    #: the record's time fields (``collision_time``, ``steer_time``) that were not measured: null, never 0.0
    unmeasured: tuple[str, ...] = ()

    @property
    def waypoints(self) -> np.ndarray:
        return self.path.poses


@dataclass
class ChildResult:
    """What the child sends back: the record's computed parts (plain data), its status and message."""

    record: dict[str, Any]
    status: str
    message: str
    elapsed_s: float  # time spent in the child from its first line to its result (s)


def compose_scenario(cfg: DictConfig | Mapping[str, Any], choices: dict[str, str] | None = None,
                     robot: Robot | None = None) -> Scenario:
    """Build the environment and the robot (unless given) and choose the start and goal poses; ``cfg`` is the
    run's config or its resolved plain form (:func:`identity_config`)."""
    choices = choices or {}
    config = cast(dict[str, Any], OmegaConf.to_container(cfg, resolve=True)) if isinstance(cfg, DictConfig) else cfg
    environment = build(config.get("env") or {}, "env", choices.get("env"))
    robot = build(config.get("robot") or {}, "robot", choices.get("robot")) if robot is None else robot
    tolerance = config.get("goal_tolerance") or {}
    try:
        goal_tolerance = GoalTolerance(**tolerance)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"goal_tolerance: expected {{position: m, heading: rad}} > 0 ({exc})") from exc
    start, goal = environment.start_goal(robot)
    return Scenario(environment, robot, Pose(*map(float, start)), Pose(*map(float, goal)), goal_tolerance)


def build_components(cfg: DictConfig, choices: dict[str, str] | None = None) -> Components:
    """Build planner, steer function, smoother and objective from their config nodes."""
    choices = choices or {}
    return Components(
        planner=build(cfg.planner, "planner", choices.get("planner")),
        steer=build(cfg.steer, "steer", choices.get("steer")),
        smoother=build(cfg.smoother, "smoother", choices.get("smoother")),
        objective=build(cfg.objective, "objective", choices.get("objective")),
    )


def identity_config(cfg: DictConfig) -> dict[str, Any]:
    """The resolved config that defines what a run computes (run-control keys left out)."""
    plain = cast(dict[str, Any], OmegaConf.to_container(cfg, resolve=True))
    return {k: v for k, v in plain.items() if k not in RUN_CONTROL_KEYS and k != "hydra"}


class SeedIdentity:
    """:func:`identity_config` of a job's runs, which differ only in ``seed``: the config is resolved once; for
    each seed only the interpolations that can depend on it are resolved again (resolving a whole config costs
    ~3 ms a run, one interpolation ~0.7 ms): those naming ``seed`` or another such value, and, to be safe, every
    resolver call (``${oc.env:...}``) and nested interpolation. ``${seed}`` itself is the seed."""

    def __init__(self, cfg: DictConfig) -> None:
        self.base = identity_config(cfg)
        raw = OmegaConf.to_container(cfg, resolve=False)
        interpolations = {keys: value for keys, value in _leaves(raw) if isinstance(value, str) and "${" in value}
        dependent: set[tuple[Any, ...]] = set()
        changed = True
        while changed:  # the interpolations that reach ``seed``, directly or through other interpolations
            changed = False
            seeded = {"seed"} | {".".join(map(str, keys)) for keys in dependent}
            for keys, value in interpolations.items():
                if keys not in dependent and _may_depend(value, seeded):
                    dependent.add(keys)
                    changed = True
        self.interpolated = [keys for keys in interpolations if keys in dependent and keys[0] in self.base]
        self.exact_seed = {keys for keys in self.interpolated if interpolations[keys].strip() == "${seed}"}

    def __call__(self, cfg: DictConfig) -> dict[str, Any]:
        """The identity of ``cfg``: the config this object was made from, with another ``seed``."""
        plain = _copied(self.base)
        plain["seed"] = cfg.seed
        for keys in self.interpolated:
            parent = plain
            for key in keys[:-1]:
                parent = parent[key]
            if keys in self.exact_seed:
                parent[keys[-1]] = cfg.seed
                continue
            node: Any = cfg
            for key in keys:
                node = node[key]
            parent[keys[-1]] = OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node
        return plain


#: an innermost interpolation ``${...}``
_REFERENCE = re.compile(r"\$\{([^${}]*)\}")


def _may_depend(value: str, seeded: set[str]) -> bool:
    """Whether the interpolation string ``value`` may change with the seed: it names a key of ``seeded`` (or a
    node above or below one); to be safe also when it nests interpolations, calls a resolver or is relative."""
    references = _REFERENCE.findall(value)
    if value.count("${") != len(references):
        return True
    for reference in references:
        name = reference.strip()
        if ":" in name or name.startswith("."):
            return True
        if any(name == key or name.startswith(key + ".") or key.startswith(name + ".") for key in seeded):
            return True
    return False


def _leaves(value: Any, keys: tuple[Any, ...] = ()) -> list[tuple[tuple[Any, ...], Any]]:
    """Every (key path, value) of the scalars of a plain tree of dicts and lists."""
    if isinstance(value, dict):
        return [leaf for k, v in value.items() for leaf in _leaves(v, (*keys, k))]
    if isinstance(value, list):
        return [leaf for i, v in enumerate(value) for leaf in _leaves(v, (*keys, i))]
    return [(keys, value)]


def _copied(value: Any) -> Any:
    """A copy of a plain tree of dicts and lists (scalars shared)."""
    if isinstance(value, dict):
        return {k: _copied(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_copied(v) for v in value]
    return value


def run(cfg: DictConfig, choices: dict[str, str], output_dir: Path,
        identity: dict[str, Any] | None = None, runner: Runner | None = None,
        inputs: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run one benchmark run and write its record into ``output_dir``; return the record.

    Never raises for a failing planner, an invalid scenario, a bad value or a bad component: those end as a
    record with the matching status. ``choices`` maps each group to the chosen option's name (the YAML file name).
    ``identity`` is :func:`identity_config` of ``cfg`` and ``inputs`` its :func:`~benchmr.inputs.run_inputs`
    (kept in the record's ``provenance.inputs``) when the caller has them already.

    Without ``runner`` (or for a component from outside benchmr), the parent composes the scenario (cached while
    it does not change) and the steer function and warms the compiled kernels; the planner, smoother and objective
    are built, checked, run and evaluated in a child forked for this run. With ``runner`` and only benchmr's own
    components, the whole run (scenario included) runs in the runner's child, reused from run to run (see
    :func:`reusable`).
    """
    started_at = datetime.now(UTC)
    clock = time.perf_counter()
    config = identity_config(cfg) if identity is None else identity
    record = _skeleton(config, choices)
    record["provenance"]["inputs"] = run_inputs(config) if inputs is None else inputs
    try:
        limits = run_limits(config)  # the resolved plain config: ~10x faster to read than the DictConfig
    except ConfigError as exc:
        return _finish(record, "error", str(exc), output_dir, started_at, clock, None)
    if runner is not None and reusable(config):
        if not runner.alive:
            _warm_parent(config, choices)
        outcome = runner.call(_run_reused, (config, choices, limits), limits.hard_limit_s, limits.post_limit_s,
                              limits.memory_limit)
        if isinstance(outcome.note, dict):
            record["scenario"] = outcome.note
    else:
        prepared = _prepare_run(config, choices)
        record["scenario"] = prepared.summary
        if isinstance(prepared, RefusedRun):
            return _finish(record, prepared.status, prepared.message, output_dir, started_at, clock, None)
        ready = prepared
        outcome = run_isolated(lambda: _run_in_child(config, choices, ready.scenario, ready.steer, limits,
                                                     ready.motion_step),
                               limits.hard_limit_s, limits.post_limit_s, limits.memory_limit)

    planner_name = choices.get("planner", "planner")
    if outcome.status == "crashed" and outcome.exitcode in _STOP_SIGNALS:
        # killed from outside (scancel, kill, a closing session), not by its own fault: no record, stop the job
        raise KeyboardInterrupt(f"the run's process was stopped by {signal.Signals(-outcome.exitcode).name}")
    if outcome.status != "ok" or outcome.value is None:
        status, message = outcome.status, outcome.message
        if outcome.stage == "post" and status == "timeout":
            # the planner returned within its limits: what ran out was the post-processing of its result
            status = "error"
            message = (f"{planner_name} returned within its time limit, but smoothing and evaluating its result "
                       f"took longer than isolation.post_limit={limits.post_limit_s:g} s; killed")
        return _finish(record, status, message, output_dir, started_at, clock, outcome.wall_time_s,
                       planning_time=outcome.value if isinstance(outcome.value, float) else None)
    child: ChildResult = outcome.value
    record.update(child.record)
    isolation_time = max(0.0, outcome.wall_time_s - child.elapsed_s)
    return _finish(record, child.status, child.message, output_dir, started_at, clock, isolation_time)


def reusable(config: Mapping[str, Any]) -> bool:
    """Whether a run may share its process with other runs (:class:`~benchmr.isolation.Runner`): all its
    components are benchmr's own. Those leave nothing behind that a later run could see (each run seeds OMPL and
    its own generators; tests/test_run_reuse.py compares every planner's run in a used process with a fresh fork);
    a plug-in from elsewhere gets a fresh fork for every run."""
    for group in GROUPS:
        target = (config.get(group) or {}).get("_target_")
        if not (isinstance(target, str) and target.startswith("benchmr.")):
            return False
    return True


@dataclass
class PreparedRun:
    """What a run's process composes before it plans, with the compiled kernels warmed."""

    summary: dict[str, Any]  # the record's ``scenario``
    scenario: Scenario
    steer: SteerFunction
    motion_step: float  # m


@dataclass
class RefusedRun:
    """Why a run ends before planning: ``status`` ``error`` or ``invalid_scenario``."""

    summary: dict[str, Any]  # the record's ``scenario`` ({} when it could not be composed)
    status: str
    message: str


def _prepare_run(config: dict[str, Any], choices: dict[str, str]) -> PreparedRun | RefusedRun:
    """Compose the scenario (cached in this process while its config stays the same) and the steer function,
    check the start and goal, and warm the kernels (:func:`_prepare_parent`)."""
    try:
        scenario = _cached_scenario(choices, config)
        summary = _scenario_summary(scenario, config)
        motion_step = _motion_check_step(config, scenario)
        steer = _cached_steer(choices, config)
    except (ConfigError, ValueError, FileNotFoundError) as exc:
        return RefusedRun({}, "error", str(exc))
    reason = scenario.invalid_reason()
    if reason is not None:
        return RefusedRun(summary, "invalid_scenario", reason)
    try:
        _prepare_parent(config, choices, scenario, steer, motion_step)
    except (ValueError, NotImplementedError) as exc:
        return RefusedRun(summary, "error", str(exc))
    return PreparedRun(summary, scenario, steer, motion_step)


def _warm_parent(config: dict[str, Any], choices: dict[str, str]) -> None:
    """:func:`_prepare_run` here, before a runner is forked from this process, so that it (and any runner started
    after a crash) starts warm. A problem is left for the runner, which repeats these steps and reports it in the
    record (any exception: the runner's record says which)."""
    with contextlib.suppress(Exception):
        _prepare_run(config, choices)


def _run_reused(argument: tuple[dict[str, Any], dict[str, str], RunLimits]) -> ChildResult:
    """A whole run in a runner's child: :func:`_prepare_run`, then :func:`_run_in_child`. The scenario's summary
    is sent to the parent before planning, so that a run that crashes or times out still records it."""
    config, choices, limits = argument
    clock = time.perf_counter()
    prepared = _prepare_run(config, choices)
    if isinstance(prepared, RefusedRun):
        return ChildResult({"scenario": prepared.summary}, prepared.status, prepared.message,
                           time.perf_counter() - clock)
    send_note(prepared.summary)
    result = _run_in_child(config, choices, prepared.scenario, prepared.steer, limits, prepared.motion_step)
    result.record["scenario"] = prepared.summary
    result.elapsed_s = time.perf_counter() - clock
    return result


#: exit codes of a child stopped from outside (SIGTERM, SIGINT, SIGHUP): the run is interrupted, not crashed
_STOP_SIGNALS = (-signal.SIGTERM, -signal.SIGINT, -signal.SIGHUP)


@dataclass(frozen=True)
class RunLimits:
    """The validated limits of one run. ``hard_limit_s`` runs from the fork to the planner's return (building
    and checking the components included), ``post_limit_s`` from there to the evaluated result."""

    time_limit: float  # s, the planner's budget
    seed: int
    hard_limit_s: float
    post_limit_s: float
    memory_limit: int | None  # bytes of address space of the run's child, None: unlimited


def _select(config: DictConfig | Mapping[str, Any], key: str) -> Any:
    """The value at the dotted ``key`` of a config or of its resolved plain form; None where it is missing."""
    if isinstance(config, DictConfig):
        return OmegaConf.select(config, key, throw_on_missing=False)
    value: Any = config
    for part in key.split("."):
        if not isinstance(value, Mapping) or part not in value:
            return None
        value = value[part]
    return value


def _number(cfg: DictConfig | Mapping[str, Any], key: str, expected: str, minimum: float = 0.0, strict: bool = True,
            allow_null: bool = False) -> float | None:
    """``cfg[key]`` as a finite float >= (or >, ``strict``) ``minimum``; else a ConfigError naming the key."""
    value = _select(cfg, key)
    if value is None and allow_null:
        return None
    number = float("nan")
    if not isinstance(value, bool):
        try:
            number = float(value)
        except (TypeError, ValueError, OverflowError):
            number = float("nan")
    if not math.isfinite(number) or number < minimum or (strict and number == minimum):
        raise ConfigError(f"{key}: expected {expected}, got {value!r}")
    return number


def run_seed(cfg: DictConfig | Mapping[str, Any]) -> int:
    """The run's seed: an integer >= 0 (a ConfigError naming ``seed`` otherwise)."""
    value = cfg.get("seed")
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ConfigError(f"seed: expected an integer >= 0, got {value!r}")
    return int(value)


def run_limits(cfg: DictConfig | Mapping[str, Any]) -> RunLimits:
    """Validate ``seed``, ``time_limit``, ``isolation.*``, ``motion_check_step`` and ``goal_tolerance`` (finite,
    positive where they must be) of the run's config or its resolved plain form; return the run's limits. Raises
    ConfigError naming the key."""
    seed = run_seed(cfg)
    time_limit = cast(float, _number(cfg, "time_limit", "a positive number of seconds"))
    grace = cast(float, _number(cfg, "isolation.grace", "a number of seconds >= 0", strict=False))
    fraction = cast(float, _number(cfg, "isolation.grace_fraction", "a number >= 0", strict=False))
    post = cast(float, _number(cfg, "isolation.post_limit", "a positive number of seconds"))
    if _select(cfg, "isolation.memory_limit") == "auto":
        memory_gib: float | None = default_memory_limit_gib()
    else:
        memory_gib = _number(cfg, "isolation.memory_limit", "a positive number of GiB, auto, or null for no limit",
                             allow_null=True)
    _number(cfg, "motion_check_step", "a positive length in metres, or null", allow_null=True)
    _number(cfg, "goal_tolerance.position", "a positive distance in metres")
    _number(cfg, "goal_tolerance.heading", "a positive angle in radians")
    memory = None if memory_gib is None else capped_memory_limit(int(memory_gib * 2**30))
    return RunLimits(time_limit=time_limit, seed=seed, hard_limit_s=time_limit * (1 + fraction) + grace,
                     post_limit_s=post, memory_limit=memory)


def default_memory_limit_gib(workers: int | None = None) -> float:
    """A memory limit per run below the memory each worker has (GiB): 80 % of the machine's memory divided by
    the workers running on it (``BENCHMR_SWEEP_WORKERS``, at most the cores), or of a Slurm job's memory; never
    above the hard limit this process inherited (``ulimit -Hv``: a run could not be given more)."""
    automatic = _automatic_memory_limit_gib(workers)
    hard = inherited_memory_limit()
    return automatic if hard is None else min(automatic, math.floor(10 * hard / 2**30) / 10)


def _automatic_memory_limit_gib(workers: int | None) -> float:
    slurm = os.environ.get("SLURM_MEM_PER_NODE") or os.environ.get("SLURM_MEM_PER_CPU")
    if slurm and slurm.isdigit():  # MiB allocated to this cluster job (per CPU: this job runs on one)
        return round(0.8 * int(slurm) / 1024, 1)
    if workers is None:
        with contextlib.suppress(ValueError):
            workers = int(os.environ.get("BENCHMR_SWEEP_WORKERS", "0")) or None
    cores = os.cpu_count() or 1
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError):
        return 4.0
    return round(0.8 * total / max(1, min(workers or cores, cores)) / 2**30, 1)


_scenario_cache: tuple[str, Scenario] | None = None
_robot_cache: tuple[str, Robot] | None = None
_steer_cache: tuple[str, SteerFunction] | None = None


def _cache_key(config: dict[str, Any], keys: tuple[str, ...], choices: dict[str, str]) -> str:
    return json.dumps([config.get(k) for k in keys] + [choices.get(k) for k in keys], sort_keys=True, default=str)


def _cached_scenario(choices: dict[str, str], config: dict[str, Any]) -> Scenario:
    """:func:`compose_scenario` of the resolved ``config``, reusing the last scenario while its config
    (environment, robot, goal tolerance; a seeded environment changes with the seed) stays the same, and the last
    robot while the robot's config does."""
    global _scenario_cache, _robot_cache
    key = _cache_key(config, ("env", "robot", "goal_tolerance"), choices)
    if _scenario_cache is not None and _scenario_cache[0] == key:
        return _scenario_cache[1]
    robot_key = _cache_key(config, ("robot",), choices)
    robot = _robot_cache[1] if _robot_cache is not None and _robot_cache[0] == robot_key else None
    scenario = compose_scenario(config, choices, robot)
    _scenario_cache, _robot_cache = (key, scenario), (robot_key, scenario.robot)
    return scenario


def _cached_steer(choices: dict[str, str], config: dict[str, Any]) -> SteerFunction:
    """The steer function, built again only when its resolved config changes (it keeps no state between runs)."""
    global _steer_cache
    key = _cache_key(config, ("steer",), choices)
    if _steer_cache is not None and _steer_cache[0] == key:
        return _steer_cache[1]
    steer = build(config.get("steer") or {}, "steer", choices.get("steer"))
    _steer_cache = (key, steer)
    return steer


def _target_backends(cfg: DictConfig | Mapping[str, Any]) -> list[Backend]:
    """The backends that the planner's and the smoother's classes name, found without building them."""
    backends: dict[int, Backend] = {}
    for group in ("planner", "smoother"):
        target = _select(cfg, f"{group}._target_")
        if not isinstance(target, str) or "." not in target:
            continue
        module, _, name = target.rpartition(".")
        try:
            backend = getattr(importlib.import_module(module), name).backend
        except Exception:  # a bad target is reported by the child's build, with the file and the key
            continue
        if isinstance(backend, Backend):
            backends.setdefault(id(backend), backend)
    return list(backends.values())


#: the groups whose components are built in the run's child (the parent builds the scenario and the steer function)
CHILD_GROUPS = ("planner", "smoother", "objective")


def _prepare_parent(config: dict[str, Any], choices: dict[str, str], scenario: Scenario, steer: SteerFunction,
                    motion_step: float) -> None:
    """Let the backends import what the child should inherit, compile the motion check's kernels here, once per
    process, instead of in every child, and check the child's component configs (their targets and keys), so that
    the child only constructs them. Raises ``NotImplementedError`` for a checker without a kernel."""
    backends = _target_backends(config)
    for group in CHILD_GROUPS:
        prepare(config.get(group) or {}, group, choices.get(group))
    for backend in backends:
        backend.prepare_parent()
    start = np.asarray(scenario.start, dtype=float)
    MotionChecker(steer, scenario.collision_checker, motion_step, scenario.robot.circumscribed_radius).warm_up(start)
    _warm_evaluation(scenario, steer)
    for backend in backends:
        backend.prepare_problem(scenario, steer, motion_step)


_warmed: set[tuple[type, ...]] = set()


def _warm_evaluation(scenario: Scenario, steer: SteerFunction) -> None:
    """Evaluate a short path here, once per (environment, collision checker, steer function) type, so that the
    compiled functions the evaluation calls are loaded in this process and not again in every run's child (a
    numba function first called in the child is loaded from its cache there, ~5-400 ms a run)."""
    key = (type(scenario.environment), type(scenario.collision_checker), type(steer))
    if key in _warmed:
        return
    _warmed.add(key)
    start = np.asarray(scenario.start, dtype=float)
    poses = start + np.array([[0.0, 0.0, 0.0], [0.3, 0.2, 0.1], [0.6, 0.1, 0.0]])
    plan = PlanResult("approximate", WaypointPath(poses))
    with contextlib.suppress(Exception):  # the run's own evaluation reports any problem
        for kind in (WaypointPath, Trajectory):
            _evaluate(_variant(kind(poses), scenario, steer, None), scenario, plan)
        edge_records(steer, poses)  # the record's edges: the steer function's word functions, called from Python


def _run_in_child(config: dict[str, Any], choices: dict[str, str], scenario: Scenario, steer: SteerFunction,
                  limits: RunLimits, motion_step: float) -> ChildResult:
    """Build the planner, smoother and objective, check them, plan, smooth and evaluate: in the forked child only.

    Calls :func:`mark_planned` with the planning time when the planner returns (the post-processing limit
    applies from then on). A configuration problem or an invalid planner result raises ExpectedError.
    """
    clock = time.perf_counter()
    try:
        built = {group: build(config.get(group) or {}, group, choices.get(group)) for group in CHILD_GROUPS}
        components = Components(planner=built["planner"], steer=steer, smoother=built["smoother"],
                                objective=built["objective"])
        components.planner.check_compatible(steer)
    except (ConfigError, ValueError) as exc:
        raise ExpectedError(str(exc)) from None
    for backend in components.backends:
        backend.prepare_child(limits.seed)
    problem = Problem(scenario=scenario, steer=steer, checker=scenario.collision_checker,
                      objective=components.objective, time_limit=limits.time_limit, motion_check_step=motion_step,
                      seed=limits.seed)
    problem.reset_counters()
    cpu_started, wall_started = time.process_time(), time.perf_counter()
    plan = components.planner.solve(problem)
    spent = (time.process_time() - cpu_started, time.perf_counter() - wall_started)
    planning_time = plan.planning_time_s if isinstance(plan, PlanResult) else None
    mark_planned(float(planning_time) if isinstance(planning_time, (int, float)) else None)
    violation = plan_violation(plan)
    if violation is not None:
        raise ExpectedError(f"planner {choices.get('planner', components.planner.name)!r} returned an invalid "
                            f"result: {violation}")
    raw = _variant(plan.path, scenario, steer, *_plan_counters(plan))
    smoothed = None
    if len(plan.waypoints) >= 2 and components.smoother.name != "none":
        problem.reset_counters()
        result = components.smoother.smooth(plan.waypoints, problem)
        kind = Trajectory if components.smoother.returns_trajectory else WaypointPath
        smoothed = _variant(kind(result.waypoints), scenario, steer, result.counters)
        smoothed.smoothing_time = result.smoothing_time_s
        smoothed.message = result.message
    record, status, message = _evaluated(plan, raw, smoothed, scenario, steer)
    record["resources"] = run_resources(plan.threads, *spent)
    return ChildResult(record=record, status=status, message=message, elapsed_s=time.perf_counter() - clock)


def run_resources(threads: int, cpu_time: float, wall_time: float) -> dict[str, Any]:
    """The record's ``provenance.resources`` of a planner's solve: its threads, the process's CPU time and the wall
    time of the call (s, the compile-or-load before the planner's own clock included), and whether its threads
    outnumber the cores of this run's worker (the cores this process may use over ``BENCHMR_SWEEP_WORKERS``, the
    sweep's workers; 1 outside a sweep and in a Slurm job, whose affinity is its own): then its cores were shared
    with other runs."""
    workers = 1
    with contextlib.suppress(ValueError):
        if "SLURM_JOB_ID" not in os.environ:  # a Slurm task's affinity is its own allocation already
            workers = max(1, int(os.environ.get("BENCHMR_SWEEP_WORKERS", "1")))
    cores = len(os.sched_getaffinity(0)) / workers
    return {"threads": threads, "cpu_time": cpu_time, "wall_time": wall_time, "cores_per_worker": cores,
            "cores_shared": threads > cores}


def plan_violation(plan: object) -> str | None:
    """What is wrong with a planner's result (status, finite times, counts, path shape, finite states), or None."""
    if not isinstance(plan, PlanResult):
        return f"expected a PlanResult, got {type(plan).__name__}"
    if plan.status not in ("exact", "approximate", "failed"):
        return f"status {plan.status!r} is not one of exact, approximate, failed"
    checks: list[tuple[str, Any, bool]] = [("planning_time_s", plan.planning_time_s, False),
                                           ("collision_time_s", plan.collision_time_s, True),
                                           ("steer_time_s", plan.steer_time_s, True)]
    for name, value, optional in checks:
        if value is None and optional:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
                or not math.isfinite(float(value)) or float(value) < 0:
            return f"{name} is {value!r} (expected a finite number of seconds >= 0)"
    for name, value in (("nodes", plan.nodes), ("collision_checks", plan.collision_checks),
                        ("steer_calls", plan.steer_calls)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0):
            return f"{name} is {value!r} (expected an integer >= 0 or None)"
    if plan.cost is not None and not (isinstance(plan.cost, (int, float, np.floating)) and not math.isnan(plan.cost)):
        return f"cost is {plan.cost!r} (expected a number or None)"
    if not isinstance(plan.path, PlannedPath):
        return f"path is a {type(plan.path).__name__}, not a WaypointPath or a Trajectory"
    poses = np.asarray(plan.path.poses)
    if poses.ndim != 2 or poses.shape[1] != 3:
        return f"the path's poses have shape {poses.shape} (expected (N, 3): x, y, yaw)"
    if not np.all(np.isfinite(poses)):
        return "the path has non-finite states (NaN or infinity)"
    if plan.status != "failed" and len(poses) == 0:
        return f"status {plan.status!r} with an empty path"
    for entry in plan.progress:
        if len(entry) != 2 or not all(math.isfinite(float(v)) for v in entry):
            return f"progress entry {entry!r} is not a pair of finite numbers (s, cost)"
    return None


def _evaluated(plan: PlanResult, raw: PathVariant, smoothed: PathVariant | None, scenario: Scenario,
               steer: SteerFunction) -> tuple[dict[str, Any], str, str]:
    """The record's metrics, parameters, progress and paths, with the run's status and message."""
    record: dict[str, Any] = {"metrics": {"raw": _evaluate(raw, scenario, plan), "smoothed": None}}
    if smoothed is not None:
        record["metrics"]["smoothed"] = _evaluate(smoothed, scenario, plan)
    record["planner_parameters"] = to_plain(plan.parameters)
    if plan.nearest_metric is not None:
        record["planner_parameters"]["nearest_metric"] = plan.nearest_metric
    record["progress"] = [{"time": float(t), "best_cost": float(c)} for t, c in plan.progress]
    record["paths"] = {"raw": _path_record(raw, steer, plan.controls),
                       "smoothed": _path_record(smoothed, steer) if smoothed else path_record()}
    status, message = _status(plan, record["metrics"]["raw"])
    if record["metrics"]["raw"]["found"] and record["metrics"]["raw"]["collision_free"] is False:
        step = scenario.environment.dense_check_step
        message += (f"; the path collides when re-checked densely (poses at most {step:g} m apart, footprint "
                    f"inflated by {sweep_margin(step):g} m)")
    notes = [smoothed.message] if smoothed is not None and smoothed.message else []
    block = record["metrics"]["smoothed"]
    if block is not None and block["found"] and block["collision_free"] is False:
        notes.append("the smoothed path collides when re-checked densely (a smoothed path that is not a success)")
    if notes:
        note = "smoother: " + "; ".join(notes)
        message = f"{message}; {note}" if message else note
    return record, status, message


def _plan_counters(plan: PlanResult) -> tuple[Counters | None, tuple[str, ...]]:
    """The planner's counters, and the record's time fields it did not measure (None times stay null)."""
    if plan.collision_checks is None:
        return None, ()
    measured = plan.steer_calls is not None
    unmeasured = tuple(key for key, value in (("collision_time", plan.collision_time_s),
                                              ("steer_time", plan.steer_time_s)) if value is None)
    return Counters(plan.collision_checks, plan.collision_time_s or 0.0, plan.steer_calls or 0,
                    plan.steer_time_s or 0.0, measured), unmeasured


def _variant(path: PlannedPath, scenario: Scenario, steer: SteerFunction, counters: Counters | None,
             unmeasured: tuple[str, ...] = ()) -> PathVariant:
    environment = scenario.environment
    dense = path.densify(steer, environment.dense_check_step, scenario.robot.circumscribed_radius)
    return PathVariant(path=path, trajectory=path.evaluation_states(steer), dense=dense, counters=counters,
                       unmeasured=unmeasured)


def _evaluate(variant: PathVariant, scenario: Scenario, plan: PlanResult) -> dict[str, Any]:
    block = empty_metrics()
    if len(variant.waypoints) >= 2:
        block.update(metrics.evaluate(variant.trajectory, scenario, dense_states=variant.dense))
        block["exact"] = scenario.reaches_goal(variant.waypoints[-1])
    counters = variant.counters
    block.update(planning_time=plan.planning_time_s, smoothing_time=variant.smoothing_time, nodes=plan.nodes)
    if counters is not None:
        block.update(collision_checks=counters.collision_checks, collision_time=counters.collision_time_s)
        if counters.steer_measured:
            block.update(steer_calls=counters.steer_calls, steer_time=counters.steer_time_s)
        block.update(dict.fromkeys(variant.unmeasured))
    return {key: to_plain(block[key]) for key in empty_metrics()}


def _path_record(variant: PathVariant, steer: SteerFunction, controls: np.ndarray | None = None) -> dict[str, Any]:
    """One entry of the record's ``paths``; ``controls``: a forward-propagated path's [u1, u2, duration s] rows; a
    waypoint path's ``edges`` are its curves between the exact waypoints, as the motion check sampled them."""
    path = variant.path
    if len(path.poses) == 0:
        return path_record()
    if isinstance(path, Trajectory):
        assert path.directions is not None
        rows = path_array(controls) if controls is not None and len(controls) else None
        return path_record("trajectory", None, path_array(variant.trajectory), path.directions, rows)
    return path_record("waypoints", path_array(path.waypoints), path_array(variant.trajectory),
                       edges=edge_records(steer, path.waypoints))


def _status(plan: PlanResult, raw: dict[str, Any]) -> tuple[str, str]:
    """The run's status from the raw path's metric block: ``solved`` only for an exact path that passes the dense
    re-check; an exact path that fails it is ``colliding`` (the smoothed path does not change the status)."""
    if not raw["found"]:
        return "failed", plan.message or "no path found within the time limit"
    if raw["exact"]:
        return ("solved" if raw["collision_free"] is not False else "colliding"), plan.message
    return "approximate", plan.message or "the path does not reach the goal within the goal tolerance"


def _motion_check_step(cfg: DictConfig | Mapping[str, Any], scenario: Scenario) -> float:
    step = cfg.get("motion_check_step")
    if step is None:
        return scenario.environment.motion_check_step
    value = _number(cfg, "motion_check_step", "a positive length in metres, or null")
    return cast(float, value)


def _skeleton(config: dict[str, Any], choices: dict[str, str]) -> dict[str, Any]:
    components = {}
    for group in GROUPS:
        params = {k: v for k, v in (config.get(group) or {}).items() if k != "_target_"}
        target = (config.get(group) or {}).get("_target_")
        components[group] = {"name": choices.get(group, target or "unknown"), "target": target, "params": params}
    return {
        "schema_version": SCHEMA_VERSION,
        "run_id": run_id(config, choices),
        "status": "error",
        "message": "",
        "seed": _as_number(config.get("seed"), int),
        "time_limit": _as_number(config.get("time_limit"), float),
        "components": components,
        "scenario": {},
        "metrics": {"raw": empty_metrics(), "smoothed": None},
        "planner_parameters": {},
        "progress": [],
        "paths": {"raw": path_record(), "smoothed": path_record()},
        "provenance": {},
        "config": config,
    }


def _as_number(value: Any, kind: type) -> Any:
    """``value`` as ``kind`` for the record's header, or 0 when it is not a number (the run then ends as error)."""
    try:
        number = kind(value)
    except (TypeError, ValueError, OverflowError):
        return kind(0)
    return number if math.isfinite(number) else kind(0)


def _scenario_summary(scenario: Scenario, cfg: DictConfig | Mapping[str, Any]) -> dict[str, Any]:
    environment = scenario.environment
    return {
        "start": list(scenario.start),
        "goal": list(scenario.goal),
        "goal_tolerance": {"position": scenario.goal_tolerance.position,
                           "heading": scenario.goal_tolerance.heading},
        "environment": environment.describe(),
        "robot": {"name": scenario.robot.name,
                  "footprint": None if scenario.robot.footprint is None else scenario.robot.footprint.tolist(),
                  "turning_radius": scenario.robot.turning_radius},
        "reference_length": environment.reference_length,
        "motion_check_step": _safe_step(cfg, scenario),
        "dense_check_step": environment.dense_check_step,
        "collision_margin": sweep_margin(environment.dense_check_step),
        "motion_check_margin": _safe_margin(cfg, scenario),
        **_scenario_identity(scenario),
    }


def _scenario_identity(scenario: Scenario) -> dict[str, Any]:
    """The record's ``scenario.id``, ``.split`` and ``.difficulty`` (:mod:`benchmr.scenario_set`); null when the
    measures cannot be computed (the run goes on: they describe the scenario, they do not decide the run)."""
    from benchmr.scenario_set import scenario_block

    try:
        return scenario_block(scenario)
    except Exception:
        return {"id": None, "split": None, "difficulty": None}


def _safe_margin(cfg: DictConfig | Mapping[str, Any], scenario: Scenario) -> float | None:
    step = _safe_step(cfg, scenario)
    return None if step is None else motion_check_margin(step, scenario.environment.dense_check_step)


def _safe_step(cfg: DictConfig | Mapping[str, Any], scenario: Scenario) -> float | None:
    try:
        return _motion_check_step(cfg, scenario)
    except ConfigError:
        return None


def _finish(record: dict[str, Any], status: str, message: str, output_dir: Path, started_at: datetime,
            clock: float, isolation_time: float | None, planning_time: float | None = None) -> dict[str, Any]:
    if planning_time is not None:  # the planner returned, what came after it failed
        record["metrics"]["raw"]["planning_time"] = planning_time
    record["status"] = status
    record["message"] = message
    record["provenance"] = provenance(started_at, time.perf_counter() - clock, isolation_time,
                                      record["provenance"].get("inputs"), record.pop("resources", None))
    paths = record.pop("paths")  # rounded arrays or rows (see path_array): spare them the recursive conversion
    plain = to_plain(record)
    plain["paths"] = paths
    write_record(plain, output_dir)
    plain["paths"] = rows_of_paths(paths)
    return plain
