"""The cluster path against a real single-node Slurm (scripts/slurm/start.sh): a normal sweep, a job cancelled
mid-sweep and Ctrl-C. Skipped, with the reason, where no Slurm answers."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
from sweep_runs import BENCHMR, environment, records_below, wait_for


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

SLURM = ["hydra/launcher=submitit_slurm", "hydra.launcher.partition=cpu", "hydra.launcher.cpus_per_task=1",
         "hydra.launcher.timeout_min=10", "hydra.sweep.dir=sweep"]
FAST = ["-m", "env=random_outdoor", "env.width=20", "env.height=20", "env.obstacle_ratio=0.05", "robot=point",
        "steer=linear", "report.figures=[summary]", *SLURM]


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
    wait_for(lambda: len(list(sweep.rglob("record.json"))) >= 1)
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
    wait_for(lambda: len(list(sweep.rglob("record.json"))) >= 1)
    ids = sorted(p.name for p in (sweep / ".submitit").iterdir() if "_" in p.name)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr[-3000:]
    assert "cancelled" in stderr and "run the same command again to resume" in stderr
    wait_for(lambda: not _queued(ids), timeout=60)


def _sleeper(folder: Path, duration_s: float) -> dict[str, str]:
    """A user planner that plans ``duration_s`` (sleeping); returns the environment that finds it (tests/fakes)."""
    (folder / "conf" / "planner").mkdir(parents=True, exist_ok=True)
    (folder / "conf" / "planner" / "sleeper.yaml").write_text(
        f"_target_: fakes.SleepingPlanner\nduration_s: {duration_s}\n")
    return environment()


def _states(ids: list[str]) -> dict[str, str]:
    out = subprocess.run(["squeue", "-h", "-r", "-o", "%i %T"], capture_output=True, text=True,
                         check=False).stdout.split("\n")
    return {line.split()[0]: line.split()[1] for line in out if line.strip() and
            any(line.split()[0].startswith(i) for i in ids)}


def test_a_rerun_does_not_submit_jobs_that_still_run(tmp_path: Path) -> None:
    """The parent died; its jobs run on. A rerun submits nothing for them, says so, and exits 1."""
    env = _sleeper(tmp_path, 2.0)
    arguments = [*FAST, "planner=sleeper,rrt", "time_limit=5", "control.runs=8", "hydra.sweeper.split=false"]
    process = subprocess.Popen([*BENCHMR, *arguments], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=tmp_path, env=env)
    sweep = tmp_path / "sweep"
    wait_for(lambda: (sweep / ".submitted.json").is_file())
    ids = list(json.loads((sweep / ".submitted.json").read_text()))
    process.kill()
    process.communicate(timeout=30)
    try:
        assert _queued([i.partition("_")[0] for i in ids])
        again = subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=tmp_path, timeout=300,
                               check=False, env=env)
        assert "still queued or running on the cluster" in again.stdout
        assert "not submitted again" in again.stderr
        assert "submitted" not in again.stdout.replace("not submitted again", "")
        assert again.returncode == 1, again.stderr[-3000:]
        assert set(json.loads((sweep / ".submitted.json").read_text())) == set(ids)  # nothing new submitted
    finally:
        subprocess.run(["scancel", *{i.partition("_")[0] for i in ids}], check=False)
        wait_for(lambda: not _queued([i.partition("_")[0] for i in ids]), timeout=120)


def _job_pythons(job_id: str) -> list[int]:
    """The pids of the Python processes that run Slurm job ``job_id`` (submitit's ``_submit``), not the runs'
    forked children."""
    base, _, task = job_id.partition("_")
    found: dict[int, int] = {}  # pid -> parent pid, of the job's processes (a run's forked child looks the same)
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            command = (entry / "cmdline").read_bytes()
            environ = (entry / "environ").read_bytes()
            parent = int((entry / "status").read_text().split("PPid:\t", 1)[1].split()[0])
        except (OSError, IndexError, ValueError):
            continue
        program = Path(command.split(b"\0")[0].decode(errors="replace")).name
        if program.startswith("python") and b"submitit.core._submit" in command and \
                f"SLURM_ARRAY_JOB_ID={base}".encode() in environ and \
                f"SLURM_ARRAY_TASK_ID={task}".encode() in environ:
            found[int(entry.name)] = parent
    top = [pid for pid, parent in found.items() if parent not in found]
    assert top, f"no Python process of job {job_id}"
    return top


def test_scancel_ends_a_running_job_at_once(tmp_path: Path) -> None:
    """submitit ignores SIGTERM; benchmr's job does not: scancel ends it before Slurm's SIGKILL (KillWait 30 s)."""
    env = _sleeper(tmp_path, 20.0)
    arguments = [*FAST, "planner=sleeper", "time_limit=30", "control.runs=3"]
    process = subprocess.Popen([*BENCHMR, *arguments], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=tmp_path, env=env)
    sweep = tmp_path / "sweep"
    try:
        wait_for(lambda: (sweep / ".submitted.json").is_file())
        ids = list(json.loads((sweep / ".submitted.json").read_text()))
        wait_for(lambda: "RUNNING" in _states(ids).values())
        time.sleep(3.0)  # inside its first run
        running = [i for i, state in _states(ids).items() if state == "RUNNING"]
        jobs = _job_pythons(running[0])
        cancelled = time.time()
        for pid in jobs:  # what the job's own processes get from scancel (the runs' children aside)
            os.kill(pid, signal.SIGTERM)
        wait_for(lambda: _states([running[0]]).get(running[0]) != "RUNNING", timeout=60)
        assert time.time() - cancelled < 15
    finally:
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=120)


def test_a_job_at_its_time_limit_is_requeued_and_finishes(tmp_path: Path) -> None:
    """hydra/launcher=slurm requeues a job that Slurm signals before its time limit; the requeued job skips the
    runs it recorded, so every run ends with one record. 40 runs of 3 s cannot finish within the job's 2 minutes;
    Slurm signals up to 60 s early and holds a requeued job ~2 minutes: this test takes about 5 minutes."""
    env = _sleeper(tmp_path, 3.0)
    arguments = ["-m", "env=random_outdoor", "env.width=20", "env.height=20", "robot=point", "steer=linear",
                 "report.figures=[summary]", "hydra/launcher=slurm", "hydra.launcher.partition=cpu",
                 "hydra.launcher.cpus_per_task=1", "hydra.launcher.timeout_min=2", "hydra.launcher.signal_delay_s=30",
                 "hydra.sweep.dir=sweep", "hydra.sweeper.split=false", "planner=sleeper", "time_limit=10",
                 "control.runs=40"]
    result = subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=tmp_path, timeout=1200,
                            check=False, env=env)
    logs = "\n".join(p.read_text() for p in (tmp_path / "sweep" / ".submitit").rglob("*.err"))
    assert "DUE TO JOB REQUEUE" in logs, logs[-3000:]
    assert result.returncode == 0, result.stderr[-3000:] + logs[-3000:]
    records = records_below(tmp_path / "sweep")
    assert sorted(r["seed"] for r in records.values()) == list(range(40))


def test_a_cancelled_job_is_seen_without_slurm_accounting(tmp_path: Path) -> None:
    """With sacct failing, submitit never sees a cancelled job end ("Bypassing sacct error"); the sweep notices
    that it left the queue without a result, reports it and ends (it used to wait forever)."""
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "sacct").write_text("#!/bin/sh\necho 'sacct: error: Slurm accounting storage is disabled' >&2\nexit 1\n")
    (fake / "sacct").chmod(0o755)
    env = _sleeper(tmp_path, 2.0)
    env["PATH"] = f"{fake}{os.pathsep}{env['PATH']}"
    arguments = [*FAST, "planner=sleeper,rrt", "time_limit=5", "control.runs=10", "hydra.sweeper.split=false",
                 "hydra.sweeper.lost_after_s=5"]
    process = subprocess.Popen([*BENCHMR, *arguments], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=tmp_path, env=env)
    sweep = tmp_path / "sweep"
    try:
        wait_for(lambda: (sweep / ".submitted.json").is_file() and any(sweep.rglob("record.json")))
        submitted = json.loads((sweep / ".submitted.json").read_text())
        sleeper = next(job_id for job_id, overrides in submitted.items() if "planner=sleeper" in overrides)
        subprocess.run(["scancel", sleeper], check=True)
        _, stderr = process.communicate(timeout=300)
    finally:
        if process.poll() is None:
            process.kill()
            subprocess.run(["scancel", *{i.partition("_")[0] for i in submitted}], check=False)
    assert process.returncode == 1, stderr[-3000:]
    assert f"slurm job {sleeper}: left the queue without a result" in stderr
    assert "left no record" in stderr
    assert (sweep / "report" / "summary.md").is_file()
