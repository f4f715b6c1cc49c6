"""``benchmr-bench spars``: the sparse roadmap spanners against OMPL's PRM*, side by side in one run (``planner=
spars,spars2,prm_star``, the default), run exactly as ``benchmr`` runs them: on each seed the planners run one after
the other on the same map, so that the machine's load falls on all of them alike. Prints per planner the runs
solved, the roadmap's size (SPARS: sparse and dense nodes and edges; PRM*: its nodes, OMPL's count), the time until
start and goal were connected (SPARS: the roadmap's own clock; OMPL's PRM* does not report it),
the planning time (wall: SPARS stops at ``max_failures`` or the time limit, PRM* at the time limit) and the CPU
time of the planner's solve in the run's child, and the path length."""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from omegaconf import open_dict

from benchmr.bench.common import compose_run
from benchmr.components import build
from benchmr.run import run

#: the planners compared when the overrides name none
DEFAULT_PLANNERS = ("spars", "spars2", "prm_star")
#: where the run's (forked) child writes the CPU time of its planner's solve (s); set before each run
_cpu_file: list[Path] = []


def _timing_cpu(solve: Callable[..., Any]) -> Callable[..., Any]:
    def timed(self: Any, problem: Any) -> Any:
        started = time.process_time()
        result = solve(self, problem)
        if _cpu_file:
            _cpu_file[0].write_text(repr(time.process_time() - started))
        return result
    return timed


def _median(values: list[float], scale: float = 1.0, unit: str = "") -> str:
    return f"{statistics.median(values) * scale:.3g}{unit}" if values else "-"


def bench_spars(overrides: Sequence[str], runs: int) -> None:
    named = [o.split("=", 1)[1] for o in overrides if o.startswith("planner=")]
    planners = named[-1].split(",") if named else list(DEFAULT_PLANNERS)
    rest = [o for o in overrides if not o.startswith("planner=")]
    setups = {p: compose_run([f"planner={p}", *rest]) for p in planners}
    for planner, (cfg, _) in setups.items():
        kind = type(build(cfg.planner, "planner", planner))
        if not getattr(kind.solve, "_spars_cpu_timed", False):
            kind.solve = _timing_cpu(kind.solve)  # type: ignore[method-assign]
            kind.solve._spars_cpu_timed = True  # type: ignore[attr-defined]
    rows: dict[str, dict[str, list[float]]] = {p: {} for p in planners}

    def keep(planner: str, key: str, value: float | None) -> None:
        if value is not None:
            rows[planner].setdefault(key, []).append(float(value))

    with tempfile.TemporaryDirectory() as folder:
        for seed in range(runs):
            for planner, (cfg, choices) in setups.items():
                with open_dict(cfg):
                    cfg.seed = seed
                _cpu_file[:] = [Path(folder) / f"cpu_{planner}_{seed}"]
                record = run(cfg, choices, Path(folder) / f"{planner}_{seed}")
                if _cpu_file[0].exists():
                    keep(planner, "cpu", float(_cpu_file[0].read_text()))
                raw = record["metrics"]["raw"] or {}
                keep(planner, "solved", 1.0 if record["status"] == "solved" else 0.0)
                keep(planner, "planning_time", raw.get("planning_time"))
                roadmap = record["planner_parameters"].get("roadmap")
                if isinstance(roadmap, dict):
                    for key in ("sparse_nodes", "sparse_edges", "dense_nodes", "dense_edges"):
                        keep(planner, key, roadmap[key])
                    keep(planner, "connected", roadmap["connected_after_s"])
                else:
                    keep(planner, "nodes", raw.get("nodes"))
                if record["status"] == "solved":
                    keep(planner, "length", raw.get("path_length"))
    cfg, choices = next(iter(setups.values()))
    print(f"{', '.join(planners)} with {choices['steer']}, {choices['robot']} in {choices['env']}, {runs} seeds "
          f"(a new environment per seed, the planners one after the other on each), time limit {cfg.time_limit} s; "
          f"medians (start-goal connected: the spanners' own clock; OMPL's PRM* does not report it)")
    for planner in planners:
        row = rows[planner]
        size = (f"sparse {_median(row.get('sparse_nodes', []))} nodes / {_median(row.get('sparse_edges', []))} edges"
                + (f", dense {_median(row['dense_nodes'])} nodes / {_median(row['dense_edges'])} edges"
                   if any(row.get("dense_nodes", [])) else "")
                if "sparse_nodes" in row else f"{_median(row.get('nodes', []))} nodes")
        print(f"  {planner:<10} {int(sum(row.get('solved', [])))}/{runs} solved; roadmap {size}; start-goal "
              f"connected after {_median(row.get('connected', []), 1e3, ' ms')}; planning time (wall) "
              f"{_median(row.get('planning_time', []), 1.0, ' s')}, "
              f"CPU of solve {_median(row.get('cpu', []), 1.0, ' s')}"
              f"; path length {_median(row.get('length', []), 1.0, ' m')}")
