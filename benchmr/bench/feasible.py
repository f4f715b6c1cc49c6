"""``benchmr-bench feasible``: the feasible tree planners' time to their first solution, side by side on the same
maps and seeds: benchmr's ``native_rrt``, ``est``, ``sbl`` and ``stride`` (Bench-MR's Fig. 7 and 8 planners).

Each seed composes the run's scenario as ``benchmr`` does (a new environment per seed) and solves it with every
planner in this process (compiled loops warmed first): wall time (``time.perf_counter``) and CPU time
(``time.process_time``) around ``solve``, counted only when the path reaches the goal and re-checks free at the
environment's dense check step (as a record's ``collision_free``).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.components import build
from benchmr.core.problem import Problem
from benchmr.run import compose_scenario
from benchmr.scenario import Scenario
from benchmr.steering.base import SteerFunction

PLANNERS = ("native_rrt", "est", "sbl", "stride")


def _problem(scenario: Scenario, steer: SteerFunction, objective: tuple[Any, str], time_limit: float, step: float,
             seed: int) -> Problem:
    """A fresh problem (a new objective, counters at zero) of one seed's scenario."""
    return Problem(scenario, steer, scenario.collision_checker, build(objective[0], "objective", objective[1]),
                   time_limit, step, seed)


def bench_feasible(overrides: Sequence[str], runs: int, planners: Sequence[str] = PLANNERS) -> None:
    walls: dict[str, list[float]] = {name: [] for name in planners}
    cpus: dict[str, list[float]] = {name: [] for name in planners}
    composed = {name: compose_run([f"planner={name}", *overrides]) for name in planners}
    cfg, choices = composed[planners[0]]
    warmed: set[str] = set()
    for seed in range(runs):
        with open_dict(cfg):
            cfg.seed = seed
        scenario = compose_scenario(cfg, choices)  # the same map for every planner
        steer = build(cfg.steer, "steer", choices["steer"])
        step = float(cfg.get("motion_check_step") or scenario.environment.motion_check_step)
        for name in planners:
            planner_cfg = composed[name][0]
            planner = build(planner_cfg.planner, "planner", name)
            objective = planner_cfg.objective, choices["objective"]
            if name not in warmed:  # compile (or load) the loop for these kernels before measuring
                planner.solve(_problem(scenario, steer, objective, float(cfg.time_limit), step, seed))
                warmed.add(name)
            task = _problem(scenario, steer, objective, float(cfg.time_limit), step, seed)
            wall, cpu = time.perf_counter(), time.process_time()
            result = planner.solve(task)
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            if result.status != "exact" or not scenario.reaches_goal(result.waypoints[-1]):
                continue
            dense = steer.densify(result.waypoints, scenario.environment.dense_check_step, task.rotation_radius)
            if np.all(scenario.collision_checker.are_free(dense)):
                walls[name].append(wall)
                cpus[name].append(cpu)
    print(f"{', '.join(planners)} + {choices['steer']}, {choices['robot']} in {choices['env']}, {runs} seeds (a new "
          f"environment per seed, the same for every planner), time limit {cfg.time_limit} s")
    for name in planners:
        if walls[name]:
            print(f"  {name:>10}: {len(walls[name])}/{runs} solved collision-free; time to first solution: wall "
                  f"median {statistics.median(walls[name]) * 1e3:.1f} ms (max {max(walls[name]) * 1e3:.1f}), CPU "
                  f"median {statistics.median(cpus[name]) * 1e3:.1f} ms (max {max(cpus[name]) * 1e3:.1f})")
        else:
            print(f"  {name:>10}: 0/{runs} solved")
