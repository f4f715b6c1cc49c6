"""``benchmr-bench collision``: validity checks per second (single poses from Python, vectorised, the compiled
kernel) and the planning core's motion check."""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
from omegaconf import DictConfig

from benchmr.bench.common import compose_run, random_poses, rate
from benchmr.components import build
from benchmr.core.motion import MotionChecker
from benchmr.run import compose_scenario
from benchmr.scenario import Scenario


def bench_collision(overrides: Sequence[str], count: int) -> None:
    cfg, choices = compose_run(overrides)
    scenario = compose_scenario(cfg, choices)
    checker = scenario.collision_checker
    poses = random_poses(scenario, count)
    checker.are_free(poses[:10])
    for x, y, yaw in poses[:10]:
        checker.is_free(x, y, yaw)
    rows = [(float(x), float(y), float(yaw)) for x, y, yaw in poses]
    is_free = checker.is_free
    single = rate(lambda: [is_free(x, y, yaw) for x, y, yaw in rows], count)
    vectorised = rate(lambda: checker.are_free(poses), count)
    free_share = float(np.mean(checker.are_free(poses)))
    print(f"collision checks, {choices['robot']} in {choices['env']} "
          f"({scenario.environment.describe().get('name', '')}), {count} random poses, {free_share:.0%} free")
    print(f"  single-pose calls from Python (what a planner callback pays): {single / 1e6:.2f} M/s "
          f"({1e6 / single:.2f} us per check)")
    print(f"  vectorised are_free:                                          {vectorised / 1e6:.2f} M/s")
    kernel = checker.kernel()
    compiled = rate(lambda: kernel.poses_free(poses, *kernel.args), count)
    print(f"  compiled kernel (what native planners and the motion check pay): {compiled / 1e6:.2f} M/s")
    bench_motion(scenario, cfg, choices, count)


def bench_motion(scenario: Scenario, cfg: DictConfig, choices: dict[str, str], count: int) -> None:
    """The planning core's motion check as OMPL's bridge calls it: random motions of up to 3 m from free poses."""
    steer = build(cfg.steer, "steer", choices["steer"])
    step = float(cfg.motion_check_step or scenario.environment.motion_check_step)
    motion = MotionChecker(steer, scenario.collision_checker, step, scenario.robot.circumscribed_radius,
                           scenario.environment.dense_check_step)  # the planners' margin
    poses = random_poses(scenario, count, seed=1)
    starts = poses[scenario.collision_checker.are_free(poses)][: max(1, count // 50)]
    generator = np.random.default_rng(2)
    goals = starts + np.column_stack([generator.uniform(-2.0, 2.0, (len(starts), 2)),
                                      generator.uniform(-1.0, 1.0, len(starts))])
    pairs = [(np.ascontiguousarray(a), np.ascontiguousarray(b)) for a, b in zip(starts, goals, strict=True)]
    motion.warm_up(pairs[0][0])
    started = time.perf_counter()
    free = sum(motion.is_free(a, b) for a, b in pairs)
    elapsed = time.perf_counter() - started
    counters = motion.counters
    print(f"  motion checks ({choices['steer']}, step {step:g} m, rotation-aware): {len(pairs) / elapsed / 1e3:.1f} k "
          f"motions/s, {counters.collision_checks / elapsed / 1e6:.2f} M poses tested/s ({free}/{len(pairs)} free; "
          f"steering {counters.steer_time_s / elapsed:.0%}, collision {counters.collision_time_s / elapsed:.0%} "
          "of the time)")
