"""The Planner Arena export: the database benchmr writes equals the one OMPL's own reader (the ``ompl`` wheel's
``ompl.tools.readBenchmarkLog``) makes from the OMPL log benchmr writes of the same runs, and the columns carry the
records' values."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from benchmr.report.plannerarena import STATUS_VALUES, experiments, progress_period, write_database, write_log
from benchmr.report.runs_table import collect

FIXTURE = Path(__file__).resolve().parents[1] / "data" / "records"
TABLES = ("experiments", "plannerConfigs", "enums", "runs", "progress")


def _dump(path: Path) -> dict[str, tuple[list[tuple[str, str]], list[tuple[object, ...]]]]:
    """Each table's columns (name, type) and rows, and each view's rows."""
    with sqlite3.connect(path) as connection:
        found = {}
        for table in TABLES:
            columns = [(row[1], row[2]) for row in connection.execute(f"PRAGMA table_info({table})")]
            found[table] = (columns, sorted(connection.execute(f"SELECT * FROM {table}").fetchall(), key=repr))
        for view in ("bestPlannerConfigsPerExperiment", "bestPlannerConfigs"):
            found[view] = ([], connection.execute(f"SELECT * FROM {view}").fetchall())
    return found


@pytest.fixture(scope="module")
def databases(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, pd.DataFrame]:
    tools = pytest.importorskip("ompl.tools", reason="the ompl wheel's benchmark log reader is needed")
    folder = tmp_path_factory.mktemp("arena")
    runs, progress = collect(FIXTURE)
    found = experiments(runs, progress)
    ours = write_database(found, folder / "benchmr.db")
    logs = write_log(found, folder / "logs")
    theirs = folder / "ompl.db"
    tools.readBenchmarkLog(str(theirs), [str(p) for p in logs], False)
    tools.computeViews(str(theirs), False)
    return ours, theirs, runs


def test_the_database_equals_ompls_reading_of_the_log(databases: tuple[Path, Path, pd.DataFrame]) -> None:
    ours, theirs, _ = databases
    mine, reference = _dump(ours), _dump(theirs)
    for name in reference:
        assert mine[name] == reference[name], name


def _check_regular_progress(progress: pd.DataFrame, table: pd.DataFrame, experiments_table: pd.DataFrame) -> None:
    """Each run's progress rows: every multiple of its experiment's period from the first improvement to the first
    at or after the end of planning, the last one the records' final best cost (the records' times are irregular)."""
    recorded = collect(FIXTURE)[1].sort_values("time").groupby("run_id")
    limits = experiments_table.set_index("id")["timelimit"]
    sampled = progress.merge(table[["id", "run_id", "experimentid", "time"]], left_on="runid", right_on="id",
                             suffixes=("", "_planning"))  # fmt: skip
    assert set(sampled["run_id"]) == set(recorded.groups)
    for run_id, rows in sampled.groupby("run_id"):
        period = progress_period(float(limits[rows["experimentid"].iloc[0]]))
        steps = np.round(rows["time"].to_numpy() / period)
        first, end = recorded.get_group(run_id)["time"].min(), rows["time_planning"].iloc[0]
        assert np.allclose(rows["time"], steps * period)
        assert steps.tolist() == list(range(int(np.ceil(first / period - 1e-9)), int(np.ceil(end / period - 1e-9)) + 1))
        assert rows["best_cost"].iloc[-1] == pytest.approx(recorded.get_group(run_id)["best_cost"].iloc[-1])


def test_runs_carry_the_records_values(databases: tuple[Path, Path, pd.DataFrame]) -> None:
    ours, _, runs = databases
    with sqlite3.connect(ours) as connection:
        table = pd.read_sql("SELECT runs.*, plannerConfigs.name AS planner FROM runs JOIN plannerConfigs "
                            "ON runs.plannerid = plannerConfigs.id", connection)  # fmt: skip
        experiments_table = pd.read_sql("SELECT * FROM experiments", connection)
        progress = pd.read_sql("SELECT * FROM progress", connection)
        enums = connection.execute("SELECT value, description FROM enums WHERE name = 'status'").fetchall()
    raw = runs[runs["variant"] == "raw"].set_index("run_id")
    assert len(table) == len(raw) == 10
    # experiments: berlin (one), random_outdoor at the two swept obstacle ratios
    assert sorted(experiments_table["name"]) == [
        "berlin_0_256,robot=point,time_limit=0.5",
        "random_outdoor,env.obstacle_ratio=0.1,robot=point,time_limit=0.2",
        "random_outdoor,env.obstacle_ratio=0.2,robot=point,time_limit=0.2",
    ]
    assert set(experiments_table["runcount"]) == {1, 2}
    assert set(table["planner"]) == {"rrt+dubins+shortcut", "rrt_star+dubins+shortcut", "rrt+reeds_shepp",
                                     "rrt_star+reeds_shepp"}  # fmt: skip
    for _, row in table.iterrows():
        record = raw.loc[row["run_id"]]
        assert row["time"] == pytest.approx(record["planning_time"])
        assert row["solved"] == int(record["found"] and record["status"] != "colliding")  # a colliding run is not
        assert row["approximate_solution"] == int(record["status"] == "approximate")
        assert row["status"] == STATUS_VALUES[record["status"]]
        assert row["solution_length"] == pytest.approx(record["path_length"])
        assert row["solution_clearance"] == pytest.approx(record["min_clearance"])
        assert row["correct_solution"] == int(record["collision_free"])
        assert row["graph_states"] == record["nodes"]
        assert row["cusps"] == record["cusps"] and row["seed"] == record["seed"]
        assert row["max_curvature"] == pytest.approx(record["max_curvature"])
    smoothed = runs[runs["variant"] == "smoothed"].set_index("run_id")
    outdoor = table[table["planner"].str.endswith("+shortcut")]
    assert outdoor["simplified_solution_length"].tolist() == pytest.approx(
        smoothed.loc[outdoor["run_id"], "path_length"].tolist()
    )
    assert table.loc[~table["planner"].str.endswith("+shortcut"), "simplification_time"].isna().all()
    assert progress["best_cost"].notna().all()
    _check_regular_progress(progress, table, experiments_table)
    assert dict(enums)[6] == "Exact solution" and dict(enums)[5] == "Approximate solution"
