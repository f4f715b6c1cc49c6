"""The command line: composition errors are clear, one run prints a summary and writes a record."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

BENCHMR = [sys.executable, "-c", "from benchmr.app import main; main()"]


def benchmr(*arguments: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=cwd, timeout=120, check=False)


def test_unknown_option_lists_the_choices(tmp_path: Path) -> None:
    result = benchmr("planner=rtt", cwd=tmp_path)
    assert result.returncode != 0
    assert "planner/rtt" in result.stderr
    assert "rrt_star" in result.stderr and "kpiece" in result.stderr


def test_misspelt_key_fails_at_composition(tmp_path: Path) -> None:
    result = benchmr("planner=rrt", "planner.params.rang=3", cwd=tmp_path)
    assert result.returncode != 0
    assert "rang" in result.stderr
    assert not (tmp_path / "outputs").exists() or not list((tmp_path / "outputs").rglob("record.json"))


def test_one_run_from_the_command_line(tmp_path: Path) -> None:
    result = benchmr("env=random_outdoor", "robot=point", "planner=rrt", "steer=dubins", "time_limit=0.3",
                     "seed=1", "hydra.run.dir=run", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "record.json" in result.stdout and "rrt+dubins" in result.stdout
    record = json.loads((tmp_path / "run" / "record.json").read_text())
    assert record["status"] in ("solved", "approximate", "failed")
    assert record["components"]["steer"]["params"]["turning_radius"] == 4.0


def test_single_run_with_an_error_exits_2_and_keeps_its_record(tmp_path: Path) -> None:
    result = benchmr("env=random_outdoor", "robot=point", "planner=rrt", "time_limit=-1", "hydra.run.dir=run",
                     cwd=tmp_path)
    assert result.returncode == 2
    assert "[error]" in result.stdout and "time_limit" in result.stdout
    assert json.loads((tmp_path / "run" / "record.json").read_text())["status"] == "error"


def test_a_bad_reuse_process_value_is_one_line_and_exit_2(tmp_path: Path) -> None:
    result = benchmr("env=random_outdoor", "robot=point", "planner=rrt", "control.reuse_process=maybe",
                     "hydra.run.dir=run", cwd=tmp_path)
    assert result.returncode == 2
    assert "control.reuse_process: expected true or false, got 'maybe'" in result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "run" / "record.json").exists()


def test_error_records_are_retried_others_kept(compose_run, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from benchmr.app import run_job

    cfg, choices = compose_run("env=random_outdoor", "env.width=20", "env.height=20", "robot=point", "planner=rrt",
                               "steer=linear", "time_limit=0.2", "control.seeds=[0,1]", "control.quiet=true")
    first = run_job(cfg, choices, tmp_path)
    error_path = tmp_path / "seed=1" / "record.json"
    broken = json.loads(error_path.read_text())
    broken["status"] = "error"
    error_path.write_text(json.dumps(broken))
    kept = (tmp_path / "seed=0" / "record.json").stat().st_mtime_ns
    second = run_job(cfg, choices, tmp_path)
    assert (tmp_path / "seed=0" / "record.json").stat().st_mtime_ns == kept
    assert second[0] == first[0]
    assert second[1]["status"] != "error"
