"""Records → tidy tables: one row per run and path variant, and the anytime progress as its own table.

The runs table has one row per run for the raw path (``variant == "raw"``) and one more where a smoother ran
(``variant == "smoothed"``). Its columns: the run's identity and status, the component names (``env``, ``robot``,
``planner``, ``steer``, ``smoother``, ``objective``), every scalar component parameter as ``<group>.<key>`` (nested
parameters as ``<group>.<key>.<subkey>``; lists are left out), every metric of
:data:`benchmr.records.METRIC_BLOCK` (:mod:`benchmr.metrics.definitions`) under its own name,
``reference_length`` (m) and ``reference_ratio`` (path_length / reference_length), the provenance (``host``,
``cpu``, ...), ``scenario_id`` (a short hash of the environment config and the start/goal poses: the runs of one
scenario share it), ``scenario.id`` and ``scenario.split`` (the stable id and the choose / held-out split of
:mod:`benchmr.scenario_set`), ``difficulty.ratio``, ``difficulty.clearance`` (m), ``difficulty.turns`` (the
scenario's difficulty measures; None in older records), ``first_solution_time`` (s: the first progress entry of
an optimizing planner, else None) and ``record`` (the record's path, relative to the sweep folder).
"""

from __future__ import annotations

import concurrent.futures
import hashlib
import json
import multiprocessing
import os
import tempfile
import warnings
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from benchmr.components import GROUPS
from benchmr.metrics.definitions import Metric, MetricMapping
from benchmr.records import METRIC_BLOCK, RECORD_FILE, SCHEMA_VERSION, SUPERSEDED, RecordError, read_record

#: statuses whose runs say nothing about the planner (the scenario or the config was at fault): left out of the
#: success shares and of the summary tables, but kept in the runs table
EXCLUDED_STATUSES = ("invalid_scenario", "error")

#: the smoother name of a run without smoothing
NO_SMOOTHER = "none"
#: the progress table's columns
PROGRESS_COLUMNS = ("run_id", "planner", "steer", "env", "seed", "time", "best_cost", "scenario_id")

#: the metric columns by type (a nullable boolean, a nullable integer and a float column each)
BOOL_METRICS: Mapping[str, Metric] = MetricMapping(lambda m: m, where=lambda m: m.type == "bool")
INT_METRICS: Mapping[str, Metric] = MetricMapping(lambda m: m, where=lambda m: m.type == "int")
NUMBER_METRICS: Mapping[str, Metric] = MetricMapping(lambda m: m, where=lambda m: m.type == "number")

_SCALARS = (str, int, float, bool, type(None))


class ReportWarning(UserWarning):
    """A record file that the report could not read and left out."""


@dataclass
class Collection:
    """What :func:`collect_records` found below a sweep folder."""

    runs: pd.DataFrame
    progress: pd.DataFrame
    record_count: int
    skipped: list[tuple[Path, str]] = field(default_factory=list)  # (file, why it was left out)


def _version_folder(folder: Path) -> bool:
    """Whether ``folder`` is a version of the experiment, a sweep of its own (``v<version>/multirun.yaml``) inside a
    folder of the layout before versions: its records are not the folder's."""
    return folder.name.startswith("v") and (folder / "multirun.yaml").is_file()


def record_files(sweep_dir: Path) -> Iterator[Path]:
    """Every ``record.json`` below ``sweep_dir``, sorted, skipping hidden folders (``.hydra``, ``.cache``...) and
    the records that reruns replaced (``superseded/``; give such a folder itself to read them)."""
    for path in sorted(sweep_dir.rglob(RECORD_FILE)):
        relative = path.relative_to(sweep_dir)
        if any(part.startswith(".") for part in relative.parts) or relative.parts[0] == SUPERSEDED \
                or not path.is_file() or _version_folder(sweep_dir / relative.parts[0]):
            continue
        yield path


def collect(sweep_dir: str | Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Read every record below ``sweep_dir`` into ``(runs, progress)`` tables (see the module docstring).

    A record of another schema version or that does not match the schema raises
    :class:`benchmr.records.RecordError` naming the file; a torn or unreadable file is skipped with a
    :class:`ReportWarning` naming it. Raises ``FileNotFoundError`` when ``sweep_dir`` is not a folder and
    ``ValueError`` when it holds no readable record.
    """
    found = collect_records(sweep_dir)
    return found.runs, found.progress


#: below this many records the report reads them in its own process; above, in :data:`READ_WORKERS` processes
PARALLEL_READ_MIN = 400
#: processes reading records (at most the CPU count)
READ_WORKERS = 4
#: record files per task of a reading process
READ_CHUNK = 200

#: what reading one record file gives: (file, rows, progress rows, why it was skipped or None)
_Read = tuple[Path, list[dict[str, Any]], list[dict[str, Any]], str | None]


def _read_one(root: Path, path: Path) -> _Read:
    """Read, validate and flatten one record file; an unreadable (torn) file is returned with why, any other
    record error raised."""
    try:
        record = read_record(path)
    except RecordError as exc:
        if isinstance(exc.__cause__, OSError | json.JSONDecodeError):
            return path, [], [], str(exc.__cause__)
        raise
    return path, flatten_record(record, path.relative_to(root).as_posix()), progress_rows(record), None


def _read_chunk(root: Path, paths: list[Path]) -> list[_Read]:
    return [_read_one(root, path) for path in paths]


def _read_all(root: Path, paths: list[Path]) -> list[_Read]:
    """Every record file read in order, in parallel processes (forked) when there are many."""
    workers = min(READ_WORKERS, os.cpu_count() or 1)
    if len(paths) < PARALLEL_READ_MIN or workers < 2 or "fork" not in multiprocessing.get_all_start_methods():
        return _read_chunk(root, paths)
    chunks = [paths[i : i + READ_CHUNK] for i in range(0, len(paths), READ_CHUNK)]
    context = multiprocessing.get_context("fork")
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        return [read for chunk in pool.map(_read_chunk, [root] * len(chunks), chunks) for read in chunk]


#: the folder (hidden, so never read as records) below a sweep folder where the flattened records are cached
CACHE_FOLDER = ".benchmr-report-cache"
#: the file that marks a sweep folder Hydra made, the only folders the report caches into
SWEEP_MARKER = "multirun.yaml"
#: bump when :func:`flatten_record` or :func:`progress_rows` change what they return
CACHE_FORMAT = 1


def _cache_key() -> list[Any]:
    """What the cached rows depend on besides the files: the cache format, the record schema and the metrics (as
    JSON gives it back)."""
    return [CACHE_FORMAT, SCHEMA_VERSION, list(METRIC_BLOCK), list(GROUPS)]


_CacheEntries = dict[str, list[Any]]  # relative path -> [size, mtime_ns, rows, progress rows]


def _load_cache(root: Path) -> _CacheEntries:
    """The cached rows (JSON, never code: a sweep folder from elsewhere cannot run anything), or none."""
    try:
        found = json.loads((root / CACHE_FOLDER / "records.json").read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(found, dict) or found.get("key") != _cache_key() or not isinstance(found.get("entries"), dict):
        return {}
    return found["entries"]


def _save_cache(root: Path, entries: _CacheEntries) -> None:
    """Write the cache atomically; a sweep folder that cannot be written to only loses the cache."""
    folder = root / CACHE_FOLDER
    try:
        folder.mkdir(exist_ok=True)
        with tempfile.NamedTemporaryFile("w", dir=folder, delete=False, suffix=".tmp") as handle:
            json.dump({"key": _cache_key(), "entries": entries}, handle, separators=(",", ":"))
        os.replace(handle.name, folder / "records.json")
    except OSError:
        return


def _read_cached(root: Path, paths: list[Path]) -> list[_Read]:
    """Every record file read in order. In a sweep folder that Hydra made (with :data:`SWEEP_MARKER`), a file whose
    size and modification time match the cache's entry is taken from the cache (``<sweep>/.benchmr-report-cache``),
    the others read (:func:`_read_all`) and cached; other folders (copies, fixtures) are read and left as they
    are."""
    if not (root / SWEEP_MARKER).is_file():
        return _read_all(root, paths)
    cache = _load_cache(root)
    stamps = {}
    for path in paths:
        status = path.stat()
        stamps[path] = (status.st_size, status.st_mtime_ns)
    missing = [p for p in paths if tuple(cache.get(p.relative_to(root).as_posix(), [None, None])[:2]) != stamps[p]]
    fresh = {read[0]: read for read in _read_all(root, missing)}
    reads: list[_Read] = []
    entries = {}
    for path in paths:
        relative = path.relative_to(root).as_posix()
        if path in fresh:
            read = fresh[path]
        else:
            _, _, rows, progress = cache[relative]
            read = (path, rows, progress, None)
        reads.append(read)
        if read[3] is None:  # unreadable files are read again next time
            entries[relative] = [*stamps[path], read[1], read[2]]
    if missing or len(entries) != len(cache):
        _save_cache(root, entries)
    return reads


def collect_records(sweep_dir: str | Path) -> Collection:
    """Like :func:`collect`, also returning how many records were read and which files were skipped, and why.

    Many records are read in parallel processes (:data:`PARALLEL_READ_MIN`, :data:`READ_WORKERS`); what was read
    is cached below the sweep folder (:data:`CACHE_FOLDER`), so that only new or changed record files are read the
    next time."""
    root = Path(sweep_dir)
    if not root.is_dir():
        raise FileNotFoundError(
            f"{root}: no such sweep folder (expected a folder holding job folders with {RECORD_FILE} files)"
        )
    rows: list[dict[str, Any]] = []
    progress: list[dict[str, Any]] = []
    skipped: list[tuple[Path, str]] = []
    count = 0
    first_of: dict[str, Path] = {}  # run id -> the file that holds it (a folder can hold a job twice)
    names_of: dict[str, tuple[Any, ...]] = {}  # run id -> its option names
    for path, record_rows, record_progress, why in _read_cached(root, list(record_files(root))):
        run = str(record_rows[0]["run_id"]) if why is None and record_rows else None
        names = tuple(record_rows[0].get(group) for group in GROUPS) if run is not None else ()
        if run is not None and run in names_of and names_of[run] != names:
            # an older record's id covers its config only: two options of the same config are two runs
            run = hashlib.sha256(f"{run}:{names}".encode()).hexdigest()[:16]
            for row in (*record_rows, *record_progress):
                row["run_id"] = run
        if run is not None:
            names_of.setdefault(run, names)
        if why is None and run in first_of:
            why = f"a second record of run {run} (counted once, from {first_of[run]})"
        if why is not None:
            warnings.warn(f"{path}: skipped, {why if run in first_of else f'not a readable record ({why})'}",
                          ReportWarning, stacklevel=2)
            skipped.append((path, why))
            continue
        if run is not None:
            first_of[run] = path
        count += 1
        rows.extend(record_rows)
        progress.extend(record_progress)
    if count == 0:
        raise ValueError(
            f"{root}: no readable {RECORD_FILE} below this folder"
            + (f" ({len(skipped)} unreadable file(s) skipped)" if skipped else "")
        )
    return Collection(
        runs=_typed_runs(pd.DataFrame.from_records(rows)),
        progress=_typed_progress(pd.DataFrame.from_records(progress, columns=list(PROGRESS_COLUMNS))),
        record_count=count,
        skipped=skipped,
    )


def scenario_id(record: Mapping[str, Any]) -> str:
    """A short hash of the environment config and the start/goal poses: equal for runs of the same scenario."""
    scenario = record.get("scenario") or {}
    key = {
        "env": (record.get("config") or {}).get("env"),
        "start": _rounded(scenario.get("start")),
        "goal": _rounded(scenario.get("goal")),
    }
    return hashlib.sha256(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()[:10]


#: the difficulty measures of a record's ``scenario.difficulty`` (benchmr.scenario_set) as table columns
DIFFICULTY_COLUMNS = ("ratio", "clearance", "turns")


def difficulty_columns(scenario: Mapping[str, Any]) -> dict[str, Any]:
    """``scenario.id``, ``scenario.split`` and ``difficulty.<measure>`` of a record's scenario (None when absent:
    older records, or no grid route)."""
    difficulty = scenario.get("difficulty") or {}
    return {"scenario.id": scenario.get("id"), "scenario.split": scenario.get("split"),
            **{f"difficulty.{name}": difficulty.get(name) for name in DIFFICULTY_COLUMNS}}


def _rounded(pose: Any) -> Any:
    return [round(float(v), 6) for v in pose] if isinstance(pose, list) else pose


def flatten_record(record: Mapping[str, Any], relative_path: str = "") -> list[dict[str, Any]]:
    """The table rows of one record: the raw variant, and the smoothed one where a smoother ran."""
    components = record["components"]
    scenario = record.get("scenario") or {}
    provenance = record["provenance"]
    reference = scenario.get("reference_length")
    base: dict[str, Any] = {
        "run_id": record["run_id"],
        "status": record["status"],
        "message": record["message"],
        "seed": record["seed"],
        "time_limit": float(record["time_limit"]),
    }
    for group in GROUPS:
        base[group] = (components.get(group) or {}).get("name")
    for group in GROUPS:
        base.update(_flat_scalars((components.get(group) or {}).get("params") or {}, group))
    base["reference_length"] = reference
    base["scenario_id"] = scenario_id(record)
    base.update(difficulty_columns(scenario))
    progress = record.get("progress") or []
    base["first_solution_time"] = progress[0].get("time") if progress else None
    base.update(
        {
            "host": provenance.get("host"),
            "cpu": provenance.get("cpu_model"),
            "git_revision": provenance.get("git_revision"),
            "benchmr_version": provenance.get("benchmr_version"),
            "ompl_version": provenance.get("ompl_version"),
            "start_time": provenance.get("start_time"),
            "wall_time": provenance.get("wall_time"),
            "record": relative_path,
        }
    )
    rows = []
    for variant in ("raw", "smoothed"):
        block = record["metrics"][variant]
        if block is None:
            continue
        row = {"variant": variant, **base}
        row.update({key: block[key] for key in METRIC_BLOCK})
        length = block["path_length"]
        row["reference_ratio"] = length / reference if length is not None and reference else None
        rows.append(row)
    return rows


def _flat_scalars(params: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in params.items():
        name = f"{prefix}.{key}"
        if isinstance(value, Mapping):
            flat.update(_flat_scalars(value, name))
        elif isinstance(value, _SCALARS):
            flat[name] = value
    return flat


def progress_rows(record: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The anytime progress of one record as rows of :data:`PROGRESS_COLUMNS`."""
    components = record["components"]
    identity = {
        "run_id": record["run_id"],
        "planner": components["planner"]["name"],
        "steer": components["steer"]["name"],
        "env": components["env"]["name"],
        "seed": record["seed"],
    }
    sid = scenario_id(record)
    return [
        {
            **identity,
            "time": float(entry["time"]),
            "best_cost": np.nan if entry["best_cost"] is None else float(entry["best_cost"]),
            "scenario_id": sid,
        }
        for entry in record["progress"]
    ]


def _typed_runs(runs: pd.DataFrame) -> pd.DataFrame:
    leading = ["run_id", "variant", "status", "seed", "time_limit", *GROUPS]
    metric_columns = list(METRIC_BLOCK)
    tail = [
        "reference_length",
        "reference_ratio",
        "scenario_id",
        "scenario.id",
        "scenario.split",
        *(f"difficulty.{name}" for name in DIFFICULTY_COLUMNS),
        "first_solution_time",
        "host",
        "cpu",
        "git_revision",
        "benchmr_version",
        "ompl_version",
        "start_time",
        "wall_time",
        "message",
        "record",
    ]
    params = sorted(c for c in runs.columns if c not in {*leading, *metric_columns, *tail})
    runs = runs[leading + params + metric_columns + tail].copy()
    for column in BOOL_METRICS:
        runs[column] = runs[column].astype("boolean")
    for column in INT_METRICS:
        runs[column] = pd.to_numeric(runs[column]).astype("Int64")
    for column in (*NUMBER_METRICS, "reference_length", "reference_ratio", "wall_time", "time_limit",
                   "first_solution_time", *(f"difficulty.{name}" for name in DIFFICULTY_COLUMNS)):
        runs[column] = pd.to_numeric(runs[column]).astype(float)
    runs["seed"] = runs["seed"].astype(int)
    for column in params:
        runs[column] = _uniform(runs[column])
    return runs.reset_index(drop=True)


def _uniform(column: pd.Series) -> pd.Series:
    """One type per column (parquet needs it): ints and floats become floats, other mixes become strings."""
    if column.dtype != object:
        return column
    kinds = {type(v) for v in column if v is not None and not (isinstance(v, float) and np.isnan(v))}
    if kinds <= {int, float} and kinds:
        return pd.to_numeric(column).astype(float)
    if len(kinds) > 1:
        return column.map(lambda v: None if v is None else str(v))
    return column


def _typed_progress(progress: pd.DataFrame) -> pd.DataFrame:
    return progress.astype({"time": float, "best_cost": float, "seed": int}).reset_index(drop=True)


def write_tables(runs: pd.DataFrame, progress: pd.DataFrame, output_dir: Path) -> list[Path]:
    """Write ``runs.parquet``, ``runs.csv``, ``progress.parquet`` and ``progress.csv``; return their paths."""
    output_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, table in (("runs", runs), ("progress", progress)):
        parquet = output_dir / f"{name}.parquet"
        table.to_parquet(parquet, index=False)
        csv = output_dir / f"{name}.csv"
        table.to_csv(csv, index=False)
        written += [parquet, csv]
    return written


def counted(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs that count for the planner: status not in :data:`EXCLUDED_STATUSES`."""
    return runs[~runs["status"].isin(EXCLUDED_STATUSES)]


def _true(rows: pd.DataFrame, column: str) -> pd.Series:
    """A nullable boolean column as booleans, missing as false."""
    return rows[column].astype("boolean").fillna(False).astype(bool)


def succeeded(rows: pd.DataFrame) -> pd.Series:
    """The rows whose path is a success: found, exact (it ends within the goal tolerance) and collision-free (it
    passes the dense re-check). The one definition of success: every share, median and figure of the report uses
    it, for the raw and the smoothed path alike (a smoothed path is judged on its own)."""
    return _true(rows, "found") & _true(rows, "exact") & _true(rows, "collision_free")


def collided(rows: pd.DataFrame) -> pd.Series:
    """The rows whose path reaches the goal (found and exact) but fails the dense re-check (status ``colliding``
    for a raw path): not a success, counted on their own."""
    fails = rows["collision_free"].astype("boolean").eq(False).fillna(False).astype(bool)
    return _true(rows, "found") & _true(rows, "exact") & fails


def variant_view(runs: pd.DataFrame, variant: str) -> pd.DataFrame:
    """One row per counted run with the metrics of ``variant``; a run without that variant counts as not found.

    For ``"smoothed"``: the runs configured with a smoother (``smoother != "none"``); one whose smoother did not
    run (no path to smooth) keeps its identity columns, with ``found``, ``exact`` and ``collision_free`` False
    and the other metrics missing.
    """
    raw = counted(runs[runs["variant"] == "raw"])
    if variant == "raw":
        return raw.copy()
    raw = raw[raw["smoother"] != NO_SMOOTHER]
    chosen = counted(runs[runs["variant"] == variant]).set_index("run_id")
    view = raw.set_index("run_id").copy()
    metrics = [*METRIC_BLOCK, "reference_ratio"]
    view[metrics] = chosen.reindex(view.index)[metrics]
    for column in BOOL_METRICS:
        view[column] = view[column].astype("boolean").fillna(False)
    view["variant"] = variant
    return view.reset_index()


def varying(runs: pd.DataFrame, column: str) -> bool:
    """Whether ``column`` takes more than one value (missing values count as one) in ``runs``."""
    return column in runs.columns and runs[column].astype(object).fillna("<none>").nunique() > 1


#: environment parameters that number things rather than measure them (a scenario row, a bucket of the Moving AI
#: .scen file): a trend over them means nothing, so ``metric_vs_parameter`` leaves them out with a note
INDEX_PARAMETERS = ("scenario", "bucket", "row", "index")


def _parameter_varies_within_an_environment(runs: pd.DataFrame, column: str) -> bool:
    """Whether ``column`` takes more than one value among the runs of one environment (a map's own size, which
    differs between maps but not within one, is not varied by the sweep)."""
    if "env" not in runs.columns:
        return bool(runs[column].nunique() > 1)
    return bool((runs.groupby("env")[column].nunique() > 1).any())


def _text_column(column: pd.Series) -> bool:
    """Whether ``column`` holds text: object or pandas' string dtype (pandas 3 reads text columns as ``str``; a
    sweep of one planner's sampler alone has no missing value to keep its column ``object``)."""
    return column.dtype == object or pd.api.types.is_string_dtype(column.dtype)


def planner_choices(runs: pd.DataFrame) -> list[str]:
    """The planners' categorical parameters (``planner.<key>`` holding text, e.g. a sampler) that the sweep varies:
    more than one value among the runs of one planner (not ``ompl_name``, which only names the planner)."""
    if "planner" not in runs.columns:
        return []
    return [c for c in runs.columns if c.startswith("planner.") and _text_column(runs[c])
            and bool((runs.groupby("planner")[c].agg(lambda v: v.astype(object).fillna("<none>").nunique()) > 1)
                     .any())]


def swept_parameters(runs: pd.DataFrame) -> list[str]:
    """The numeric environment parameters (``env.<key>``) that the sweep varies: more than one value among the
    runs of one environment; seeds left out."""
    swept = []
    for column in runs.columns:
        if not column.startswith("env.") or column.rsplit(".", 1)[-1] == "seed":
            continue
        values = runs[column]
        if pd.api.types.is_bool_dtype(values) or not pd.api.types.is_numeric_dtype(values):
            continue
        if _parameter_varies_within_an_environment(runs, column):
            swept.append(column)
    return swept


def physical_parameters(runs: pd.DataFrame) -> tuple[list[str], dict[str, str]]:
    """The swept environment parameters (see :func:`swept_parameters`) that are physical quantities, and the
    others with why they are not: indices (:data:`INDEX_PARAMETERS`) and headings (``*_yaw``, radians of a
    start or goal pose, which a scenario sets rather than the environment). Start and goal poses are lists and
    never columns."""
    quantities: list[str] = []
    others: dict[str, str] = {}
    for column in swept_parameters(runs):
        key = column.removeprefix("env.").rsplit(".", 1)[-1]
        if key in INDEX_PARAMETERS:
            others[column] = "an index (it numbers scenarios or rows, it measures nothing)"
        elif key.endswith("_yaw") or key.split("_", 1)[0] in ("start", "goal"):
            others[column] = "a start or goal pose, not a property of the environment"
        else:
            quantities.append(column)
    return quantities, others


def swept_axes(runs: pd.DataFrame) -> list[str]:
    """The parameter columns the sweep varies besides the component choices: ``time_limit`` (within an
    environment) and every scalar ``<group>.<key>`` that takes more than one value among the runs of one option of
    its group (a planner parameter that only differs between planners is not swept); seeds left out."""
    axes = (
        ["time_limit"]
        if "time_limit" in runs.columns and _parameter_varies_within_an_environment(runs, "time_limit")
        else []
    )
    for column in runs.columns:
        group = column.split(".", 1)[0]
        if "." not in column or group not in GROUPS or group not in runs.columns:
            continue
        if column.rsplit(".", 1)[-1] == "seed" or pd.api.types.is_bool_dtype(runs[column]):
            continue
        pairs = runs[[group, column]].drop_duplicates()  # a missing value counts as a value of its own
        if pairs[group].duplicated().any():
            axes.append(column)
    return axes
