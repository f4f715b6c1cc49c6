"""Measure how faithful a sweep's stored paths are: for every waypoint path with edges, rebuild each edge from its
stored pieces (``steering.rebuild_edges``, independent of benchmr's kernels) and compare with the run's steer
function's curve between the exact poses; and compare the curve obtained by re-steering the rounded waypoints.

Run: ``PYTHONPATH=$PWD:$PWD/tests python tests/steering/measure_edges.py SWEEP_DIR``. Prints one line per steer
function: paths, edges, paths whose rebuilt edges differ from the checked curve by more than 1e-6 m (or rad), paths
whose re-steered rounded waypoints differ by more than 1 mm, how many of those (called collision-free) collide when
re-checked densely, and the largest difference.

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
from benchmr.run import compose_scenario
from benchmr.steering.base import SteerFunction

FRACTIONS = np.linspace(0.0, 1.0, 41)


class Tally:
    """One steer function's counts over a sweep's waypoint paths."""

    def __init__(self) -> None:
        self.paths = self.edges = self.rebuilt_differ = self.re_steered_differ = self.re_steered_collide = 0
        self.largest = 0.0

    def row(self, name: str) -> str:
        return (f"{name:<16} {self.paths:>6} {self.edges:>6} {self.rebuilt_differ:>13} {self.re_steered_differ:>15} "
                f"{self.re_steered_collide:>18} {self.largest:>15.3f} m")


def main(folder: Path) -> None:
    tallies: dict[str, Tally] = defaultdict(Tally)
    steers: dict[str, SteerFunction] = {}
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
        scenario = None
        for variant in ("raw", "smoothed"):
            entry = record["paths"][variant]
            if entry["kind"] != "waypoints" or not entry["edges"]:
                continue
            tally = tallies[component["name"]]
            tally.paths += 1
            tally.edges += len(entry["edges"])
            rebuilt_error = re_steered_error = 0.0
            rounded = np.array(entry["waypoints"])
            for i, edge in enumerate(entry["edges"]):
                a, b = np.array(edge["start"]), np.array(edge["end"])
                checked = steer.interpolate(a, b, FRACTIONS)
                rebuilt_error = max(rebuilt_error, pose_error(Rebuilt(edge).at_fractions(FRACTIONS), checked))
                re_steered_error = max(re_steered_error,
                                       pose_error(steer.interpolate(rounded[i], rounded[i + 1], FRACTIONS), checked))
            tally.rebuilt_differ += rebuilt_error > 1e-6
            tally.largest = max(tally.largest, re_steered_error)
            if re_steered_error > 1e-3:
                tally.re_steered_differ += 1
                choices = {group: chosen["name"] for group, chosen in record["components"].items()}
                scenario = scenario or compose_scenario(record["config"], choices)
                dense = steer.densify(rounded, scenario.environment.dense_check_step,
                                      scenario.robot.circumscribed_radius)
                free = bool(np.all(scenario.collision_checker.are_free(dense)))
                tally.re_steered_collide += record["metrics"][variant]["collision_free"] is True and not free
    print(f"{'steer':<16} {'paths':>6} {'edges':>6} {'rebuilt>1e-6':>13} {'re-steered>1mm':>15} "
          f"{'of them colliding':>18} {'largest re-steer':>17}")
    for name, tally in sorted(tallies.items()):
        print(tally.row(name))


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
