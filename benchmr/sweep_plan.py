"""What a sweep costs before it runs (``benchmr -m ... --dry-run``): its jobs, runs and CPU-hours.

The estimate is an upper bound on planning: every run is taken to use its whole time limit (planners that stop
at their first solution end earlier), plus :data:`RUN_OVERHEAD_S` for building, evaluating and recording it. It
leaves out what the line names: numba's first compile of each kernel (:data:`COMPILE_CPU_S`, once per machine)
and the extra threads of a multi-threaded planner.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

#: s a run costs beyond its time limit, at most as measured on a loaded 2-core machine (median 3.5 ms; the dense
#: re-check of long paths and smoothing reach tens of ms)
RUN_OVERHEAD_S = 0.05
#: CPU-s a compiled kernel's first compile takes, as measured on this 2-core machine (cached afterwards)
COMPILE_CPU_S = (60.0, 110.0)
#: CPU-hours above which the dry run suggests a cluster
CLUSTER_CPU_HOURS = 8.0


def cpu_hours(jobs: Sequence[tuple[float, int]]) -> float:
    """CPU-hours of ``jobs``, each (time limit in s, number of runs), at most."""
    return sum(runs * (limit + RUN_OVERHEAD_S) for limit, runs in jobs) / 3600.0


def plan_text(sweep_dir: str, jobs: Sequence[tuple[float, int]], workers: int) -> str:
    """The dry run's report of a sweep into ``sweep_dir`` of ``jobs`` (time limit s, runs) on ``workers``."""
    runs = sum(n for _, n in jobs)
    limits = Counter[float]()
    for limit, n in jobs:
        limits[limit] += n
    spread = ", ".join(f"{limit:g} s: {n}" for limit, n in sorted(limits.items()))
    hours = cpu_hours(jobs)
    wall = hours / max(1, workers)
    text = (f"[benchmr] dry run of {sweep_dir}: {len(jobs)} jobs, {runs} runs (time limit: runs {spread}); at most "
            f"{hours:.2f} CPU-hours of planning (each run's time limit + {RUN_OVERHEAD_S:g} s; not counted: the "
            f"first run of each new compiled planner × steer × collision kernel compiles it, {COMPILE_CPU_S[0]:g}–"
            f"{COMPILE_CPU_S[1]:g} CPU-s once per machine, and a multi-threaded planner's (cforest's) extra threads), "
            f"about {_duration(wall)} on {workers} worker{'s' if workers != 1 else ''}; nothing ran")
    if hours > CLUSTER_CPU_HOURS:
        text += f"\n[benchmr] more than {CLUSTER_CPU_HOURS:g} CPU-hours: consider a cluster (hydra/launcher=slurm)"
    return text


def _duration(hours: float) -> str:
    seconds = hours * 3600.0
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{hours:.1f} h"
