"""``benchmr-bench tree_growth``: how a tree planner's rate holds up as its tree grows: nodes and collision checks
per second of one planner (default ``native_rrt_star``) at time limits 1, 4 and 16 s on one map and seed (default:
car, Reeds-Shepp, random_indoor, seed 1), run exactly as ``benchmr`` runs it. Rates per second of wall time and per
second of the CPU time of the planner's ``solve`` in the run's child (on a loaded machine the wall time also holds
the time the child waited for a core)."""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path

from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.bench.rrt import _cpu_file, _timing_cpu
from benchmr.components import build
from benchmr.run import run

SETUP = ("planner=native_rrt_star", "env=random_indoor", "robot=car", "steer=reeds_shepp", "seed=1")
LIMITS = (1.0, 4.0, 16.0)


def bench_tree_growth(overrides: Sequence[str]) -> None:
    cfg, choices = compose_run([*SETUP, *overrides])
    kind = type(build(cfg.planner, "planner", choices["planner"]))
    if not getattr(kind.solve, "_cpu_timed", False):
        kind.solve = _timing_cpu(kind.solve)  # type: ignore[method-assign]
        kind.solve._cpu_timed = True  # type: ignore[attr-defined]
    print(f"{choices['planner']} with {choices['steer']}, {choices['robot']} in {choices['env']}, seed {cfg.seed}")
    rates, cpu_rates = [], []
    with tempfile.TemporaryDirectory() as folder:
        for limit in LIMITS:
            with open_dict(cfg):
                cfg.time_limit = limit
            _cpu_file[:] = [Path(folder) / f"cpu_{limit}"]
            record = run(cfg, choices, Path(folder) / str(limit))
            raw = record["metrics"]["raw"]
            elapsed = raw["planning_time"] or limit
            cpu = float(_cpu_file[0].read_text()) if _cpu_file[0].exists() else None
            nodes, checks = raw["nodes"] or 0, raw["collision_checks"] or 0
            rates.append(checks / elapsed)
            cpu_rates.append(checks / cpu if cpu else float("nan"))
            steer_calls = raw["steer_calls"] or 0
            print(f"  {limit:>4g} s: {record['status']}, {nodes} nodes ({nodes / elapsed:.3g}/s), {checks} collision "
                  f"checks ({checks / elapsed:.3g}/s, {checks / max(nodes, 1):.0f} per node), "
                  f"{steer_calls / max(nodes, 1):.0f} steer calls per node; time: collision "
                  f"{(raw['collision_time'] or 0.0) / elapsed:.0%}, "
                  f"steering {(raw['steer_time'] or 0.0) / elapsed:.0%}; "
                  f"path length {raw['path_length']:.2f} m"
                  + (f"; CPU of solve {cpu:.2f} s: {checks / cpu:.3g} checks per CPU s, "
                     f"{cpu / max(nodes, 1) * 1e6:.0f} µs per node" if cpu else ""))
    print(f"  checks per second at {LIMITS[-1]:g} s / at {LIMITS[0]:g} s: {rates[-1] / rates[0]:.2f} "
          f"(per CPU second: {cpu_rates[-1] / cpu_rates[0]:.2f})")


#: tree sizes of :func:`bench_tree_sizes`: about what native_rrt_star reaches in 1, 4 and 16 s on a quiet machine
SIZES = (4000, 12000, 27000)


def bench_tree_sizes(overrides: Sequence[str]) -> None:
    """``benchmr-bench tree_sizes``: native_rrt_star's compiled loop run in this process until its tree holds 4,000,
    12,000 and 27,000 nodes (a time limit far above), by CPU time: checks per CPU second, CPU per node over each
    step of growth, and the loop's profile counters (the share of neighbour searches, the steer distances they
    computed a node, the share of passing cost changes down rewired subtrees)."""
    import time

    from benchmr.core.problem import Problem
    from benchmr.planners import cycles, rrt_core
    from benchmr.planners.native_rrt import NativeRRT
    from benchmr.run import compose_scenario

    cfg, choices = compose_run([*SETUP, *overrides])
    scenario = compose_scenario(cfg, choices)
    steer = build(cfg.steer, "steer", choices["steer"])
    planner = build(cfg.planner, "planner", choices["planner"])
    assert isinstance(planner, NativeRRT)
    step = float(cfg.get("motion_check_step") or scenario.environment.motion_check_step)
    problem = Problem(scenario, steer, scenario.collision_checker, build(cfg.objective, "objective",
                                                                          choices["objective"]), 1e3, step, cfg.seed)
    call = planner._caller(problem)
    call(0.0, 2)  # compile (or load) first
    rate = cycles.calibrate()
    print(f"{choices['planner']} with {choices['steer']}, {choices['robot']} in {choices['env']}, seed {cfg.seed}, "
          f"motion check step {step} m; CPU time of the compiled loop by tree size")
    previous = None
    for size in SIZES:
        wall, cpu = time.perf_counter(), time.process_time()
        counters = call(1e3, size)[4]
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        nodes, checks = int(counters[rrt_core.NODES]), int(counters[rrt_core.TESTED])
        ticks = wall * rate
        line = (f"  {nodes:>6} nodes: CPU {cpu:.2f} s, {checks / cpu:.3g} checks per CPU s, {checks / nodes:.0f} "
                f"checks a node, {counters[rrt_core.NEAR_MEASURED] / nodes:.0f} neighbour-search steer distances a "
                f"node; neighbour searches {counters[rrt_core.NEAR_TICKS] / ticks:.0%}, subtree cost updates "
                f"{counters[rrt_core.SUBTREE_TICKS] / ticks:.0%} of the wall time; {counters[rrt_core.DUPLICATES]} "
                f"draws on a node")
        if previous is not None:
            grown, spent, checked = nodes - previous[0], cpu - previous[1], checks - previous[2]
            line += f" | growing from {previous[0]}: {spent / grown * 1e6:.0f} µs CPU a node, {checked / spent:.3g} " \
                    "checks per CPU s"
        print(line, flush=True)
        previous = (nodes, cpu, checks)

