"""A result bundle (``benchmr-report --bundle``): written, moved elsewhere, redrawn from alone, the same summary."""

from __future__ import annotations

import shutil
import sqlite3
import tarfile
from pathlib import Path

import pytest

from benchmr.report.bundle import DATABASE_FILE, LOCK_FILE, README_FILE, package_lock
from benchmr.report.generate import main

FIGURES = ["--figures", "summary", "--jobs", "1"]


def _summary(folder: Path) -> str:
    return (folder / "report" / "summary.md").read_text()


@pytest.mark.parametrize("archive", [False, True])
def test_bundle_moved_elsewhere_redraws_the_same_summary(sweep: Path, tmp_path: Path, archive: bool,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    (sweep / "multirun.yaml").write_text("hydra:\n  overrides:\n    task: [+sweep=mine]\n  runtime:\n"
                                         f"    config_sources: [{{path: 'file://{tmp_path / 'paper'}'}}]\n")
    (tmp_path / "paper").mkdir()
    (tmp_path / "paper" / "mine.yaml").write_text("# @package _global_\nexperiment: {name: mine, version: 1}\n")
    aside = sweep / "superseded" / "2026-01-01T00-00-00Z" / "env.obstacle_ratio=0.1,planner=rrt" / "seed=1"
    aside.mkdir(parents=True)
    shutil.copy(sweep / "env.obstacle_ratio=0.1,planner=rrt" / "seed=1" / "record.json", aside)
    (aside.parents[1] / "reasons.txt").write_text("env.obstacle_ratio=0.1,planner=rrt/seed=1/record.json: changed\n")
    assert main([str(sweep), *FIGURES]) == 0
    original = _summary(sweep)

    target = tmp_path / ("out.tar.gz" if archive else "out")
    assert main([str(sweep), *FIGURES, "--bundle", str(target)]) == 0
    assert f"bundle: {target}" in capsys.readouterr().out
    assert target.is_file() if archive else target.is_dir()
    assert not (tmp_path / "out").exists() or not archive  # the archive only
    elsewhere = tmp_path / "reader"
    elsewhere.mkdir()
    moved = Path(shutil.move(str(target), elsewhere / target.name.replace("out", "got")))
    shutil.rmtree(sweep)  # the author's folder and experiment file are gone
    shutil.rmtree(tmp_path / "paper")

    assert main([str(moved), *FIGURES]) == 0
    folder = elsewhere / "got"
    assert _summary(folder) == original
    assert len(list(folder.rglob("record.json"))) == 14  # 13 records and the superseded one
    assert "mine.yaml" in (folder / "report" / "index.html").read_text()  # the bundled experiment file, shown
    assert "Superseded records" in (folder / "report" / "index.md").read_text()
    lock = (folder / LOCK_FILE).read_text()
    assert "numpy==" in lock and "pandas==" in lock and lock.startswith("# python ")
    assert (folder / README_FILE).is_file()
    with sqlite3.connect(folder / DATABASE_FILE) as connection:
        assert connection.execute("SELECT COUNT(*) FROM runs").fetchone() == (13,)
    if archive:
        with tarfile.open(moved) as opened:
            assert {Path(name).parts[0] for name in opened.getnames()} == {"out"}
            assert not any(".benchmr-report-cache" in name or name.endswith("/.lock") for name in opened.getnames())


def test_bundle_refuses_an_existing_folder_or_one_inside_the_sweep(sweep: Path, tmp_path: Path,
                                                                   capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("")
    assert main([str(sweep), *FIGURES, "--bundle", str(tmp_path / "full")]) == 1
    assert "exists and is not an empty folder" in capsys.readouterr().err
    assert main([str(sweep), *FIGURES, "--bundle", str(sweep / "inside")]) == 1
    assert "outside the sweep folder" in capsys.readouterr().err
    assert not (sweep / "inside").exists()


def test_archive_that_is_not_a_bundle_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "a" / "b").mkdir(parents=True)
    with tarfile.open(tmp_path / "x.tar.gz", "w:gz") as archive:
        archive.add(tmp_path / "a", arcname="a")
    assert main([str(tmp_path / "x.tar.gz")]) == 1
    assert "not a benchmr bundle" in capsys.readouterr().err


def test_package_lock_lists_every_distribution_once() -> None:
    lines = [line for line in package_lock().splitlines() if not line.startswith("#")]
    names = [line.split("==")[0].lower().replace("_", "-") for line in lines]
    assert len(names) == len(set(names)) and "benchmr" in names
