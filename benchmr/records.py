"""The run record: one JSON file per run, of a fixed and versioned schema.

A record is plain data (dicts, lists, numbers, strings, null). It is the only thing the report stage reads. Every
field is listed in :data:`RECORD_FIELDS` with its type and unit, and :func:`validate_record` checks a record
against that list; the fields of a metric block (:data:`METRIC_BLOCK`) come from the table of metrics,
:data:`benchmr.metrics.definitions.METRICS`. Records are written atomically (a temporary file in the same
folder, then a rename), so a reader never sees half a record.

Bump :data:`SCHEMA_VERSION` whenever a field is added, removed, renamed or changes meaning.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import platform
import socket
import subprocess
import tempfile
from collections.abc import Iterable, Mapping
from datetime import UTC, datetime
from functools import cache
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import orjson

from benchmr.metrics.definitions import MetricMapping

SCHEMA_VERSION = 4
#: the keys of ``paths.raw`` and ``paths.smoothed``
PATH_FIELDS = ("kind", "waypoints", "trajectory", "directions", "controls", "edges")
#: the keys of one entry of ``paths.*.edges`` (see :func:`benchmr.core.path.edge_records`)
EDGE_FIELDS = ("steer", "start", "end", "distance", "word", "parameters", "pieces")
#: path kinds (:mod:`benchmr.core.path`); null when there is no path
PATH_KINDS = ("waypoints", "trajectory")
RECORD_FILE = "record.json"
#: the folder of a sweep (or of a run's output folder) that keeps the records reruns replaced (never read as
#: current results)
SUPERSEDED = "superseded"

#: every status a run can end with; ``solved``: the raw path reaches the goal and passes the dense re-check;
#: ``colliding``: it reaches the goal but the re-check finds a collision (not a success)
STATUSES = ("solved", "colliding", "approximate", "failed", "timeout", "crashed", "invalid_scenario", "error")

#: the metrics of one path variant (``metrics.raw`` and ``metrics.smoothed``): name -> (type, meaning), derived
#: from :data:`benchmr.metrics.definitions.METRICS` whenever it is read (units and more: see there)
METRIC_BLOCK: Mapping[str, tuple[str, str]] = MetricMapping(lambda m: (m.schema_type, m.meaning))

#: the top-level record fields: dotted name -> (type, unit and meaning)
RECORD_FIELDS: dict[str, tuple[str, str]] = {
    "schema_version": ("int", "the schema version of this record (see SCHEMA_VERSION)"),
    "run_id": ("str", "hex digest of the resolved run configuration (seed included) and of the chosen option's "
               "name in each group; same config and names, same id"),
    "status": ("str", "one of " + ", ".join(STATUSES)),
    "message": ("str", "what happened, in words (why a run failed, was refused or crashed)"),
    "seed": ("int", "the run's seed (environment generation and planner sampling)"),
    "time_limit": ("number", "s; the planner's time budget"),
    "components": ("object", "for each of env, robot, planner, steer, smoother, objective: {name, params}"),
    "scenario": ("object", "start, goal ([x m, y m, yaw rad]), goal_tolerance, environment summary, "
                 "reference_length (m or null), motion_check_step (m), dense_check_step (m), collision_margin "
                 "(m: the collision_free re-check's footprint inflation, half dense_check_step; absent in older "
                 "records, which re-checked the poses alone), motion_check_margin (m: the planners' motion "
                 "check's, half motion_check_step plus collision_margin); id (16 hex: the scenario's stable id "
                 "over the map's "
                 "content, the poses and the robot), split ('choose' or 'held_out', fixed by the id) and difficulty "
                 "({ratio, clearance m, turns, route_length m, straight_line m}: benchmr.scenario_set; null fields "
                 "without a grid route); id, split and difficulty are absent in older records and null where they "
                 "could not be computed"),
    "metrics": ("object", "{raw: metric block, smoothed: metric block or null when no smoother ran}"),
    "planner_parameters": ("object", "the planner's effective parameters, as the planner reports them"),
    "progress": ("list", "anytime progress: [{time (s since the solve started), best_cost}] for optimizing planners"),
    "paths": ("object", "{raw, smoothed}: each {kind, waypoints, trajectory, directions, controls}; kind "
              "'waypoints' (poses joined by the steer function: trajectory = the path resampled as Bench-MR "
              "evaluates it, 500 states) or 'trajectory' (a dense pose sequence evaluated as it is: waypoints "
              "empty, directions +1/-1 per pose); poses as [[x m, y m, yaw rad], ...]; controls: for a forward-"
              "propagated trajectory the control sequence that drives it, [[u_1, ..., u_m, duration s], ...] in "
              "the model's units (steer=kinematic_car: v m/s, δ rad; kinematic_single_track: a m/s², δ̇ rad/s), "
              "else empty; kind null and empty lists when there is no path; edges: for kind 'waypoints' the curve "
              "of each edge between the exact (unrounded) waypoints, as the motion check sampled it: [{steer, "
              "start, end (poses), distance (m, the steer function's), word (e.g. Reeds-Shepp 'L+R-S-L-', or "
              "null), parameters (turning_radius m, kappa 1/m, sigma 1/m^2, ...), pieces}], a piece either {type "
              "L|S|R|clothoid, length (m, negative in reverse), curvature (1/m at its start, + left), sharpness "
              "(1/m^2)} or {type poses, ends: [[x, y, yaw], ...]} (blends through each end: position straight, "
              "heading along its shortest arc); "
              "edges null when the steer function does not describe its curves, for trajectories and when there is "
              "no path: then trajectory is the authoritative path"),
    "provenance": ("object", "benchmr, OMPL and Python versions, git revision, host, cpu, start time (UTC, "
                   "ISO 8601), wall time of the whole run (s), isolation overhead (s); inputs: {benchmr: digest "
                   "of benchmr's code, files: {file: digest} of the data files and plug-in modules the run read} "
                   "(absent in records written before benchmr stored it); resources: {threads, cpu_time (s, the run's "
                   "process, all threads), wall_time (s), cores_per_worker, cores_shared (threads > cores_per_worker)} "
                   "of the planner's solve (absent where the planner did not return, and in older records)"),
    "config": ("object", "the resolved configuration that ran"),
}

PROVENANCE_FIELDS = ("benchmr_version", "ompl_version", "python_version", "git_revision", "host", "cpu_model",
                     "start_time", "wall_time", "isolation_time")


class RecordError(ValueError):
    """A record that does not match the schema."""


def run_id(config: Mapping[str, Any], choices: Mapping[str, str] | None = None) -> str:
    """A stable identity of a run: the SHA-256 (16 hex digits) of its resolved configuration (seed included) and
    of the chosen option's name in each group (``choices``), so that two options with the same resolved config
    (``myrrt.yaml`` made of ``defaults: [rrt]``) are two runs. Without ``choices``: the config's alone, the id that
    records written before the names counted have (:func:`legacy_run_id`)."""
    plain = to_plain(config)
    identity = plain if not choices else {"choices": {str(k): str(v) for k, v in choices.items()}, "config": plain}
    canonical = json.dumps(identity, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canonical.encode()).hexdigest()[:16]


def legacy_run_id(config: Mapping[str, Any]) -> str:
    """The run id that benchmr gave a run before the option names were part of it (its config's hash alone)."""
    return run_id(config)


def to_plain(value: Any) -> Any:
    """Convert numpy scalars/arrays, tuples and non-finite floats into JSON-safe plain data (NaN, inf -> null)."""
    if isinstance(value, Mapping):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist())
    if isinstance(value, list | tuple):
        return [to_plain(v) for v in value]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        number = float(value)
        return number if math.isfinite(number) else None
    return value


def path_rows(states: np.ndarray | None, decimals: int = 6) -> list[list[float]]:
    """An ``(N, 3)`` path as rounded JSON rows."""
    return path_array(states, decimals).tolist()


def path_array(states: np.ndarray | None, decimals: int = 6) -> np.ndarray:
    """An ``(N, k)`` path rounded as the record stores it, still an array: :func:`write_record` writes arrays as
    rows, and an array crosses a process boundary (pickle) as one buffer, not as N·k float objects."""
    if states is None or len(states) == 0:
        return np.zeros((0, 3))
    return np.round(np.asarray(states, dtype=float), decimals)


def rows_of_paths(paths: Mapping[str, Any]) -> dict[str, Any]:
    """``paths`` with every array (see :func:`path_array`) turned into rows: the record as a reader sees it."""
    return {variant: {key: value.tolist() if isinstance(value, np.ndarray) else value for key, value in entry.items()}
            if isinstance(entry, dict) else entry for variant, entry in paths.items()}


def write_record(record: Mapping[str, Any], folder: Path) -> Path:
    """Validate and write ``record`` (plain data, see :func:`to_plain`; paths may be arrays, see :func:`path_array`)
    as ``folder/record.json`` atomically.

    Returns the path. The file is compact JSON (``python -m json.tool record.json`` shows it indented). It is
    written to a temporary file and renamed, so a reader never sees half a record; it is not synced to disk one
    by one (a few ms a run): :func:`sync_files` syncs a job's records before its marker claims them, and a record
    that a machine crash left empty is unreadable, so a rerun runs it again.
    """
    validate_record(record)
    text = orjson.dumps(record, option=orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_APPEND_NEWLINE)
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / RECORD_FILE
    descriptor, temporary = tempfile.mkstemp(dir=folder, prefix=".record-", suffix=".tmp")
    try:
        os.fchmod(descriptor, 0o644)  # mkstemp creates 0600; records are shared (cluster file systems)
        with os.fdopen(descriptor, "wb") as stream:
            stream.write(text)
        os.replace(temporary, target)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return target


def sync_files(paths: Iterable[Path]) -> None:
    """Flush ``paths`` and their folders to disk (``fsync``), e.g. a job's records before its marker is written."""
    targets = list(dict.fromkeys(target for path in paths for target in (Path(path), Path(path).parent)))
    for target in targets:
        with contextlib.suppress(OSError):
            descriptor = os.open(target, os.O_RDONLY | (os.O_DIRECTORY if target.is_dir() else 0))
            try:
                os.fsync(descriptor)
            finally:
                os.close(descriptor)


def read_record(path: Path) -> dict[str, Any]:
    """Read and validate one record; a record of another schema version is a :class:`RecordError`."""
    try:
        record = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise RecordError(f"{path}: not a readable JSON record ({exc})") from exc
    version = record.get("schema_version") if isinstance(record, dict) else None
    while version in UPGRADES:
        record = UPGRADES[version](record)
        version = record["schema_version"]
    if version != SCHEMA_VERSION:
        raise RecordError(f"{path}: schema_version {version!r}, but this benchmr reads version {SCHEMA_VERSION}")
    try:
        validate_record(record)
    except RecordError as exc:
        raise RecordError(f"{path}: {exc}") from exc
    return record


Rows = list[list[float]] | np.ndarray


def path_record(kind: str | None = None, waypoints: Rows | None = None, trajectory: Rows | None = None,
                directions: list[float] | np.ndarray | None = None, controls: Rows | None = None,
                edges: list[dict[str, Any]] | None = None) -> dict[str, Any]:
    """One entry of ``paths`` (rows, see :func:`path_rows`, or arrays, see :func:`path_array`; ``edges``: see
    :func:`benchmr.core.path.edge_records`, None when not known); no arguments: no path."""
    def given(value: Any) -> Any:
        return [] if value is None else value

    return {"kind": kind, "waypoints": given(waypoints), "trajectory": given(trajectory),
            "directions": given(directions), "controls": given(controls), "edges": edges}


def _upgrade_1(record: dict[str, Any]) -> dict[str, Any]:
    """Schema 1 -> 2: paths gained ``kind`` (every version-1 path is waypoints) and ``directions``."""
    for variant in ("raw", "smoothed"):
        path = record.get("paths", {}).get(variant)
        if isinstance(path, dict):
            path["kind"] = "waypoints" if path.get("waypoints") else None
            path["directions"] = []
    record["schema_version"] = 2
    return record


def _upgrade_2(record: dict[str, Any]) -> dict[str, Any]:
    """Schema 2 -> 3: paths gained ``controls`` (empty: no version-2 path was forward-propagated)."""
    for variant in ("raw", "smoothed"):
        path = record.get("paths", {}).get(variant)
        if isinstance(path, dict):
            path["controls"] = []
    record["schema_version"] = 3
    return record


def _add_edges(record: dict[str, Any]) -> dict[str, Any]:
    """Paths gained ``edges``; a record written before stored no curves (null: its trajectory is authoritative)."""
    for variant in ("raw", "smoothed"):
        path = record.get("paths", {}).get(variant)
        if isinstance(path, dict):
            path.setdefault("edges", None)
    return record


def _upgrade_3(record: dict[str, Any]) -> dict[str, Any]:
    """Schema 3 -> 4: status ``colliding`` split off ``solved``: a solved run whose raw path failed the dense
    re-check (``metrics.raw.collision_free`` false) becomes ``colliding`` (its message already says that the path
    collides when re-checked)."""
    raw = record.get("metrics", {}).get("raw")
    if record.get("status") == "solved" and isinstance(raw, dict) and raw.get("collision_free") is False:
        record["status"] = "colliding"
    _add_edges(record)  # paths gained edges in schema 4: a record written before stored no curves
    record["schema_version"] = 4
    return record


#: schema version -> the function that lifts such a record one version up (old sweeps stay readable)
UPGRADES = {1: _upgrade_1, 2: _upgrade_2, 3: _upgrade_3}


_TYPE_CHECKS = {
    "int": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "number": lambda v: isinstance(v, int | float) and not isinstance(v, bool),
    "bool": lambda v: isinstance(v, bool),
    "str": lambda v: isinstance(v, str),
    "object": lambda v: isinstance(v, dict),
    "list": lambda v: isinstance(v, list),
    "null": lambda v: v is None,
}


def _matches(value: Any, declared: str) -> bool:
    return any(_TYPE_CHECKS[kind](value) for kind in declared.split("|"))


def validate_record(record: Mapping[str, Any]) -> None:
    """Raise :class:`RecordError` naming the first field that is missing, extra or of the wrong type."""
    missing = [key for key in RECORD_FIELDS if key not in record]
    extra = [key for key in record if key not in RECORD_FIELDS]
    if missing or extra:
        raise RecordError(f"record fields missing: {missing}, unexpected: {extra}")
    for key, (declared, _) in RECORD_FIELDS.items():
        if not _matches(record[key], declared):
            raise RecordError(f"record field {key!r} should be {declared}, got {type(record[key]).__name__}")
    if record["schema_version"] != SCHEMA_VERSION:
        raise RecordError(f"schema_version is {record['schema_version']}, expected {SCHEMA_VERSION}")
    if record["status"] not in STATUSES:
        raise RecordError(f"status {record['status']!r} is not one of {STATUSES}")
    for variant in ("raw", "smoothed"):
        if variant not in record["metrics"]:
            raise RecordError(f"metrics.{variant} is missing")
        block = record["metrics"][variant]
        if block is None and variant == "smoothed":
            continue
        if not isinstance(block, dict):
            raise RecordError(f"metrics.{variant} should be an object")
        if set(block) != set(METRIC_BLOCK):
            raise RecordError(f"metrics.{variant} keys differ from the schema: "
                              f"missing {sorted(set(METRIC_BLOCK) - set(block))}, "
                              f"unexpected {sorted(set(block) - set(METRIC_BLOCK))}")
        for key, (declared, _) in METRIC_BLOCK.items():
            if not _matches(block[key], declared):
                raise RecordError(f"metrics.{variant}.{key} should be {declared}, got {block[key]!r}")
    for key in PROVENANCE_FIELDS:
        if key not in record["provenance"]:
            raise RecordError(f"provenance.{key} is missing")
    for variant in ("raw", "smoothed"):
        path = record["paths"].get(variant)
        if not (isinstance(path, dict) and set(path) == set(PATH_FIELDS)):
            raise RecordError(f"paths.{variant} should be an object with {', '.join(PATH_FIELDS)}")
        if path["kind"] not in (None, *PATH_KINDS):
            raise RecordError(f"paths.{variant}.kind {path['kind']!r} is not null or one of {PATH_KINDS}")
        edges = path["edges"]
        if edges is not None and not (isinstance(edges, list)
                                      and all(isinstance(e, dict) and set(e) == set(EDGE_FIELDS) for e in edges)):
            raise RecordError(f"paths.{variant}.edges should be null or a list of {{{', '.join(EDGE_FIELDS)}}}")
    for entry in record["progress"]:
        if not (isinstance(entry, dict) and set(entry) == {"time", "best_cost"}):
            raise RecordError(f"progress entries must be {{time, best_cost}}, got {entry!r}")


def empty_metrics(found: bool = False) -> dict[str, Any]:
    """A metric block with every field null (``found`` as given): for runs that produced no path."""
    block: dict[str, Any] = dict.fromkeys(METRIC_BLOCK)
    block["found"] = found
    return block


@cache
def machine_provenance() -> dict[str, Any]:
    """What benchmr runs on: package versions, git revision, host and CPU model (computed once per process)."""
    def version(package: str) -> str | None:
        try:
            return metadata.version(package)
        except metadata.PackageNotFoundError:
            return None

    return {
        "benchmr_version": version("benchmr"),
        "ompl_version": version("ompl"),
        "python_version": platform.python_version(),
        "git_revision": _git_revision(),
        "host": socket.gethostname(),
        "cpu_model": _cpu_model(),
    }


def provenance(start_time: datetime, wall_time: float, isolation_time: float | None,
               inputs: Mapping[str, Any] | None = None,
               resources: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Where and with what a run ran. ``start_time`` is converted to UTC ISO 8601; ``inputs``: the digests of what
    the run read besides its config (:func:`benchmr.inputs.run_inputs`), kept as ``inputs`` when given;
    ``resources``: what the planner's solve used (:func:`benchmr.run.run_resources`), kept when given."""
    block = {
        **machine_provenance(),
        "start_time": start_time.astimezone(UTC).isoformat(timespec="milliseconds"),
        "wall_time": wall_time,
        "isolation_time": isolation_time,
    }
    if inputs is not None:
        block["inputs"] = dict(inputs)
    if resources is not None:
        block["resources"] = dict(resources)
    return block


def _git_revision() -> str | None:
    root = Path(__file__).resolve().parents[1]
    try:
        result = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=5, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    revision = result.stdout.strip()
    if result.returncode != 0 or not revision:
        return None
    dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True, timeout=5, check=False).stdout.strip()
    return revision + ("-dirty" if dirty else "")


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()
