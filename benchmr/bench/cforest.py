"""``benchmr-bench cforest``: the final path length of ``cforest`` with 1 and with 2 threads against
``native_rrt_star`` and OMPL's ``rrt_star``, on the same seeds (a new environment per seed, the same for every
planner), each run exactly as ``benchmr`` runs it (a forked child, a record each), one after the other, with the
report's paired test (:func:`benchmr.report.statistics.compare`: Wilcoxon's signed-rank test over the pairs, Holm's
correction, Cliff's delta); an unsolved or colliding run counts as +inf (censored). Beside each planner: its
threads, and the median CPU time and wall time of its solves (``provenance.resources``), with the load average.
"""

from __future__ import annotations

import itertools
import math
import os
import statistics
import tempfile
from collections.abc import Sequence
from pathlib import Path

import pandas as pd
from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.components import build
from benchmr.report.statistics import compare, holm_adjusted
from benchmr.run import compose_scenario, run

SETUP = ("env=random_indoor", "robot=car", "steer=reeds_shepp", "time_limit=5")
#: label -> the overrides that make it
VARIANTS: dict[str, tuple[str, ...]] = {
    "cforest_1": ("planner=cforest", "planner.num_threads=1"),
    "cforest_2": ("planner=cforest", "planner.num_threads=2"),
    "native_rrt_star": ("planner=native_rrt_star",),
    "rrt_star": ("planner=rrt_star",),
}


def bench_cforest(overrides: Sequence[str], runs: int) -> None:
    print(f"final path length, {' '.join((*SETUP, *overrides))}, seeds 0..{runs - 1}, runs one after the other; "
          f"load average before: {os.getloadavg()[0]:.1f}")
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for label, chosen in VARIANTS.items():
            cfg, choices = compose_run([*SETUP, *chosen, *overrides])
            prepare = getattr(build(cfg.planner, "planner", choices["planner"]).backend, "prepare_problem", None)
            if prepare is not None:  # compile the native loop here, not in the runs' children
                prepare(compose_scenario(cfg, choices), build(cfg.steer, "steer", choices["steer"]),
                        float(cfg.get("motion_check_step") or 0.1))
            for seed in range(runs):
                with open_dict(cfg):
                    cfg.seed = seed
                record = run(cfg, choices, Path(folder) / label / str(seed))
                raw = record["metrics"]["raw"]
                resources = record["provenance"].get("resources") or {}
                solved = record["status"] == "solved"
                rows.append({"planner": label, "scenario_id": "random_indoor", "seed": seed,
                             "path_length": raw["path_length"] if solved else math.inf, "solved": solved,
                             "threads": resources.get("threads"), "cpu_time": resources.get("cpu_time"),
                             "wall_time": resources.get("wall_time"), "load": os.getloadavg()[0]})
    table = pd.DataFrame(rows)
    for label in VARIANTS:
        part = table[table.planner == label]
        lengths = sorted(part.path_length)
        print(f"  {label:<16} {int(part.solved.sum())}/{len(part)} solved; path length median "
              f"{statistics.median(lengths):.2f} m; threads {part.threads.dropna().max()}; solve CPU median "
              f"{part.cpu_time.median():.2f} s over wall {part.wall_time.median():.2f} s "
              f"(CPU/wall {(part.cpu_time / part.wall_time).median():.2f}); load average during "
              f"{part.load.min():.1f}-{part.load.max():.1f}")
    found = holm_adjusted([compare(table, "path_length", a, b) for a, b in itertools.combinations(VARIANTS, 2)])
    print("  paired comparisons of path_length (Wilcoxon signed-rank over the seeds, Holm-adjusted; Cliff's delta "
          "< 0: the first is shorter):")
    for c in found:
        print(f"    {c.a} vs {c.b}: {c.pairs} pairs, medians {c.median_a:.2f} / {c.median_b:.2f} m, {c.test} p = "
              f"{c.p:.3g}, Holm p = {c.p_holm:.3g}, delta {c.delta:+.2f}")
