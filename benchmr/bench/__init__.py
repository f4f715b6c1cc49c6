"""``benchmr-bench``: measurements that the README and the issues quote, each printed with its setup.

    benchmr-bench collision env=random_indoor robot=car        # validity checks per second
    benchmr-bench rrt env=random_indoor robot=car steer=reeds_shepp --runs 30
    benchmr-bench feasible env=random_indoor robot=car steer=reeds_shepp --runs 20  # native_rrt, est, sbl, stride
    benchmr-bench steer --count 100000                           # steer calls per second, against OMPL's
    benchmr-bench rrt_star_checks --runs 5                       # RRT*'s collision checks in 2 s, OMPL and native
    benchmr-bench isolation                                      # per-run cost of the forked child
    benchmr-bench lattice --runs 1                               # ARA* on Berlin, A* on Boston (lattice.py)
    benchmr-bench load env=boston_1_1024                         # environment load and distance field
    benchmr-bench propagation env=random_indoor robot=car        # forward-propagation steps per second per model
    benchmr-bench sweep planner=rrt control.runs=50 ...          # a sweep against its ideal, overhead, resume
    benchmr-bench verdict --count 2100                           # collision_free against an exact swept area
    benchmr-bench report outputs/sweeps/quickstart --runs 3      # benchmr-report's time, and where it goes
    benchmr-bench tree_growth                                    # native_rrt_star's rates at 1, 4 and 16 s
    benchmr-bench cforest --runs 20                              # cforest 1 and 2 threads vs RRT*, paired test
    benchmr-bench spars env=random_indoor robot=car steer=reeds_shepp time_limit=5 --runs 10  # vs prm_star
    benchmr-bench tree_sizes                                     # its loop's CPU at 4,000 / 12,000 / 27,000 nodes

Every command composes benchmr's config with the given overrides (the same names as ``benchmr``), so any
environment and robot can be measured. Numbers are wall-clock on this machine; the CPU model is printed.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence

from benchmr.bench.cforest import bench_cforest
from benchmr.bench.collision import bench_collision
from benchmr.bench.feasible import bench_feasible
from benchmr.bench.isolation import bench_isolation
from benchmr.bench.lattice import bench_lattice
from benchmr.bench.load import bench_load
from benchmr.bench.propagation import bench_propagation
from benchmr.bench.report import bench_report
from benchmr.bench.rrt import bench_rrt
from benchmr.bench.rrt_star_checks import bench_rrt_star_checks
from benchmr.bench.spars import bench_spars
from benchmr.bench.steer import bench_steer
from benchmr.bench.sweep import bench_sweep
from benchmr.bench.tree_growth import bench_tree_growth, bench_tree_sizes
from benchmr.bench.verdict import bench_verdict
from benchmr.cli import add_version, import_from_working_directory
from benchmr.records import machine_provenance

RUNS_DEFAULT = 30

#: the measurements by name: each takes the parsed arguments (``overrides``, ``count``, ``runs``); a new one is a
#: module of this package with its function, listed here
BENCHES: dict[str, Callable[[argparse.Namespace], None]] = {
    "collision": lambda a: bench_collision(a.overrides, a.count or 200_000),
    "rrt": lambda a: bench_rrt(a.overrides, a.runs),
    "feasible": lambda a: bench_feasible(a.overrides, a.runs),
    "steer": lambda a: bench_steer(a.count or 200_000),
    "rrt_star_checks": lambda a: bench_rrt_star_checks(a.overrides, a.runs),
    "isolation": lambda a: bench_isolation(a.runs * 10),
    "lattice": lambda a: bench_lattice(a.overrides, a.runs),
    "load": lambda a: bench_load(a.overrides),
    "propagation": lambda a: bench_propagation(a.overrides, a.count or 200_000),
    "sweep": lambda a: bench_sweep(a.overrides, a.workers),
    "verdict": lambda a: bench_verdict(a.overrides, a.count or 2100),
    "report": lambda a: _report(a),
    "tree_growth": lambda a: bench_tree_growth(a.overrides),
    "cforest": lambda a: bench_cforest(a.overrides, a.runs),
    "spars": lambda a: bench_spars(a.overrides, a.runs),
    "tree_sizes": lambda a: bench_tree_sizes(a.overrides),
}


def _report(arguments: argparse.Namespace) -> None:
    if len(arguments.overrides) != 1:
        raise SystemExit("benchmr-bench report: give one sweep folder (benchmr-bench report SWEEP_DIR)")
    bench_report(arguments.overrides[0], arguments.runs if arguments.runs != RUNS_DEFAULT else 3)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="benchmr-bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=sorted(BENCHES))
    parser.add_argument("overrides", nargs="*", help="config overrides, as for benchmr ('report': the sweep folder)")
    parser.add_argument("--count", type=int, default=None,
                        help="poses for 'collision' and 'propagation' (200000), pose pairs for 'steer' (200000), "
                             "paths for 'verdict' (2100)")
    parser.add_argument("--runs", type=int, default=RUNS_DEFAULT,
                        help="seeds for 'rrt', attempts for 'isolation', tries for 'report' (default there: 3)")
    parser.add_argument("--workers", type=int, default=None, help="workers for 'sweep' (default: one per core)")
    add_version(parser)
    arguments = parser.parse_args(argv)
    import_from_working_directory()  # the benches' overrides may name a plug-in of the working directory
    machine = machine_provenance()
    print(f"# {machine['cpu_model']}, host {machine['host']}, Python {machine['python_version']}, "
          f"OMPL {machine['ompl_version']}, benchmr {machine['benchmr_version']}")
    BENCHES[arguments.what](arguments)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
