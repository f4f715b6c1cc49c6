"""The record's ``paths.*.edges``: validated, written at full precision, and null in records written before."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from test_records import minimal_record

from benchmr.core.path import edge_records
from benchmr.records import PATH_FIELDS, RecordError, path_record, read_record, validate_record, write_record
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def test_edges_are_written_at_full_precision(tmp_path: Path) -> None:
    waypoints = np.array([[0.1234567891234, 2.0, 0.7], [5.000000123456789, 3.0, -2.9999999999]])
    edges = edge_records(ReedsSheppSteer(2.0), waypoints)
    record = minimal_record()
    record["paths"]["raw"] = path_record("waypoints", np.round(waypoints, 6), np.round(waypoints, 6), edges=edges)
    written = read_record(write_record(record, tmp_path))["paths"]["raw"]["edges"]
    assert written == edges  # exact floats: the JSON round trip loses nothing
    assert written[0]["start"] == waypoints[0].tolist() and written[0]["end"] == waypoints[1].tolist()


def test_malformed_edges_are_refused() -> None:
    record = minimal_record()
    record["paths"]["raw"]["edges"] = [{"start": [0.0, 0.0, 0.0]}]
    with pytest.raises(RecordError, match=r"paths\.raw\.edges should be null or a list of"):
        validate_record(record)
    record["paths"]["raw"]["edges"] = "L+S+R+"
    with pytest.raises(RecordError, match=r"paths\.raw\.edges"):
        validate_record(record)


def test_records_written_before_edges_are_read_with_edges_null(tmp_path: Path) -> None:
    record = minimal_record() | {"schema_version": 3}  # schema 4 added the edges
    for variant in ("raw", "smoothed"):
        del record["paths"][variant]["edges"]
    (tmp_path / "record.json").write_text(json.dumps(record))
    read = read_record(tmp_path / "record.json")
    for variant in ("raw", "smoothed"):
        assert set(read["paths"][variant]) == set(PATH_FIELDS) and read["paths"][variant]["edges"] is None
    source = next((Path(__file__).parent / "data" / "records").rglob("record.json"))  # schema 1
    assert all(read_record(source)["paths"][v]["edges"] is None for v in ("raw", "smoothed"))
