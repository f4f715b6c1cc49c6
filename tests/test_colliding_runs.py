"""A planner that drives straight through the walls and claims its path exact: in a sweep its runs are
``colliding``, never successes, in the records, the tables, the statistics, the success figure, the Planner Arena
export and the console summary, and the report says how many collided."""

from __future__ import annotations

import math
import sqlite3
from pathlib import Path

import pandas as pd
import pytest
from conftest import Composer
from omegaconf import OmegaConf, open_dict
from sweep_runs import benchmr, records_below, user_planner

from benchmr.report.figures import success_shares
from benchmr.report.plannerarena import COLLIDING_STATUS, experiments, write_database
from benchmr.report.runs_table import collect, collided, succeeded, variant_view
from benchmr.report.summary_tables import statistic_rows, summary_keys, summary_statistics
from benchmr.run import run

#: three seeds of a 50 x 50 corridor grid with 3-cell corridors: the straight start-goal segment crosses walls
SWEEP = ["-m", "env=random_indoor", "env.corridor_radius=1", "robot=point", "steer=reeds_shepp",
         "planner=straight,rrt", "time_limit=0.5", "control.seeds=[0,1,2]", "hydra.launcher.n_jobs=1",
         "report.figures=[success,summary]"]  # fmt: skip


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    folder = tmp_path_factory.mktemp("colliding")
    user_planner(folder, "straight", "_target_: fakes.StraightThroughWallsPlanner\n")
    result = benchmr(*SWEEP, "hydra.sweep.dir=sweep", cwd=folder)
    assert result.returncode == 0, result.stderr[-3000:]
    return folder / "sweep", result.stdout


def _straight(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["planner"] == "straight"]


def test_the_records_say_colliding(sweep: tuple[Path, str]) -> None:
    records = [r for r in records_below(sweep[0]).values() if r["components"]["planner"]["name"] == "straight"]
    assert len(records) == 3
    for record in records:
        raw = record["metrics"]["raw"]
        assert raw["found"] and raw["exact"] and raw["collision_free"] is False
        assert record["status"] == "colliding" and "collides when re-checked" in record["message"]


def test_tables_and_statistics_count_no_success(sweep: tuple[Path, str]) -> None:
    runs, _ = collect(sweep[0])
    raw = _straight(variant_view(runs, "raw"))
    assert len(raw) == 3 and not succeeded(raw).any() and collided(raw).all()
    stats = _straight(summary_statistics(runs)).iloc[0]
    assert (stats["success"], stats["success_low"], stats["successes"]) == (0.0, 0.0, 0)
    assert (stats["colliding"], stats["colliding_paths"], stats["exact"]) == (100.0, 3, 100.0)
    assert math.isnan(stats["path_length_median"]) and stats["path_length_n"] == 0  # no length pooled
    assert math.isinf(stats["planning_time_median"])  # censored: no run succeeded
    rows = _straight(statistic_rows(runs, summary_keys(runs)))
    assert rows["path_length"].isna().all() and rows["planning_time"].map(math.isinf).all()
    shares = _straight(success_shares(runs)).set_index("measure")["share"]
    assert shares["success (exact, collision-free)"] == 0 and shares["colliding (exact, fails the re-check)"] == 100
    assert shares["exact"] == 100  # the planner's claim stays visible


def test_the_report_says_how_many_collided(sweep: tuple[Path, str]) -> None:
    folder, stdout = sweep
    summary = next(line.split() for line in stdout.splitlines() if line.startswith("straight "))
    assert summary[:7] == ["straight", "3", "0", "100", "100", "0", "3"]  # runs, success, found, exact, free, collided
    index = (folder / "report" / "index.md").read_text()
    assert "colliding 3" in index  # the statuses line
    assert "3 raw path(s) reach the goal but collide when re-checked densely (straight 3)" in index
    table = (folder / "report" / "summary.md").read_text()
    assert "| straight | 3 | 0 [0, 56] | 100 | 100 | 0 | 100 (3) | 0 | – |" in table
    assert "colliding" in (folder / "report" / "index.html").read_text()


def test_planner_arena_does_not_count_them_solved(sweep: tuple[Path, str], tmp_path: Path) -> None:
    runs, progress = collect(sweep[0])
    database = write_database(experiments(runs, progress), tmp_path / "arena.db")
    with sqlite3.connect(database) as connection:
        rows = connection.execute(
            "SELECT runs.solved, runs.approximate_solution, runs.correct_solution, runs.status FROM runs JOIN "
            "plannerConfigs ON runs.plannerid = plannerConfigs.id WHERE plannerConfigs.name LIKE 'straight%'"
        ).fetchall()
        name = connection.execute(
            "SELECT description FROM enums WHERE name = 'status' AND value = ?", (COLLIDING_STATUS,)
        ).fetchone()
    assert rows == [(0, 0, 0, COLLIDING_STATUS)] * 3
    assert name == ("Colliding solution",)


def test_a_smoother_that_makes_a_free_path_collide_is_said_and_kept_apart(compose_run: Composer,
                                                                          tmp_path: Path) -> None:
    cfg, choices = compose_run("env=random_indoor", "env.corridor_radius=1", "robot=point", "steer=reeds_shepp",
                               "planner=rrt", "time_limit=30", "seed=0")
    with open_dict(cfg):
        cfg.smoother = OmegaConf.create({"_target_": "fakes.StraightThroughWallsSmoother"})
    record = run(cfg, choices, tmp_path)
    raw, smoothed = record["metrics"]["raw"], record["metrics"]["smoothed"]
    assert raw["exact"] and raw["collision_free"], record["message"]
    assert record["status"] == "solved"  # the planner's result: its raw path
    assert smoothed["exact"] and smoothed["collision_free"] is False
    assert "smoother: the smoothed path collides when re-checked densely" in record["message"]
