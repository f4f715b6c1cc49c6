"""Launching a sweep's jobs through Hydra's submitit launchers (Slurm, local) so that the sweep survives them.

Hydra's own ``launch`` waits for the jobs one after the other and raises at the first that did not complete
(``UncompletedJobError`` for a cancelled, timed-out or lost job), leaving the others running unobserved. Here the
jobs are submitted the same way (the same executor parameters), their ids are printed, every job is waited for,
progress is read from the sweep folder while they run, a job that died becomes a failed :class:`JobReturn` (its
missing runs are counted from the records on disk), and Ctrl-C (or SIGTERM) cancels the submitted jobs unless
the sweep says to leave them running (``hydra.sweeper.cancel_on_interrupt=false``).
"""

from __future__ import annotations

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


def launch(launcher: BaseSubmititLauncher, job_overrides: Sequence[Sequence[str]], initial_job_idx: int,
           progress: Callable[[], str], cancel_on_interrupt: bool = True,
           every_s: float = 30.0) -> list[JobReturn]:
    """Submit the jobs, wait for all of them, and return one JobReturn each (failed for a job that died)."""
    assert launcher.config is not None
    executor = _executor(launcher)
    Path(str(launcher.config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)
    params = [(list(overrides), "hydra.sweep.dir", initial_job_idx + i, f"job_id_for_{initial_job_idx + i}",
               Singleton.get_state()) for i, overrides in enumerate(job_overrides)]
    jobs = executor.map_array(launcher, *zip(*params, strict=True))
    ids = [str(job.job_id) for job in jobs]
    print(f"[benchmr] submitted {len(jobs)} {launcher._EXECUTOR} jobs: {_ranges(ids)}; logs in "
          f"{launcher.params['submitit_folder']}", flush=True)
    try:
        last = time.time()
        while not all(job.done() for job in jobs):
            time.sleep(1.0)
            if not sys.stdout.isatty() and time.time() - last >= every_s:
                last = time.time()
                running = sum(1 for job in jobs if not job.done())
                print(f"[benchmr] {running} jobs running {progress()}", flush=True)
    except KeyboardInterrupt:
        waiting = [job for job in jobs if not job.done()]
        if cancel_on_interrupt:
            for job in waiting:
                job.cancel(check=False)
            print(f"\n[benchmr] cancelled {len(waiting)} jobs: {_ranges([str(j.job_id) for j in waiting])}",
                  file=sys.stderr)
        else:
            print(f"\n[benchmr] left {len(waiting)} jobs running: {_ranges([str(j.job_id) for j in waiting])}; "
                  "their records land in the sweep folder, rerun the command when they end", file=sys.stderr)
        raise
    returns = []
    for job, overrides in zip(jobs, job_overrides, strict=True):
        try:
            returns.append(job.results()[0])
        except Exception as exc:  # cancelled, timed out, node lost: what it finished is on disk
            failed = JobReturn(overrides=list(overrides), status=JobStatus.FAILED)
            failed._return_value = RuntimeError(f"{launcher._EXECUTOR} job {job.job_id}: "
                                                f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}")
            returns.append(failed)
    return returns


def _ranges(ids: list[str]) -> str:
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

