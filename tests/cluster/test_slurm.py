"""The cluster path against a real single-node Slurm (scripts/slurm/start.sh): a normal sweep, a job cancelled
mid-sweep and Ctrl-C. Skipped, with the reason, where no Slurm answers."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest


def _slurm_reason() -> str | None:
    if shutil.which("sbatch") is None or shutil.which("sacct") is None:
        return "no Slurm here (sbatch, sacct): apt-get install slurm-wlm munge slurmdbd mariadb-server, then " \
               "scripts/slurm/start.sh"
    try:
        info = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, timeout=10, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return "sinfo does not answer: start Slurm with scripts/slurm/start.sh"
    if "idle" not in info.stdout and "mix" not in info.stdout and "alloc" not in info.stdout:
        return f"no Slurm node is up (sinfo: {info.stdout.strip() or info.stderr.strip()}): scripts/slurm/start.sh"
    return None


REASON = _slurm_reason()
pytestmark = [pytest.mark.slow, pytest.mark.skipif(REASON is not None, reason=REASON or "")]

BENCHMR = [sys.executable, "-c", "from benchmr.app import main; main()"]
SLURM = ["hydra/launcher=submitit_slurm", "hydra.launcher.partition=cpu", "hydra.launcher.cpus_per_task=1",
         "hydra.launcher.timeout_min=10", "hydra.sweep.dir=sweep"]
FAST = ["-m", "env=random_outdoor", "env.width=20", "env.height=20", "env.obstacle_ratio=0.05", "robot=point",
        "steer=linear", "report.figures=[summary]", *SLURM]


def environment() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}


def records_below(folder: Path) -> dict[str, dict]:
    return {str(p.relative_to(folder)): json.loads(p.read_text()) for p in folder.rglob("record.json")}


def _wait_for(condition, timeout: float = 180) -> None:  # type: ignore[no-untyped-def]
    deadline = time.time() + timeout
    while not condition():
        if time.time() > deadline:
            raise AssertionError("timed out waiting")
        time.sleep(0.2)


def _queued(ids: list[str]) -> list[str]:
    out = subprocess.run(["squeue", "-h", "-o", "%i"], capture_output=True, text=True, check=False).stdout.split()
    return [i for i in out if any(i.startswith(j) for j in ids)]


def test_sweep_on_slurm_writes_records_markers_and_resumes(tmp_path: Path) -> None:
    arguments = [*FAST, "planner=rrt,kpiece", "time_limit=0.1", "control.runs=2"]
    result = subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=tmp_path, timeout=600,
                            check=False, env=environment())
    assert result.returncode == 0, result.stderr[-3000:]
    assert "submitted" in result.stdout and "slurm jobs" in result.stdout
    assert len(records_below(tmp_path / "sweep")) == 4
    assert len(list((tmp_path / "sweep").rglob(".benchmr-job.json"))) == 2
    mtimes = {p: p.stat().st_mtime_ns for p in (tmp_path / "sweep").rglob("record.json")}
    again = subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=tmp_path, timeout=600,
                           check=False, env=environment())
    # "2 already done", unless a config file changed in between (then the jobs run and skip every record)
    assert again.returncode == 0, again.stderr[-3000:]
    assert {p: p.stat().st_mtime_ns for p in mtimes} == mtimes


SLOW = ["planner=rrt_star,informed_rrt_star", "time_limit=0.5", "control.runs=12", "hydra.sweeper.split=false"]


def test_cancelled_job_is_reported_and_the_rest_finishes(tmp_path: Path) -> None:
    arguments = [*FAST, *SLOW]
    process = subprocess.Popen([*BENCHMR, *arguments], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=tmp_path, env=environment())
    sweep = tmp_path / "sweep"
    _wait_for(lambda: len(list(sweep.rglob("record.json"))) >= 1)
    array = sorted(p.name for p in (sweep / ".submitit").iterdir() if "_" in p.name)
    assert array, "no array task folders under .submitit/"
    subprocess.run(["scancel", array[-1]], check=True)
    _, stderr = process.communicate(timeout=600)
    assert process.returncode == 1, stderr[-3000:]
    assert "Traceback" not in stderr
    assert "left no record" in stderr
    assert f"slurm job {array[-1]}" in stderr
    assert len(list(sweep.rglob(".benchmr-job.json"))) == 1  # the job that finished wrote its marker
    assert (sweep / "report" / "summary.md").is_file()


def test_ctrl_c_cancels_the_submitted_jobs(tmp_path: Path) -> None:
    arguments = [*FAST, *SLOW]
    process = subprocess.Popen([*BENCHMR, *arguments], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=tmp_path, env=environment())
    sweep = tmp_path / "sweep"
    _wait_for(lambda: len(list(sweep.rglob("record.json"))) >= 1)
    ids = sorted(p.name for p in (sweep / ".submitit").iterdir() if "_" in p.name)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr[-3000:]
    assert "cancelled" in stderr and "run the same command again to resume" in stderr
    _wait_for(lambda: not _queued(ids), timeout=60)
