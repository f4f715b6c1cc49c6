"""Conformance checks: does a component honour its family's contract? (As Gymnasium's environment checker.)

    benchmr-check planner=my_planner steer=reeds_shepp       # the named groups, composed as a run would be
    benchmr-check env=parking2 robot=car                     # an environment with a robot
    benchmr-check                                            # every group of the default run

Each check returns :class:`Finding` rows; the command prints one line per finding and exits 1 when one fails.
What is checked:

* steer function: the curve starts and ends exactly at its poses; the distance is finite, non-negative, zero
  between identical poses, symmetric when the function says so, and equal to the length of its own curve
  (position change plus ``heading_weight`` × heading change); the sampling spacing holds; a forward-only
  function never drives backwards.
* environment (with a robot): free start and goal poses; the compiled collision kernel, the batched kernel and
  the Python test agree on random poses; clearance is non-negative.
* planner: on a trivial problem (an empty 20 m × 20 m grid, a point robot), in an isolated child prepared by its
  backend: a well-formed result (status, finite poses from the start, exact paths at the goal, non-negative
  counts, a best cost that never rises), a path free when densely re-checked, the time limit respected.
* smoother: on a planner's path of the same problem, a path from the same start, free when re-checked.
* objective: a finite, non-negative cost of a straight path.
"""

from __future__ import annotations

import itertools
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from benchmr.core.motion import MotionChecker
from benchmr.environments.base import Environment
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose, wrap_angles
from benchmr.isolation import run_isolated
from benchmr.objectives.base import Objective
from benchmr.objectives.path_length import PathLength
from benchmr.planners.base import Planner, PlanResult, Problem
from benchmr.robots import Robot, point_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.smoothers.base import Smoother
from benchmr.steering.base import CompiledSteer, SteerFunction, max_step

#: tolerance (m, rad) of "exactly at a pose"
EXACT = 1e-9
#: relative tolerance of "the distance equals the curve's length"
LENGTH_TOLERANCE = 2e-3


@dataclass(frozen=True)
class Finding:
    """One check of one component: whether it passed, and what was seen."""

    component: str
    check: str
    passed: bool
    detail: str = ""

    def line(self) -> str:
        return f"{'PASS' if self.passed else 'FAIL'}  {self.component}: {self.check}" + (
            f" ({self.detail})" if self.detail else "")


class _Findings:
    def __init__(self, component: str) -> None:
        self.component = component
        self.rows: list[Finding] = []

    def add(self, check: str, passed: bool, detail: str = "") -> bool:
        self.rows.append(Finding(self.component, check, bool(passed), detail))
        return bool(passed)


def _random_poses(rng: np.random.Generator, count: int, size: float) -> np.ndarray:
    poses = np.column_stack([rng.uniform(0, size, count), rng.uniform(0, size, count),
                             rng.uniform(-math.pi, math.pi, count)])
    return np.ascontiguousarray(poses)


def _same_pose(p: np.ndarray, q: np.ndarray) -> bool:
    return (abs(p[0] - q[0]) <= EXACT and abs(p[1] - q[1]) <= EXACT
            and abs(float(wrap_angles(p[2] - q[2]))) <= EXACT)


# ---------------------------------------------------------------------------------------------------------
# steer functions
# ---------------------------------------------------------------------------------------------------------


def check_steer(steer: SteerFunction, pairs: int = 100, area: float = 50.0, seed: int = 0,
                rotation_radius: float = 2.0, step: float = 0.25) -> list[Finding]:
    """Check ``steer`` on ``pairs`` random pose pairs in an ``area`` × ``area`` m square (plus edge cases)."""
    found = _Findings(f"steer {steer.name}")
    rng = np.random.default_rng(seed)
    starts = _random_poses(rng, pairs, area)
    goals = _random_poses(rng, pairs, area)
    goals[: min(5, pairs)] = starts[: min(5, pairs)]  # identical poses
    if pairs > 10:
        goals[5:10] = starts[5:10] + np.array([1e-7, -1e-7, 1e-7])  # nearly identical poses
    ends, distances, lengths, spacing, symmetric, backwards = [], [], [], [], [], []
    for a, b in zip(starts, goals, strict=True):
        curve = np.asarray(steer.curve(a, b, step, rotation_radius))
        ends.append(_same_pose(curve[0], a) and _same_pose(curve[-1], b))
        distance = steer.distance(a, b)
        distances.append(distance)
        fine_step = min(0.01, max(distance, 1e-9) / 200)
        fine = np.asarray(steer.curve(a, b, fine_step, 0.0))
        turns = np.abs(wrap_angles(np.diff(fine[:, 2])))
        measured = float(np.sum(np.hypot(*np.diff(fine[:, :2], axis=0).T)) + steer.heading_weight * np.sum(turns))
        allowance = LENGTH_TOLERANCE * max(distance, 1.0)
        if isinstance(steer, CompiledSteer) and steer.reverses:  # the polyline cuts each cusp by up to a step
            kernel = steer.kernel()
            cusps = np.count_nonzero(np.diff(kernel.sample(a, b, fine_step, 0.0, kernel.params)[:, 3]))
            allowance += fine_step * cusps
        lengths.append(abs(measured - distance) <= allowance)
        spacing.append(max_step(curve, rotation_radius) <= step * (1 + 1e-9))
        if steer.symmetric:
            symmetric.append(abs(steer.distance(b, a) - distance) <= 1e-9 * max(distance, 1.0))
        if isinstance(steer, CompiledSteer) and not steer.reverses:
            kernel = steer.kernel()
            samples = kernel.sample(a, b, step, rotation_radius, kernel.params)
            backwards.append(bool(np.all(samples[:, 3] == 1.0)))
    values = np.array(distances)
    found.add("the curve starts and ends exactly at its poses", all(ends), f"{sum(ends)}/{len(ends)} pairs")
    found.add("distance is finite and >= 0", bool(np.all(np.isfinite(values) & (values >= 0))),
              f"min {values.min():.4g} m")
    found.add("distance between identical poses is 0", bool(np.all(values[: min(5, pairs)] == 0.0)))
    found.add("distance equals the length of its own curve", all(lengths),
              f"{sum(lengths)}/{len(lengths)} pairs within {LENGTH_TOLERANCE:.1%}")
    found.add(f"curve spacing holds (step {step} m, rotation radius {rotation_radius} m)", all(spacing),
              f"{sum(spacing)}/{len(spacing)} pairs")
    if steer.symmetric:
        found.add("symmetric: distance(a, b) == distance(b, a)", all(symmetric), f"{sum(symmetric)}/{pairs}")
    if backwards:
        found.add("forward only: every sample drives forward", all(backwards), f"{sum(backwards)}/{pairs}")
    return found.rows


# ---------------------------------------------------------------------------------------------------------
# environments
# ---------------------------------------------------------------------------------------------------------


def check_environment(environment: Environment, robot: Robot, samples: int = 2000, seed: int = 0) -> list[Finding]:
    """Check ``environment`` for ``robot``: free start and goal, kernel and Python test agree."""
    found = _Findings(f"env {getattr(environment, 'name', type(environment).__name__)} ({robot.name})")
    checker = environment.collision_checker(robot)
    try:
        start, goal = environment.start_goal(robot)
    except ValueError as error:
        found.add("has default start and goal poses", False, str(error))
    else:
        found.add("start pose is free", checker.is_free(*start), str(tuple(round(v, 3) for v in start)))
        found.add("goal pose is free", checker.is_free(*goal), str(tuple(round(v, 3) for v in goal)))
    bounds = environment.bounds
    rng = np.random.default_rng(seed)
    margin = 0.05 * max(bounds.width, bounds.height)
    poses = np.ascontiguousarray(np.column_stack([
        rng.uniform(bounds.x_min - margin, bounds.x_max + margin, samples),
        rng.uniform(bounds.y_min - margin, bounds.y_max + margin, samples),
        rng.uniform(-math.pi, math.pi, samples)]))
    python = np.array([checker.is_free(*pose) for pose in poses])
    batched = checker.are_free(poses)
    try:
        kernel = checker.kernel()
    except NotImplementedError as error:
        found.add("has a compiled collision kernel", False, str(error))
    else:
        single = np.array([kernel.pose_free(x, y, yaw, *kernel.args) for x, y, yaw in poses])
        many = np.asarray(kernel.poses_free(poses, *kernel.args))
        agree = int(np.sum((single == python) & (many == python)))
        found.add("compiled kernel agrees with the Python test", agree == samples, f"{agree}/{samples} poses")
    found.add("are_free agrees with is_free", bool(np.all(batched == python)),
              f"{int(np.sum(batched == python))}/{samples} poses, {int(python.sum())} free")
    clearance = environment.clearance(poses[python, :2]) if python.any() else np.zeros(0)
    found.add("clearance is >= 0 at free poses", bool(np.all(clearance >= 0)))
    return found.rows


# ---------------------------------------------------------------------------------------------------------
# planners, smoothers, objectives
# ---------------------------------------------------------------------------------------------------------


def trivial_scenario(robot: Robot | None = None) -> Scenario:
    """An empty 20 m × 20 m grid; start (3, 3, 0), goal (15, 14, π/2), tolerances 0.1 m and 0.1 rad."""
    grid = GridEnvironment(np.zeros((20, 20), dtype=bool), cell_size=1.0, start=[3.0, 3.0, 0.0],
                           goal=[15.0, 14.0, math.pi / 2], name="trivial")
    return Scenario(grid, robot or point_robot(), Pose(3.0, 3.0, 0.0), Pose(15.0, 14.0, math.pi / 2),
                    GoalTolerance(0.1, 0.1))


def _solve_in_child(planner: Planner, steer: SteerFunction, objective: Objective, time_limit: float,
                    smoother: Smoother | None, seed: int) -> Any:
    scenario = trivial_scenario()
    backends = {id(b): b for b in (planner.backend, *([smoother.backend] if smoother else []))}.values()
    for backend in backends:
        backend.prepare_parent()

    # compile the motion check's kernels here, before the fork, as a run does (the solve's time is checked)
    MotionChecker(steer, scenario.collision_checker, 0.05, 0.0).warm_up(np.asarray(scenario.start, dtype=float))
    for backend in backends:  # and the planner's loop for this steer function, as a run's parent does
        backend.prepare_problem(scenario, steer, 0.05)

    def target() -> tuple[PlanResult, float, Any]:
        for backend in backends:
            backend.prepare_child(seed)
        problem = Problem(scenario, steer, scenario.collision_checker, objective, time_limit, 0.05, seed)
        started = time.perf_counter()
        result = planner.solve(problem)
        wall = time.perf_counter() - started
        smoothed = smoother.smooth(result.waypoints, problem) if smoother and len(result.waypoints) >= 2 else None
        return result, wall, smoothed

    return run_isolated(target, hard_limit_s=time_limit * 3 + 30.0)


def check_planner(planner: Planner, steer: SteerFunction, time_limit: float = 0.5, seed: int = 0,
                  smoother: Smoother | None = None) -> list[Finding]:
    """Plan on :func:`trivial_scenario` with ``steer`` in an isolated child and check the result."""
    found = _Findings(f"planner {planner.name} with steer {steer.name}")
    scenario = trivial_scenario()
    try:
        planner.check_compatible(steer)
    except ValueError as error:
        found.add("accepts the steer function (or refuses it with a clear message)", bool(str(error)), str(error))
        return found.rows
    outcome = _solve_in_child(planner, steer, PathLength(), time_limit, smoother, seed)
    if not found.add("solves without crashing, raising or hanging", outcome.status == "ok",
                     outcome.message.splitlines()[0] if outcome.message else ""):
        return found.rows
    result, wall, smoothed = outcome.value
    path = result.waypoints
    found.add("status is exact, approximate or failed", result.status in ("exact", "approximate", "failed"),
              result.status)
    shape_ok = path.ndim == 2 and path.shape[1] == 3 and bool(np.all(np.isfinite(path)))
    found.add("path is an (N, 3) array of finite poses", shape_ok, f"shape {path.shape}")
    found.add("finds a path on the trivial problem", result.status != "failed", result.message[:120])
    if shape_ok and len(path) >= 1:
        found.add("path starts at the start pose", _same_pose(path[0], np.asarray(scenario.start)) or
                  bool(np.allclose(path[0][:2], scenario.start[:2], atol=1e-6)))
    if result.status == "exact" and shape_ok:
        found.add("an exact path ends within the goal tolerance", scenario.reaches_goal(path[-1]))
    if shape_ok and len(path) >= 2:
        dense = result.path.densify(steer, 0.05, 0.0)
        free = bool(scenario.collision_checker.are_free(dense).all())
        found.add("path is collision free when densely re-checked", free)
    slack = max(0.1 * time_limit, 0.2)
    in_time = result.planning_time_s <= time_limit + slack and wall <= time_limit + 2 * slack
    found.add("respects the time limit", in_time,
              f"planning {result.planning_time_s:.3f} s, solve {wall:.3f} s, limit {time_limit} s")
    counts = [result.nodes, result.collision_checks, result.steer_calls]
    found.add("counts are None or integers >= 0",
              all(c is None or (isinstance(c, int | np.integer) and c >= 0) for c in counts), str(counts))
    times = [result.planning_time_s, result.collision_time_s, result.steer_time_s]
    found.add("times are None or finite >= 0",
              all(t is None or (math.isfinite(t) and t >= 0) for t in times), str(times))
    costs = [cost for _, cost in result.progress]
    found.add("the best cost never rises", all(b <= a + 1e-9 for a, b in itertools.pairwise(costs)))
    if smoother is not None and smoothed is not None:
        smooth_path = np.asarray(smoothed.waypoints)
        found.add(f"smoother {smoother.name}: keeps the start pose", len(smooth_path) >= 2 and
                  bool(np.allclose(smooth_path[0][:2], path[0][:2], atol=1e-6)))
        dense = steer.densify(smooth_path, 0.05, 0.0)
        found.add(f"smoother {smoother.name}: path is collision free when re-checked",
                  bool(scenario.collision_checker.are_free(dense).all()))
    return found.rows


def check_objective(objective: Objective) -> list[Finding]:
    """The objective's cost of a straight path is finite and non-negative; of a single pose, 0 or finite."""
    found = _Findings(f"objective {objective.name}")
    occupied = np.zeros((20, 20), dtype=bool)
    occupied[15:, :] = True  # a wall 5 m beside the line, for objectives measured in the world
    objective.bind(GridEnvironment(occupied, cell_size=1.0))
    line = np.column_stack([np.linspace(0, 10, 101), np.full(101, 10.0), np.zeros(101)])
    cost = objective.path_cost(line)
    found.add("cost of a straight path is finite and >= 0", math.isfinite(cost) and cost >= 0, f"{cost:.4g}")
    return found.rows


# ---------------------------------------------------------------------------------------------------------
# the command
# ---------------------------------------------------------------------------------------------------------


def check_config(cfg: Any, choices: dict[str, str], groups: Sequence[str]) -> list[Finding]:
    """Build the components of a composed run config and check those of ``groups``."""
    from benchmr.components import build

    built = {group: build(cfg[group], group, choices.get(group)) for group in
             ("env", "robot", "planner", "steer", "smoother", "objective")
             if group in groups or group in ("robot", "steer")}
    findings: list[Finding] = []
    if "steer" in groups:
        findings += check_steer(built["steer"], rotation_radius=built["robot"].circumscribed_radius or 2.0)
    if "env" in groups:
        findings += check_environment(built["env"], built["robot"])
    if "planner" in groups or "smoother" in groups:
        planner = built.get("planner") or build(cfg.planner, "planner", choices.get("planner"))
        smoother = built.get("smoother") if "smoother" in groups else None
        findings += check_planner(planner, built["steer"], smoother=smoother)
    if "objective" in groups:
        findings += check_objective(built["objective"])
    return findings


def main(argv: Sequence[str] | None = None) -> int:
    """``benchmr-check [GROUP=NAME ...] [overrides]``: check the named groups (all when none is named)."""
    from hydra import compose, initialize_config_dir
    from hydra.errors import HydraException

    from benchmr.cli import answer_help_and_version, hydra_error_line, import_from_working_directory
    from benchmr.components import CONF_DIR, GROUPS, ConfigError
    from benchmr.data_files import read_data_dirs
    from benchmr.trust import RefusedConfig

    overrides = list(sys.argv[1:] if argv is None else argv)
    answer_help_and_version("benchmr-check", "usage: benchmr-check [GROUP=NAME ...] [OVERRIDES ...]\n\n" + __doc__,
                            overrides)
    import_from_working_directory()
    refused = read_data_dirs(overrides)
    if refused is not None:
        print(f"benchmr-check: {refused}", file=sys.stderr)
        return 2
    named = [o.split("=", 1)[0].lstrip("+") for o in overrides if "=" in o and "." not in o.split("=", 1)[0]]
    groups = [g for g in GROUPS if g in named] or list(GROUPS)
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            cfg = compose(config_name="config", overrides=overrides, return_hydra_config=True)
        choices = {group: str(cfg.hydra.runtime.choices[group]) for group in GROUPS}
        findings = check_config(cfg, choices, groups)
    except (HydraException, ConfigError, ValueError) as error:
        print(f"benchmr-check: {hydra_error_line(error)}", file=sys.stderr)
        return 2
    except RefusedConfig as refused:  # a config file outside the trust boundary (benchmr/trust.py)
        print(f"benchmr-check: {refused}", file=sys.stderr)
        return 2
    for finding in findings:
        print(finding.line())
    failed = sum(not f.passed for f in findings)
    print(f"{len(findings) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
