"""The ``benchmr`` sweeper: Hydra's basic cartesian sweeper, made cheap to start and resumable.

- It does not compose every job's config up front (Hydra's basic sweeper does, at about 16 configs a second):
  it composes one job per swept value (the first job, and one holding each further value), so a typo in any
  value fails at once, before the first run, with one line and exit 2.
- It skips jobs that a previous invocation finished: a finished job leaves a marker in its folder with a
  fingerprint of the job's overrides and of every config file, and the digests of what its runs read besides
  their config (benchmr's code, data files, plug-in modules: :mod:`benchmr.inputs`); a job whose marker matches
  is not launched, and the plan line names what changed for the others. Inside a job, each run is skipped when
  its record (same run id, same inputs) exists, so a sweep killed half-way loses no finished record and a change
  re-runs exactly what it changes; a replaced record is kept in ``superseded/``.
- It prints a plan (total, done, to run), tells the jobs the sweep's size for their progress lines, and at
  the end runs the report stage over the sweep folder and prints a summary per planner.
"""


import contextlib
import fcntl
import hashlib
import importlib
import json
import logging
import os
import socket
import sys
import threading
import time
from collections import Counter
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Optional

from hydra._internal.config_loader_impl import get_overrides_dirname
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.utils import JobReturn, JobStatus
from hydra.errors import HydraException
from omegaconf import OmegaConf, open_dict
from omegaconf.errors import OmegaConfBaseException

from benchmr.app import JOB_MARKER, progress_text, superseded_dir
from benchmr.components import CONF_DIR, SWEEPS_DIR, ConfigError, user_folder
from benchmr.trust import RefusedConfig

log = logging.getLogger(__name__)

MARKER = JOB_MARKER


@dataclass
class BenchmrSweeperConf:
    """The sweeper's config node (``hydra/sweeper=benchmr``). No ``from __future__ import annotations`` in this
    module: Hydra's plugin scan executes it outside ``sys.modules``, where string annotations break dataclasses."""

    _target_: str = "hydra_plugins.benchmr_plugins.sweeper.BenchmrSweeper"
    max_batch_size: Optional[int] = None  # noqa: UP045 - OmegaConf structured configs need typing.Optional
    params: Optional[dict[str, str]] = None  # noqa: UP045
    resume: bool = True  # skip jobs finished by an earlier invocation of the same sweep
    report: bool = True  # run the report stage at the end
    split: bool = True  # split jobs into parts of their seeds when there are fewer than four jobs per worker
    cancel_on_interrupt: bool = True  # Ctrl-C or SIGTERM cancels submitted cluster jobs (false: leave them running)
    lost_after_s: float = 60.0  # s a Slurm job may be missing from squeue, without a result, before it counts as ended
    dry_run: bool = False  # `benchmr -m ... --dry-run`: print the jobs, runs and CPU-hours, run nothing


ConfigStore.instance().store(group="hydra/sweeper", name="benchmr", node=BenchmrSweeperConf, provider="benchmr")


#: the schemes of the config sources that read files (Hydra's and benchmr's: hydra_plugins/.../sweeps_source.py)
_FILE_SCHEMES = ("file", "benchmr-conf", "benchmr-sweeps", "benchmr-user-conf")


def config_fingerprint(config_sources: Any = None) -> str:
    """A hash of every config and experiment file that can compose a run, and of benchmr's installed version.

    The folders: benchmr's shipped ``conf/`` and ``sweeps/``, the working directory's ``sweeps/`` and ``conf/``,
    and every file-based source of the composed config (``hydra.runtime.config_sources``: a user's
    ``hydra.searchpath=[file://...]`` and ``--config-dir`` included).
    """
    return config_digests(config_sources)[0]


def config_digests(config_sources: Any = None) -> tuple[str, dict[str, str]]:
    """:func:`config_fingerprint` and the digest of each file it covers (by :func:`benchmr.inputs.label`), with
    benchmr's version as ``benchmr version``: what the plan line compares to name the files that changed."""
    from benchmr.inputs import label

    digest = hashlib.sha256()
    files: dict[str, str] = {}
    with contextlib.suppress(metadata.PackageNotFoundError):
        version = metadata.version("benchmr")
        digest.update(version.encode())
        files["benchmr version"] = version
    folders: list[Path | None] = [CONF_DIR, SWEEPS_DIR, Path.cwd() / "sweeps", user_folder("conf")]
    for source in config_sources or []:
        if source.get("schema") in _FILE_SCHEMES and source.get("path"):
            folders.append(Path(str(source["path"])))
    seen: set[Path] = set()
    for folder in folders:
        if folder is None or not folder.is_dir() or folder.resolve() in seen:
            continue
        seen.add(folder.resolve())
        digest.update(str(folder.resolve()).encode())
        for path in sorted(folder.rglob("*.yaml")):
            content = path.read_bytes()
            digest.update(str(path.relative_to(folder)).encode())
            digest.update(content)
            files[label(path)] = hashlib.sha256(content).hexdigest()[:16]
    return digest.hexdigest()[:16], files


#: the sweep folder's record of each fingerprint's config files (``<fingerprint>.json``: label -> digest)
FINGERPRINTS = ".benchmr-fingerprints"


def _record_status(record: Path) -> tuple[str | None, str]:
    """(status, first line of the message) of a record, (None, "") when there is none (or it is unreadable)."""
    try:
        data = json.loads(record.read_text())
        return data.get("status"), str(data.get("message") or "").split("\n", 1)[0]
    except (OSError, json.JSONDecodeError, AttributeError):
        return None, ""


class SweepLock:
    """An exclusive lock on a sweep folder (``.lock``, ``flock``): a second sweep into it says so and exits."""

    def __init__(self, sweep_dir: Path) -> None:
        self.path = sweep_dir / ".lock"
        self.descriptor: int | None = None

    def acquire(self) -> bool:
        descriptor = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(descriptor)
            return False
        os.ftruncate(descriptor, 0)
        os.write(descriptor, f"{os.getpid()} {socket.gethostname()}\n".encode())
        self.descriptor = descriptor
        return True

    def holder(self) -> str:
        try:
            return self.path.read_text().strip() or "unknown"
        except OSError:
            return "unknown"

    def release(self) -> None:
        if self.descriptor is not None:
            os.close(self.descriptor)
            self.descriptor = None


def sweep_dir_name(config: Any) -> str:
    """The sweep folder a sweep of ``config`` writes into (for messages)."""
    return str(OmegaConf.select(config, "hydra.sweep.dir", default="?"))


def _covering_jobs(jobs: list[list[str]]) -> list[list[str]]:
    """The jobs to compose before the first run, so that every value of every swept axis is composed once: the
    first job, then each job that holds an override not seen yet (``planner=rrt,rtt``: the job with ``rtt``).
    One composition per swept value (a 5 × 4 sweep: at most 8), not one per job."""
    seen: set[str] = set()
    chosen = []
    for job in jobs:
        if not seen.issuperset(job):
            chosen.append(job)
            seen.update(job)
    return chosen


class ProgressBar:
    """One updating line on a terminal: the sweep's progress read from its ``.progress`` file."""

    def __init__(self, progress: Path, total: int, started: float) -> None:
        self.progress, self.total, self.started = progress, total, started
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._loop, name="benchmr-progress", daemon=True)

    def line(self) -> str:
        try:
            marks = self.progress.read_bytes()
        except OSError:
            marks = b""
        done = min(len(marks), self.total) if self.total else len(marks)
        width = 30
        filled = int(width * done / self.total) if self.total else 0
        return f"[benchmr] {'#' * filled}{'.' * (width - filled)} {progress_text(marks, self.total, self.started)}"

    def _loop(self) -> None:
        while not self.stop.wait(0.25):
            self._show("\r" + self.line())

    @staticmethod
    def _show(text: str) -> None:
        """Write to the terminal without sys.stdout's lock: a worker forked while this thread held it would
        inherit it locked and hang at its first print."""
        with contextlib.suppress(OSError):
            os.write(sys.stdout.fileno(), text.encode())

    def __enter__(self) -> "ProgressBar":
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop.set()
        self.thread.join()
        sys.stdout.flush()
        self._show("\r" + self.line() + "\n")


class BenchmrSweeper(BasicSweeper):
    def __init__(self, max_batch_size: int | None = None, params: dict[str, str] | None = None,
                 resume: bool = True, report: bool = True, split: bool = True,
                 cancel_on_interrupt: bool = True, lost_after_s: float = 60.0, dry_run: bool = False) -> None:
        super().__init__(max_batch_size=max_batch_size, params=params)
        self.dry_run = dry_run
        self.cancel_on_interrupt = cancel_on_interrupt
        self.lost_after_s = lost_after_s
        self.resume = resume
        self.report = report
        self.split = split

    def sweep(self, arguments: list[str]) -> Any:
        assert self.config is not None and self.launcher is not None and self.hydra_context is not None
        started = time.time()
        sweep_dir = Path(self.config.hydra.sweep.dir)
        if self.dry_run:
            print(self._plan(arguments), flush=True)
            return []
        sweep_dir.mkdir(parents=True, exist_ok=True)
        lock = SweepLock(sweep_dir)
        if not lock.acquire():
            print(f"[benchmr] another sweep (pid and host: {lock.holder()}) is writing into {sweep_dir}: wait for it "
                  "to end, or give this one another folder (hydra.sweep.dir=...)", file=sys.stderr)
            raise SystemExit(3)
        try:
            return self._sweep(arguments, sweep_dir, started)
        finally:
            lock.release()

    def _sweep(self, arguments: list[str], sweep_dir: Path, started: float) -> Any:
        assert self.config is not None and self.launcher is not None and self.hydra_context is not None
        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        overrides = parser.parse_overrides(self._parse_config() + list(arguments))
        jobs = [job for batch in self.split_arguments(overrides, None) for job in batch]
        self._refuse_outside(sweep_dir, jobs, parser)
        self._refuse_shared_options(jobs, parser)
        OmegaConf.save(self.config, sweep_dir / "multirun.yaml")
        fingerprint, files = config_digests(OmegaConf.select(self.config, "hydra.runtime.config_sources"))
        self._save_fingerprint(sweep_dir, fingerprint, files)
        found = {tuple(job): self._state(sweep_dir, job, parser, fingerprint, files) for job in jobs}
        states = {job: state for job, (state, _) in found.items()}
        todo = [job for job in jobs if not (self.resume and states[tuple(job)] == "done")]
        todo, busy = self._not_still_running(sweep_dir, todo)
        print(f"[benchmr] sweep {sweep_dir}: {len(jobs)} jobs, {len(jobs) - len(todo) - len(busy)} already done, "
              f"{len(todo)} to run{self._reasons(found, todo, sweep_dir)}", flush=True)
        (sweep_dir / "plan.json").write_text(json.dumps({"jobs": len(jobs), "to_run": len(todo)}))

        returns: list[list[JobReturn]] = []
        problems: list[str] = []
        if busy:
            problems.append(f"{len(busy)} job{'s' if len(busy) > 1 else ''} of an earlier invocation "
                            f"{'are' if len(busy) > 1 else 'is'} still queued or running on the cluster and "
                            f"{'were' if len(busy) > 1 else 'was'} not submitted again: run the same command when "
                            "they have ended")
        expected: dict[tuple[str, ...], list[Path]] = {}
        if todo:
            for job in _covering_jobs(todo):
                self._validate_first(job)
            seeds = {tuple(job): self._job_seeds(job, parser) for job in todo}
            for job in todo:
                folder = self._job_dir(sweep_dir, job, parser)
                job_seeds = seeds[tuple(job)]
                if job_seeds is not None:
                    single = job_seeds[0] is None
                    expected[tuple(job)] = [folder / "record.json"] if single else \
                        [folder / f"seed={s}" / "record.json" for s in job_seeds]
            tasks = self._tasks(todo, seeds)
            total = sum(len(v) for v in expected.values()) if len(expected) == len(todo) else 0
            self._export(sweep_dir, started, fingerprint, len(todo), total)
            bar = ProgressBar(sweep_dir / ".progress", total, started) if sys.stdout.isatty() and total else None
            if bar is not None:
                os.environ["BENCHMR_PROGRESS"] = "bar"
            batch_size = self.max_batch_size or len(tasks)
            with bar or contextlib.nullcontext():
                for first in range(0, len(tasks), batch_size):
                    batch = tasks[first : first + batch_size]
                    try:
                        results = self._launch(batch, first, sweep_dir, total, started)
                    except Exception as exc:  # a worker or a cluster job died: what it finished is on disk
                        problems.append(f"the launcher lost jobs of this sweep: {type(exc).__name__}: "
                                        f"{str(exc).splitlines()[0] if str(exc) else ''}")
                        continue
                    for task, result in zip(batch, results, strict=True):
                        problems += self._job_problems(task, result)
                    returns.append(results)
        problems += self._run_problems(todo, expected)
        print(f"[benchmr] sweep finished in {time.time() - started:.1f} s", flush=True)
        aside = superseded_dir(sweep_dir, started)
        replaced = sum(1 for _ in aside.rglob("record*.json")) if aside.is_dir() else 0
        if replaced:
            print(f"[benchmr] {replaced} record{'s' if replaced > 1 else ''} that this rerun replaced "
                  f"{'are' if replaced > 1 else 'is'} kept in {aside} (why: {aside / 'reasons.txt'})", flush=True)
        if self.report and (todo or not (sweep_dir / "report" / "index.md").is_file()):
            self._report(sweep_dir)
        elif self.report:
            print(f"[benchmr] nothing new to report: {sweep_dir / 'report'} is up to date", flush=True)
        if problems:
            for line in problems:
                print(f"[benchmr] {line}", file=sys.stderr)
            print("[benchmr] the sweep is incomplete or has errors: fix them and run the same command again "
                  "(finished runs are kept)", file=sys.stderr)
            raise SystemExit(1)
        return returns

    #: what a job's time limit and seeds can depend on besides the sweep's config: overrides of these keys
    _PLAN_KEYS = ("time_limit", "seed", "control", "experiment", "isolation")

    def _plan(self, arguments: list[str]) -> str:
        """The dry run's line: jobs, runs and the CPU-hours they need at most (each run using its whole time limit
        plus :data:`benchmr.sweep_plan.RUN_OVERHEAD_S`), composing one job per distinct value of the overrides
        that can change a time limit or the seeds (:attr:`_PLAN_KEYS`); nothing is written."""
        assert self.config is not None and self.hydra_context is not None
        from benchmr.app import job_seeds
        from benchmr.sweep_plan import plan_text

        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        overrides = parser.parse_overrides(self._parse_config() + list(arguments))
        jobs = [job for batch in self.split_arguments(overrides, None) for job in batch]
        for job in _covering_jobs(jobs):
            self._validate_first(job)
        composed: dict[tuple[str, ...], tuple[float, int]] = {}
        runs: list[tuple[float, int]] = []
        common = set(jobs[0]).intersection(*jobs[1:]) if jobs else set()  # the command's and the file's fixed ones
        for job in jobs:
            parsed = parser.parse_overrides(job)
            key = tuple(text for text, o in zip(job, parsed, strict=True) if text in common
                        or o.key_or_group.split(".", 1)[0].split("/", 1)[0] in self._PLAN_KEYS)
            if key not in composed:
                cfg = self.hydra_context.config_loader.load_sweep_config(self.config, list(key))
                seeds = job_seeds(cfg)
                composed[key] = (float(cfg.time_limit), 1 if seeds is None else len(seeds))
            runs.append(composed[key])
        return plan_text(sweep_dir_name(self.config), runs, self._workers())

    def _on_cluster(self) -> bool:
        """Whether the jobs go through Hydra's submitit launchers (Slurm, or submitit's local executor)."""
        return type(self.launcher).__module__.startswith("hydra_plugins.hydra_submitit_launcher")

    def _not_still_running(self, sweep_dir: Path, todo: list[list[str]]) -> tuple[list[list[str]], list[list[str]]]:
        """Split ``todo`` into the jobs to submit and those an earlier invocation submitted that the cluster still
        has queued or running (the parent may have died, or left them running after Ctrl-C): never submitted
        twice."""
        if not self._on_cluster() or not todo:
            return todo, []
        cluster = importlib.import_module("hydra_plugins.benchmr_plugins.cluster")
        running, why = cluster.still_running(sweep_dir)
        if why is not None:
            print(f"[benchmr] could not see which jobs of an earlier invocation still run: {why}; such jobs would "
                  "run twice", file=sys.stderr)
        keys = {tuple(overrides): job_id for job_id, overrides in running.items()}
        busy = [job for job in todo if tuple(cluster.job_key(job)) in keys]
        if busy:
            ids = cluster.id_ranges(sorted({keys[tuple(cluster.job_key(job))] for job in busy}))
            print(f"[benchmr] {len(busy)} jobs of this sweep are still queued or running on the cluster ({ids}): "
                  "not submitted again", flush=True)
        return [job for job in todo if job not in busy], busy

    def _launch(self, batch: list[list[str]], first: int, sweep_dir: Path, total: int,
                started: float) -> list[JobReturn]:
        """Launch a batch; through submitit, wait for every job, print their ids and progress (cluster.py)."""
        assert self.launcher is not None
        if not self._on_cluster():
            return list(self.launcher.launch(batch, initial_job_idx=first))
        cluster = importlib.import_module("hydra_plugins.benchmr_plugins.cluster")  # submitit: imported when used

        def progress() -> str:
            try:
                marks = (sweep_dir / ".progress").read_bytes()
            except OSError:
                marks = b""
            return progress_text(marks, total, started)

        returns: list[JobReturn] = cluster.launch(self.launcher, batch, first, progress,
                                                  cancel_on_interrupt=self.cancel_on_interrupt,
                                                  lost_after_s=self.lost_after_s)
        return returns

    def _reasons(self, found: dict[tuple[str, ...], tuple[str, list[str]]], todo: list[list[str]],
                 sweep_dir: Path) -> str:
        """Why jobs run again: what changed since their marker was written (config files, benchmr's code, data
        files, plug-in modules), or records are missing."""
        counts = {state: sum(1 for job in todo if found[tuple(job)][0] == state) for state in ("changed", "incomplete")}
        names = list(dict.fromkeys(name for job in todo for name in found[tuple(job)][1]))
        parts = []
        if counts["changed"]:
            shown = ", ".join(names[:6]) + (f" and {len(names) - 6} more" if len(names) > 6 else "")
            parts.append(f"{counts['changed']} whose inputs changed since they finished ({shown}): a run whose "
                         "config or inputs changed is re-run, its old record moved to "
                         f"{sweep_dir / 'superseded'}")
        if counts["incomplete"]:
            parts.append(f"{counts['incomplete']} finished before but with records missing")
        return f" ({'; '.join(parts)})" if parts else ""

    def _validate_first(self, job: list[str]) -> None:
        """Compose and resolve a job (see :func:`_covering_jobs`: the first, and one for each further value of a
        swept axis): a typo, an interpolation error or an unknown key ends here with one line, exit 2, before
        anything runs."""
        assert self.config is not None and self.hydra_context is not None
        from benchmr.app import _error_line, job_seeds, known_keys_violation

        try:
            cfg = self.hydra_context.config_loader.load_sweep_config(self.config, list(job))
            with open_dict(cfg):
                del cfg["hydra"]
            OmegaConf.to_container(cfg, resolve=True)
            violation = known_keys_violation(cfg)
            if violation is not None:
                raise ConfigError(violation)
            job_seeds(cfg)
        except (ConfigError, OmegaConfBaseException, HydraException) as exc:
            print(f"benchmr: {_error_line(exc)}", file=sys.stderr)
            raise SystemExit(2) from None
        except RefusedConfig as exc:
            print(f"benchmr: {exc}", file=sys.stderr)
            raise SystemExit(2) from None

    def _job_seeds(self, job: list[str], parser: OverridesParser) -> list[int | None] | None:
        """The job's seeds (``[None]``: the single run of ``seed``, in the job's folder), from the sweep's config
        and the job's own overrides of ``seed`` and ``control.*``; ``None`` when they cannot be known without
        composing the job."""
        assert self.config is not None
        from benchmr.app import job_seeds

        values: dict[str, Any] = {"seed": OmegaConf.select(self.config, "seed"),
                                  "seeds": OmegaConf.select(self.config, "control.seeds"),
                                  "runs": OmegaConf.select(self.config, "control.runs")}
        keys = {"seed": "seed", "control.seeds": "seeds", "control.runs": "runs"}
        try:
            for override in parser.parse_overrides(job):
                if override.key_or_group in keys:
                    values[keys[override.key_or_group]] = override.value()
            cfg = OmegaConf.create({"seed": values["seed"],
                                    "control": {"seeds": values["seeds"], "runs": values["runs"]}})
            seeds = job_seeds(cfg)
        except Exception:
            return None
        return [None] if seeds is None else list(seeds)

    def _tasks(self, todo: list[list[str]], seeds: dict[tuple[str, ...], list[int | None] | None]) -> list[list[str]]:
        """The launches: each job, or, when there are fewer jobs than four per worker, each job split into parts
        of its seeds (``control.part=i/n``) so that every worker stays busy until the end."""
        workers = self._workers()
        if not self.split or getattr(self.launcher, "dispatches_runs", False) or len(todo) >= 4 * workers:
            return todo  # benchmr's launcher shares each job's runs between its workers itself
        tasks = []
        for job in todo:
            count = len(seeds[tuple(job)] or [0])
            parts = min(count, max(1, -(-8 * workers // len(todo))))
            tasks += [list(job)] if parts == 1 else [[*job, f"control.part={i}/{parts}"] for i in range(parts)]
        return tasks

    def _workers(self) -> int:
        assert self.config is not None
        launcher = self.config.hydra.launcher
        for key in ("n_jobs", "array_parallelism", "tasks_per_node"):
            value = OmegaConf.select(launcher, key)
            if isinstance(value, int) and value > 0:
                return value
        return os.cpu_count() or 1

    def _export(self, sweep_dir: Path, started: float, fingerprint: str, jobs: int, runs: int) -> None:
        """What the jobs read from their environment: the sweep's folder, size, start, fingerprint and process.
        benchmr's code digest is computed here, once, for the workers forked from this process to inherit."""
        from benchmr.inputs import code_digest

        code_digest()
        os.environ.update({"BENCHMR_SWEEP_DIR": str(sweep_dir.resolve()), "BENCHMR_SWEEP_JOBS": str(jobs),
                           "BENCHMR_SWEEP_RUNS": str(runs), "BENCHMR_SWEEP_START": str(started),
                           "BENCHMR_SWEEP_FINGERPRINT": fingerprint, "BENCHMR_SWEEP_PID": str(os.getpid()),
                           "BENCHMR_SWEEP_WORKERS": str(self._workers())})
        (sweep_dir / ".progress").write_text("")

    @staticmethod
    def _job_problems(task: list[str], result: JobReturn) -> list[str]:
        name = " ".join(task)
        if result.status != JobStatus.COMPLETED:
            return [f"job {name} failed: {type(result._return_value).__name__}: {result._return_value}"]
        value = result._return_value
        if isinstance(value, dict) and "config_error" in value:
            return [f"job {name}: {value['config_error']}"]
        return []

    def _run_problems(self, todo: list[list[str]], expected: dict[tuple[str, ...], list[Path]]) -> list[str]:
        """One line per distinct error message (with its count) and one for the runs that left no record."""
        errors: Counter[str] = Counter()
        missing = 0
        for job in todo:
            for path in expected.get(tuple(job), []):
                status, message = _record_status(path)
                if status is None:
                    missing += 1
                elif status == "error":
                    errors[message] += 1
        lines = [f"{count} run{'s' if count > 1 else ''} ended in error: {message}"
                 for message, count in errors.most_common()]
        if missing:
            lines.append(f"{missing} run{'s' if missing > 1 else ''} left no record (a job died, was cancelled or "
                         "timed out)")
        return lines

    def _refuse_outside(self, sweep_dir: Path, jobs: list[list[str]], parser: OverridesParser) -> None:
        """Exit 2 if a job's folder (named from its overrides, e.g. a sweep parameter's value ``a/../../x``) would
        be outside the sweep's folder: a shared experiment file writes only inside it."""
        root = os.path.normpath(os.path.abspath(sweep_dir))
        for job in jobs:
            folder = os.path.normpath(os.path.abspath(self._job_dir(sweep_dir, job, parser)))
            if os.path.commonpath([root, folder]) != root:
                print(f"benchmr: job {' '.join(job)}: refused: its folder {folder} would be outside the sweep's "
                      f"folder {root} (a value with '..'); give values without '..'", file=sys.stderr)
                raise SystemExit(2)

    @staticmethod
    def _refuse_shared_options(jobs: list[list[str]], parser: OverridesParser) -> None:
        """Exit 2 if a component option that a job chooses (``planner=rrt,mine``) is a config file outside the
        trust boundary (benchmr/trust.py): only the first job is composed before the sweep starts, so the files of
        the others are read here, before anything runs."""
        from benchmr.components import GROUPS, config_file
        from benchmr.trust import read_config_file

        seen: set[tuple[str, str]] = set()
        for job in jobs:
            for override in parser.parse_overrides(job):
                choice = (override.key_or_group, str(override.value()))
                if choice[0] not in GROUPS or choice in seen:
                    continue
                seen.add(choice)
                path = config_file(*choice)
                if path is None:
                    continue  # the job's composition names the missing option
                try:
                    read_config_file(path, shared=True)
                except RefusedConfig as exc:
                    print(f"benchmr: {exc}", file=sys.stderr)
                    raise SystemExit(2) from None

    def _job_dir(self, sweep_dir: Path, job: list[str], parser: OverridesParser) -> Path:
        assert self.config is not None
        naming = self.config.hydra.job.config.override_dirname
        dirname = get_overrides_dirname(overrides=parser.parse_overrides(job), exclude_keys=list(naming.exclude_keys),
                                        item_sep=naming.item_sep, kv_sep=naming.kv_sep)
        return sweep_dir / dirname

    def _state(self, sweep_dir: Path, job: list[str], parser: OverridesParser, fingerprint: str,
               files: dict[str, str]) -> tuple[str, list[str]]:
        """(``done`` (its marker matches), ``changed``, ``incomplete`` (records are missing) or ``new``, what
        changed since the marker was written: config files (``files`` against the marker's fingerprint's), its
        overrides, benchmr's code, the data files and plug-in modules its runs read). A marker of an older benchmr
        (no ``inputs``) matches on its fingerprint alone: its runs read what was not recorded."""
        from benchmr.inputs import code_digest, current_digests

        marker = self._job_dir(sweep_dir, job, parser) / MARKER
        try:
            data = json.loads(marker.read_text())
        except (OSError, json.JSONDecodeError):
            return "new", []
        if not isinstance(data, dict):
            return "new", []
        changed = [] if data.get("overrides") == sorted(job) else ["the job's overrides"]
        if data.get("fingerprint") != fingerprint:
            changed += self._changed_config(sweep_dir, str(data.get("fingerprint")), files)
        inputs = data.get("inputs")
        if isinstance(inputs, dict):
            if inputs.get("benchmr") != code_digest():
                changed.append("benchmr's code")
            stored = inputs.get("files") or {}
            changed += [name for name, digest in current_digests(stored).items() if digest != stored[name]]
        if changed:
            return "changed", changed
        records = data.get("records") or []
        done = records and all((marker.parent / record).is_file() for record in records)
        return ("done" if done else "incomplete"), []

    @staticmethod
    def _save_fingerprint(sweep_dir: Path, fingerprint: str, files: dict[str, str]) -> None:
        """Keep the config files' digests of this fingerprint, so that a later invocation can name those that
        changed."""
        folder = sweep_dir / FINGERPRINTS
        target = folder / f"{fingerprint}.json"
        if target.is_file():
            return
        folder.mkdir(exist_ok=True)
        temporary = folder / f".{fingerprint}.{os.getpid()}.tmp"
        temporary.write_text(json.dumps(files, sort_keys=True))
        os.replace(temporary, target)

    @staticmethod
    def _changed_config(sweep_dir: Path, fingerprint: str, files: dict[str, str]) -> list[str]:
        """The config files (and benchmr's version) that differ from those of an earlier ``fingerprint``; one
        general reason when that fingerprint's files were not kept (a sweep of an older benchmr)."""
        try:
            before = json.loads((sweep_dir / FINGERPRINTS / f"{fingerprint}.json").read_text())
        except (OSError, json.JSONDecodeError, ValueError):
            return ["config files or benchmr's version"]
        if not isinstance(before, dict):
            return ["config files or benchmr's version"]
        return sorted(name for name in set(before) | set(files) if before.get(name) != files.get(name)) or \
            ["config files"]

    def _report(self, sweep_dir: Path) -> None:
        assert self.config is not None
        try:
            from benchmr.report import collect, console_summary, generate_report
        except ImportError as exc:
            print(f"[benchmr] no report: {exc}", file=sys.stderr)
            return
        figures = OmegaConf.select(self.config, "report.figures")
        try:
            report_dir = generate_report(sweep_dir, figures=None if figures is None else list(figures),
                                         progress=lambda line: print(f"[benchmr] report: {line}", flush=True))
            runs, _ = collect(sweep_dir)
        except Exception as exc:
            print(f"[benchmr] the report stage failed: {type(exc).__name__}: {exc}", file=sys.stderr)
            return
        print(console_summary(runs), flush=True)
        claims = report_dir / "claims.md"
        if claims.is_file():
            print(claims.read_text(), flush=True)
        print(f"[benchmr] report: {report_dir}", flush=True)
