"""Launching a sweep's jobs through Hydra's submitit launchers (Slurm, local) so that the sweep survives them.

Hydra's own ``launch`` waits for the jobs one after the other and raises at the first that did not complete
(``UncompletedJobError`` for a cancelled, timed-out or lost job), leaving the others running unobserved. Here the
jobs are submitted the same way (the same executor parameters), their ids are printed, every job is waited for,
progress is read from the sweep folder while they run, a job that died becomes a failed :class:`JobReturn` (its
missing runs are counted from the records on disk), and Ctrl-C (or SIGTERM) cancels the submitted jobs unless
the sweep says to leave them running (``hydra.sweeper.cancel_on_interrupt=false``).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, JobStatus
from hydra_plugins.hydra_submitit_launcher.config import BaseQueueConf
from hydra_plugins.hydra_submitit_launcher.submitit_launcher import BaseSubmititLauncher
from omegaconf import OmegaConf


def _executor(launcher: BaseSubmititLauncher) -> Any:
    """The submitit executor with the launcher's parameters, as Hydra's launcher builds it."""
    import submitit

    params = dict(launcher.params)
    init_keys = {"max_num_timeout"}
    init = {"folder": params["submitit_folder"],
            **{f"{launcher._EXECUTOR}_{k}": v for k, v in params.items() if k in init_keys}}
    executor = submitit.AutoExecutor(cluster=launcher._EXECUTOR, **init)
    base = set(OmegaConf.structured(BaseQueueConf).keys())
    executor.update_parameters(**{k if k in base else f"{launcher._EXECUTOR}_{k}": v for k, v in params.items()
                                  if k not in init_keys | {"submitit_folder"}})
    return executor


class QueueWatch:
    """Notices Slurm jobs that left the queue without a result: submitit learns that a job ended from ``sacct``;
    without accounting (or with ``sacct`` failing) a cancelled job never looks ended to it ("Bypassing sacct
    error") and the sweep would wait forever. A job that ``squeue`` has not listed for ``lost_after_s`` seconds
    and that left no result is taken as ended (the margin covers a result file that a shared file system shows
    late)."""

    def __init__(self, lost_after_s: float, every_s: float = 5.0) -> None:
        self.lost_after_s, self.every_s = lost_after_s, every_s
        self.checked = 0.0
        self.missing: dict[str, float] = {}  # job id -> when squeue first did not list it
        self.gone: set[str] = set()

    def lost(self, waiting: Sequence[Any]) -> set[str]:
        """The ids of ``waiting`` jobs taken as ended without a result."""
        now = time.time()
        if now - self.checked < self.every_s:
            return self.gone
        self.checked = now
        try:
            result = subprocess.run(["squeue", "-h", "-r", "-o", "%i"], capture_output=True, text=True, timeout=30,
                                    check=False)
        except (OSError, subprocess.SubprocessError):
            return self.gone
        if result.returncode != 0:
            return self.gone  # the controller does not answer: nothing can be said
        queued = set(result.stdout.split())
        for job in waiting:
            job_id = str(job.job_id)
            if job_id in queued:
                self.missing.pop(job_id, None)
            else:
                self.missing.setdefault(job_id, now)
        self.gone = {job_id for job_id, since in self.missing.items() if now - since >= self.lost_after_s}
        return self.gone


def launch(launcher: BaseSubmititLauncher, job_overrides: Sequence[Sequence[str]], initial_job_idx: int,
           progress: Callable[[], str], cancel_on_interrupt: bool = True,
           every_s: float = 30.0, lost_after_s: float = 60.0) -> list[JobReturn]:
    """Submit the jobs, wait for all of them, and return one JobReturn each (failed for a job that died, also one
    that left Slurm's queue without a result, see :class:`QueueWatch`)."""
    assert launcher.config is not None
    executor = _executor(launcher)
    Path(str(launcher.config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)
    params = [(list(overrides), "hydra.sweep.dir", initial_job_idx + i, f"job_id_for_{initial_job_idx + i}",
               Singleton.get_state()) for i, overrides in enumerate(job_overrides)]
    jobs = executor.map_array(launcher, *zip(*params, strict=True))
    ids = [str(job.job_id) for job in jobs]
    remember_submitted(Path(str(launcher.config.hydra.sweep.dir)), ids, job_overrides)
    print(f"[benchmr] submitted {len(jobs)} {launcher._EXECUTOR} jobs: {id_ranges(ids)}; logs in "
          f"{launcher.params['submitit_folder']}", flush=True)
    watch = QueueWatch(lost_after_s) if launcher._EXECUTOR == "slurm" else None
    gone: set[str] = set()

    def ended(job: Any) -> bool:
        return bool(job.done()) or str(job.job_id) in gone

    try:
        last = time.time()
        while not all(ended(job) for job in jobs):
            time.sleep(1.0)
            if watch is not None:
                gone = watch.lost([job for job in jobs if not job.done()])
            if not sys.stdout.isatty() and time.time() - last >= every_s:
                last = time.time()
                running = sum(1 for job in jobs if not ended(job))
                print(f"[benchmr] {running} jobs running {progress()}", flush=True)
    except KeyboardInterrupt:
        waiting = [job for job in jobs if not job.done()]
        if cancel_on_interrupt:
            for job in waiting:
                job.cancel(check=False)
            print(f"\n[benchmr] cancelled {len(waiting)} jobs: {id_ranges([str(j.job_id) for j in waiting])}",
                  file=sys.stderr)
        else:
            print(f"\n[benchmr] left {len(waiting)} jobs running: {id_ranges([str(j.job_id) for j in waiting])}; "
                  "their records land in the sweep folder, rerun the command when they end", file=sys.stderr)
        raise
    returns = []
    for job, overrides in zip(jobs, job_overrides, strict=True):
        if not job.done() and str(job.job_id) in gone:
            failed = JobReturn(overrides=list(overrides), status=JobStatus.FAILED)
            failed._return_value = RuntimeError(
                f"{launcher._EXECUTOR} job {job.job_id}: left the queue without a result (cancelled, timed out or "
                f"its node lost; submitit could not read its end from sacct)")
            returns.append(failed)
            continue
        try:
            returns.append(job.results()[0])
        except Exception as exc:  # cancelled, timed out, node lost: what it finished is on disk
            failed = JobReturn(overrides=list(overrides), status=JobStatus.FAILED)
            failed._return_value = RuntimeError(f"{launcher._EXECUTOR} job {job.job_id}: "
                                                f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}")
            returns.append(failed)
    return returns


def id_ranges(ids: list[str]) -> str:
    """Job ids, an array's tasks shortened to ``1234_[0-9]``."""
    arrays: dict[str, list[int]] = {}
    plain = []
    for job_id in ids:
        base, _, task = job_id.partition("_")
        if task.isdigit():
            arrays.setdefault(base, []).append(int(task))
        else:
            plain.append(job_id)
    parts = [f"{base}_[{min(tasks)}-{max(tasks)}]" if len(tasks) > 1 else f"{base}_{tasks[0]}"
             for base, tasks in arrays.items()]
    return ", ".join(parts + plain) or "none"



#: the sweep folder's list of submitted cluster jobs: job id -> the job's overrides
SUBMITTED = ".submitted.json"


def remember_submitted(sweep_dir: Path, ids: list[str], job_overrides: Sequence[Sequence[str]]) -> None:
    """Add the submitted jobs to the sweep folder's list, so that a rerun (the parent may have died meanwhile) can
    tell which of its jobs are still queued or running."""
    path = sweep_dir / SUBMITTED
    try:
        known = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        known = {}
    known.update({job_id: job_key(overrides) for job_id, overrides in zip(ids, job_overrides, strict=True)})
    temporary = path.with_suffix(f".{os.getpid()}.tmp")
    temporary.write_text(json.dumps(known))
    os.replace(temporary, path)


def job_key(overrides: Sequence[str]) -> list[str]:
    """A job's overrides without the sweeper's part of it (a part belongs to its job)."""
    return sorted(o for o in overrides if not o.startswith("control.part="))


def still_running(sweep_dir: Path) -> tuple[dict[str, list[str]], str | None]:
    """The jobs this sweep folder submitted that Slurm still has queued or running ({job id: overrides}), and why
    that could not be asked (``squeue`` missing or failing), or None."""
    try:
        known = json.loads((sweep_dir / SUBMITTED).read_text())
    except (OSError, json.JSONDecodeError):
        return {}, None
    if not known:
        return {}, None
    try:
        result = subprocess.run(["squeue", "-h", "-r", "-o", "%i"], capture_output=True, text=True, timeout=30,
                                check=False)
    except (OSError, subprocess.SubprocessError) as exc:
        return {}, f"squeue could not be asked ({type(exc).__name__}: {exc})"
    if result.returncode != 0:
        return {}, f"squeue failed ({(result.stderr.strip().splitlines() or ['no message'])[0]})"
    queued = set(result.stdout.split())
    return {job_id: overrides for job_id, overrides in known.items() if job_id in queued}, None
