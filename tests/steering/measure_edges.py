"""Measure how faithful a sweep's stored paths are: for every waypoint path with edges, rebuild each edge from its
stored pieces (``steering.rebuild_edges``, independent of benchmr's kernels) and compare with the run's steer
function's curve between the exact poses; and compare the curve obtained by re-steering the rounded waypoints.

Run: ``PYTHONPATH=$PWD:$PWD/tests python tests/steering/measure_edges.py SWEEP_DIR``. Prints one line per steer
function: paths, paths whose rebuilt edges differ from the checked curve by more than 1e-6 m (or rad), paths whose
re-steered rounded waypoints differ by more than 1 mm, and the largest such difference.
"""

from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
from steering.rebuild_edges import Rebuilt, pose_error

from benchmr.components import build
from benchmr.records import RecordError, read_record

FRACTIONS = np.linspace(0.0, 1.0, 41)


def main(folder: Path) -> None:
    counts: dict[str, list[float]] = defaultdict(lambda: [0, 0, 0, 0.0, 0])
    steers: dict[str, object] = {}
    for path in sorted(folder.rglob("record.json")):
        try:
            record = read_record(path)
        except RecordError:
            continue
        component = record["components"]["steer"]
        key = f"{component['name']} {sorted(component['params'].items())}"
        if key not in steers:
            steers[key] = build({"_target_": component["target"], **component["params"]}, "steer",
                                component["name"])
        steer = steers[key]
        for variant in ("raw", "smoothed"):
            entry = record["paths"][variant]
            if entry["kind"] != "waypoints" or not entry["edges"]:
                continue
            row = counts[component["name"]]
            row[0] += 1
            rebuilt_error = re_steered_error = 0.0
            rounded = np.array(entry["waypoints"])
            for i, edge in enumerate(entry["edges"]):
                a, b = np.array(edge["start"]), np.array(edge["end"])
                checked = steer.interpolate(a, b, FRACTIONS)  # type: ignore[attr-defined]
                rebuilt_error = max(rebuilt_error, pose_error(Rebuilt(edge).at_fractions(FRACTIONS), checked))
                re_steered = steer.interpolate(rounded[i], rounded[i + 1], FRACTIONS)  # type: ignore[attr-defined]
                re_steered_error = max(re_steered_error, pose_error(re_steered, checked))
            row[1] += rebuilt_error > 1e-6
            row[2] += re_steered_error > 1e-3
            row[3] = max(row[3], re_steered_error)
            row[4] += len(entry["edges"])
    print(f"{'steer':<16} {'paths':>6} {'edges':>6} {'rebuilt>1e-6':>13} {'re-steered>1mm':>15} "
          f"{'largest re-steer':>17}")
    for name, (paths, rebuilt, re_steered, largest, edges) in sorted(counts.items()):
        print(f"{name:<16} {paths:>6} {edges:>6} {rebuilt:>13} {re_steered:>15} {largest:>15.3f} m")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
