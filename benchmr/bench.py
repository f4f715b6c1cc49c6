"""``benchmr-bench``: measurements that the README and the issues quote, each printed with its setup.

    benchmr-bench collision env=random_indoor robot=car        # validity checks per second
    benchmr-bench rrt env=random_indoor robot=car steer=reeds_shepp --runs 30
    benchmr-bench isolation                                      # per-run cost of the forked child
    benchmr-bench load env=boston_1_1024                         # environment load and distance field

Every command composes benchmr's config with the given overrides (the same names as ``benchmr``), so any
environment and robot can be measured. Numbers are wall-clock on this machine; the CPU model is printed.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, open_dict

from benchmr.components import CONF_DIR, GROUPS, build
from benchmr.core.motion import MotionChecker
from benchmr.isolation import run_isolated
from benchmr.records import machine_provenance
from benchmr.run import compose_scenario, run
from benchmr.scenario import Scenario


def _compose(overrides: Sequence[str]) -> tuple[DictConfig, dict[str, str]]:
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=list(overrides), return_hydra_config=True)
    choices = {group: str(cfg.hydra.runtime.choices[group]) for group in GROUPS}
    with open_dict(cfg):
        del cfg["hydra"]
    return cfg, choices


def random_poses(scenario: Scenario, count: int, seed: int = 0) -> np.ndarray:
    """``count`` uniformly random poses inside the environment's bounds."""
    bounds = scenario.environment.bounds
    generator = np.random.default_rng(seed)
    return np.column_stack([generator.uniform(bounds.x_min, bounds.x_max, count),
                            generator.uniform(bounds.y_min, bounds.y_max, count),
                            generator.uniform(-np.pi, np.pi, count)])


def _rate(function: Callable[[], object], calls: int) -> float:
    started = time.perf_counter()
    function()
    return calls / (time.perf_counter() - started)


def bench_collision(overrides: Sequence[str], count: int) -> None:
    cfg, choices = _compose(overrides)
    scenario = compose_scenario(cfg, choices)
    checker = scenario.collision_checker
    poses = random_poses(scenario, count)
    checker.are_free(poses[:10])
    for x, y, yaw in poses[:10]:
        checker.is_free(x, y, yaw)
    rows = [(float(x), float(y), float(yaw)) for x, y, yaw in poses]
    is_free = checker.is_free
    single = _rate(lambda: [is_free(x, y, yaw) for x, y, yaw in rows], count)
    vectorised = _rate(lambda: checker.are_free(poses), count)
    free_share = float(np.mean(checker.are_free(poses)))
    print(f"collision checks, {choices['robot']} in {choices['env']} "
          f"({scenario.environment.describe().get('name', '')}), {count} random poses, {free_share:.0%} free")
    print(f"  single-pose calls from Python (what a planner callback pays): {single / 1e6:.2f} M/s "
          f"({1e6 / single:.2f} us per check)")
    print(f"  vectorised are_free:                                          {vectorised / 1e6:.2f} M/s")
    kernel = checker.kernel()
    compiled = _rate(lambda: kernel.poses_free(poses, *kernel.args), count)
    print(f"  compiled kernel (what native planners and the motion check pay): {compiled / 1e6:.2f} M/s")
    bench_motion(scenario, cfg, choices, count)


def bench_motion(scenario: Scenario, cfg: DictConfig, choices: dict[str, str], count: int) -> None:
    """The planning core's motion check as OMPL's bridge calls it: random motions of up to 3 m from free poses."""
    steer = build(cfg.steer, "steer", choices["steer"])
    step = float(cfg.motion_check_step or scenario.environment.motion_check_step)
    motion = MotionChecker(steer, scenario.collision_checker, step, scenario.robot.circumscribed_radius)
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


def bench_rrt(overrides: Sequence[str], runs: int) -> None:
    cfg, choices = _compose(["planner=rrt", "objective.stop_at_first_solution=true", *overrides])
    times, lengths, statuses, isolation = [], [], [], []
    with tempfile.TemporaryDirectory() as folder:
        for seed in range(runs):
            with open_dict(cfg):
                cfg.seed = seed
            record = run(cfg, choices, Path(folder) / str(seed))
            statuses.append(record["status"])
            if record["status"] == "solved":
                times.append(record["metrics"]["raw"]["planning_time"])
                lengths.append(record["metrics"]["raw"]["path_length"])
            if record["provenance"]["isolation_time"] is not None:
                isolation.append(record["provenance"]["isolation_time"])
    solved = len(times)
    print(f"{choices['planner']}+{choices['steer']}, {choices['robot']} in {choices['env']}, {runs} seeds "
          f"(a new environment per seed), time limit {cfg.time_limit} s: {solved}/{runs} solved")
    if times:
        print(f"  time to first solution: median {statistics.median(times) * 1e3:.1f} ms, "
              f"mean {statistics.mean(times) * 1e3:.1f} ms, max {max(times) * 1e3:.1f} ms")
        print(f"  path length: median {statistics.median(lengths):.2f} m")
    if isolation:
        print(f"  isolation overhead per run: median {statistics.median(isolation) * 1e3:.1f} ms")


def bench_isolation(attempts: int) -> None:
    run_isolated(lambda: None, 10.0)
    started = time.perf_counter()
    for _ in range(attempts):
        run_isolated(lambda: np.zeros((500, 3)), 10.0)
    per_attempt = (time.perf_counter() - started) / attempts
    print(f"forked planning child: {per_attempt * 1e3:.2f} ms per attempt (fork, pipe, result of 500 poses, reap),"
          f" {attempts} attempts")


def bench_load(overrides: Sequence[str]) -> None:
    cfg, choices = _compose(overrides)
    started = time.perf_counter()
    scenario = compose_scenario(cfg, choices)
    loaded = time.perf_counter()
    scenario.environment.clearance(np.array([[scenario.start.x, scenario.start.y]]))
    distance = time.perf_counter()
    print(f"{choices['env']}: load {loaded - started:.3f} s, distance field {distance - loaded:.3f} s, "
          f"total {distance - started:.3f} s")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="benchmr-bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=["collision", "rrt", "isolation", "load"])
    parser.add_argument("overrides", nargs="*", help="config overrides, as for benchmr")
    parser.add_argument("--count", type=int, default=200_000, help="poses for 'collision'")
    parser.add_argument("--runs", type=int, default=30, help="seeds for 'rrt', attempts for 'isolation'")
    arguments = parser.parse_args(argv)
    machine = machine_provenance()
    print(f"# {machine['cpu_model']}, host {machine['host']}, Python {machine['python_version']}, "
          f"OMPL {machine['ompl_version']}, benchmr {machine['benchmr_version']}")
    if arguments.what == "collision":
        bench_collision(arguments.overrides, arguments.count)
    elif arguments.what == "rrt":
        bench_rrt(arguments.overrides, arguments.runs)
    elif arguments.what == "isolation":
        bench_isolation(arguments.runs * 10)
    else:
        bench_load(arguments.overrides)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
