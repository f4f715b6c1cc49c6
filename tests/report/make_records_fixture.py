"""Copy the records of real sweeps into the report's committed fixture, thinning the trajectories.

    python tests/report/make_records_fixture.py SWEEP_DIR [SWEEP_DIR ...]

Each ``record.json`` below a sweep folder is copied to ``tests/data/records/<job>/<seed=s>/record.json`` with its
``paths.<variant>.trajectory`` thinned to at most :data:`TRAJECTORY_STATES` states (the first, every k-th and the
last), so that a record stays a few KB. Everything else, the metrics included (evaluated on the full 500-state
trajectory when the run ran), is kept as recorded; the copy is validated against the schema.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

from benchmr.records import write_record
from benchmr.report.runs_table import record_files

FIXTURE_DIR = Path(__file__).resolve().parents[1] / "data" / "records"
TRAJECTORY_STATES = 25


def thinned(states: list[list[float]], keep: int = TRAJECTORY_STATES) -> list[list[float]]:
    """At most ``keep`` of ``states``: evenly spaced, the first and the last included."""
    if len(states) <= keep:
        return states
    step = (len(states) - 1) / (keep - 1)
    return [states[round(i * step)] for i in range(keep)]


def copy_sweep(sweep_dir: Path, fixture_dir: Path = FIXTURE_DIR) -> list[Path]:
    """Copy (thinned) every record of ``sweep_dir`` into ``fixture_dir``; return the written paths."""
    written = []
    for path in record_files(sweep_dir):
        record = json.loads(path.read_text())
        for variant in ("raw", "smoothed"):
            block = record["paths"][variant]
            block["trajectory"] = thinned(block["trajectory"])
        written.append(write_record(record, fixture_dir / path.parent.relative_to(sweep_dir)))
    return written


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweeps", nargs="+", type=Path)
    for sweep in parser.parse_args(argv).sweeps:
        for path in copy_sweep(sweep):
            print(f"{path} ({path.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
