"""A synthetic but schema-valid sweep for the report tests (importable as ``report.report_records``).

The sweep: planners rrt and rrt_star, steer dubins, smoother shortcut, env random_outdoor with
env.obstacle_ratio in {0.1, 0.2}, seeds 1-3 (12 runs), plus one invalid_scenario run. Outcomes and metric values
are simple functions of (planner, ratio, seed), so that the tests can state the expected tables by hand:

* rrt: path_length 60 + seed, planning_time 0.01 * seed, steer time measured; fails (no path) at ratio 0.2,
  seed 3; cusps seed % 2.
* rrt_star: path_length 50 + seed, planning_time 1.0 (its time limit), steer time not measured, anytime progress;
  approximate (not exact) at ratio 0.2, seed 2; cusps 0.
* ratio 0.1, seed 1, rrt: the raw path is exact but in collision (status colliding: not a success).
* smoothed path: length raw - 5, always collision free and as exact as the raw one.
* reference_length 45 m everywhere.
* scenario difficulty: ratio 1 + obstacle ratio + 0.05 seed, clearance 2 - obstacle ratio - 0.1 seed m, turns
  = seed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from benchmr.records import METRIC_BLOCK, SCHEMA_VERSION, empty_metrics, path_record, validate_record, write_record

PLANNERS = ("rrt", "rrt_star")
RATIOS = (0.1, 0.2)
SEEDS = (1, 2, 3)
REFERENCE = 45.0
START = [2.5, 2.5, 0.0]
GOAL = [45.5, 45.5, 0.0]
FOOTPRINT = [[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]]


def outcome(planner: str, ratio: float, seed: int) -> dict[str, bool]:
    """found / exact / collision_free of the raw path of one synthetic run."""
    found = not (planner == "rrt" and ratio == 0.2 and seed == 3)
    exact = found and not (planner == "rrt_star" and ratio == 0.2 and seed == 2)
    free = found and not (planner == "rrt" and ratio == 0.1 and seed == 1)
    return {"found": found, "exact": exact, "collision_free": free}


def _trajectory(bulge: float, states: int = 12) -> list[list[float]]:
    """A path from START to GOAL bowed ``bulge`` metres to the side at its middle."""
    rows = []
    for i in range(states):
        t = i / (states - 1)
        side = bulge * (1 - (2 * t - 1) ** 2) / 2**0.5
        x = START[0] + t * (GOAL[0] - START[0]) + side
        y = START[1] + t * (GOAL[1] - START[1]) - side
        rows.append([round(x, 6), round(y, 6), 0.785398])
    return rows


def _block(planner: str, ratio: float, seed: int, smoothed: bool) -> dict[str, Any]:
    flags = outcome(planner, ratio, seed)
    planning_time = 0.01 * seed if planner == "rrt" else 1.0
    block = empty_metrics(found=flags["found"])
    if flags["found"]:
        length = (60.0 if planner == "rrt" else 50.0) + seed - (5.0 if smoothed else 0.0)
        block.update(
            exact=flags["exact"],
            collision_free=True if smoothed else flags["collision_free"],
            path_length=length,
            max_curvature=0.1 * seed,
            normalized_curvature=ratio * seed,
            aol=0.01 * seed,
            cusps=(seed % 2) if planner == "rrt" else 0,
            mean_clearance=2.0 + ratio,
            min_clearance=0.5,
            max_clearance=5.0,
        )
    measured = planner == "rrt" and not smoothed
    block.update(
        planning_time=planning_time,
        smoothing_time=0.005 if smoothed else None,
        nodes=100 * seed,
        collision_checks=1000 * seed,
        collision_time=0.3 * planning_time,
        steer_calls=50 * seed if measured else None,
        steer_time=0.1 * planning_time if measured else None,
    )
    assert set(block) == set(METRIC_BLOCK)
    return block


def _status(flags: dict[str, bool]) -> str:
    """The status benchmr gives these outcomes (benchmr.run._status)."""
    if not flags["found"]:
        return "failed"
    if not flags["exact"]:
        return "approximate"
    return "solved" if flags["collision_free"] else "colliding"


def make_record(planner: str, ratio: float, seed: int, status: str | None = None) -> dict[str, Any]:
    """One schema-valid synthetic record (see the module docstring)."""
    flags = outcome(planner, ratio, seed)
    env_params = {
        "width": 48,
        "height": 48,
        "cell_size": 1.0,
        "obstacle_ratio": ratio,
        "border": True,
        "seed": seed,
        "start": START,
        "goal": GOAL,
    }
    config = {
        "env": {"_target_": "benchmr.environments.random_outdoor.RandomOutdoorGrid", **env_params},
        "robot": {"_target_": "benchmr.robots.polygon_robot", "name": "box", "footprint": FOOTPRINT},
        "planner": {"_target_": f"benchmr.planners.ompl_planners.{planner}", "range": 0.0},
        "steer": {"_target_": "benchmr.steering.ompl_spaces.dubins", "turning_radius": 4.0},
        "smoother": {"_target_": "benchmr.smoothers.ompl.shortcut"},
        "objective": {"_target_": "benchmr.objectives.path_length"},
        "seed": seed,
        "time_limit": 1.0,
        "goal_tolerance": {"position": 0.1, "heading": 0.1},
    }
    components = {
        group: {
            "name": name,
            "target": config[group]["_target_"],
            "params": {k: v for k, v in config[group].items() if k != "_target_"},
        }
        for group, name in (
            ("env", "random_outdoor"),
            ("robot", "box"),
            ("planner", planner),
            ("steer", "dubins"),
            ("smoother", "shortcut"),
            ("objective", "path_length"),
        )
    }
    invalid = status == "invalid_scenario"
    raw = empty_metrics() if invalid else _block(planner, ratio, seed, smoothed=False)
    smoothed = _block(planner, ratio, seed, smoothed=True) if flags["found"] and not invalid else None
    progress = (
        [
            {"time": 0.1, "best_cost": 70.0 + seed},
            {"time": 0.5, "best_cost": 55.0 + seed},
            {"time": 0.9, "best_cost": 50.0 + seed},
        ]
        if planner == "rrt_star" and flags["found"]
        else []
    )
    path = _trajectory((1.0 + seed) * (1 if planner == "rrt" else -1)) if flags["found"] and not invalid else []
    record = {
        "schema_version": SCHEMA_VERSION,
        "run_id": f"{planner}-{ratio}-{seed}-{status or 'run'}",
        "status": status or _status(flags),
        "message": "",
        "seed": seed,
        "time_limit": 1.0,
        "components": components,
        "scenario": {
            "start": START,
            "goal": GOAL,
            "goal_tolerance": {"position": 0.1, "heading": 0.1},
            "environment": {"kind": "grid", "name": "random_outdoor", "width_m": 48.0, "height_m": 48.0},
            "robot": {"name": "box", "footprint": FOOTPRINT, "turning_radius": 4.0},
            "reference_length": REFERENCE,
            "motion_check_step": 0.5,
            "dense_check_step": 0.1,
            # the difficulty of the scenario (benchmr.scenario_set): harder with the obstacle ratio and the seed
            "id": f"{int(ratio * 10):02d}{seed:014x}",
            "split": "choose",
            "difficulty": {"ratio": 1.0 + ratio + 0.05 * seed, "clearance": 2.0 - ratio - 0.1 * seed,
                           "turns": seed, "route_length": 45.0, "straight_line": 40.0},
        },
        "metrics": {"raw": raw, "smoothed": smoothed},
        "planner_parameters": {"range": 1.0},
        "progress": [] if invalid else progress,
        "paths": {
            "raw": path_record("waypoints" if path else None, path[::4], path),
            "smoothed": path_record("waypoints", path[::4], path) if smoothed and path else path_record(),
        },
        "provenance": {
            "benchmr_version": "0.1.0",
            "ompl_version": "2.0.1",
            "python_version": "3.12",
            "git_revision": None,
            "host": "testhost",
            "cpu_model": "test cpu",
            "start_time": "2026-01-01T00:00:00+00:00",
            "wall_time": 1.5,
            "isolation_time": 0.01,
        },
        "config": config,
    }
    validate_record(record)
    return record


def write_sweep(root: Path) -> Path:
    """Write the synthetic sweep (job folders with seed=<s> subfolders) below ``root``; return ``root``."""
    for planner in PLANNERS:
        for ratio in RATIOS:
            job = root / f"env.obstacle_ratio={ratio},planner={planner}"
            for seed in SEEDS:
                write_record(make_record(planner, ratio, seed), job / f"seed={seed}")
    write_record(
        make_record("rrt", 0.2, 4, status="invalid_scenario"), root / "env.obstacle_ratio=0.2,planner=rrt" / "seed=4"
    )
    return root
