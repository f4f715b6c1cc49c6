"""The ``benchmr`` sweeper: Hydra's basic cartesian sweeper, made cheap to start and resumable.

- It does not compose every job's config up front (Hydra's basic sweeper does, at about 16 configs a second):
  only the first job is validated, so a typo still fails at once.
- It skips jobs that a previous invocation finished: a finished job leaves a marker in its folder with a
  fingerprint of the job's overrides and of every config file; a job whose marker matches is not launched.
  Inside a job, each run is skipped when its record (same run id) exists, so a sweep killed half-way loses
  no finished record and a changed config re-runs exactly what it changes.
- It prints a plan (total, done, to run), tells the jobs the sweep's size for their progress lines, and at
  the end runs the report stage over the sweep folder and prints a summary per planner.
"""


import hashlib
import json
import logging
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from hydra._internal.config_loader_impl import get_overrides_dirname
from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.utils import JobReturn, JobStatus
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, SWEEPS_DIR, user_folder

log = logging.getLogger(__name__)

MARKER = ".benchmr-job.json"


@dataclass
class BenchmrSweeperConf:
    """The sweeper's config node (``hydra/sweeper=benchmr``). No ``from __future__ import annotations`` in this
    module: Hydra's plugin scan executes it outside ``sys.modules``, where string annotations break dataclasses."""

    _target_: str = "hydra_plugins.benchmr_plugins.sweeper.BenchmrSweeper"
    max_batch_size: Optional[int] = None  # noqa: UP045 - OmegaConf structured configs need typing.Optional
    params: Optional[dict[str, str]] = None  # noqa: UP045
    resume: bool = True  # skip jobs finished by an earlier invocation of the same sweep
    report: bool = True  # run the report stage at the end


ConfigStore.instance().store(group="hydra/sweeper", name="benchmr", node=BenchmrSweeperConf, provider="benchmr")


def config_fingerprint() -> str:
    """A hash of every config and experiment file benchmr can load (shipped, and the working directory's)."""
    digest = hashlib.sha256()
    folders = [CONF_DIR, SWEEPS_DIR, Path.cwd() / "sweeps", user_folder("conf")]
    for folder in folders:
        if folder is not None and folder.is_dir():
            for path in sorted(folder.rglob("*.yaml")):
                digest.update(str(path.relative_to(folder)).encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _status(record: Path) -> str | None:
    try:
        return json.loads(record.read_text()).get("status")
    except (OSError, json.JSONDecodeError, AttributeError):
        return None


class BenchmrSweeper(BasicSweeper):
    def __init__(self, max_batch_size: int | None = None, params: dict[str, str] | None = None,
                 resume: bool = True, report: bool = True) -> None:
        super().__init__(max_batch_size=max_batch_size, params=params)
        self.resume = resume
        self.report = report

    def sweep(self, arguments: list[str]) -> Any:
        assert self.config is not None and self.launcher is not None and self.hydra_context is not None
        started = time.time()
        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        overrides = parser.parse_overrides(self._parse_config() + list(arguments))
        jobs = [job for batch in self.split_arguments(overrides, None) for job in batch]

        sweep_dir = Path(self.config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        OmegaConf.save(self.config, sweep_dir / "multirun.yaml")
        fingerprint = config_fingerprint()
        todo = [job for job in jobs if not (self.resume and self._finished(sweep_dir, job, parser, fingerprint))]
        print(f"[benchmr] sweep {sweep_dir}: {len(jobs)} jobs, {len(jobs) - len(todo)} already done, "
              f"{len(todo)} to run", flush=True)
        (sweep_dir / "plan.json").write_text(json.dumps({"jobs": len(jobs), "to_run": len(todo)}))

        returns: list[list[JobReturn]] = []
        failures = 0
        if todo:
            self.validate_batch_is_legal(todo[:1])
            os.environ["BENCHMR_SWEEP_DIR"] = str(sweep_dir.resolve())
            os.environ["BENCHMR_SWEEP_JOBS"] = str(len(todo))
            os.environ["BENCHMR_SWEEP_START"] = str(started)
            (sweep_dir / ".progress").write_text("")
            batch_size = self.max_batch_size or len(todo)
            for first in range(0, len(todo), batch_size):
                batch = todo[first : first + batch_size]
                results = list(self.launcher.launch(batch, initial_job_idx=first))
                for job, result in zip(batch, results, strict=True):
                    if result.status == JobStatus.COMPLETED:
                        self._mark_finished(sweep_dir, job, parser, fingerprint)
                    else:
                        failures += 1
                        print(f"[benchmr] job {' '.join(job)} failed: {result._return_value!r}", file=sys.stderr)
                returns.append(results)
        print(f"[benchmr] sweep finished in {time.time() - started:.1f} s ({failures} failed jobs)", flush=True)
        if self.report and (todo or not (sweep_dir / "report" / "index.md").is_file()):
            self._report(sweep_dir)
        elif self.report:
            print(f"[benchmr] nothing new to report: {sweep_dir / 'report'} is up to date", flush=True)
        return returns

    def _job_dir(self, sweep_dir: Path, job: list[str], parser: OverridesParser) -> Path:
        assert self.config is not None
        naming = self.config.hydra.job.config.override_dirname
        dirname = get_overrides_dirname(overrides=parser.parse_overrides(job), exclude_keys=list(naming.exclude_keys),
                                        item_sep=naming.item_sep, kv_sep=naming.kv_sep)
        return sweep_dir / dirname

    def _finished(self, sweep_dir: Path, job: list[str], parser: OverridesParser, fingerprint: str) -> bool:
        marker = self._job_dir(sweep_dir, job, parser) / MARKER
        try:
            data = json.loads(marker.read_text())
        except (OSError, json.JSONDecodeError):
            return False
        if data.get("fingerprint") != fingerprint or data.get("overrides") != sorted(job):
            return False
        records = data.get("records") or []
        return bool(records) and all((marker.parent / record).is_file() for record in records)

    def _mark_finished(self, sweep_dir: Path, job: list[str], parser: OverridesParser, fingerprint: str) -> None:
        folder = self._job_dir(sweep_dir, job, parser)
        if folder.is_dir():
            records = sorted(str(path.relative_to(folder)) for path in folder.rglob("record.json"))
            if any(_status(folder / record) == "error" for record in records):
                return  # no marker: the next invocation retries the runs that ended in an error
            temporary = folder / (MARKER + ".tmp")
            temporary.write_text(json.dumps({"fingerprint": fingerprint, "overrides": sorted(job), "records": records}))
            os.replace(temporary, folder / MARKER)

    def _report(self, sweep_dir: Path) -> None:
        assert self.config is not None
        try:
            from benchmr.report import collect, console_summary, generate_report
        except ImportError as exc:
            print(f"[benchmr] no report: {exc}", file=sys.stderr)
            return
        figures = OmegaConf.select(self.config, "report.figures")
        try:
            report_dir = generate_report(sweep_dir, figures=None if figures is None else list(figures))
            runs, _ = collect(sweep_dir)
        except Exception as exc:
            print(f"[benchmr] the report stage failed: {type(exc).__name__}: {exc}", file=sys.stderr)
            return
        print(console_summary(runs), flush=True)
        print(f"[benchmr] report: {report_dir}", flush=True)
