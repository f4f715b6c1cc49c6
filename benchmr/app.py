"""The ``benchmr`` command: a Hydra app that runs one benchmark run (or, with ``-m``, a sweep of them).

    benchmr env=random_indoor robot=car planner=rrt_star steer=reeds_shepp time_limit=2 seed=3

Each run writes ``record.json`` into the Hydra output folder and prints a one-line summary with its path.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, open_dict

from benchmr.components import CONF_DIR, GROUPS, ConfigError
from benchmr.records import RECORD_FILE
from benchmr.records import run_id as compute_run_id
from benchmr.run import identity_config, run


def job_seeds(cfg: DictConfig) -> list[int] | None:
    """The seeds this job runs one after the other, or ``None`` for the single run of ``seed``.

    ``control.seeds`` lists them (a single number is a list of one); else ``control.runs=N`` gives N seeds
    counted up from ``seed`` (as Bench-MR's ``benchmark.runs``).
    """
    seeds = cfg.control.seeds
    if seeds is not None:
        values = [seeds] if isinstance(seeds, int) else list(seeds)
        if not values or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in values):
            raise ConfigError(f"control.seeds: expected a list of integers >= 0, got {seeds!r}")
        return [int(v) for v in values]
    runs = cfg.control.runs
    if not isinstance(runs, int) or isinstance(runs, bool) or runs < 1:
        raise ConfigError(f"control.runs: expected an integer >= 1, got {runs!r}")
    return None if runs == 1 else list(range(int(cfg.seed), int(cfg.seed) + runs))


def run_job(cfg: DictConfig, choices: dict[str, str], output_dir: Path) -> list[dict[str, Any]]:
    """Run the job's runs: one per seed (see :func:`job_seeds`), one record each."""
    seeds = job_seeds(cfg)
    plan = [(int(cfg.seed), output_dir)] if seeds is None else [(seed, output_dir / f"seed={seed}") for seed in seeds]
    records = []
    for seed, folder in plan:
        run_cfg = cfg.copy()
        with open_dict(run_cfg):
            run_cfg.seed = seed
        existing = _existing_record(folder, compute_run_id(identity_config(run_cfg)))
        # A record of the same run id is kept, unless it is an error (a configuration or input problem, cheap to
        # retry once fixed outside the config, e.g. a missing map file).
        if existing is not None and cfg.control.skip_existing and existing.get("status") != "error":
            records.append(existing)
            _sweep_progress(len(plan), skipped=True)
            continue
        record = run(run_cfg, choices, folder)
        records.append(record)
        if not cfg.control.quiet:
            print(summary_line(record, folder / RECORD_FILE) + _sweep_progress(len(plan)), flush=True)
    return records


def _sweep_progress(runs_per_job: int, skipped: bool = False) -> str:
    """Count this run in the sweep's progress file and describe the sweep's progress (empty outside a sweep).

    The file holds one byte a run (``.`` ran, ``s`` skipped: its record existed); the ETA uses the runs that ran.
    """
    sweep_dir = os.environ.get("BENCHMR_SWEEP_DIR")
    if not sweep_dir:
        return ""
    progress = Path(sweep_dir) / ".progress"
    descriptor = os.open(progress, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(descriptor, b"s" if skipped else b".")
    finally:
        os.close(descriptor)
    marks = progress.read_bytes()
    done, ran = len(marks), marks.count(b".")
    total = max(done, int(os.environ.get("BENCHMR_SWEEP_JOBS", "1")) * runs_per_job)
    elapsed = time.time() - float(os.environ.get("BENCHMR_SWEEP_START", time.time()))
    eta = elapsed / ran * (total - done) if ran else 0.0
    return f"  [{done}/{total} runs, {_clock(elapsed)} elapsed, ETA {_clock(eta)}]"


def _clock(seconds: float) -> str:
    minutes, secs = divmod(int(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"


def default_sweep_dir(arguments: list[str]) -> str:
    """A stable sweep folder named from the command line, so that running the same sweep again resumes it.

    ``+sweep=NAME`` gives ``outputs/sweeps/NAME``; further overrides add a short hash of them.
    """
    name = "cli"
    others = []
    for argument in arguments:
        key, _, value = argument.lstrip("+~").partition("=")
        if key == "sweep":
            name = value
        elif not argument.startswith("-") and not key.startswith(("hydra.", "hydra/", "control.", "report.")):
            others.append(argument)
    if others or name == "cli":
        name += "-" + hashlib.sha256("\n".join(sorted(others)).encode()).hexdigest()[:8]
    return f"outputs/sweeps/{name}"


def _existing_record(folder: Path, expected_id: str) -> dict[str, Any] | None:
    path = folder / RECORD_FILE
    if not path.is_file():
        return None
    try:
        record = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    return record if isinstance(record, dict) and record.get("run_id") == expected_id else None


def summary_line(record: dict[str, Any], path: Path) -> str:
    """A one-line summary of a run's outcome and where its record is."""
    names = record["components"]
    raw = record["metrics"]["raw"]
    parts = [f"[{record['status']}]", f"{names['planner']['name']}+{names['steer']['name']}",
             f"on {names['env']['name']} ({names['robot']['name']}) seed {record['seed']}"]
    if raw.get("found"):
        parts.append(f"length {raw['path_length']:.2f} m, {raw['planning_time']:.3f} s,"
                     f" cusps {raw['cusps']}, collision-free {raw['collision_free']}")
        smoothed = record["metrics"]["smoothed"]
        if smoothed and smoothed.get("found"):
            parts.append(f"| {names['smoother']['name']}: {smoothed['path_length']:.2f} m in "
                         f"{smoothed['smoothing_time']:.3f} s, cusps {smoothed['cusps']}, "
                         f"collision-free {smoothed['collision_free']}")
    elif record["message"]:
        parts.append(f"- {record['message'].splitlines()[0]}")
    parts.append(f"-> {path}")
    return " ".join(parts)


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")
def _hydra_main(cfg: DictConfig) -> None:
    hydra_cfg = HydraConfig.get()
    choices = {group: str(hydra_cfg.runtime.choices.get(group)) for group in GROUPS}
    try:
        records = run_job(cfg, choices, Path(hydra_cfg.runtime.output_dir))
    except ConfigError as exc:
        print(f"benchmr: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    if hydra_cfg.mode == RunMode.RUN and any(record["status"] == "error" for record in records):
        raise SystemExit(2)  # a single run with a configuration or input error: scripts see it (sweeps go on)


def main() -> None:
    """Console entry point. A multirun without ``hydra.sweep.dir`` gets a stable folder (see default_sweep_dir)."""
    arguments = sys.argv[1:]
    multirun = any(a in ("-m", "--multirun") for a in arguments)
    if multirun and not any(a.startswith("hydra.sweep.dir=") for a in arguments):
        # beside the other overrides, so that Hydra's argument parser reads it with them
        overrides = [i for i, a in enumerate(arguments) if "=" in a and not a.startswith("-")]
        position = overrides[-1] + 2 if overrides else len(sys.argv)
        sys.argv.insert(position, f"hydra.sweep.dir={default_sweep_dir(arguments)}")
    try:
        _hydra_main()
    except KeyboardInterrupt:
        print("\nbenchmr: interrupted. Every finished run's record is kept; run the same command again to resume.",
              file=sys.stderr)
        raise SystemExit(130) from None
    sys.stdout.flush()


if __name__ == "__main__":
    main()
