"""The committed real records (tests/data/records, see its README): the collected table against the records
read directly, golden counts and means, and the figures that need a map or a reference length."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from benchmr.records import METRIC_BLOCK
from benchmr.report import generate_report
from benchmr.report.runs_table import collect, record_files
from benchmr.report.summary_tables import summary_keys, summary_latex, summary_markdown

FIXTURE = Path(__file__).resolve().parents[1] / "data" / "records"


@pytest.fixture(scope="module")
def tables() -> tuple[pd.DataFrame, pd.DataFrame]:
    return collect(FIXTURE)


def _same(table_value: object, record_value: object) -> bool:
    if record_value is None:
        return bool(pd.isna(table_value))
    if isinstance(record_value, float):
        return table_value == pytest.approx(record_value, rel=1e-12)
    return table_value == record_value


def test_every_record_value_is_in_the_table(tables: tuple[pd.DataFrame, pd.DataFrame]) -> None:
    runs, progress = tables
    checked = 0
    for path in record_files(FIXTURE):
        record = json.loads(path.read_text())
        for variant in ("raw", "smoothed"):
            block = record["metrics"][variant]
            rows = runs[(runs["run_id"] == record["run_id"]) & (runs["variant"] == variant)]
            assert len(rows) == (0 if block is None else 1), (path, variant)
            if block is None:
                continue
            row = rows.iloc[0]
            for key in METRIC_BLOCK:
                assert _same(row[key], block[key]), (path, variant, key, row[key], block[key])
            for group, component in record["components"].items():
                assert row[group] == component["name"]
            assert row["seed"] == record["seed"] and row["time_limit"] == record["time_limit"]
            assert _same(row["reference_length"], record["scenario"]["reference_length"])
            assert row["host"] == record["provenance"]["host"]
            checked += 1
        steps = progress[progress["run_id"] == record["run_id"]]
        assert steps["time"].tolist() == [entry["time"] for entry in record["progress"]]
    assert checked == len(runs)


def test_golden_counts_and_means(tables: tuple[pd.DataFrame, pd.DataFrame]) -> None:
    runs, progress = tables
    raw = runs[runs["variant"] == "raw"]
    assert len(raw) == 10 and (runs["variant"] == "smoothed").sum() == 8
    # two of the version-1 records were solved with a path that fails the re-check: read as colliding
    assert raw["status"].value_counts().to_dict() == {"solved": 3, "colliding": 2, "approximate": 5}
    colliding = raw[raw["status"] == "colliding"]
    assert colliding["exact"].all() and not colliding["collision_free"].any()
    assert len(progress) == 15 and set(progress["planner"]) == {"rrt_star"}
    lengths = raw.groupby(["planner", "steer"])["path_length"].mean()
    assert lengths["rrt", "dubins"] == pytest.approx((72.163873 + 132.841547 + 76.042471 + 83.998925) / 4, abs=1e-5)
    assert lengths["rrt_star", "dubins"] == pytest.approx((69.948007 + 58.384705 + 76.042471 + 77.783296) / 4, abs=1e-5)
    berlin = raw[raw["env"] == "berlin_0_256"]
    assert len(berlin) == 2 and berlin["reference_length"].between(368.0, 370.0).all()  # the .scen file's optimum
    assert berlin["reference_ratio"].tolist() == pytest.approx(
        (berlin["path_length"] / berlin["reference_length"]).tolist()
    )
    # random_outdoor at obstacle ratio 0.2: both planners end approximate, so no exact path has a length
    assert "| random_outdoor | 0.2 | rrt | dubins | shortcut | raw | 2 | 0 [0, 66] | 100 | 0 | 0 | 0 (0) | 0 | – |" in (
        summary_markdown(runs)
    )


def test_summary_has_a_block_per_environment(tables: tuple[pd.DataFrame, pd.DataFrame]) -> None:
    runs, _ = tables
    # the obstacle ratio is swept on random_outdoor (berlin has none: "–")
    assert summary_keys(runs) == ["env", "env.obstacle_ratio", "planner", "steer", "smoother", "variant"]
    lines = summary_markdown(runs).splitlines()
    assert lines[1] == "| " + " | ".join([":---"] * 6 + ["---:"] * 14) + " |"  # + normalized curvature, AOL
    table = lines[: lines.index("")]
    envs = [line.split(" | ")[0].removeprefix("| ") for line in table[2:]]
    assert envs == ["berlin_0_256"] * 2 + ["random_outdoor"] * 8  # berlin: no smoother; outdoor: raw and smoothed
    assert [line.split(" | ")[1] for line in table[2:4]] == ["–", "–"]
    assert lines[lines.index("") + 1].startswith("Success: exact and collision-free paths")
    latex = summary_latex(runs).splitlines()
    body = latex[latex.index(r"\midrule") + 1 : latex.index(r"\bottomrule")]
    assert [line.split(" & ")[0] for line in body] == ["berlin\\_0\\_256"] * 2 + [r"\midrule"] + [
        "random\\_outdoor"
    ] * 8


def test_maps_and_reference_lengths_of_real_records(tmp_path: Path) -> None:
    folder = generate_report(FIXTURE, figures=["paths", "reference_ratio"], output=tmp_path / "report")
    index = (folder / "index.md").read_text()
    assert "## Left out" not in index
    assert "could not be rebuilt" not in index  # the random grid and the Moving AI map are drawn under the paths
    for name in ("paths", "reference_ratio"):
        assert (folder / f"{name}.png").stat().st_size > 5000
        assert (folder / f"{name}.pdf").stat().st_size > 1000
