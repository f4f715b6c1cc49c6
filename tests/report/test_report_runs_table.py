"""Records → tables: counts and means of the synthetic sweep (see conftest.py), skipping and errors, summaries."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from benchmr.records import METRIC_BLOCK, RecordError, empty_metrics, path_record, write_record
from benchmr.report.figures import step_values
from benchmr.report.runs_table import (
    ReportWarning,
    collect,
    collect_records,
    physical_parameters,
    record_files,
    swept_parameters,
    variant_view,
    write_tables,
)
from benchmr.report.statistics import wilson_interval
from benchmr.report.summary_tables import (
    console_keys,
    console_summary,
    latex_escape,
    summary_latex,
    summary_markdown,
    summary_statistics,
)
from report.report_records import REFERENCE, make_record


def test_one_row_per_run_and_variant(sweep: Path) -> None:
    runs, progress = collect(sweep)
    raw = runs[runs["variant"] == "raw"]
    smoothed = runs[runs["variant"] == "smoothed"]
    assert len(raw) == 13  # 2 planners x 2 ratios x 3 seeds + 1 invalid scenario
    assert len(smoothed) == 11  # every run that found a path (one rrt run failed, the invalid one has none)
    assert raw["run_id"].is_unique and smoothed["run_id"].is_unique
    assert set(smoothed["run_id"]) <= set(raw["run_id"])
    assert raw["status"].value_counts().to_dict() == {
        "solved": 9,
        "colliding": 1,  # ratio 0.1, seed 1, rrt: exact but in collision
        "failed": 1,
        "approximate": 1,
        "invalid_scenario": 1,
    }
    assert len(progress) == 6 * 3  # the six rrt_star runs, three improvements each
    assert list(progress.columns[:7]) == ["run_id", "planner", "steer", "env", "seed", "time", "best_cost"]
    assert set(progress["planner"]) == {"rrt_star"}


def test_columns_names_parameters_metrics_and_provenance(sweep: Path) -> None:
    runs, _ = collect(sweep)
    for column in (
        "run_id",
        "status",
        "seed",
        "time_limit",
        "env",
        "robot",
        "planner",
        "steer",
        "smoother",
        "objective",
        "env.obstacle_ratio",
        "env.width",
        "steer.turning_radius",
        "reference_length",
        "reference_ratio",
        "host",
        "cpu",
        *METRIC_BLOCK,
    ):
        assert column in runs.columns, column
    assert "env.start" not in runs.columns  # lists are left out: scalars only
    assert set(runs["host"]) == {"testhost"} and set(runs["cpu"]) == {"test cpu"}
    assert set(runs["smoother"]) == {"shortcut"}


def test_means_match_the_generator(sweep: Path) -> None:
    runs, progress = collect(sweep)
    raw = runs[(runs["variant"] == "raw") & runs["found"].fillna(False)]
    lengths = raw.groupby("planner")["path_length"].mean()
    assert lengths["rrt"] == pytest.approx((61 + 62 + 63 + 61 + 62) / 5)
    assert lengths["rrt_star"] == pytest.approx(52.0)
    smoothed = runs[runs["variant"] == "smoothed"].groupby("planner")["path_length"].mean()
    assert smoothed["rrt"] == pytest.approx(lengths["rrt"] - 5)
    row = runs[(runs["run_id"] == "rrt-0.1-1-run") & (runs["variant"] == "raw")].iloc[0]
    assert row["reference_ratio"] == pytest.approx(61 / REFERENCE)
    assert row["found"] and not row["collision_free"]
    assert progress.groupby("seed")["best_cost"].min().to_dict() == {1: 51.0, 2: 52.0, 3: 53.0}
    assert runs["cusps"].dtype == "Int64" and runs["found"].dtype == "boolean"


def test_scenario_id_groups_runs_of_one_scenario(sweep: Path) -> None:
    runs, _ = collect(sweep)
    raw = runs[runs["variant"] == "raw"]
    # env.seed follows the run's seed here, so each (ratio, seed) is its own map, shared by both planners
    per_scenario = raw.groupby("scenario_id")["planner"].apply(lambda p: tuple(sorted(p)))
    assert len(per_scenario) == 2 * 3 + 1
    assert (per_scenario == ("rrt", "rrt_star")).sum() == 6


def test_hidden_folders_and_temporary_files_are_ignored_and_torn_files_skipped(sweep: Path) -> None:
    hidden = sweep / ".hydra" / "record.json"
    hidden.parent.mkdir()
    hidden.write_text("{ not json")
    (sweep / "env.obstacle_ratio=0.1,planner=rrt" / "seed=1" / ".record-abc.tmp").write_text("{")
    torn = sweep / "torn" / "record.json"
    torn.parent.mkdir()
    torn.write_text(json.dumps(make_record("rrt", 0.1, 7))[:200])
    with pytest.warns(ReportWarning, match=re.escape(str(torn))) as caught:
        found = collect_records(sweep)
    assert [path for path, _ in found.skipped] == [torn]
    assert not any(".hydra" in str(w.message) for w in caught)
    assert found.record_count == 13


def test_unknown_schema_version_names_the_file(tmp_path: Path) -> None:
    record = make_record("rrt", 0.1, 1)
    record["schema_version"] = 99
    path = tmp_path / "job" / "record.json"
    path.parent.mkdir()
    path.write_text(json.dumps(record))
    with pytest.raises(RecordError, match=re.escape(str(path)) + ".*schema_version 99"):
        collect(tmp_path)


def test_missing_or_empty_folder_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="no such sweep folder"):
        collect(tmp_path / "absent")
    with pytest.raises(ValueError, match=r"no readable record\.json"):
        collect(tmp_path)


def test_mixed_parameter_types_still_write_parquet(tmp_path: Path) -> None:
    for seed, value in ((1, 3), (2, "three")):
        record = make_record("rrt", 0.1, seed)
        record["components"]["planner"]["params"]["range"] = value
        record["components"]["planner"]["params"]["nested"] = {"depth": seed}
        write_record(record, tmp_path / "sweep" / f"seed={seed}")
    runs, progress = collect(tmp_path / "sweep")
    assert sorted(runs["planner.range"].unique()) == ["3", "three"]
    assert sorted(runs["planner.nested.depth"].unique()) == [1, 2]
    written = write_tables(runs, progress, tmp_path / "report")
    assert all(p.stat().st_size > 0 for p in written)
    back = pd.read_parquet(tmp_path / "report" / "runs.parquet")
    assert len(back) == len(runs) and back["found"].dtype == "boolean"


def test_smoothed_view_counts_runs_without_a_smoothed_path_as_not_found(sweep: Path) -> None:
    runs, _ = collect(sweep)
    view = variant_view(runs, "smoothed")
    assert len(view) == 12  # every counted run: the invalid scenario is left out
    assert view["found"].sum() == 11
    failed = view[view["run_id"] == "rrt-0.2-3-run"].iloc[0]
    assert not failed["found"] and math.isnan(failed["path_length"])


def test_swept_parameters_leave_out_seeds(sweep: Path) -> None:
    runs, _ = collect(sweep)
    assert swept_parameters(runs) == ["env.obstacle_ratio"]


def test_swept_parameters_vary_within_an_environment(sweep: Path) -> None:
    runs, _ = collect(sweep)
    ratio = runs["env.obstacle_ratio"]
    # a map's own size differs between maps, not within one: not swept
    maps = runs.assign(
        env=np.where(ratio == 0.1, "intel_lab", "freiburg"), **{"env.width": np.where(ratio == 0.1, 150, 455)}
    )
    assert swept_parameters(maps) == []
    both = runs.assign(**{"env.width": np.where(runs["seed"] == 1, 50.0, 60.0)})
    assert swept_parameters(both) == ["env.obstacle_ratio", "env.width"]


def test_physical_parameters_leave_out_indices_and_poses(sweep: Path) -> None:
    runs, _ = collect(sweep)
    varied = runs.assign(
        **{
            "env.scenario": runs["seed"].astype(float),
            "env.bucket": runs["seed"] % 2,
            "env.start_yaw": 0.5 * runs["seed"],
            "env.placement": np.where(runs["seed"] == 1, "grid", "random"),  # not numeric
            "env.corridor_radius": 2.0 + runs["seed"],
        }
    )
    quantities, others = physical_parameters(varied)
    assert quantities == ["env.obstacle_ratio", "env.corridor_radius"]  # in column order
    assert sorted(others) == ["env.bucket", "env.scenario", "env.start_yaw"]
    assert others["env.scenario"].startswith("an index") and "pose" in others["env.start_yaw"]


def test_step_values_hold_the_best_cost_until_it_improves() -> None:
    grid = np.array([0.0, 0.1, 0.3, 0.5, 1.0])
    values = step_values(np.array([0.5, 0.1, 0.9]), np.array([55.0, 70.0, 50.0]), grid)
    np.testing.assert_array_equal(values, [np.inf, 70.0, 70.0, 55.0, 50.0])
    np.testing.assert_array_equal(
        step_values(np.array([0.1, 0.2]), np.array([70.0, 80.0]), grid[2:]), [70.0, 70.0, 70.0]
    )
    assert np.isinf(step_values(np.array([]), np.array([]), grid)).all()


def test_summary_statistics_by_swept_parameter_planner_and_variant(sweep: Path) -> None:
    runs, _ = collect(sweep)
    stats = summary_statistics(runs).set_index(["env.obstacle_ratio", "planner", "variant"])
    assert len(stats) == 8  # the swept obstacle ratio is a key of its own
    assert stats.loc[(0.1, "rrt", "raw"), "runs"] == 3
    assert stats.loc[(0.2, "rrt", "raw"), "found"] == pytest.approx(200 / 3)
    assert stats.loc[(0.1, "rrt", "raw"), "collision_free"] == pytest.approx(200 / 3)
    assert stats.loc[(0.1, "rrt", "smoothed"), "collision_free"] == 100
    assert stats.loc[(0.2, "rrt_star", "raw"), "exact"] == pytest.approx(200 / 3)
    low, high = wilson_interval(2, 3)
    assert stats.loc[(0.2, "rrt_star", "raw"), ["success_low", "success_high"]].tolist() == pytest.approx(
        [100 * low, 100 * high]
    )
    assert stats.loc[(0.1, "rrt", "raw"), "planning_time_mean"] == pytest.approx(0.02)
    assert stats.loc[(0.1, "rrt", "smoothed"), "planning_time_mean"] == pytest.approx(0.025)
    # quality over the exact paths only: rrt_star at 0.2 is approximate for seed 2, so its lengths are 51 and 53
    assert stats.loc[(0.2, "rrt_star", "raw"), "path_length_n"] == 2
    assert stats.loc[(0.2, "rrt_star", "raw"), "path_length_std"] == pytest.approx(np.std([51, 53], ddof=1))
    # ... and over the collision-free ones: rrt at 0.1 collides for seed 1 (colliding, not a success): 62 and 63
    assert stats.loc[(0.1, "rrt", "raw"), "path_length_median"] == 62.5
    assert stats.loc[(0.1, "rrt", "raw"), ["success", "colliding", "colliding_paths", "successes"]].tolist() == \
        pytest.approx([200 / 3, 100 / 3, 1, 2])
    assert stats.loc[(0.1, "rrt", "smoothed"), ["success", "colliding_paths"]].tolist() == [100, 0]  # smoothed free
    # the planning time censors the colliding run too: 0.02, 0.03 and > limit
    assert stats.loc[(0.1, "rrt", "raw"), "planning_time_median"] == pytest.approx(0.03)
    # the planning time censors the unsolved run (rrt, 0.2, seed 3) at the limit: median of 0.01, 0.02 and > limit
    assert stats.loc[(0.2, "rrt", "raw"), "planning_time_median"] == pytest.approx(0.02)
    assert stats.loc[(0.2, "rrt", "raw"), "planning_time_n"] == 3
    assert np.isnan(stats.loc[(0.1, "rrt", "raw"), "path_length_low"])  # 3 paths: no 95 % interval
    assert stats.loc[(0.1, "rrt_star", "raw"), "cusps_mean"] == 0


def test_summary_texts(sweep: Path) -> None:
    runs, _ = collect(sweep)
    markdown = summary_markdown(runs)
    # medians with Wilson's interval of the success share (2 of 3: 21-94 %; seed 1 collides), the colliding
    # share and count, then the paper's mean ± std; normalized curvature ratio * seed and AOL 0.01 * seed (median
    # over seeds 2 and 3: 0.25 and 0.025)
    assert ("| 0.1 | rrt | raw | 3 | 67 [21, 94] | 100 | 100 | 67 | 33 (1) | 2 | 62.50 | 0.250 | 0.25 | 0.025 | 0.50 "
            "| 2.10 | 0.030 |" in markdown)
    assert "| 0.2 | rrt_star | raw | 3 | 67 [21, 94] | 100 | 67 | 100 | 0 (0) | 2 | 52.00 |" in markdown
    row = (
        "| 0.1 | rrt | raw | 3 | 67 | 100 | 100 | 67 | 33 (1) | 62.50 ± 0.71 | 0.250 ± 0.071 | 0.25 ± 0.07 "
        "| 0.025 ± 0.007 | 0.50 ± 0.71 | 2.10 ± 0.00 | 0.020 ± 0.010 |"
    )
    assert row in markdown
    assert (
        "| 0.1 | raw | path length (m) | rrt vs rrt_star | 62.50 vs 52.00 | 2 / 3 | mann-whitney | 0.200 |" in markdown
    )
    assert "(none: no pairwise difference is significant at 5 %)" in markdown
    assert "Friedman's test needs 3 planners or more" in markdown
    latex = summary_latex(runs)
    assert (r"0.2 & rrt\_star & raw & $3$ & $67$ & $100$ & $67$ & $100$ & $0 (0)$ & $52.00 \pm 1.41$ & "
            r"$0.200 \pm 0.141$") in latex
    assert r"0.1 & rrt & raw & $3$ & $67 [21, 94]$ & $100$ & $100$ & $67$ & $33 (1)$ & $2$ & $62.50$" in latex
    assert latex.count(r"\begin{tabular}") == 4  # medians, mean ± std, planners' and raw-vs-smoothed comparisons
    assert latex_escape("a_b & 50%") == r"a\_b \& 50\%"


def test_console_summary_rows_are_the_summarys_groups(sweep: Path) -> None:
    text = console_summary(collect(sweep)[0])
    lines = text.splitlines()
    assert lines[0].split() == [
        "env.obstacle_ratio", "planner", "variant", "runs", "success", "%", "found", "%", "exact", "%",
        "collision-free", "%", "colliding", "median", "length", "m", "median", "time", "s",
    ]  # fmt: skip
    # seed 1 collides: not a success, counted as colliding; the median length over seeds 2 and 3
    assert lines[2].split() == ["0.1", "rrt", "raw", "3", "67", "100", "100", "67", "1", "62.50", "0.020"]
    # smoothed: 5 m shorter, always collision free; planning time with the 0.005 s of smoothing
    assert lines[3].split() == ["0.1", "rrt", "smoothed", "3", "100", "100", "100", "100", "0", "57.00", "0.025"]
    # rrt_star at 0.2: the median length over its two exact paths (51 and 53 m; seed 2 is approximate)
    assert lines[8].split() == ["0.2", "rrt_star", "raw", "3", "67", "100", "67", "100", "0", "52.00", "1.000"]
    assert "1 run(s) with status invalid_scenario or error not counted" in lines[-1]
    assert len(lines) == 11


def _two_environments(sweep: Path) -> pd.DataFrame:
    runs, _ = collect(sweep)
    runs.loc[runs["env.obstacle_ratio"] == 0.2, "env"] = "random_forest"
    return runs


def test_console_summary_keeps_environments_apart(sweep: Path) -> None:
    runs = _two_environments(sweep)
    lines = console_summary(runs).splitlines()
    assert lines[0].split()[:4] == ["env", "planner", "variant", "runs"]
    rows = [line.split() for line in lines[2:-1]]
    assert [row[:3] for row in rows] == [
        [env, planner, variant]
        for env in ("random_forest", "random_outdoor")
        for planner in ("rrt", "rrt_star")
        for variant in ("raw", "smoothed")
    ]
    # random_forest (ratio 0.2), rrt: seed 3 fails; lengths 61, 62; times 0.01, 0.02, 0.03 s
    assert rows[0] == ["random_forest", "rrt", "raw", "3", "67", "67", "67", "67", "0", "61.50", "0.020"]
    # random_outdoor (ratio 0.1), rrt: every seed found a path, seed 1's is in collision
    assert rows[4] == ["random_outdoor", "rrt", "raw", "3", "67", "100", "100", "67", "1", "62.50", "0.020"]
    assert not any(line.startswith("(pooled") for line in lines)


def test_console_summary_pools_the_least_important_factor_to_stay_short(sweep: Path) -> None:
    runs = _two_environments(sweep)
    assert console_keys(runs, max_rows=8) == (["env", "planner", "variant"], {})
    assert console_keys(runs, max_rows=4) == (["planner", "variant"], {"env": 2})
    lines = console_summary(runs, max_rows=4).splitlines()
    assert len(lines) == 2 + 4 + 2
    assert lines[2].split() == ["rrt", "raw", "6", "67", "83", "83", "67", "1", "62.00", "0.020"]  # maps pooled
    assert lines[-2] == ("(pooled over env (2 values) to keep within 4 rows; the report's summary.md has every group)")
    steers = runs.assign(steer=np.where(runs["seed"] == 1, "reeds_shepp", "dubins"))
    assert console_keys(steers, max_rows=8) == (["env", "planner", "variant"], {"steer": 2})
    lines = console_summary(steers, max_rows=2).splitlines()
    assert [line.split()[:2] for line in lines[2:4]] == [["rrt", "6"], ["rrt_star", "6"]]  # raw paths only
    assert "pooled over steer (2 values), env (2 values); raw paths only to keep within 2 rows" in lines[-2]


def test_a_run_that_never_started_is_kept_but_not_counted(sweep: Path) -> None:
    record = make_record("rrt", 0.1, 5)
    record.update(
        status="error",
        message="env=random_outdoor: unknown key 'obstacle_ration'",
        scenario={},
        metrics={"raw": empty_metrics(), "smoothed": None},
        progress=[],
        paths={"raw": path_record(), "smoothed": path_record()},
    )
    write_record(record, sweep / "broken")
    runs, _ = collect(sweep)
    row = runs[runs["run_id"] == record["run_id"]]
    assert len(row) == 1 and row["status"].iloc[0] == "error" and pd.isna(row["reference_length"].iloc[0])
    assert record["run_id"] not in set(variant_view(runs, "raw")["run_id"])
    assert "2 run(s) with status invalid_scenario or error not counted" in console_summary(runs)


def test_reading_in_parallel_processes_gives_the_same_tables(sweep: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import benchmr.report.runs_table as table

    serial = collect_records(sweep)
    monkeypatch.setattr(table, "PARALLEL_READ_MIN", 1)
    monkeypatch.setattr(table, "READ_CHUNK", 2)  # several tasks, in order
    monkeypatch.setattr(table.os, "cpu_count", lambda: 2)
    parallel = collect_records(sweep)
    pd.testing.assert_frame_equal(parallel.runs, serial.runs)
    pd.testing.assert_frame_equal(parallel.progress, serial.progress)
    assert parallel.record_count == serial.record_count == 13


def test_the_cache_gives_the_same_tables_and_rereads_changed_files(
    sweep: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import json as json_module

    import benchmr.report.runs_table as table

    collect_records(sweep)
    assert not (sweep / table.CACHE_FOLDER).exists()  # not a sweep folder Hydra made: nothing written into it
    (sweep / "multirun.yaml").write_text("hydra: {}\n")
    first = collect_records(sweep)
    cache = sweep / table.CACHE_FOLDER / "records.json"
    assert cache.is_file() and len(json_module.loads(cache.read_text())["entries"]) == 13
    read: list[Path] = []
    original = table._read_one
    monkeypatch.setattr(table, "_read_one", lambda root, path: read.append(path) or original(root, path))
    again = collect_records(sweep)
    assert read == []  # every file from the cache
    pd.testing.assert_frame_equal(again.runs, first.runs)
    pd.testing.assert_frame_equal(again.progress, first.progress)
    changed = next(record_files(sweep))
    record = json_module.loads(changed.read_text())
    record["message"] = "changed after the first report"
    changed.write_text(json_module.dumps(record))
    third = collect_records(sweep)
    assert read == [changed]
    assert "changed after the first report" in set(third.runs["message"])
    cache.write_text(json_module.dumps({"key": ["another format"], "entries": {}}))
    read.clear()
    collect_records(sweep)
    assert len(read) == 13  # a cache of another format is not used


def test_a_run_held_twice_is_counted_once_with_a_warning(tmp_path: Path) -> None:
    import shutil

    from benchmr.report.runs_table import ReportWarning, collect_records
    from report.report_records import write_sweep

    sweep = write_sweep(tmp_path / "sweep")
    once = collect_records(sweep)
    job = next(p for p in sweep.iterdir() if p.is_dir() and not p.name.startswith("."))
    shutil.copytree(job, sweep / f"copy-of-{job.name}")
    with pytest.warns(ReportWarning, match="a second record of run"):
        twice = collect_records(sweep)
    assert twice.record_count == once.record_count
    assert len(twice.runs) == len(once.runs) and twice.runs["run_id"].is_unique == once.runs["run_id"].is_unique
    assert len(twice.skipped) == sum(1 for _ in job.rglob("record.json"))


def test_a_smoothed_path_that_collides_is_not_a_success_of_the_smoothed_rows(sweep: Path) -> None:
    runs, _ = collect(sweep)
    # rrt, ratio 0.1, seed 2: the raw path is free (status solved), the smoother makes it collide
    runs.loc[(runs["run_id"] == "rrt-0.1-2-run") & (runs["variant"] == "smoothed"), "collision_free"] = False
    stats = summary_statistics(runs).set_index(["env.obstacle_ratio", "planner", "variant"])
    raw, smoothed = stats.loc[(0.1, "rrt", "raw")], stats.loc[(0.1, "rrt", "smoothed")]
    assert raw["colliding_paths"] == 1 and raw["success"] == pytest.approx(200 / 3)  # seed 1's raw path only
    assert smoothed["colliding_paths"] == 1 and smoothed["success"] == pytest.approx(200 / 3)
    assert smoothed["path_length_n"] == 2  # seeds 1 and 3 (56 and 58 m): the colliding smoothed path left out
    assert smoothed["path_length_median"] == pytest.approx(57.0)
    assert runs.loc[runs["run_id"] == "rrt-0.1-2-run", "status"].unique().tolist() == ["solved"]
