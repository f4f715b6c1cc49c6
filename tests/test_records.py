"""The record schema: every field present and typed, atomic writes, stable run ids, version checks."""

from __future__ import annotations

import copy
import json
import math
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from benchmr.records import (
    METRIC_BLOCK,
    RECORD_FIELDS,
    SCHEMA_VERSION,
    RecordError,
    empty_metrics,
    path_array,
    path_record,
    path_rows,
    provenance,
    read_record,
    rows_of_paths,
    run_id,
    to_plain,
    validate_record,
    write_record,
)


def minimal_record() -> dict[str, Any]:
    return {
        "schema_version": SCHEMA_VERSION,
        "run_id": run_id({"seed": 1}),
        "status": "failed",
        "message": "",
        "seed": 1,
        "time_limit": 1.0,
        "components": {},
        "scenario": {},
        "metrics": {"raw": empty_metrics(), "smoothed": None},
        "planner_parameters": {},
        "progress": [{"time": 0.1, "best_cost": 12.0}],
        "paths": {"raw": path_record(), "smoothed": path_record()},
        "provenance": provenance(datetime.now(UTC), 0.1, None),
        "config": {"seed": 1},
    }


def test_minimal_record_is_valid_and_round_trips(tmp_path: Path) -> None:
    record = minimal_record()
    path = write_record(record, tmp_path)
    assert path.name == "record.json"
    assert read_record(path) == json.loads(json.dumps(record))
    assert not [p for p in tmp_path.iterdir() if p.name != "record.json"], "no temporary file may be left"
    assert path.stat().st_mode & 0o777 == 0o644


def test_paths_given_as_arrays_are_written_as_the_rows_of_lists(tmp_path: Path) -> None:
    """The child hands paths over as rounded arrays (one buffer through the pipe); on disk they are the same
    rows that lists of floats give, so a reader cannot tell the two apart."""
    rng = np.random.default_rng(3)
    poses = rng.normal(scale=40.0, size=(500, 3))
    poses[0] = [2e-6, -0.0, 123456.7891234]
    directions = np.where(rng.random(500) < 0.5, -1.0, 1.0)
    as_arrays = minimal_record()
    as_lists = copy.deepcopy(as_arrays)
    as_arrays["paths"]["raw"] = path_record("trajectory", None, path_array(poses), directions)
    as_lists["paths"]["raw"] = path_record("trajectory", None, path_rows(poses), directions.tolist())
    first, second = tmp_path / "arrays", tmp_path / "lists"
    write_record(as_arrays, first)
    write_record(as_lists, second)
    assert json.loads((first / "record.json").read_text()) == json.loads((second / "record.json").read_text())
    assert read_record(first / "record.json")["paths"] == rows_of_paths(as_arrays["paths"]) == as_lists["paths"]
    assert read_record(first / "record.json")["paths"]["raw"]["trajectory"][0] == [2e-6, -0.0, 123456.789123]


@pytest.mark.parametrize("field", sorted(RECORD_FIELDS))
def test_every_field_is_required(field: str) -> None:
    record = minimal_record()
    del record[field]
    with pytest.raises(RecordError, match=field):
        validate_record(record)


@pytest.mark.parametrize(("field", "bad"), [("seed", "1"), ("status", "great"), ("time_limit", True),
                                             ("progress", {}), ("schema_version", SCHEMA_VERSION + 1)])
def test_wrong_types_are_rejected(field: str, bad: object) -> None:
    record = minimal_record()
    record[field] = bad
    with pytest.raises(RecordError):
        validate_record(record)


def test_metric_blocks_are_checked() -> None:
    record = minimal_record()
    record["metrics"]["raw"]["cusps"] = 1.5
    with pytest.raises(RecordError, match="cusps"):
        validate_record(record)
    record = minimal_record()
    del record["metrics"]["raw"]["aol"]
    with pytest.raises(RecordError, match="aol"):
        validate_record(record)
    assert set(empty_metrics()) == set(METRIC_BLOCK)


def test_unknown_schema_version_fails_clearly(tmp_path: Path) -> None:
    record = minimal_record()
    record["schema_version"] = 99
    (tmp_path / "record.json").write_text(json.dumps(record))
    with pytest.raises(RecordError, match=r"record.json: schema_version 99"):
        read_record(tmp_path / "record.json")


@pytest.mark.parametrize(("version", "free", "status"), [(3, False, "colliding"), (3, True, "solved"),
                                                      (2, False, "colliding"), (1, None, "solved")])
def test_old_solved_records_whose_path_collides_are_read_as_colliding(tmp_path: Path, version: int,
                                                                     free: bool | None, status: str) -> None:
    record = minimal_record()
    record["schema_version"], record["status"] = version, "solved"
    record["message"] = "; the path collides when re-checked densely (poses at most 0.1 m apart)"
    record["metrics"]["raw"].update(found=True, exact=True, collision_free=free)
    paths = record["paths"]
    for variant in ("raw", "smoothed"):  # as the version wrote them
        for key in {3: (), 2: ("controls",), 1: ("controls", "directions", "kind")}[version]:
            del paths[variant][key]
    (tmp_path / "record.json").write_text(json.dumps(record))
    read = read_record(tmp_path / "record.json")
    assert read["schema_version"] == SCHEMA_VERSION == 4
    assert read["status"] == status and read["message"] == record["message"]
    failed = minimal_record() | {"schema_version": 3}  # other statuses are kept
    failed["metrics"]["raw"].update(found=True, exact=False, collision_free=False)
    failed["status"] = "approximate"
    (tmp_path / "record.json").write_text(json.dumps(failed))
    assert read_record(tmp_path / "record.json")["status"] == "approximate"


def test_failed_write_keeps_the_old_record(tmp_path: Path) -> None:
    good = minimal_record()
    write_record(good, tmp_path)
    bad = copy.deepcopy(good)
    bad["status"] = "not-a-status"
    with pytest.raises(RecordError):
        write_record(bad, tmp_path)
    assert read_record(tmp_path / "record.json")["status"] == "failed"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["record.json"]


def test_run_id_is_stable_and_sensitive() -> None:
    config = {"planner": {"params": {"range": 2.0}}, "seed": 3}
    assert run_id(config) == run_id(copy.deepcopy(config))
    assert run_id(config) == run_id({"seed": 3, "planner": {"params": {"range": 2.0}}})
    assert run_id(config) != run_id({**config, "seed": 4})


def test_to_plain_makes_json_safe_data() -> None:
    plain = to_plain({"a": np.float32(1.5), "b": np.int64(2), "c": np.array([1.0, math.nan]), "d": math.inf,
                      "e": np.bool_(True), "f": (1, 2)})
    assert plain == {"a": 1.5, "b": 2, "c": [1.0, None], "d": None, "e": True, "f": [1, 2]}
    json.dumps(plain, allow_nan=False)


def test_provenance_names_the_machine() -> None:
    info = provenance(datetime(2026, 1, 2, 3, 4, 5, tzinfo=UTC), 1.0, 0.01)
    assert info["start_time"] == "2026-01-02T03:04:05.000+00:00"
    assert info["python_version"].count(".") == 2
    assert info["ompl_version"]
    assert info["host"] and info["cpu_model"]
