"""Schema 3: forward-propagated paths carry their controls; older records are upgraded when read."""

from __future__ import annotations

import json
from pathlib import Path

from benchmr.records import PATH_FIELDS, SCHEMA_VERSION, path_record, read_record

DATA = Path(__file__).resolve().parents[1] / "data" / "records"


def test_schema_1_records_are_upgraded_through_2_to_3(tmp_path: Path) -> None:
    source = next(DATA.rglob("record.json"))
    assert json.loads(source.read_text())["schema_version"] == 1
    record = read_record(source)
    assert record["schema_version"] == SCHEMA_VERSION == 4
    for variant in ("raw", "smoothed"):
        assert set(record["paths"][variant]) == set(PATH_FIELDS) and record["paths"][variant]["controls"] == []
    version_2 = json.loads(source.read_text())
    version_2["schema_version"] = 2
    for variant in ("raw", "smoothed"):
        version_2["paths"][variant].update(kind=None, directions=[])
    (tmp_path / "record.json").write_text(json.dumps(version_2))
    assert read_record(tmp_path / "record.json")["paths"]["raw"]["controls"] == []


def test_path_record_carries_controls_with_durations() -> None:
    entry = path_record("trajectory", None, [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]], [1.0, 1.0], [[1.0, 0.2, 0.1]])
    assert entry["controls"] == [[1.0, 0.2, 0.1]] and set(entry) == set(PATH_FIELDS)
    assert path_record()["controls"] == []
