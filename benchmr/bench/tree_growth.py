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
