"""Versioned results: an experiment file's sweep writes ``outputs/sweeps/<name>/v<version>``; editing a config and
rerunning keeps every earlier record (moved to ``superseded/``, listed in the report); a new version starts a new
folder and leaves the old one untouched, byte for byte."""

from __future__ import annotations

import hashlib
import subprocess
import sys
from pathlib import Path

from sweep_runs import benchmr, environment, records_below, user_planner

from benchmr.app import default_sweep_dir, version_folder
from benchmr.components import ConfigError
from benchmr.report.generate import sweep_folder

EXPERIMENT = """# @package _global_
experiment: {{name: mine, version: {version}}}
defaults:
  - override /env: random_outdoor
  - override /robot: point
  - override /steer: linear
env: {{width: 20, height: 20, obstacle_ratio: 0.05}}
time_limit: 0.1
control: {{seeds: [0, 1]}}
report: {{figures: [summary]}}
hydra:
  sweeper:
    params:
      planner: my_rrt
"""


def _tree(folder: Path) -> dict[str, str]:
    """Every file below ``folder`` (hidden ones too) and the digest of its bytes."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _records(folder: Path) -> dict[str, dict]:
    return {name: r for name, r in records_below(folder).items() if not name.startswith("superseded/")}


def test_edit_and_version_bump_keep_every_earlier_record(tmp_path: Path) -> None:
    text = (Path(__file__).resolve().parents[1] / "conf" / "planner" / "rrt.yaml").read_text()
    assert "range: 0" in text
    user_planner(tmp_path, "my_rrt", text)
    (tmp_path / "sweeps").mkdir()
    (tmp_path / "sweeps" / "mine.yaml").write_text(EXPERIMENT.format(version=1))
    first = benchmr("-m", "+sweep=mine", cwd=tmp_path)
    assert first.returncode == 0, first.stderr[-3000:]
    one = tmp_path / "outputs" / "sweeps" / "mine" / "v1"
    before = _records(one)
    assert len(before) == 2 and all(r["config"]["planner"]["params"]["range"] == 0 for r in before.values())

    # within a version: an edited planner file re-runs its runs; the old records are kept and listed
    user_planner(tmp_path, "my_rrt", text.replace("range: 0", "range: 3"))
    second = benchmr("-m", "+sweep=mine", cwd=tmp_path)
    assert second.returncode == 0, second.stderr[-3000:]
    found = records_below(one)
    kept = {name: r for name, r in found.items() if name.startswith("superseded/")}
    assert sorted(r["run_id"] for r in kept.values()) == sorted(r["run_id"] for r in before.values())
    assert all(r["config"]["planner"]["params"]["range"] == 3 for r in _records(one).values())
    index = (one / "report" / "index.md").read_text()
    assert "## Superseded records" in index
    assert sum(1 for line in index.splitlines() if line.startswith("- `superseded/") and "changed" in line) == 2
    assert "Superseded records" in (one / "report" / "index.html").read_text()

    # a new version: a new folder; version 1's is untouched, byte for byte
    snapshot = _tree(one)
    (tmp_path / "sweeps" / "mine.yaml").write_text(EXPERIMENT.format(version=2))
    third = benchmr("-m", "+sweep=mine", cwd=tmp_path)
    assert third.returncode == 0, third.stderr[-3000:]
    assert _tree(one) == snapshot
    two = tmp_path / "outputs" / "sweeps" / "mine" / "v2"
    assert len(_records(two)) == 2
    assert all(r["config"]["experiment"]["version"] == 2 for r in _records(two).values())

    # benchmr-report on the experiment's folder reports its newest version, and says so
    report = subprocess.run([sys.executable, "-c", "import sys; from benchmr.report import main; sys.exit(main())",
                             "outputs/sweeps/mine"], cwd=tmp_path,
                            capture_output=True, text=True, env=environment(), timeout=300, check=False)
    assert report.returncode == 0, report.stderr[-3000:]
    assert "reporting the newest, v2 (the others: v1" in report.stderr
    assert (two / "report" / "summary.md").is_file()
    assert _tree(one) == snapshot


def test_sweep_folder_names_the_version() -> None:
    folder = default_sweep_dir(["-m", "+sweep=quickstart", "experiment.version=3"])
    assert folder == "outputs/sweeps/quickstart${benchmr_version_folder:${experiment.version}}"
    assert version_folder(2) == "/v2" and version_folder("2b") == "/v2b" and version_folder(None) == ""
    for bad in ("../x", "a/b", ".hidden", ""):
        try:
            version_folder(bad)
        except ConfigError as exc:
            assert "experiment.version" in str(exc)
        else:
            raise AssertionError(f"{bad!r} accepted")


def test_report_of_the_old_layout_and_of_versions(tmp_path: Path) -> None:
    """A folder of the layout before versions is its own sweep; one holding versions gives the newest, numerically
    (v10 after v9); a version folder inside an old folder is not read as the old folder's records."""
    assert sweep_folder(tmp_path) == (tmp_path, None)
    for name in ("v9", "v10", "v2"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "multirun.yaml").write_text("hydra: {}\n")
    (tmp_path / "vague").mkdir()  # not a version: no multirun.yaml
    chosen, line = sweep_folder(tmp_path)
    assert chosen == tmp_path / "v10"
    assert line is not None and "v2, v9" in line
    from benchmr.report.runs_table import record_files

    (tmp_path / "v9" / "job").mkdir()
    (tmp_path / "v9" / "job" / "record.json").write_text("{}")
    (tmp_path / "vague" / "record.json").write_text("{}")
    assert [p.relative_to(tmp_path).as_posix() for p in record_files(tmp_path)] == ["vague/record.json"]
