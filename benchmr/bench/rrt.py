"""``benchmr-bench rrt``: RRT's time to its first solution over seeds, run exactly as ``benchmr`` runs it."""

from __future__ import annotations

import statistics
import tempfile
from collections.abc import Sequence
from pathlib import Path

from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.run import run


def bench_rrt(overrides: Sequence[str], runs: int) -> None:
    cfg, choices = compose_run(["planner=rrt", "objective.stop_at_first_solution=true", *overrides])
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
