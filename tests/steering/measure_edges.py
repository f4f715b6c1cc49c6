"""Measure how faithful a sweep's stored paths are: for every waypoint path with edges, rebuild each edge from its
stored pieces (``steering.rebuild_edges``, independent of benchmr's kernels) and compare with the run's steer
function's curve between the exact poses; and compare the curve obtained by re-steering the rounded waypoints.

Run: ``PYTHONPATH=$PWD:$PWD/tests python tests/steering/measure_edges.py SWEEP_DIR``. Prints one line per steer
function: paths, paths whose rebuilt edges differ from the checked curve by more than 1e-6 m (or rad), paths whose
re-steered rounded waypoints differ by more than 1 mm, and the largest such difference.

``measure_edges.py --pairs N``: the same rebuild for N random pose pairs per shipped steer function (0.5, 3 and
15 m apart in turn; every 7th with parallel headings, every 11th a whole-metre offset), against its interpolation
and its motion-check sampling; prints the largest pose error of each.
"""

from __future__ import annotations

import math
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
from steering.rebuild_edges import STEP, Rebuilt, pose_error
from steering.test_curve_pieces import PIECEWISE_SAMPLED, STEERS

from benchmr.components import build
from benchmr.core.path import edge_records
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


def pairs(count: int) -> None:
    rng = np.random.default_rng(11)
    print(f"{'steer':<24} {'pairs':>6} {'vs interpolate':>15} {'vs sampled':>12}")
    for name, steer in STEERS.items():
        worst_interpolated = worst_sampled = 0.0
        done = 0
        for i in range(count):
            scale = (0.5, 3.0, 15.0)[i % 3]
            a = np.array([*rng.uniform(-scale, scale, 2), rng.uniform(-math.pi, math.pi)])
            b = np.array([*rng.uniform(-scale, scale, 2), rng.uniform(-math.pi, math.pi)])
            if i % 7 == 0:
                b[2] = a[2]
            if i % 11 == 0:
                b[:2] = a[:2] + np.round(b[:2] - a[:2])
            [edge] = edge_records(steer, np.array([a, b])) or [{"pieces": None}]
            if edge["pieces"] is None or (name == "posq" and a[0] == b[0] and a[1] == b[1]):
                continue  # POSQ does not turn on the spot (its interpolation jumps to b)
            done += 1
            rebuilt = Rebuilt(edge)
            worst_interpolated = max(worst_interpolated, pose_error(rebuilt.at_fractions(FRACTIONS),
                                                                    steer.interpolate(a, b, FRACTIONS)))
            sampled = steer.curve(a, b, STEP)
            expected = rebuilt.sampled_as_checked(name in PIECEWISE_SAMPLED, len(sampled) - 1)
            worst_sampled = max(worst_sampled, pose_error(expected, sampled))
        print(f"{name:<24} {done:>6} {worst_interpolated:>15.2e} {worst_sampled:>12.2e}")


if __name__ == "__main__":
    if sys.argv[1] == "--pairs":
        pairs(int(sys.argv[2]))
    else:
        main(Path(sys.argv[1]))
