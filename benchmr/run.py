"""One benchmark run, from a resolved config to a record: the whole data flow in one place.

    compose scenario → build problem (in a forked child) → plan → smooth → evaluate → write record

The parent process builds the scenario (environment, robot, start and goal) and the components from the config,
and lets the components' backends prepare it (imports, compiled kernels), but creates no planning-library object:
everything that plans runs in a forked child (:mod:`benchmr.isolation`), where each backend is prepared first
(OMPL is seeded before any OMPL object exists), so that (scenario, planner, seed) is reproducible and a crash or a
hang becomes a record instead of taking the caller down. Paths are densified, re-checked and evaluated by their
kind (:mod:`benchmr.core.path`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, cast

import numpy as np
from omegaconf import DictConfig, OmegaConf

from benchmr import metrics
from benchmr.backends.base import Backend
from benchmr.components import GROUPS, ConfigError, build
from benchmr.core.motion import Counters, MotionChecker
from benchmr.core.path import Path as PlannedPath
from benchmr.core.path import Trajectory, WaypointPath
from benchmr.geometry import Pose
from benchmr.isolation import run_isolated
from benchmr.objectives.base import Objective
from benchmr.planners.base import Planner, PlanResult, Problem
from benchmr.records import (
    SCHEMA_VERSION,
    empty_metrics,
    path_record,
    path_rows,
    provenance,
    run_id,
    to_plain,
    write_record,
)
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.smoothers.base import Smoother
from benchmr.steering.base import SteerFunction

#: config keys that control how a run is executed but not what it computes: left out of the run id
RUN_CONTROL_KEYS = ("control", "report", "show")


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

    @property
    def waypoints(self) -> np.ndarray:
        return self.path.poses


@dataclass
class ChildResult:
    plan: PlanResult
    raw: PathVariant
    smoothed: PathVariant | None
    elapsed_s: float  # time spent in the child from its first line to its result (s)


def compose_scenario(cfg: DictConfig, choices: dict[str, str] | None = None) -> Scenario:
    """Build the environment and the robot and choose the start and goal poses."""
    choices = choices or {}
    environment = build(cfg.env, "env", choices.get("env"))
    robot = build(cfg.robot, "robot", choices.get("robot"))
    tolerance = cfg.get("goal_tolerance") or {}
    try:
        goal_tolerance = GoalTolerance(**OmegaConf.to_container(tolerance, resolve=True))  # type: ignore[arg-type]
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


def run(cfg: DictConfig, choices: dict[str, str], output_dir: Path) -> dict[str, Any]:
    """Run one benchmark run and write its record into ``output_dir``; return the record.

    Never raises for a failing planner, an invalid scenario or a bad component: those end as a record with the
    matching status. ``choices`` maps each group to the chosen option's name (the YAML file name).
    """
    started_at = datetime.now(UTC)
    clock = time.perf_counter()
    config = identity_config(cfg)
    record = _skeleton(config, choices)
    isolation_time: float | None = None
    try:
        scenario = compose_scenario(cfg, choices)
        record["scenario"] = _scenario_summary(scenario, cfg)
        components = build_components(cfg, choices)
        components.planner.check_compatible(components.steer)
        motion_step = _motion_check_step(cfg, scenario)
        time_limit = _time_limit(cfg)
    except (ConfigError, ValueError, FileNotFoundError) as exc:
        return _finish(record, "error", str(exc), output_dir, started_at, clock, None)
    reason = scenario.invalid_reason()
    if reason is not None:
        return _finish(record, "invalid_scenario", reason, output_dir, started_at, clock, None)
    try:
        _prepare_parent(scenario, components, motion_step)
    except (ValueError, NotImplementedError) as exc:
        return _finish(record, "error", str(exc), output_dir, started_at, clock, None)

    outcome = run_isolated(
        lambda: _plan_in_child(scenario, components, time_limit, motion_step, int(cfg.seed)),
        hard_limit_s=time_limit + float(cfg.isolation.grace) + float(cfg.isolation.grace_fraction) * time_limit,
    )
    if outcome.status != "ok" or outcome.value is None:
        return _finish(record, outcome.status, outcome.message, output_dir, started_at, clock, outcome.wall_time_s)
    child: ChildResult = outcome.value
    plan = child.plan
    isolation_time = max(0.0, outcome.wall_time_s - child.elapsed_s)

    record["metrics"]["raw"] = _evaluate(child.raw, scenario, plan)
    if child.smoothed is not None:
        record["metrics"]["smoothed"] = _evaluate(child.smoothed, scenario, plan)
    record["planner_parameters"] = to_plain(plan.parameters)
    if plan.nearest_metric is not None:
        record["planner_parameters"]["nearest_metric"] = plan.nearest_metric
    record["progress"] = [{"time": float(t), "best_cost": float(c)} for t, c in plan.progress]
    record["paths"] = {"raw": _path_record(child.raw),
                       "smoothed": _path_record(child.smoothed) if child.smoothed else path_record()}
    status, message = _status(plan, record["metrics"]["raw"])
    if record["metrics"]["raw"]["found"] and record["metrics"]["raw"]["collision_free"] is False:
        step = scenario.environment.dense_check_step
        message += f"; the path collides when re-checked densely (poses at most {step:g} m apart)"
    if child.smoothed is not None and child.smoothed.message:
        message = f"{message}; smoother: {child.smoothed.message}" if message else f"smoother: {child.smoothed.message}"
    return _finish(record, status, message, output_dir, started_at, clock, isolation_time)


def _prepare_parent(scenario: Scenario, components: Components, motion_step: float) -> None:
    """Let the backends import what the child should inherit, and compile the motion check's kernels here, once
    per process, instead of in every child. Raises ``NotImplementedError`` for a checker without a kernel."""
    for backend in components.backends:
        backend.prepare_parent()
    start = np.asarray(scenario.start, dtype=float)
    MotionChecker(components.steer, scenario.collision_checker, motion_step,
                  scenario.robot.circumscribed_radius).warm_up(start)


def _plan_in_child(scenario: Scenario, components: Components, time_limit: float, motion_step: float,
                   seed: int) -> ChildResult:
    """Everything that touches the planning backends: runs in the forked child only."""
    clock = time.perf_counter()
    for backend in components.backends:
        backend.prepare_child(seed)
    problem = Problem(scenario=scenario, steer=components.steer, checker=scenario.collision_checker,
                      objective=components.objective, time_limit=time_limit, motion_check_step=motion_step,
                      seed=seed)
    problem.reset_counters()
    plan = components.planner.solve(problem)
    raw = _variant(plan.path, scenario, components.steer, _plan_counters(plan))
    smoothed = None
    if len(plan.waypoints) >= 2 and components.smoother.name != "none":
        problem.reset_counters()
        result = components.smoother.smooth(plan.waypoints, problem)
        smoothed = _variant(WaypointPath(result.waypoints), scenario, components.steer, result.counters)
        smoothed.smoothing_time = result.smoothing_time_s
        smoothed.message = result.message
    return ChildResult(plan=plan, raw=raw, smoothed=smoothed, elapsed_s=time.perf_counter() - clock)


def _plan_counters(plan: PlanResult) -> Counters | None:
    if plan.collision_checks is None:
        return None
    measured = plan.steer_calls is not None
    return Counters(plan.collision_checks, plan.collision_time_s or 0.0, plan.steer_calls or 0,
                    plan.steer_time_s or 0.0, measured)


def _variant(path: PlannedPath, scenario: Scenario, steer: SteerFunction, counters: Counters | None) -> PathVariant:
    environment = scenario.environment
    dense = path.densify(steer, environment.dense_check_step, scenario.robot.circumscribed_radius)
    return PathVariant(path=path, trajectory=path.evaluation_states(steer), dense=dense, counters=counters)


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
    return {key: to_plain(block[key]) for key in empty_metrics()}


def _path_record(variant: PathVariant) -> dict[str, Any]:
    path = variant.path
    if len(path.poses) == 0:
        return path_record()
    if isinstance(path, Trajectory):
        assert path.directions is not None
        return path_record("trajectory", None, path_rows(variant.trajectory), path.directions.tolist())
    return path_record("waypoints", path_rows(path.waypoints), path_rows(variant.trajectory))


def _status(plan: PlanResult, raw: dict[str, Any]) -> tuple[str, str]:
    if not raw["found"]:
        return "failed", plan.message or "no path found within the time limit"
    if raw["exact"]:
        return "solved", plan.message
    return "approximate", plan.message or "the path does not reach the goal within the goal tolerance"


def _time_limit(cfg: DictConfig) -> float:
    value = cfg.get("time_limit")
    try:
        seconds = float(value)
    except (TypeError, ValueError):
        seconds = float("nan")
    if not (seconds > 0 and seconds < float("inf")):
        raise ConfigError(f"time_limit: expected a positive number of seconds, got {value!r}")
    return seconds


def _motion_check_step(cfg: DictConfig, scenario: Scenario) -> float:
    step = cfg.get("motion_check_step")
    if step is None:
        return scenario.environment.motion_check_step
    if not float(step) > 0:
        raise ConfigError(f"motion_check_step: expected a positive length in metres, got {step}")
    return float(step)


def _skeleton(config: dict[str, Any], choices: dict[str, str]) -> dict[str, Any]:
    components = {}
    for group in GROUPS:
        params = {k: v for k, v in (config.get(group) or {}).items() if k != "_target_"}
        target = (config.get(group) or {}).get("_target_")
        components[group] = {"name": choices.get(group, target or "unknown"), "target": target, "params": params}
    return {
        "schema_version": SCHEMA_VERSION,
        "run_id": run_id(config),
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
        return kind(value)
    except (TypeError, ValueError, OverflowError):
        return kind(0)


def _scenario_summary(scenario: Scenario, cfg: DictConfig) -> dict[str, Any]:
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
    }


def _safe_step(cfg: DictConfig, scenario: Scenario) -> float | None:
    try:
        return _motion_check_step(cfg, scenario)
    except ConfigError:
        return None


def _finish(record: dict[str, Any], status: str, message: str, output_dir: Path, started_at: datetime,
            clock: float, isolation_time: float | None) -> dict[str, Any]:
    record["status"] = status
    record["message"] = message
    record["provenance"] = provenance(started_at, time.perf_counter() - clock, isolation_time)
    paths = record.pop("paths")  # already plain rows (see path_rows): spare them the recursive conversion
    plain = to_plain(record)
    plain["paths"] = paths
    write_record(plain, output_dir)
    return plain
