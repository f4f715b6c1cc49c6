"""benchmr's local launcher (``hydra/launcher=benchmr``, the default): every worker takes runs of any job.

Hydra's joblib launcher gives each job to one worker process, started fresh (it imports everything again) and
composing the job's config once per launched part; a sweep of a few jobs with many seeds then leaves workers
idle at the end, and a sweep of many one-run jobs pays ~0.25 s per job. Here:

- ``n_jobs`` workers are forked from the sweep's process, which has imported benchmr already, so the first run
  starts within a composition of the sweep's start;
- the parent hands out the runs of a job one at a time: a worker asks for a job (the first one nobody has
  started, else the started one with the most runs left), composes it once and runs it through Hydra's
  ``run_job`` (its output folder and ``.hydra`` files as usual), and the task asks the parent for each next run
  (:func:`benchmr.app.run_job`'s ``claim``), so that every worker stays busy until the sweep's last run;
- a worker that dies is replaced; its job is reported as failed, and the run it held left no record, which the
  sweeper reports (a run itself never takes a worker down: it runs in its own forked child);
- workers die with the sweep's process however it ends (``PR_SET_PDEATHSIG``), and are killed when it is
  interrupted (Ctrl-C, SIGTERM), which then raises ``KeyboardInterrupt`` as before.

A task function without a ``claim`` parameter (any other Hydra app) runs each job whole on one worker.
"""


import contextlib
import ctypes
import inspect
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any, Optional

from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from hydra.core.utils import JobReturn, JobStatus, run_job, setup_globals
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, open_dict

from benchmr.components import ConfigError
from benchmr.trust import RefusedConfig

_PR_SET_PDEATHSIG = 1
_WAIT = object()  # the parent's answer "no job yet, ask again" (kept in the parent, never sent)


@dataclass
class BenchmrLauncherConf:
    """The launcher's config node (``hydra/launcher=benchmr``); no ``from __future__`` types here (Hydra's plugin
    scan executes the module outside ``sys.modules``, where string annotations break structured configs)."""

    _target_: str = "hydra_plugins.benchmr_plugins.launcher.BenchmrLauncher"
    n_jobs: Optional[int] = None  # noqa: UP045 - workers; null or <= 0: one per core


ConfigStore.instance().store(group="hydra/launcher", name="benchmr", node=BenchmrLauncherConf, provider="benchmr")


def worker_count(n_jobs: int | None) -> int:
    """The number of workers ``n_jobs`` asks for: one per core when it is null or <= 0."""
    return n_jobs if isinstance(n_jobs, int) and n_jobs > 0 else (os.cpu_count() or 1)


@dataclass
class _Job:
    """The parent's view of one job: how many runs it has (known once a worker composed it) and who works on it."""

    overrides: list[str]
    count: int | None = None
    next: int = 0
    workers: set[int] = field(default_factory=set)
    started: bool = False
    status: JobStatus = JobStatus.COMPLETED
    values: list[Any] = field(default_factory=list)
    errors: list[BaseException] = field(default_factory=list)

    @property
    def remaining(self) -> int:
        return 0 if self.count is None else self.count - self.next


class BenchmrLauncher(Launcher):
    #: the sweeper need not split jobs into parts: this launcher shares the runs of a job between workers
    dispatches_runs = True

    def __init__(self, n_jobs: int | None = None) -> None:
        self.n_jobs = n_jobs
        self.config: DictConfig | None = None
        self.task_function: TaskFunction | None = None
        self.hydra_context: HydraContext | None = None

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        self.config = config
        self.task_function = task_function
        self.hydra_context = hydra_context

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        assert self.config is not None and self.task_function is not None and self.hydra_context is not None
        setup_globals()
        Path(str(self.config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)
        jobs = [_Job(list(overrides)) for overrides in job_overrides]
        claims = "claim" in inspect.signature(self.task_function).parameters
        context = multiprocessing.get_context("fork")
        workers: dict[int, tuple[Any, Connection]] = {}
        serial = 0

        def start() -> None:
            nonlocal serial
            parent_end, child_end = context.Pipe()
            process = context.Process(target=self._worker, name=f"benchmr-worker-{serial}",
                                      args=(child_end, jobs, initial_job_idx, claims), daemon=True)
            process.start()
            child_end.close()
            workers[serial] = (process, parent_end)
            serial += 1

        count = worker_count(self.n_jobs) if claims else min(worker_count(self.n_jobs), len(jobs))
        for _ in range(count):
            start()
        finished: list[tuple[Any, Connection]] = []
        deaths = 0
        waiting: list[int] = []  # workers that asked for a job while the only work left was being composed
        try:
            while workers:
                ready = wait([connection for _, connection in workers.values()])
                for number, (process, connection) in list(workers.items()):
                    if connection not in ready:
                        continue
                    try:
                        message = connection.recv()
                    except (EOFError, OSError):
                        self._lost(number, process, connection, jobs)
                        del workers[number]
                        if number in waiting:
                            waiting.remove(number)
                        deaths += 1
                        # replace it while work is left (bounded: a worker that dies before any job would loop)
                        if any(not job.started or job.remaining for job in jobs) and deaths <= len(jobs) + count:
                            start()
                        continue
                    if message[0] == "job":
                        waiting.append(number)
                    else:
                        reply = self._answer(number, message, jobs)
                        if message[0] != "done":
                            connection.send(reply)
                for number in list(waiting):
                    choice = self._next_job(number, jobs, claims)
                    if choice is _WAIT:
                        continue
                    waiting.remove(number)
                    workers[number][1].send(choice)
                    if choice is None:  # no work left for it: it exits
                        finished.append(workers.pop(number))
        except BaseException:
            for process, connection in [*workers.values(), *finished]:
                with contextlib.suppress(ProcessLookupError, TypeError):
                    os.kill(process.pid, signal.SIGKILL)
                connection.close()
            raise
        finally:
            for process, connection in [*workers.values(), *finished]:
                connection.close()
                process.join()
        return [self._job_return(job) for job in jobs]

    @staticmethod
    def _next_job(number: int, jobs: list[_Job], claims: bool) -> int | object | None:
        """The job a worker should work on: the first one nobody started, else (when the task asks for its runs one
        by one) the started one with the most runs left; None: no work is left; ``_WAIT``: ask again later (a job
        is being composed, its number of runs not yet known)."""
        fresh = [i for i, job in enumerate(jobs) if not job.started]
        shared = sorted((i for i, job in enumerate(jobs) if claims and job.remaining > 0),
                        key=lambda i: -jobs[i].remaining)
        choice = fresh[0] if fresh else (shared[0] if shared else None)
        if choice is None:
            composing = claims and any(job.count is None and job.workers for job in jobs)
            return _WAIT if composing else None
        jobs[choice].started = True
        jobs[choice].workers.add(number)
        return choice

    @staticmethod
    def _answer(number: int, message: tuple[Any, ...], jobs: list[_Job]) -> Any:
        """The parent's reply to a worker's claim of a job's next run (its index, or None), or its report."""
        kind = message[0]
        if kind == "claim":
            job = jobs[message[1]]
            if job.count is None:
                job.count = int(message[2])
            if job.next < job.count:
                job.next += 1
                return job.next - 1
            return None
        if kind == "done":
            job = jobs[message[1]]
            job.workers.discard(number)
            status, value = message[2], message[3]
            if status == JobStatus.COMPLETED:
                job.values.append(value)
            else:
                job.status = JobStatus.FAILED
                job.errors.append(value)
            return None
        raise ValueError(f"benchmr launcher: unknown message {kind!r}")

    @staticmethod
    def _lost(number: int, process: Any, connection: Connection, jobs: list[_Job]) -> None:
        """A worker died: each job it worked on is failed with why; the run it held left no record."""
        process.join()
        connection.close()
        for job in jobs:
            if number in job.workers:
                job.workers.discard(number)
                job.status = JobStatus.FAILED
                job.errors.append(RuntimeError(f"a sweep worker died (exit code {process.exitcode}) while it ran "
                                               "this job; the run it held left no record"))

    def _job_return(self, job: _Job) -> JobReturn:
        result = JobReturn(overrides=job.overrides, status=job.status)
        if job.status == JobStatus.COMPLETED:
            values = [v for v in job.values if v is not None]
            config_errors = [v for v in values if isinstance(v, dict)]
            if config_errors:
                result.return_value = config_errors[0]
            else:
                result.return_value = [item for value in values if isinstance(value, list) for item in value]
        else:
            result.return_value = job.errors[0] if job.errors else RuntimeError("the job did not run")
        return result

    def _worker(self, connection: Connection, jobs: list[_Job], initial_job_idx: int, claims: bool) -> None:
        """A worker: ask for a job, compose and run it (asking for its runs one by one), report, repeat."""
        with contextlib.suppress(OSError, AttributeError):  # die with the sweep's process, however it ends
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # the sweep's process decides what an interrupt does
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        assert self.config is not None and self.task_function is not None and self.hydra_context is not None
        while True:
            connection.send(("job",))
            index = connection.recv()
            if index is None:
                break
            status, value = self._execute(connection, index, jobs[index].overrides, initial_job_idx, claims)
            try:
                connection.send(("done", index, status, value))
            except Exception:  # an unpicklable return value or exception: its text
                connection.send(("done", index, status, RuntimeError(f"{type(value).__name__}: {value}")))
        connection.close()

    def _execute(self, connection: Connection, index: int, overrides: list[str], initial_job_idx: int,
                 claims: bool) -> tuple[JobStatus, Any]:
        """Compose job ``index`` and run it as Hydra's launchers do (``run_job``): its folder, ``.hydra`` files."""
        assert self.config is not None and self.task_function is not None and self.hydra_context is not None
        task = self.task_function

        def claim(count: int) -> Iterator[int]:
            """The indices of the job's runs that the parent gives this worker, one at a time."""
            while True:
                connection.send(("claim", index, count))
                run = connection.recv()
                if run is None:
                    return
                yield run

        function: Callable[[Any], Any] = (lambda cfg: task(cfg, claim=claim)) if claims else task  # type: ignore[call-arg]
        try:
            sweep_config = self.hydra_context.config_loader.load_sweep_config(self.config, list(overrides))
            with open_dict(sweep_config):
                sweep_config.hydra.job.id = f"{sweep_config.hydra.job.name}_{initial_job_idx + index}"
                sweep_config.hydra.job.num = initial_job_idx + index
            HydraConfig.instance().set_config(sweep_config)
            result = run_job(hydra_context=self.hydra_context, config=sweep_config, task_function=function,
                             job_dir_key="hydra.sweep.dir", job_subdir_key="hydra.sweep.subdir")
        except Exception as exc:
            return JobStatus.FAILED, exc
        except RefusedConfig as exc:  # a job's own option (a sweep parameter) is a refused config file
            return JobStatus.FAILED, ConfigError(str(exc))
        return result.status, result._return_value
