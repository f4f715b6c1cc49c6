"""How long ``benchmr-report`` takes as sweeps grow: records synthesised from a real sweep's, then the command timed.

    python -m benchmr.report.scale outputs/sweeps/quickstart --records 200,2000,20000 --repeat 2

Each synthetic record is a copy of a real one with its own run id and seed (so that runs stay distinct and pair up
as in a sweep of more seeds), written below ``--work`` (a temporary folder by default); ``benchmr-report`` then runs
as a user runs it (a fresh process: imports included) on each size, ``--repeat`` times, and the wall times are
printed with the machine's load average before and after, since a timing taken while the machine is busy is not
one to trust.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from benchmr.report.runs_table import record_files


def synthesise(source: Path, target: Path, count: int) -> int:
    """Write ``count`` records below ``target``, copies of the records below ``source`` in turn (copy ``k`` of a
    record: run id hashed from the original's and ``k``, seed + 100000 k, in folder ``copy=<k>/<its path>``)."""
    originals = [(path.relative_to(source), json.loads(path.read_text())) for path in record_files(source)]
    if not originals:
        raise ValueError(f"{source}: no record.json below this folder")
    shutil.rmtree(target, ignore_errors=True)
    for index in range(count):
        copy, which = divmod(index, len(originals))
        relative, record = originals[which]
        record = dict(record)
        record["run_id"] = hashlib.sha256(f"{record['run_id']}:{copy}".encode()).hexdigest()[:16]
        record["seed"] = int(record["seed"]) + 100_000 * copy
        path = target / f"copy={copy}" / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(record, separators=(",", ":")))
    return count


def time_report(sweep: Path) -> float:
    """Wall time (s) of ``benchmr-report SWEEP`` in a fresh process, into a new report folder (every figure drawn:
    none kept from an earlier report)."""
    output = sweep / "report"
    shutil.rmtree(output, ignore_errors=True)
    started = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", "import sys; from benchmr.report import main; sys.exit(main(sys.argv[1:]))", str(sweep),
         "--quiet"],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    return time.perf_counter() - started


def main(argv: Sequence[str] | None = None) -> int:
    """The command line (see the module docstring)."""
    parser = argparse.ArgumentParser(prog="python -m benchmr.report.scale", description=__doc__.splitlines()[0])
    parser.add_argument("source", type=Path, help="a sweep folder whose records are copied")
    parser.add_argument("--records", default="200,2000,20000", help="comma-separated numbers of records")
    parser.add_argument("--repeat", type=int, default=2, help="timings per size")
    parser.add_argument("--work", type=Path, default=None, help="where the synthetic sweeps go (default: a temp dir)")
    arguments = parser.parse_args(argv)
    from benchmr.report.generate import sweep_folder

    source, _ = sweep_folder(arguments.source)  # an experiment's folder: its newest version
    work = arguments.work or Path(tempfile.mkdtemp(prefix="benchmr-scale-"))
    print(f"{'records':>8}  {'report s':>24}  load average before -> after (1 min)")
    for count in (int(text) for text in arguments.records.split(",")):
        folder = work / f"records-{count}"
        synthesise(source, folder, count)
        times = []
        before = os.getloadavg()[0]
        for _ in range(arguments.repeat):
            times.append(time_report(folder))
        after = os.getloadavg()[0]
        print(f"{count:>8}  {', '.join(f'{t:.1f}' for t in times):>24}  {before:.2f} -> {after:.2f}", flush=True)
    if arguments.work is None:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
