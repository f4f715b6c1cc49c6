"""``benchmr-bench sweep``: a whole sweep against its ideal, the per-run overhead, the first run and the resume.

    benchmr-bench sweep planner=rrt env=random_indoor robot=car steer=reeds_shepp env.corridor_radius=2,3,4,5 \
        time_limit=0.2 control.runs=50

runs ``benchmr -m OVERRIDES`` into a fresh temporary sweep folder (report stage off, so the sweep is measured
alone), then the same command again (the resume of the finished sweep), and prints from the records:

- the sweep's wall time against the ideal: the runs' planning times summed, over the workers, for the whole
  command and for the sweeper's own part (from its start, after Python and Hydra started, as it prints it);
- the median per-run overhead, ``provenance.wall_time − planning_time`` (everything a run costs beyond planning),
  and the largest ones (each worker's first run starts numba and loads the compiled kernels);
- the time from the command to the first run's start, and from the last run's end to the command's.
"""

from __future__ import annotations

import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

COMMAND = [sys.executable, "-c", "from benchmr.app import main; main()"]


def _timed(arguments: list[str], cwd: Path) -> tuple[float, float, subprocess.CompletedProcess[str]]:
    """(epoch at start, wall seconds, the finished process) of ``benchmr ARGUMENTS``."""
    environment = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    epoch, started = time.time(), time.perf_counter()
    result = subprocess.run([*COMMAND, *arguments], capture_output=True, text=True, cwd=cwd, env=environment,
                            check=False)
    return epoch, time.perf_counter() - started, result


def bench_sweep(overrides: list[str], workers: int | None) -> None:
    workers = workers or os.cpu_count() or 1
    with tempfile.TemporaryDirectory(prefix="benchmr-bench-sweep-") as folder:
        cwd = Path(folder)
        arguments = ["-m", *overrides, "hydra.sweep.dir=sweep", f"hydra.launcher.n_jobs={workers}",
                     "hydra.sweeper.report=false", "control.quiet=true"]
        epoch, wall, result = _timed(arguments, cwd)
        if result.returncode != 0:
            print(result.stdout[-2000:], result.stderr[-2000:], sep="\n")
            raise SystemExit(f"benchmr-bench sweep: the sweep exited with {result.returncode}")
        records = [json.loads(p.read_text()) for p in (cwd / "sweep").rglob("record.json")]
        _, resume, again = _timed(arguments, cwd)
    planning = [r["metrics"]["raw"]["planning_time"] or 0.0 for r in records]
    overhead = [r["provenance"]["wall_time"] - (r["metrics"]["raw"]["planning_time"] or 0.0) for r in records]
    starts = [datetime.fromisoformat(r["provenance"]["start_time"]).timestamp() for r in records]
    ideal = sum(planning) / workers
    print(f"sweep of {len(records)} runs on {workers} workers: {wall:.2f} s for the command "
          f"(planning {sum(planning):.2f} s in total: ideal {ideal:.2f} s, {ideal / wall:.0%} of ideal)")
    sweeper = re.search(r"sweep finished in ([0-9.]+) s", result.stdout)
    if sweeper:
        own = float(sweeper.group(1))
        print(f"the sweeper's own time (from its start): {own:.1f} s, {ideal / own:.0%} of ideal")
    print(f"per-run overhead (wall_time - planning_time): median {statistics.median(overhead) * 1e3:.1f} ms, "
          f"mean {statistics.fmean(overhead) * 1e3:.1f} ms")
    slowest = sorted(overhead)[-workers:]
    print(f"largest per-run overheads (each worker's first run): {', '.join(f'{o:.2f}' for o in slowest)} s")
    ends = [start + r["provenance"]["wall_time"] for start, r in zip(starts, records, strict=True)]
    print(f"first run started {min(starts) - epoch:.2f} s after the command; the command ended "
          f"{epoch + wall - max(ends):.2f} s after the last run")
    print(f"resume of the finished sweep: {resume:.2f} s (exit {again.returncode})")
