"""The report stage end to end: generate_report and the benchmr-report command."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from benchmr.records import write_record
from benchmr.report import FIGURES, generate_report, main
from benchmr.report.runs_table import collect
from report.report_records import make_record, write_sweep


@pytest.fixture(scope="module")
def full_report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """(sweep folder, report folder) of the synthetic sweep with every figure."""
    sweep = write_sweep(tmp_path_factory.mktemp("full") / "sweep")
    return sweep, generate_report(sweep)


def test_every_figure_applies_to_the_synthetic_sweep(full_report: tuple[Path, Path]) -> None:
    sweep, folder = full_report
    assert folder == sweep / "report"
    drawn = [name for name in FIGURES if name != "critical_difference"]  # two planners: no Friedman ranks
    for name in drawn:
        png, pdf = folder / f"{name}.png", folder / f"{name}.pdf"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000, name
        assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 1000, name
    index = (folder / "index.md").read_text()
    assert "## Left out\n\n- **critical_difference**: Friedman's test needs 3 planners or more" in index
    for name in drawn:
        assert f"[{name}.png]({name}.png)" in index
    assert "13 records read (13 runs, 11 with a smoothed path)" in index
    assert "Hardware: testhost (test cpu)" in index


def test_tables_are_written_and_read_back(full_report: tuple[Path, Path]) -> None:
    sweep, folder = full_report
    runs, progress = collect(sweep)
    back = pd.read_parquet(folder / "runs.parquet")
    pd.testing.assert_frame_equal(back, runs, check_dtype=False)
    assert len(pd.read_csv(folder / "runs.csv")) == len(runs) == 24
    assert len(pd.read_parquet(folder / "progress.parquet")) == len(progress) == 18
    assert "| 0.1 | rrt_star | smoothed | 3 | 100 [44, 100] |" in (folder / "summary.md").read_text()
    assert (folder / "summary.tex").read_text().startswith("% benchmr summary")


def test_figures_the_data_cannot_support_are_noted_not_drawn(tmp_path: Path) -> None:
    sweep = tmp_path / "sweep"
    for seed in (1, 2):
        write_record(make_record("rrt", 0.1, seed), sweep / f"seed={seed}")
    stale = sweep / "report" / "anytime.png"  # left by an earlier report, when the figure applied
    stale.parent.mkdir(parents=True)
    stale.write_bytes(b"old")
    folder = generate_report(sweep, figures=["success", "anytime", "metric_vs_parameter"])
    index = (folder / "index.md").read_text()
    assert (folder / "success.png").is_file()
    assert not (folder / "anytime.png").exists() and not (folder / "metric_vs_parameter.pdf").exists()
    left_out = index.split("## Left out", 1)[1]
    assert "**anytime**: no anytime progress" in left_out
    assert "**metric_vs_parameter**: no physical environment parameter (a numeric quantity) varies" in left_out
    assert not (folder / "summary.md").exists()  # not asked for


def test_unknown_figure_names_are_refused_with_the_valid_ones(sweep: Path) -> None:
    with pytest.raises(ValueError, match=r"unknown name 'sucess'; valid names are: success, distributions"):
        generate_report(sweep, figures=["sucess"])


def test_main_end_to_end(sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    output = tmp_path / "out"
    assert main([str(sweep), "--figures", "success,summary", "--output", str(output)]) == 0
    printed = capsys.readouterr().out
    assert "rrt_star" in printed and f"report: {output / 'index.html'} (index.md beside it)" in printed
    assert sorted(p.name for p in output.iterdir()) == sorted(
        [
            ".figures.json",  # the figures' keys: an unchanged figure is not redrawn
            "index.html",
            "index.md",
            "progress.csv",
            "progress.parquet",
            "runs.csv",
            "runs.parquet",
            "success.pdf",
            "success.png",
            "summary.md",
            "summary.tex",
        ]
    )
    assert not (sweep / "report").exists()


def test_main_fails_clearly(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(tmp_path / "absent")]) == 1
    assert "no such sweep folder" in capsys.readouterr().err
    record = make_record("rrt", 0.1, 1)
    record["schema_version"] = 99
    path = tmp_path / "old" / "job" / "record.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps(record))
    assert main([str(tmp_path / "old")]) == 1
    assert f"{path}: schema_version 99" in capsys.readouterr().err


def test_main_writes_the_planner_arena_database_and_ompl_logs(
    sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import sqlite3

    database, logs = tmp_path / "arena" / "sweep.db", tmp_path / "logs"
    arguments = [str(sweep), "--figures", "summary", "--output", str(tmp_path / "out")]
    assert main([*arguments, "--plannerarena", str(database), "--ompl-log", str(logs)]) == 0
    captured = capsys.readouterr()
    printed = captured.out
    assert f"Planner Arena database: {database}" in printed and f"OMPL benchmark logs: 2 in {logs}" in printed
    progress = captured.err.splitlines()  # what it was doing, on stderr
    assert progress[0].startswith("benchmr-report: read 13 records (") and progress[0].endswith(" s)")
    assert any(line.startswith("benchmr-report: computed the summary and its tests") for line in progress)
    with sqlite3.connect(database) as connection:
        # two experiments (obstacle ratios 0.1 and 0.2), 12 counted runs and the invalid scenario
        assert connection.execute("SELECT COUNT(*) FROM experiments").fetchone() == (2,)
        assert connection.execute("SELECT COUNT(*) FROM runs").fetchone() == (13,)
        assert connection.execute("SELECT COUNT(*) FROM runs WHERE status = 1").fetchone() == (1,)
    assert sorted(p.name for p in logs.iterdir()) == ["000.log", "001.log"]


def test_a_second_report_keeps_unchanged_figures_and_redraws_changed_ones(sweep: Path, tmp_path: Path) -> None:
    from benchmr.records import read_record, write_record

    first: list[str] = []
    items = ["success", "time_split", "summary"]
    folder = generate_report(sweep, figures=items, output=tmp_path / "r", progress=first.append)
    assert any(line.startswith("drew success") for line in first)
    stamp = (folder / "success.png").stat().st_mtime_ns
    again: list[str] = []
    generate_report(sweep, figures=items, output=tmp_path / "r", progress=again.append)
    assert any(line.startswith("kept success") for line in again)
    assert any(line.startswith("kept summary") for line in again) and (folder / "summary.md").is_file()
    assert (folder / "success.png").stat().st_mtime_ns == stamp
    generate_report(sweep, figures=["success"], output=tmp_path / "r", width=3.5, progress=again.append)
    assert any(line.startswith("drew success") for line in again)  # another width: redrawn
    path = next(sweep.rglob("record.json"))
    record = read_record(path)
    record["seed"] = 99
    write_record(record, path.parent)
    changed: list[str] = []
    generate_report(sweep, figures=["success"], output=tmp_path / "r", width=3.5, progress=changed.append)
    assert any(line.startswith("drew success") for line in changed)


def test_the_width_and_jobs_options_are_checked(sweep: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main([str(sweep), "--width", "three"])
    assert "--width" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main([str(sweep), "--jobs", "0"])
    assert "--jobs: expected a number of processes of 1 or more, got 0" in capsys.readouterr().err
