"""The sweep engine broken on purpose: every failure ends as records and an exit status, never as a traceback,
a stale result or a process left behind."""

from __future__ import annotations

import itertools
import signal
import time
from pathlib import Path

import pytest
from sweep_runs import benchmr, records_below, start, user_planner, wait_for

FAST = ["env=random_outdoor", "env.width=20", "env.height=20", "env.obstacle_ratio=0.05", "robot=point",
        "steer=linear", "time_limit=0.1", "report.figures=[summary]"]


def test_planner_that_segfaults_when_built_is_a_record_and_the_sweep_goes_on(tmp_path: Path) -> None:
    user_planner(tmp_path, "segv", "_target_: fakes.SegfaultingConstructorPlanner\n")
    result = benchmr("-m", *FAST, "planner=segv,rrt", "control.seeds=[0,1]", "hydra.launcher.n_jobs=2",
                     "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    records = records_below(tmp_path / "sweep")
    statuses = {(r["components"]["planner"]["name"], r["seed"]): r["status"] for r in records.values()}
    assert {k: v for k, v in statuses.items() if k[0] == "segv"} == {("segv", 0): "crashed", ("segv", 1): "crashed"}
    assert {v for k, v in statuses.items() if k[0] == "rrt"} <= {"solved", "approximate", "failed"}
    assert len(list((tmp_path / "sweep").rglob(".benchmr-job.json"))) == 2
    assert (tmp_path / "sweep" / "report" / "summary.md").is_file()


def test_changed_user_yaml_reruns_its_runs(tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    (mine / "planner").mkdir(parents=True)
    text = (Path(__file__).resolve().parents[1] / "conf" / "planner" / "rrt.yaml").read_text()
    (mine / "planner" / "my_rrt.yaml").write_text(text)
    arguments = ["-m", *FAST, "planner=my_rrt", "control.seeds=[0,1]", f"hydra.searchpath=[file://{mine}]",
                 "hydra.sweep.dir=sweep"]
    first = benchmr(*arguments, cwd=tmp_path)
    assert first.returncode == 0, first.stderr[-3000:]
    before = {name: r["run_id"] for name, r in records_below(tmp_path / "sweep").items()}
    assert len(before) == 2
    (mine / "planner" / "my_rrt.yaml").write_text(text.replace("range: 0", "range: 3"))
    second = benchmr(*arguments, cwd=tmp_path)
    assert second.returncode == 0, second.stderr[-3000:]
    assert "1 jobs, 0 already done, 1 to run (1 whose inputs changed since they finished " \
        "(mine/planner/my_rrt.yaml)" in second.stdout
    found = records_below(tmp_path / "sweep")
    after = {name: r for name, r in found.items() if not name.startswith("superseded/")}
    assert all(after[name]["run_id"] != before[name] for name in before)
    assert all(r["config"]["planner"]["params"]["range"] == 3 for r in after.values())
    # the range-0 records are kept aside, not lost
    kept = {name: r for name, r in found.items() if name.startswith("superseded/")}
    assert sorted(r["run_id"] for r in kept.values()) == sorted(before.values())
    assert all(r["config"]["planner"]["params"]["range"] == 0 for r in kept.values())


def test_sweep_whose_runs_all_fail_exits_non_zero_with_one_line_per_error(tmp_path: Path) -> None:
    result = benchmr("-m", *FAST, "planner=rrt", "time_limit=-1,-2", "seed=0,1", "hydra.sweep.dir=sweep",
                     cwd=tmp_path)
    assert result.returncode == 1
    assert "2 runs ended in error: time_limit: expected a positive number of seconds, got -1" in result.stderr
    assert "2 runs ended in error: time_limit: expected a positive number of seconds, got -2" in result.stderr
    assert "Traceback" not in result.stderr
    assert not list((tmp_path / "sweep").rglob(".benchmr-job.json"))  # errors are retried by the next run


@pytest.mark.parametrize(("arguments", "words"), [
    (["-m", "+sweep=cusps_vs_corridor_width", "experiment.scale=papr"], "papr"),
    (["-m", "+sweep=quickstart", "control.runs=25"], "control.runs=25 has no effect: control.seeds is set"),
    (["-m", "planner=rrt,kpiece", "+time_limt=2"], "time_limt: no such key"),
    (["+time_limt=2"], "time_limt: no such key"),
    (["+isolation.gracee=1"], "isolation.gracee: no such key in isolation"),
    (["seed=abc"], "seed: expected an integer >= 0, got 'abc'"),
])
def test_bad_command_is_one_clear_line(tmp_path: Path, arguments: list[str], words: str) -> None:
    result = benchmr(*arguments, "hydra.sweep.dir=sweep", "hydra.run.dir=run", cwd=tmp_path)
    assert result.returncode == 2, result.stdout[-2000:] + result.stderr[-2000:]
    assert words in result.stderr
    assert "Traceback" not in result.stderr
    assert not list(tmp_path.rglob("record.json"))


def test_one_job_runs_each_seed_once_and_resumes(tmp_path: Path) -> None:
    result = benchmr("-m", *FAST, "planner=rrt", "control.runs=6", "hydra.launcher.n_jobs=2", "hydra.sweep.dir=sweep",
                     cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    sweep = tmp_path / "sweep"
    (job,) = [p.parent for p in sweep.rglob(".benchmr-job.json")]
    assert sorted(p.parent.name for p in job.rglob("record.json")) == [f"seed={s}" for s in range(6)]
    starts = {r["provenance"]["start_time"] for r in records_below(sweep).values()}
    assert len(starts) == 6
    assert "6/6 runs" in result.stdout
    again = benchmr("-m", *FAST, "planner=rrt", "control.runs=6", "hydra.launcher.n_jobs=2", "hydra.sweep.dir=sweep",
                    cwd=tmp_path)
    assert "1 jobs, 1 already done, 0 to run" in again.stdout


def _children(pid: int) -> set[int]:
    """Every live process whose environment names ``pid`` as its sweep's main process (Hydra's joblib workers,
    started fresh), or that descends from ``pid`` (benchmr's forked workers and their runs)."""
    found = set()
    parents: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            status = (entry / "status").read_text()
            if "State:\tZ" in status:
                continue
            parents[int(entry.name)] = int(status.split("PPid:\t", 1)[1].split()[0])
            if f"BENCHMR_SWEEP_PID={pid}".encode() in (entry / "environ").read_bytes():
                found.add(int(entry.name))
        except (OSError, IndexError, ValueError):
            continue
    frontier = {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _alive(pids: set[int]) -> set[int]:
    """Those of ``pids`` still running (not ended, not zombies)."""
    alive = set()
    for pid in pids:
        try:
            if "State:\tZ" not in Path(f"/proc/{pid}/status").read_text():
                alive.add(pid)
        except OSError:
            continue
    return alive


LONG = ["-m", *FAST, "planner=rrt", "time_limit=0.3", "control.runs=24", "hydra.launcher.n_jobs=2",
        "hydra.sweep.dir=sweep"]


def test_sigterm_mid_sweep_ends_cleanly_and_the_rerun_completes_exactly_the_missing_runs(tmp_path: Path) -> None:
    process = start(*LONG, cwd=tmp_path)
    sweep = tmp_path / "sweep"
    wait_for(lambda: len(list(sweep.rglob("record.json"))) >= 3)
    workers = _children(process.pid)
    assert workers
    process.send_signal(signal.SIGTERM)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr[-3000:]
    assert "run the same command again to resume" in stderr
    wait_for(lambda: not _alive(workers), timeout=15)
    kept = {name: (sweep / name).stat().st_mtime_ns for name in records_below(sweep)}
    assert 3 <= len(kept) < 24
    leftover = next(iter(sweep.rglob("record.json"))).parent.parent / "seed=23" / ".record-x.tmp"
    leftover.parent.mkdir(exist_ok=True)
    leftover.write_text("")
    again = benchmr(*LONG, cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-3000:]
    after = records_below(sweep)
    assert len(after) == 24
    assert {name: (sweep / name).stat().st_mtime_ns for name in kept} == kept
    assert again.stdout.count("record.json") == 24 - len(kept)
    assert not list(sweep.rglob(".record-*.tmp"))


def test_workers_end_when_the_main_process_is_killed(tmp_path: Path) -> None:
    process = start(*LONG, cwd=tmp_path)
    wait_for(lambda: len(list((tmp_path / "sweep").rglob("record.json"))) >= 2)
    workers = _children(process.pid)
    assert workers
    process.kill()
    process.communicate(timeout=30)
    wait_for(lambda: not _alive(workers), timeout=15)


def test_a_second_sweep_into_the_same_folder_says_so_and_exits(tmp_path: Path) -> None:
    process = start(*LONG, cwd=tmp_path)
    try:
        wait_for(lambda: (tmp_path / "sweep" / ".lock").is_file() and (tmp_path / "sweep" / ".progress").is_file())
        second = benchmr(*LONG, cwd=tmp_path, timeout=60)
        assert second.returncode == 3
        assert "another sweep" in second.stderr and "hydra.sweep.dir" in second.stderr
    finally:
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=60)


def test_progress_bar_reads_the_progress_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from hydra_plugins.benchmr_plugins.sweeper import ProgressBar

    progress = tmp_path / ".progress"
    progress.write_bytes(b"s....")
    monkeypatch.setattr(time, "time", lambda: 1_000_000.0)  # the clock stands still: no verdict on the machine's speed
    line = ProgressBar(progress, 10, 1_000_000.0 - 8).line()
    assert "#" * 15 + "." * 15 in line
    assert "[5/10 runs, 0:00:08 elapsed, ETA 0:00:10]" in line


def test_a_dead_worker_loses_only_its_runs_and_the_sweep_says_so(tmp_path: Path) -> None:
    user_planner(tmp_path, "killer", "_target_: fakes.WorkerKillingPlanner\ndelay_s: 3.0\n")
    # rrt's job finishes while the killer waits, then the killer's job takes its worker down
    result = benchmr("-m", *FAST, "planner=rrt,killer", "control.seeds=[0,1]", "hydra.launcher.n_jobs=2",
                     "hydra.sweep.dir=sweep", "hydra.sweeper.split=false", cwd=tmp_path)
    assert result.returncode == 1
    assert "planner=killer control.seeds=[0,1] failed: RuntimeError: a sweep worker died" in result.stderr
    assert "2 runs left no record" in result.stderr
    assert "Traceback" not in result.stderr
    assert len(records_below(tmp_path / "sweep")) == 2
    assert (tmp_path / "sweep" / "report" / "summary.md").is_file()


def _intervals(sweep: Path) -> list[tuple[float, float]]:
    """(start, end) epoch seconds of every run below ``sweep``."""
    from datetime import datetime

    spans = []
    for record in records_below(sweep).values():
        start = datetime.fromisoformat(record["provenance"]["start_time"]).timestamp()
        spans.append((start, start + record["provenance"]["wall_time"]))
    return spans


def test_the_runs_of_one_job_are_shared_by_every_worker(tmp_path: Path) -> None:
    """benchmr's launcher hands out a job's runs one at a time: a one-job sweep keeps both workers busy (runs
    overlap in time) and every run is done once."""
    user_planner(tmp_path, "sleeper", "_target_: fakes.SleepingPlanner\nduration_s: 0.4\n")
    result = benchmr("-m", *FAST, "planner=sleeper", "control.runs=8", "hydra.launcher.n_jobs=2",
                     "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    records = records_below(tmp_path / "sweep")
    assert sorted(r["seed"] for r in records.values()) == list(range(8))
    assert result.stdout.count("record.json") == 8  # each run ran once
    spans = sorted(_intervals(tmp_path / "sweep"))
    overlapping = sum(1 for (_, end), (start, _) in itertools.pairwise(spans) if start < end)
    assert overlapping >= 4, spans
    assert len(list((tmp_path / "sweep").rglob(".benchmr-job.json"))) == 1


def test_many_one_run_jobs_each_get_their_record_and_marker(tmp_path: Path) -> None:
    result = benchmr("-m", *FAST, "planner=rrt", "seed=range(0,6)", "hydra.launcher.n_jobs=2",
                     "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    assert sorted(r["seed"] for r in records_below(tmp_path / "sweep").values()) == list(range(6))
    assert len(list((tmp_path / "sweep").rglob(".benchmr-job.json"))) == 6
    again = benchmr("-m", *FAST, "planner=rrt", "seed=range(0,6)", "hydra.launcher.n_jobs=2",
                    "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert "6 jobs, 6 already done, 0 to run" in again.stdout


def test_hydras_joblib_launcher_still_runs_a_split_sweep(tmp_path: Path) -> None:
    result = benchmr("-m", *FAST, "planner=rrt", "control.runs=4", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
                     "hydra.sweep.dir=sweep", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    assert sorted(r["seed"] for r in records_below(tmp_path / "sweep").values()) == [0, 1, 2, 3]
    assert len(list((tmp_path / "sweep").rglob(".benchmr-job.json"))) == 1
