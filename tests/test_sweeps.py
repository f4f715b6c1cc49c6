"""Sweeps: a small multirun end to end, resume, experiment files, and the submitit launcher."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra

from benchmr.app import default_sweep_dir
from benchmr.components import CONF_DIR

REPOSITORY = Path(__file__).resolve().parents[1]
SWEEP_FILES = sorted(p.stem for p in (REPOSITORY / "sweeps").glob("*.yaml"))
BENCHMR = [sys.executable, "-c", "from benchmr.app import main; main()"]
SMALL = ["-m", "env=random_outdoor", "env.width=20", "env.height=20", "env.obstacle_ratio=0.05", "robot=point",
         "steer=reeds_shepp", "planner=rrt,kpiece", "time_limit=0.2", "control.seeds=[0,1]", "hydra.launcher.n_jobs=2",
         "report.figures=[success,summary]"]


def benchmr(*arguments: str, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    environment = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    return subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=cwd, timeout=timeout,
                          check=False, env=environment)


def records_below(folder: Path) -> dict[str, dict]:
    return {str(p.relative_to(folder)): json.loads(p.read_text()) for p in folder.rglob("record.json")}


def test_small_sweep_end_to_end_and_resume(tmp_path: Path) -> None:
    result = benchmr(*SMALL, "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    sweep = tmp_path / "sweep"
    records = records_below(sweep)
    assert len(records) == 4, sorted(records)
    assert {r["components"]["planner"]["name"] for r in records.values()} == {"rrt", "kpiece"}
    assert all("seed=" in name for name in records)
    assert "4/4 runs" in result.stdout
    assert (sweep / "report" / "runs.csv").is_file()
    assert (sweep / "report" / "success.png").stat().st_size > 1000
    assert "kpiece" in result.stdout and "median" in result.stdout

    # resume: nothing to do
    again = benchmr(*SMALL, "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-3000:]
    assert "2 jobs, 2 already done, 0 to run" in again.stdout
    assert records_below(sweep) == records

    # delete two records: exactly those run again, the others stay untouched
    deleted = sorted(records)[:2]
    for name in deleted:
        (sweep / name).unlink()
    mtimes = {name: (sweep / name).stat().st_mtime_ns for name in records if name not in deleted}
    third = benchmr(*SMALL, "hydra.sweep.dir=sweep", "hydra.launcher.n_jobs=1", cwd=tmp_path)
    assert third.returncode == 0, third.stderr[-3000:]
    assert third.stdout.count("record.json") == 2
    after = records_below(sweep)
    assert sorted(after) == sorted(records)
    assert {name: (sweep / name).stat().st_mtime_ns for name in mtimes} == mtimes
    for name in deleted:
        assert after[name]["run_id"] == records[name]["run_id"]


@pytest.mark.parametrize("name", SWEEP_FILES)
def test_every_sweep_file_composes(name: str) -> None:
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"+sweep={name}"], return_hydra_config=True)
    GlobalHydra.instance().clear()
    assert cfg.experiment.name == name
    assert cfg.experiment.version >= 1
    assert cfg.hydra.sweeper.params, "an experiment file sweeps at least one axis"
    assert float(cfg.time_limit) > 0
    from benchmr.report.generate import report_items

    assert report_items(list(cfg.report.figures)) == list(cfg.report.figures)


@pytest.mark.parametrize("name", [n for n in SWEEP_FILES if n != "quickstart"])
def test_paper_scale_is_one_override_away(name: str) -> None:
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        reduced = compose(config_name="config", overrides=[f"+sweep={name}"])
        paper = compose(config_name="config", overrides=[f"+sweep={name}", "experiment.scale=paper"])
    GlobalHydra.instance().clear()
    # the paper's scale is larger in maps, time or seeds (a reduced scale may run more seeds than the paper, so that
    # its paired tests see the effect at shorter limits: smoothing_vs_optimizing)
    larger = [len(paper.control.seeds) > len(reduced.control.seeds), paper.time_limit > reduced.time_limit]
    if "width" in reduced.env:  # generated grids grow; fixed worlds (parking, Moving AI) get more seeds and time
        assert paper.env.width >= reduced.env.width
        larger.append(paper.env.width > reduced.env.width)
    assert any(larger)
    assert len(paper.control.seeds) >= 5  # every figure of the paper has at least 5 runs per configuration


def test_user_sweep_folder_is_found(tmp_path: Path) -> None:
    (tmp_path / "sweeps").mkdir()
    (tmp_path / "sweeps" / "mine.yaml").write_text(
        "# @package _global_\nexperiment: {name: mine, version: 1}\ntime_limit: 0.25\n")
    result = benchmr("+sweep=mine", "--cfg", "job", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "time_limit: 0.25" in result.stdout


def test_sweep_folder_is_named_from_the_command() -> None:
    versioned = "outputs/sweeps/quickstart${benchmr_version_folder:${experiment.version}}"  # /v<version>
    assert default_sweep_dir(["-m", "+sweep=quickstart"]) == versioned
    assert default_sweep_dir(["-m", "+sweep=quickstart", "hydra.launcher.n_jobs=4", "control.seeds=[1]"]) == versioned
    one = default_sweep_dir(["-m", "planner=rrt,kpiece", "steer=dubins"])
    assert one == default_sweep_dir(["-m", "steer=dubins", "planner=rrt,kpiece"])
    assert one != default_sweep_dir(["-m", "planner=rrt", "steer=dubins"])


def test_submitit_local_smoke(tmp_path: Path) -> None:
    result = benchmr("-m", "env=random_outdoor", "env.width=20", "env.height=20", "robot=point", "planner=rrt",
                     "steer=linear", "time_limit=0.2", "seed=0,1", "hydra/launcher=submitit_local",
                     "hydra.launcher.timeout_min=5", "hydra.sweep.dir=sweep", "report.figures=[summary]",
                     cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    records = records_below(tmp_path / "sweep")
    assert len(records) == 2
    assert all(r["status"] in ("solved", "approximate", "failed") for r in records.values())


def test_unknown_experiment_lists_the_shipped_ones(tmp_path: Path) -> None:
    result = benchmr("-m", "+sweep=nosuch", cwd=tmp_path)
    assert result.returncode == 2  # a composition error: one line (benchmr.cli), as the README says
    assert "Could not find 'sweep/nosuch' (available: " in result.stderr and len(result.stderr.splitlines()) == 1
    assert all(name in result.stderr for name in SWEEP_FILES)
