"""``benchmr-bench lattice``: the lattice planners' speed, run exactly as ``benchmr`` runs them.

    benchmr-bench lattice                                   # ARA* on Berlin_0_256 row 718 (point), A* on Boston
    benchmr-bench lattice planner=adstar time_limit=30      # any lattice planner, any limit
    benchmr-bench lattice env.scenario=-1 robot=car --runs 3

For the lattice planner (default ``arastar``, ``unicycle_0.25.mprim``, Berlin_0_256 row 718, point robot, 10 s):
expansions per second of its search (nodes over the planning time after the lattice and heuristic were
prepared, and over the whole planning time), the time to its first solution, and its final path length against
the scenario file's optimal length (8-connected, no corner cutting: a lower bound only for a point robot). Then
``astar``'s planning time on Boston_1_1024 (the same row number, point robot). Printed beside Bench-MR's SBPL
1.3.1 numbers as the issue quotes them (measured on this kind of machine; SBPL is not installed here).
"""

from __future__ import annotations

import re
import statistics
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.run import run

DEFAULTS = ["env=berlin_0_256", "env.scenario=718", "robot=point", "planner=arastar", "time_limit=10"]
#: Bench-MR with SBPL 1.3.1 (the issue's measurement): expansions per second, seconds to a first solution
SBPL_EXPANSIONS_PER_S = (2.5e5, 5.1e5)
SBPL_FIRST_SOLUTION_S = (13.0, 38.0)


def _runs(overrides: Sequence[str], runs: int) -> tuple[list[dict[str, Any]], dict[str, str], Any]:
    cfg, choices = compose_run(list(overrides))
    records = []
    with tempfile.TemporaryDirectory() as folder:
        for seed in range(runs):
            with open_dict(cfg):
                cfg.seed = seed
            records.append(run(cfg, choices, Path(folder) / str(seed)))
    return records, choices, cfg


def bench_lattice(overrides: Sequence[str], runs: int) -> None:
    records, choices, cfg = _runs([*DEFAULTS, *overrides], runs)
    row = cfg.env.get("scenario", "?")
    print(f"{choices['planner']} ({cfg.planner.get('primitives', '?')}), {choices['robot']} on {choices['env']} "
          f"row {row}, time limit {cfg.time_limit} s, {runs} run(s):")
    rates, whole, firsts, lengths = [], [], [], []
    reference = None
    for record in records:
        raw = record["metrics"]["raw"]
        reference = record["scenario"].get("reference_length")
        prepared = re.search(r"prepared in ([0-9.]+) s", record["message"] or "")
        planning, nodes = raw.get("planning_time"), raw.get("nodes")
        if planning and nodes:
            whole.append(nodes / planning)
            if prepared and planning > float(prepared.group(1)):
                rates.append(nodes / (planning - float(prepared.group(1))))
        if record["progress"]:
            firsts.append(record["progress"][0]["time"])
        if raw.get("found"):
            lengths.append(raw["path_length"])
        print(f"  status {record['status']}, collision-free {raw.get('collision_free')}, {nodes} expansions in "
              f"{planning:.3f} s, {record['message'][:240]}")
    low, high = SBPL_EXPANSIONS_PER_S
    if rates:
        print(f"  expansions per second (search):   median {statistics.median(rates):.3g}   "
              f"(Bench-MR's SBPL 1.3.1: {low:.2g}-{high:.2g})")
        print(f"  expansions per second (whole):    median {statistics.median(whole):.3g}   "
              "(lattice, swept cells and heuristic preparation included)")
    first_low, first_high = SBPL_FIRST_SOLUTION_S
    if firsts:
        print(f"  time to first solution:           median {statistics.median(firsts):.3f} s   "
              f"(Bench-MR's SBPL 1.3.1: none within 5 s, {first_low:g}-{first_high:g} s)")
    if lengths:
        ratio = f" = {statistics.median(lengths) / reference:.3f} x the optimal {reference:.2f} m" if reference else ""
        print(f"  final path length:                median {statistics.median(lengths):.2f} m{ratio}")
    grid_records, grid_choices, grid_cfg = _runs(
        ["env=boston_1_1024", f"env.scenario={row}", "robot=point", "planner=astar", "time_limit=30"], runs)
    times = [r["metrics"]["raw"]["planning_time"] for r in grid_records if r["metrics"]["raw"].get("found")]
    lengths = [r["metrics"]["raw"]["path_length"] for r in grid_records if r["metrics"]["raw"].get("found")]
    reference = grid_records[0]["scenario"].get("reference_length")
    print(f"astar, point on {grid_choices['env']} row {grid_cfg.env.scenario}: "
          + (f"planning time median {statistics.median(times) * 1e3:.1f} ms, length {lengths[0]:.3f} m "
             f"(optimal {reference})" if times else "no path"))
