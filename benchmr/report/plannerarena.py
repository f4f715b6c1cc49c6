"""Export to OMPL's benchmark database, the file Planner Arena (plannerarena.org) and ``ompl_benchmark_statistics``
read: tables ``experiments``, ``plannerConfigs``, ``enums``, ``runs`` and ``progress``, and the views
``bestPlannerConfigsPerExperiment`` and ``bestPlannerConfigs``.

The mapping from benchmr's runs table (raw path variant; runs with status error are configuration mistakes and
left out):

* an **experiment** is one environment (with its swept parameters), robot and time limit; its runs are the seeds
  (random environments draw a new map per seed, as Bench-MR's tables pool them);
* a **planner configuration** is planner + steer function (+ smoother when one ran), its settings the planner's
  parameters;
* a **run** has OMPL's columns (``time``, ``solved``, ``approximate_solution``, ``status``, ``solution_length``,
  ``solution_clearance``, ``correct_solution``, ``graph_states``, ``simplification_time``,
  ``simplified_solution_length``, ``simplified_correct_solution``) and benchmr's other metrics as extra columns
  under their own names (``cusps``, ``max_curvature``, ``aol``, ...), with ``seed`` and ``run_id``;
* **progress** rows are the anytime best costs (``time``, ``best_cost``) sampled as OMPL's benchmark samples them:
  on a regular period (:func:`progress_period`: OMPL's ``Request::timeBetweenUpdates``, 0.05 s, or time_limit/50
  when that is shorter), at every multiple of it up to the first one at or after the run's end, each the best
  cost found by then (a step function of the records' improvements; before the first solution no row, where OMPL
  writes +inf). benchmr's records keep one row per improvement, at irregular times; Planner Arena's Progress tab
  smooths the rows with loess, which fails on those ("There are other near singularities as well").

``solved`` is OMPL's: the planner returned a solution, exact or approximate (``approximate_solution`` tells them
apart), except that a **colliding** run (an exact path that fails benchmr's dense re-check) is not solved: its
``solved`` is 0, its ``correct_solution`` 0 and its ``status`` the value benchmr adds after OMPL's,
"Colliding solution" (:data:`COLLIDING_STATUS`), so Planner Arena's solved share never counts a path through an
obstacle. The success share of benchmr's summary (exact and collision-free) is the share of runs with ``solved``
1 and ``approximate_solution`` 0.

:func:`write_database` writes the SQLite file directly; :func:`write_log` writes OMPL's text log
(``Benchmark::saveResultsToFile``'s format) of the same experiments, which OMPL's own reader
(``ompl.tools.readBenchmarkLog``, shipped in the ``ompl`` wheel) turns into the same database (the tests compare
the two).
"""

from __future__ import annotations

import math
import sqlite3
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from benchmr.report.runs_table import NO_SMOOTHER, swept_axes, variant_view

#: OMPL's PlannerStatus::StatusType names, by value (ompl/base/PlannerStatus.h), and benchmr's one more: the
#: ``status`` enum
STATUS_NAMES = (
    "Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout", "Approximate solution",
    "Exact solution", "Crash", "Abort", "Infeasible", "Colliding solution",
)  # fmt: skip
#: the status value benchmr adds after OMPL's (the last of :data:`STATUS_NAMES`): an exact path that collides
COLLIDING_STATUS = 10
#: benchmr's record status -> OMPL's status value
STATUS_VALUES = {
    "solved": 6,
    "colliding": COLLIDING_STATUS,
    "approximate": 5,
    "failed": 4,  # no solution within the time limit: OMPL's TIMEOUT
    "timeout": 4,
    "crashed": 7,
    "invalid_scenario": 1,  # start or goal in collision (OMPL would say which; the record's message does)
}

Value = float | int | str | None

#: OMPL's progress sampling period (s): ``ompl::tools::Benchmark::Request::timeBetweenUpdates``'s default
OMPL_UPDATE_PERIOD = 0.05
#: the fewest progress samples of a run that plans to its time limit (a shorter period than OMPL's below 2.5 s)
MIN_PROGRESS_SAMPLES = 50


def progress_period(time_limit: float) -> float:
    """The progress sampling period (s) for a time limit (s): OMPL's 0.05 s, or ``time_limit / 50`` if shorter."""
    return min(OMPL_UPDATE_PERIOD, time_limit / MIN_PROGRESS_SAMPLES)


def regular_progress(
    times: Sequence[float], costs: Sequence[float], period: float, end: float
) -> list[tuple[float, float]]:
    """The best cost at each multiple of ``period`` (s) up to the first one at or after ``end`` (s, the run's
    planning time, so that the final cost has a sample), from a run's improvements (``times`` in s, ascending, and
    their ``costs``): the last cost found at or before each sample time; no sample before the first improvement."""
    if not len(times):
        return []
    end = max(float(end), float(times[-1])) if math.isfinite(float(end)) else float(times[-1])
    samples: list[tuple[float, float]] = []
    step, improvement = 1, 0
    while (step - 1) * period < end * (1 - 1e-12):  # to the first multiple at or after the end: the final cost
        time = step * period
        while improvement < len(times) and times[improvement] <= time * (1 + 1e-12):
            improvement += 1
        if improvement:
            samples.append((round(time, 9), float(costs[improvement - 1])))
        step += 1
    return samples


@dataclass(frozen=True)
class Column:
    """One property of a run: OMPL's name (words; the database column joins them with ``_``), SQL type, and how
    to read it from a run's row (raw variant) and its smoothed row (``None`` without a smoother)."""

    name: str
    sql_type: str
    value: Callable[[pd.Series, pd.Series | None], Value]

    @property
    def column(self) -> str:
        return "_".join(self.name.split())


def _number(row: pd.Series | None, key: str) -> float | None:
    if row is None or key not in row.index or pd.isna(row[key]):
        return None
    value = float(row[key])
    return value if math.isfinite(value) else None


def _integer(row: pd.Series | None, key: str) -> int | None:
    value = _number(row, key)
    return None if value is None else int(value)


def _flag(row: pd.Series | None, key: str) -> int | None:
    if row is None or key not in row.index or pd.isna(row[key]):
        return None
    return int(bool(row[key]))


def _solved(raw: pd.Series, _: pd.Series | None) -> int:
    """OMPL's ``solved``: a path found, exact or approximate, that is not a colliding exact path."""
    return int(bool(raw["found"]) and str(raw["status"]) != "colliding")


def _approximate(raw: pd.Series, _: pd.Series | None) -> int:
    return int(bool(raw["found"]) and not bool(raw["exact"] if not pd.isna(raw["exact"]) else False))


#: OMPL's run properties that benchmr measures, in OMPL's words
OMPL_COLUMNS = (
    Column("time", "REAL", lambda raw, _: _number(raw, "planning_time")),
    Column("solved", "BOOLEAN", _solved),
    Column("approximate solution", "BOOLEAN", _approximate),
    Column("status", "ENUM", lambda raw, _: STATUS_VALUES.get(str(raw["status"]), 0)),
    Column("solution length", "REAL", lambda raw, _: _number(raw, "path_length")),
    Column("solution clearance", "REAL", lambda raw, _: _number(raw, "min_clearance")),
    Column("correct solution", "BOOLEAN", lambda raw, _: _flag(raw, "collision_free")),
    Column("graph states", "INTEGER", lambda raw, _: _integer(raw, "nodes")),
)
#: OMPL's properties of the simplified (smoothed) path
SIMPLIFIED_COLUMNS = (
    Column("simplification time", "REAL", lambda _, smoothed: _number(smoothed, "smoothing_time")),
    Column("simplified solution length", "REAL", lambda _, smoothed: _number(smoothed, "path_length")),
    Column("simplified correct solution", "BOOLEAN", lambda _, smoothed: _flag(smoothed, "collision_free")),
)
#: the metrics the OMPL columns already carry (the others become extra columns under their own names)
MAPPED_METRICS = ("planning_time", "found", "exact", "path_length", "min_clearance", "collision_free", "nodes")


def _reader(key: str, kind: str, smoothed: bool) -> Callable[[pd.Series, pd.Series | None], Value]:
    """How a metric of the raw (or, with ``smoothed``, the smoothed) row is read, by its type."""
    read: Callable[[pd.Series | None, str], Value] = {"bool": _flag, "int": _integer, "number": _number}[kind]

    def value(raw: pd.Series, smooth: pd.Series | None) -> Value:
        return read(smooth if smoothed else raw, key)

    return value


def _extra_columns(smoothed: bool) -> list[Column]:
    """benchmr's metrics that OMPL has no column for, under their own names (``simplified <name>`` for the smoothed
    path's), and the run's seed and id."""
    from benchmr.metrics.definitions import METRICS

    columns = [Column("seed", "INTEGER", lambda raw, _: _integer(raw, "seed"))]
    columns.append(Column("run id", "VARCHAR(16)", lambda raw, _: str(raw["run_id"])))
    for metric in METRICS:
        if metric.name in MAPPED_METRICS or metric.name == "smoothing_time":
            continue
        sql = {"bool": "BOOLEAN", "int": "INTEGER", "number": "REAL"}[metric.type]
        words = metric.name.replace("_", " ")
        columns.append(Column(words, sql, _reader(metric.name, metric.type, smoothed=False)))
        if smoothed and metric.source == "path":
            columns.append(Column(f"simplified {words}", sql, _reader(metric.name, metric.type, smoothed=True)))
    return columns


@dataclass
class ArenaPlanner:
    """One planner configuration of an experiment: its name, settings lines and runs (with their progress)."""

    name: str
    settings: list[str]
    runs: list[dict[str, Value]] = field(default_factory=list)
    progress: list[list[tuple[float, float]]] = field(default_factory=list)


@dataclass
class ArenaExperiment:
    """One experiment of the database (see the module docstring)."""

    name: str
    totaltime: float
    timelimit: float
    memorylimit: float
    runcount: int
    version: str
    hostname: str
    cpuinfo: str
    date: str
    seed: str
    setup: list[str]
    columns: list[Column]
    planners: list[ArenaPlanner]


def _token(text: object) -> str:
    """One whitespace-free token (OMPL's log reads names and hosts as the last word of a line)."""
    return "_".join(str(text).split()) or "unknown"


def experiments(runs: pd.DataFrame, progress: pd.DataFrame) -> list[ArenaExperiment]:
    """The runs and progress tables as OMPL benchmark experiments (one per environment, swept parameters, robot and
    time limit), planners sorted by name, runs by seed."""
    raw = variant_view(runs, "raw")
    raw = pd.concat([raw, runs[(runs["variant"] == "raw") & (runs["status"] == "invalid_scenario")]])
    raw = raw.drop_duplicates("run_id")
    smoothed_rows = runs[runs["variant"] == "smoothed"].set_index("run_id")
    axes = [a for a in swept_axes(raw) if a != "time_limit"]
    keys = ["env", *axes, "robot", "time_limit"]
    by_run = {run_id: rows.sort_values("time") for run_id, rows in progress.groupby("run_id")}
    found: list[ArenaExperiment] = []
    for key, group in raw.groupby(keys, sort=True, dropna=False):
        values = dict(zip(keys, key, strict=True))
        with_smoother = bool((group["smoother"] != NO_SMOOTHER).any())
        columns = [*OMPL_COLUMNS, *(SIMPLIFIED_COLUMNS if with_smoother else ()), *_extra_columns(with_smoother)]
        planners = []
        for (planner, steer, smoother), rows in group.groupby(["planner", "steer", "smoother"], sort=True):
            name = f"{planner}+{steer}" + (f"+{smoother}" if smoother != NO_SMOOTHER else "")
            first = rows.iloc[0]
            settings = [
                f"{column.removeprefix('planner.')} = {first[column]}"
                for column in rows.columns
                if column.startswith("planner.") and not pd.isna(first[column])
            ]
            settings += [f"steer = {steer}", f"smoother = {smoother}"]
            entry = ArenaPlanner(name=_token(name), settings=settings)
            for _, row in rows.sort_values("seed").iterrows():
                smooth = smoothed_rows.loc[row["run_id"]] if row["run_id"] in smoothed_rows.index else None
                entry.runs.append({c.column: c.value(row, smooth) for c in columns})
                steps = by_run.get(row["run_id"])
                entry.progress.append(
                    []
                    if steps is None
                    else regular_progress(
                        steps["time"].astype(float).tolist(),
                        steps["best_cost"].astype(float).tolist(),
                        progress_period(float(values["time_limit"])),
                        _number(row, "planning_time") or float(values["time_limit"]),
                    )
                )
            planners.append(entry)
        name = ",".join(
            [str(values["env"])]
            + [f"{a}={values[a]}" for a in axes if not pd.isna(values[a])]
            + [f"robot={values['robot']}", f"time_limit={values['time_limit']:g}"]
        )
        versions = sorted(group["benchmr_version"].dropna().astype(str).unique())
        ompl_versions = sorted(group["ompl_version"].dropna().astype(str).unique())
        found.append(
            ArenaExperiment(
                name=_token(name),
                totaltime=float(group["wall_time"].astype(float).fillna(0.0).sum()),
                timelimit=float(values["time_limit"]),
                memorylimit=0.0,
                runcount=int(group.groupby(["planner", "steer", "smoother"]).size().max()),
                version="benchmr " + _token("/".join(versions) or "unknown"),
                hostname=_token(",".join(sorted(group["host"].dropna().astype(str).unique()))),
                cpuinfo="\n".join(sorted(group["cpu"].dropna().astype(str).unique())) + "\n",
                date=str(group["start_time"].dropna().astype(str).min()),
                seed=str(int(group["seed"].min())),
                setup=[
                    f"benchmr experiment {name}",
                    f"OMPL {'/'.join(ompl_versions) or 'unknown'}",
                    f"seeds {', '.join(str(s) for s in sorted(group['seed'].astype(int).unique()))} (each seed: "
                    "its own map for random environments, and the planner's sampling)",
                ],
                columns=columns,
                planners=planners,
            )
        )
    return found


#: OMPL's table definitions (the schema ompl.tools.readBenchmarkLog creates)
SCHEMA = """
CREATE TABLE IF NOT EXISTS experiments
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, timelimit REAL, memorylimit REAL,
    runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME, seed VARCHAR(24),
    setup TEXT);
CREATE TABLE IF NOT EXISTS plannerConfigs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE IF NOT EXISTS enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE IF NOT EXISTS runs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
    FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
    FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS progress
    (runid INTEGER, time REAL, PRIMARY KEY (runid, time), FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE)
"""
#: the progress properties, in OMPL's words and types
PROGRESS_COLUMNS = (("time", "REAL"), ("best cost", "REAL"))


def _settings_text(lines: Sequence[str]) -> str:
    """The settings as OMPL's reader stores them: each line with its newline, followed by ``;``."""
    return "".join(f"{line}\n;" for line in lines)


def write_database(found: Sequence[ArenaExperiment], path: str | Path) -> Path:
    """Write ``found`` into a new SQLite file at ``path`` (an existing file is replaced) with OMPL's schema and
    views; return the path."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.unlink(missing_ok=True)
    with sqlite3.connect(target) as connection:
        cursor = connection.cursor()
        cursor.execute("PRAGMA FOREIGN_KEYS = ON")
        cursor.executescript(SCHEMA)
        cursor.executemany(
            "INSERT INTO enums VALUES (?, ?, ?)", [("status", value, text) for value, text in enumerate(STATUS_NAMES)]
        )
        run_columns: set[str] = set()
        if any(any(planner.progress) for experiment in found for planner in experiment.planners):
            cursor.execute("ALTER TABLE progress ADD best_cost REAL")  # as OMPL's reader: only with progress data
        for experiment in found:
            cursor.execute(
                "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, "
                "cpuinfo, date, seed, setup) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    experiment.name, experiment.totaltime, experiment.timelimit, experiment.memorylimit,
                    experiment.runcount, experiment.version, experiment.hostname, experiment.cpuinfo,
                    experiment.date, experiment.seed, "".join(f"{line}\n" for line in experiment.setup),
                ),
            )  # fmt: skip
            experiment_id = cursor.lastrowid
            for column in experiment.columns:
                if column.column not in run_columns:
                    cursor.execute(f"ALTER TABLE runs ADD {column.column} {column.sql_type}")
                    run_columns.add(column.column)
            names = ["experimentid", "plannerid", *(c.column for c in experiment.columns)]
            insert = f"INSERT INTO runs ({', '.join(names)}) VALUES ({', '.join('?' * len(names))})"
            for planner in experiment.planners:
                settings = _settings_text(planner.settings)
                cursor.execute(
                    "SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?", (planner.name, settings)
                )
                known = cursor.fetchone()
                if known is None:
                    cursor.execute(
                        "INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)", (planner.name, settings)
                    )
                    planner_id = cursor.lastrowid
                else:
                    planner_id = known[0]
                for run, steps in zip(planner.runs, planner.progress, strict=True):
                    cursor.execute(insert, [experiment_id, planner_id, *(run[c.column] for c in experiment.columns)])
                    run_id = cursor.lastrowid
                    if steps:  # without any progress the table has no best_cost column
                        cursor.executemany(
                            "INSERT OR IGNORE INTO progress (runid, time, best_cost) VALUES (?, ?, ?)",
                            [(run_id, time, cost) for time, cost in steps],
                        )
        _create_views(cursor)
        connection.commit()
    return target


def _create_views(cursor: sqlite3.Cursor) -> None:
    """The two views OMPL's ``computeViews`` adds: per experiment and overall, each planner name's configuration
    with the highest mean success and then the lowest mean time (planning plus simplification time)."""
    cursor.execute("PRAGMA table_info(runs)")
    total = "time + simplification_time" if "simplification_time" in [c[1] for c in cursor.fetchall()] else "time"
    per_run = (
        "SELECT plannerid, plannerConfigs.name AS plannerName, experimentid, solved, "
        f"{total} AS total_time FROM plannerConfigs INNER JOIN experiments INNER JOIN runs "
        "ON plannerConfigs.id = runs.plannerid AND experiments.id = runs.experimentid"
    )
    for view, grouping in (("bestPlannerConfigsPerExperiment", ", experimentid"), ("bestPlannerConfigs", "")):
        means = (
            f"SELECT plannerid, plannerName{grouping}, AVG(solved) AS avg_solved, AVG(total_time) AS avg_total_time "
            f"FROM ({per_run}) GROUP BY plannerid{grouping}"
        )
        best = (
            f"SELECT plannerid{grouping}, MIN(avg_solved) AS avg_solved, avg_total_time FROM ({means}) "
            f"GROUP BY plannerName{grouping} ORDER BY avg_solved DESC, avg_total_time ASC"
        )
        cursor.execute(f"DROP VIEW IF EXISTS {view}")
        cursor.execute(f"CREATE VIEW {view} AS {best}")


def _log_value(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def log_text(experiment: ArenaExperiment) -> str:
    """One experiment in OMPL's benchmark log format (``ompl::tools::Benchmark::saveResultsToStream``)."""
    version = experiment.version.split(" ", 1)
    lines = [
        f"{version[0]} version {version[1]}",
        f"Experiment {experiment.name}",
        "0 experiment properties",
        f"Running on {experiment.hostname}",
        f"Starting at {experiment.date}",
        "<<<|",
        *experiment.setup,
        "|>>>",
        "<<<|",
        experiment.cpuinfo.rstrip("\n"),
        "|>>>",
        f"{experiment.seed} is the random seed",
        f"{experiment.timelimit!r} seconds per run",
        f"{experiment.memorylimit!r} MB per run",
        f"{experiment.runcount} runs per planner",
        f"{experiment.totaltime!r} seconds spent to collect the data",
        "1 enum type",
        "|".join(["status", *STATUS_NAMES]),
        f"{len(experiment.planners)} planners",
    ]
    for planner in experiment.planners:
        lines += [planner.name, f"{len(planner.settings)} common properties", *planner.settings]
        lines.append(f"{len(experiment.columns)} properties for each run")
        lines += [f"{column.name} {column.sql_type}" for column in experiment.columns]
        lines.append(f"{len(planner.runs)} runs")
        lines += ["".join(f"{_log_value(run[c.column])}; " for c in experiment.columns) for run in planner.runs]
        if any(planner.progress):
            lines.append(f"{len(PROGRESS_COLUMNS)} progress properties for each run")
            lines += [f"{name} {sql_type}" for name, sql_type in PROGRESS_COLUMNS]
            lines.append(f"{len(planner.progress)} runs")
            lines += ["".join(f"{time!r},{cost!r},;" for time, cost in steps) for steps in planner.progress]
        lines.append(".")
    return "\n".join(lines) + "\n"


def write_log(found: Sequence[ArenaExperiment], folder: str | Path) -> list[Path]:
    """Write one OMPL benchmark log per experiment into ``folder`` (``<n>.log``, in order); return the paths."""
    target = Path(folder)
    target.mkdir(parents=True, exist_ok=True)
    paths = []
    for number, experiment in enumerate(found):
        path = target / f"{number:03d}.log"
        path.write_text(log_text(experiment))
        paths.append(path)
    return paths


def export(runs: pd.DataFrame, progress: pd.DataFrame, path: str | Path) -> Path:
    """Write the Planner Arena database of a sweep's tables to ``path``; return it."""
    return write_database(experiments(runs, progress), path)
