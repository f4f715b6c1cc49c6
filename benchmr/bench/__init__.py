"""``benchmr-bench``: measurements that the README and the issues quote, each printed with its setup.

    benchmr-bench collision env=random_indoor robot=car        # validity checks per second
    benchmr-bench rrt env=random_indoor robot=car steer=reeds_shepp --runs 30
    benchmr-bench steer --count 100000                           # steer calls per second, against OMPL's
    benchmr-bench rrt_star_checks --runs 5                       # RRT*'s collision checks in 2 s, OMPL and native
    benchmr-bench isolation                                      # per-run cost of the forked child
    benchmr-bench lattice --runs 1                               # ARA* on Berlin, A* on Boston (lattice.py)
    benchmr-bench load env=boston_1_1024                         # environment load and distance field
    benchmr-bench propagation env=random_indoor robot=car        # forward-propagation steps per second per model
    benchmr-bench sweep planner=rrt control.runs=50 ...          # a sweep against its ideal, overhead, resume
    benchmr-bench tree_growth                                    # native_rrt_star's rates at 1, 4 and 16 s

Every command composes benchmr's config with the given overrides (the same names as ``benchmr``), so any
environment and robot can be measured. Numbers are wall-clock on this machine; the CPU model is printed.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence

from benchmr.bench.collision import bench_collision
from benchmr.bench.isolation import bench_isolation
from benchmr.bench.lattice import bench_lattice
from benchmr.bench.load import bench_load
from benchmr.bench.propagation import bench_propagation
from benchmr.bench.rrt import bench_rrt
from benchmr.bench.rrt_star_checks import bench_rrt_star_checks
from benchmr.bench.steer import bench_steer
from benchmr.bench.sweep import bench_sweep
from benchmr.bench.tree_growth import bench_tree_growth
from benchmr.records import machine_provenance

#: the measurements by name: each takes the parsed arguments (``overrides``, ``count``, ``runs``); a new one is a
#: module of this package with its function, listed here
BENCHES: dict[str, Callable[[argparse.Namespace], None]] = {
    "collision": lambda a: bench_collision(a.overrides, a.count),
    "rrt": lambda a: bench_rrt(a.overrides, a.runs),
    "steer": lambda a: bench_steer(a.count),
    "rrt_star_checks": lambda a: bench_rrt_star_checks(a.overrides, a.runs),
    "isolation": lambda a: bench_isolation(a.runs * 10),
    "lattice": lambda a: bench_lattice(a.overrides, a.runs),
    "load": lambda a: bench_load(a.overrides),
    "propagation": lambda a: bench_propagation(a.overrides, a.count),
    "sweep": lambda a: bench_sweep(a.overrides, a.workers),
    "tree_growth": lambda a: bench_tree_growth(a.overrides),
}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="benchmr-bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=sorted(BENCHES))
    parser.add_argument("overrides", nargs="*", help="config overrides, as for benchmr")
    parser.add_argument("--count", type=int, default=200_000, help="poses for 'collision'")
    parser.add_argument("--runs", type=int, default=30, help="seeds for 'rrt', attempts for 'isolation'")
    parser.add_argument("--workers", type=int, default=None, help="workers for 'sweep' (default: one per core)")
    arguments = parser.parse_args(argv)
    machine = machine_provenance()
    print(f"# {machine['cpu_model']}, host {machine['host']}, Python {machine['python_version']}, "
          f"OMPL {machine['ompl_version']}, benchmr {machine['benchmr_version']}")
    BENCHES[arguments.what](arguments)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
