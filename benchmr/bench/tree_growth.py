"""``benchmr-bench tree_growth``: how a tree planner's rate holds up as its tree grows: nodes and collision checks
per second of one planner (default ``native_rrt_star``) at time limits 1, 4 and 16 s on one map and seed (default:
car, Reeds-Shepp, random_indoor, seed 1), run exactly as ``benchmr`` runs it."""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path

from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.run import run

SETUP = ("planner=native_rrt_star", "env=random_indoor", "robot=car", "steer=reeds_shepp", "seed=1")
LIMITS = (1.0, 4.0, 16.0)


def bench_tree_growth(overrides: Sequence[str]) -> None:
    cfg, choices = compose_run([*SETUP, *overrides])
    print(f"{choices['planner']} with {choices['steer']}, {choices['robot']} in {choices['env']}, seed {cfg.seed}")
    rates = []
    with tempfile.TemporaryDirectory() as folder:
        for limit in LIMITS:
            with open_dict(cfg):
                cfg.time_limit = limit
            record = run(cfg, choices, Path(folder) / str(limit))
            raw = record["metrics"]["raw"]
            elapsed = raw["planning_time"] or limit
            nodes, checks = raw["nodes"] or 0, raw["collision_checks"] or 0
            rates.append(checks / elapsed)
            steer_calls = raw["steer_calls"] or 0
            print(f"  {limit:>4g} s: {record['status']}, {nodes} nodes ({nodes / elapsed:.3g}/s), {checks} collision "
                  f"checks ({checks / elapsed:.3g}/s, {checks / max(nodes, 1):.0f} per node), "
                  f"{steer_calls / max(nodes, 1):.0f} steer calls per node; time: collision "
                  f"{(raw['collision_time'] or 0.0) / elapsed:.0%}, "
                  f"steering {(raw['steer_time'] or 0.0) / elapsed:.0%}; "
                  f"path length {raw['path_length']:.2f} m")
    print(f"  checks per second at {LIMITS[-1]:g} s / at {LIMITS[0]:g} s: {rates[-1] / rates[0]:.2f}")
