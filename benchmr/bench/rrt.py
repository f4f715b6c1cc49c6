"""``benchmr-bench rrt``: time to the first solution over seeds, run exactly as ``benchmr`` runs it, of several
planners side by side in one run (``planner=rrt,native_rrt``, the default): on each seed the planners run one after
the other on the same map, so that the machine's load falls on all of them alike. Prints the planners' wall-clock
planning time and the CPU time of the planner's ``solve`` in the run's child (with its set-up: an upper bound of the
planning's CPU time; on a loaded machine the wall time also holds the time the child waited for a core)."""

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
DEFAULT_PLANNERS = ("rrt", "native_rrt")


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


def bench_rrt(overrides: Sequence[str], runs: int) -> None:
    named = [o.split("=", 1)[1] for o in overrides if o.startswith("planner=")]
    planners = named[-1].split(",") if named else list(DEFAULT_PLANNERS)
    rest = [o for o in overrides if not o.startswith("planner=")]
    setups = {p: compose_run([f"planner={p}", "objective.stop_at_first_solution=true", *rest]) for p in planners}
    for planner, (cfg, _) in setups.items():
        kind = type(build(cfg.planner, "planner", planner))
        if not getattr(kind.solve, "_cpu_timed", False):
            kind.solve = _timing_cpu(kind.solve)  # type: ignore[method-assign]
            kind.solve._cpu_timed = True  # type: ignore[attr-defined]
    times: dict[str, list[float]] = {p: [] for p in planners}
    cpu: dict[str, list[float]] = {p: [] for p in planners}
    lengths: dict[str, list[float]] = {p: [] for p in planners}
    statuses: dict[str, list[str]] = {p: [] for p in planners}
    isolation: dict[str, list[float]] = {p: [] for p in planners}
    with tempfile.TemporaryDirectory() as folder:
        for seed in range(runs):
            for planner, (cfg, choices) in setups.items():
                with open_dict(cfg):
                    cfg.seed = seed
                _cpu_file[:] = [Path(folder) / f"cpu_{planner}_{seed}"]
                record = run(cfg, choices, Path(folder) / f"{planner}_{seed}")
                if _cpu_file[0].exists():
                    cpu[planner].append(float(_cpu_file[0].read_text()))
                statuses[planner].append(record["status"])
                if record["status"] == "solved":
                    times[planner].append(record["metrics"]["raw"]["planning_time"])
                    lengths[planner].append(record["metrics"]["raw"]["path_length"])
                if record["provenance"]["isolation_time"] is not None:
                    isolation[planner].append(record["provenance"]["isolation_time"])
    cfg, choices = next(iter(setups.values()))
    print(f"{', '.join(planners)} with {choices['steer']}, {choices['robot']} in {choices['env']}, {runs} seeds "
          f"(a new environment per seed, the planners one after the other on each), time limit {cfg.time_limit} s")
    for planner in planners:
        solved = len(times[planner])
        line = f"  {planner:<12} {solved}/{runs} solved"
        if times[planner]:
            line += (f"; time to first solution: median {statistics.median(times[planner]) * 1e3:.1f} ms, "
                     f"mean {statistics.mean(times[planner]) * 1e3:.1f} ms, max {max(times[planner]) * 1e3:.1f} ms"
                     f"; path length median {statistics.median(lengths[planner]):.2f} m")
        if cpu[planner]:
            line += f"; CPU of solve: median {statistics.median(cpu[planner]) * 1e3:.1f} ms"
        if isolation[planner]:
            line += f"; isolation overhead median {statistics.median(isolation[planner]) * 1e3:.1f} ms"
        print(line)
    for label, values in (("time to first solution (wall)", times), ("CPU of solve", cpu)):
        medians = {p: statistics.median(t) for p, t in values.items() if t}
        if len(medians) == 2:
            (a, ta), (b, tb) = medians.items()
            print(f"  median {label}, {a} / {b}: {ta / tb:.2f}")
