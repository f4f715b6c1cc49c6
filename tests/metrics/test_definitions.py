"""The one table of metrics (benchmr.metrics.definitions): consistent, and the source of every list of metrics."""

from __future__ import annotations

import dataclasses
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pytest

from benchmr import records
from benchmr.metrics import definitions, evaluate, table
from benchmr.metrics.definitions import METRICS, Metric, check_definitions, metric, names, select
from benchmr.records import METRIC_BLOCK, RecordError, empty_metrics, provenance, run_id, validate_record
from benchmr.report import figures
from benchmr.report import summary_tables as tables

FAKE = Metric("detour", "number", "m", "detour (m)", "path length minus the straight-line distance", "quality", True,
              shown_in=("distributions", "summary"), decimals=1)


@pytest.fixture
def with_fake(monkeypatch: pytest.MonkeyPatch) -> Metric:
    """The table with one more metric, :data:`FAKE`, as if someone had added its definition."""
    monkeypatch.setattr(definitions, "METRICS", (*METRICS, FAKE))
    return FAKE


def record_with(block: dict[str, Any]) -> dict[str, Any]:
    return {
        "schema_version": records.SCHEMA_VERSION, "run_id": run_id({"seed": 1}), "status": "failed", "message": "",
        "seed": 1, "time_limit": 1.0, "components": {}, "scenario": {}, "metrics": {"raw": block, "smoothed": None},
        "planner_parameters": {}, "progress": [],
        "paths": {"raw": records.path_record(), "smoothed": records.path_record()},
        "provenance": provenance(datetime.now(UTC), 0.1, None), "config": {"seed": 1},
    }


def test_the_table_is_consistent() -> None:
    check_definitions()
    assert [m.name for m in METRICS][:3] == ["found", "exact", "collision_free"]
    assert metric("aol").label == "AOL (rad/m)"
    with pytest.raises(KeyError, match=r"unknown metric 'speed'.*path_length"):
        metric("speed")


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"name": "path_length"}, "unique"),
        ({"type": "float"}, "type"),
        ({"kind": "speed"}, "kind"),
        ({"source": "planner"}, "source"),
        ({"shown_in": ("boxes",)}, "report views"),
        ({"label": "detour"}, r"unit in parentheses, \(m\)"),
        ({"unit": ""}, "booleans"),
        ({"meaning": "a | b"}, "one line"),
        ({"decimals": -1}, "decimals"),
    ],
)
def test_inconsistent_definitions_are_named(change: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=rf"metric '{change.get('name', 'detour')}'.*{message}"):
        check_definitions((*METRICS, dataclasses.replace(FAKE, **change)))


def test_the_record_schema_is_the_table() -> None:
    assert list(METRIC_BLOCK) == [m.name for m in METRICS]
    assert METRIC_BLOCK["found"] == ("bool", metric("found").meaning)
    assert METRIC_BLOCK["cusps"][0] == "int|null"
    assert list(empty_metrics()) == list(METRIC_BLOCK)


def test_the_report_picks_its_metrics_from_the_table() -> None:
    assert dict(figures.SUCCESS_MEASURES) == {m.name: m.label for m in select(kind="outcome")}
    assert list(figures.DISTRIBUTION_METRICS) == list(names(shown_in="distributions"))
    assert list(figures.PARAMETER_METRICS) == list(names(shown_in="metric_vs_parameter"))
    assert list(tables.SUMMARY_METRICS) == list(names(shown_in="summary"))
    assert all(figures.metric_label(name) == label for name, label in figures.DISTRIBUTION_METRICS.items())
    assert figures.is_count("cusps") and not figures.is_count("path_length")


def test_a_metric_added_to_the_table_appears_everywhere(with_fake: Metric) -> None:
    # the record schema: the empty block has it, and a block without it (or with a wrong type) is refused
    block = empty_metrics()
    assert "detour" in block and block["detour"] is None
    assert METRIC_BLOCK["detour"] == ("number|null", with_fake.meaning)
    validate_record(record_with(block))
    with pytest.raises(RecordError, match=r"missing.*detour"):
        validate_record(record_with({k: v for k, v in block.items() if k != "detour"}))
    with pytest.raises(RecordError, match="detour"):
        validate_record(record_with({**block, "detour": "far"}))
    # the report: its label lookup, the figure and summary metric lists, the typed runs-table columns
    assert figures.metric_label("detour") == "detour (m)"
    assert figures.DISTRIBUTION_METRICS["detour"] == "detour (m)"
    assert "detour" not in figures.PARAMETER_METRICS
    assert "detour (m)" in tables._headings(["planner"])
    # evaluate (and so benchmr-metrics) returns every path metric, null until a formula computes it
    assert "detour" in evaluate([[0, 0, 0], [1, 0, 0]]) and evaluate([[0, 0, 0]])["detour"] is None
    # the README's table
    assert "| `detour` | number/null | m | quality | lower | path length minus the straight-line distance |" in (
        table.markdown_table()
    )


def test_readme_table_is_the_generated_one() -> None:
    """If this fails, regenerate the table: python -m benchmr.metrics.table --readme"""
    readme = Path(__file__).resolve().parents[2] / "README.md"
    assert table.readme_table(readme.read_text(encoding="utf-8")) == table.markdown_table()


def test_table_command_rewrites_and_checks_the_readme(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    readme = tmp_path / "README.md"
    readme.write_text("# x\n\nbefore\n\n<!-- metrics-table:start -->\nold\n<!-- metrics-table:end -->\n\nafter\n")
    assert table.main(["--check", "--file", str(readme)]) == 1
    assert table.main(["--readme", "--file", str(readme)]) == 0
    text = readme.read_text()
    assert text.startswith("# x\n\nbefore\n\n<!-- metrics-table:start") and text.endswith("-->\n\nafter\n")
    assert table.readme_table(text) == table.markdown_table()
    assert table.main(["--check", "--file", str(readme)]) == 0
    capsys.readouterr()
    assert table.main([]) == 0
    assert capsys.readouterr().out == table.markdown_table()
    readme.write_text("no markers\n")
    with pytest.raises(ValueError, match="metrics-table"):
        table.main(["--readme", "--file", str(readme)])
