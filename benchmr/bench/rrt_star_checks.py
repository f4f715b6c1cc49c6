"""``benchmr-bench rrt_star_checks``: collision checks that RRT* makes in its time limit with Reeds-Shepp on the
50 × 50 indoor grid with the car (``motion_check_step=0.36``, Bench-MR's setting of the issue), for OMPL's
``rrt_star`` (through the bridge) and ``native_rrt_star``, run exactly as ``benchmr`` runs them, side by side with
Bench-MR's reference (about 1.0 × 10⁵ in 2 s), with each planner's split of its time.
"""

from __future__ import annotations

import statistics
import tempfile
from collections.abc import Sequence
from pathlib import Path

from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.components import build
from benchmr.run import compose_scenario, run

#: Bench-MR's RRT* with Reeds-Shepp on that map in 2 s (the issue's reference)
REFERENCE_CHECKS = 1.0e5
SETUP = ("env=random_indoor", "robot=car", "steer=reeds_shepp", "motion_check_step=0.36", "time_limit=2")


def bench_rrt_star_checks(overrides: Sequence[str], runs: int) -> None:
    print(f"RRT* collision checks, {' '.join((*SETUP, *overrides))}, seeds 0..{runs - 1}; "
          f"Bench-MR's reference: {REFERENCE_CHECKS:.2g} checks in 2 s")
    for planner in ("rrt_star", "native_rrt_star"):
        cfg, choices = compose_run([*SETUP, f"planner={planner}", *overrides])
        prepare = getattr(build(cfg.planner, "planner", planner).backend, "prepare_problem", None)
        if prepare is not None:  # compile the native loop here, not in the runs' children (see native_rrt)
            prepare(compose_scenario(cfg, choices), build(cfg.steer, "steer", choices["steer"]),
                    float(cfg.motion_check_step))
        checks, shares, statuses = [], [], []
        with tempfile.TemporaryDirectory() as folder:
            for seed in range(runs):
                with open_dict(cfg):
                    cfg.seed = seed
                record = run(cfg, choices, Path(folder) / str(seed))
                statuses.append(record["status"])
                raw = record["metrics"]["raw"]
                if raw["collision_checks"] is None:
                    continue
                checks.append(raw["collision_checks"])
                total = raw["planning_time"] or 1.0
                shares.append(((raw["collision_time"] or 0.0) / total, (raw["steer_time"] or 0.0) / total))
        if not checks:
            print(f"  {planner:<16} no counted run ({', '.join(statuses)})")
            continue
        collision_share = statistics.median(s[0] for s in shares)
        steer_share = statistics.median(s[1] for s in shares)
        print(f"  {planner:<16} collision checks: median {statistics.median(checks):.3g} "
              f"(min {min(checks):.3g}, max {max(checks):.3g}) in {cfg.time_limit} s, "
              f"{statistics.median(checks) / REFERENCE_CHECKS:.2f} x Bench-MR; time: collision {collision_share:.0%}, "
              f"steering {steer_share:.0%}, the rest {1 - collision_share - steer_share:.0%}; "
              f"{statuses.count('solved')}/{len(statuses)} solved")
