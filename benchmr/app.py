"""The ``benchmr`` command: a Hydra app that runs one benchmark run (or, with ``-m``, a sweep of them).

    benchmr env=random_indoor robot=car planner=rrt_star steer=reeds_shepp time_limit=2 seed=3

Each run writes ``record.json`` into the Hydra output folder and prints a one-line summary with its path.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from functools import cache
from pathlib import Path
from typing import Any

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf, open_dict
from omegaconf.errors import OmegaConfBaseException

from benchmr.cli import answer_help_and_version, config_errors_exit_2, hydra_error_line, import_from_working_directory
from benchmr.components import CONF_DIR, GROUPS, ConfigError
from benchmr.data_files import DATA_DIRS_KEY, command_line_data_dirs, read_data_dirs
from benchmr.inputs import changed_inputs, run_inputs
from benchmr.isolation import Runner
from benchmr.records import RECORD_FILE, SUPERSEDED, legacy_run_id, sync_files
from benchmr.records import run_id as compute_run_id
from benchmr.run import SeedIdentity, run, run_seed
from benchmr.trust import RefusedConfig, composition_deadline, end_composition

#: the file that marks a finished job of a sweep (read by the sweeper: a rerun skips the job)
JOB_MARKER = ".benchmr-job.json"
#: the resolver that turns ``experiment.version`` into the sweep folder's last part (see :func:`default_sweep_dir`)
VERSION_RESOLVER = "benchmr_version_folder"


def version_folder(version: Any) -> str:
    """``/v<version>`` below an experiment's folder, ``""`` without a version: each version of an experiment file
    writes its own folder and leaves the others' untouched."""
    if version is None:
        return ""
    text = str(version)
    if not text or "/" in text or "\\" in text or text.startswith("."):
        raise ConfigError(f"experiment.version: expected a version number or name without '/' or a leading '.', "
                          f"got {text!r}")
    return f"/v{text}"


if not OmegaConf.has_resolver(VERSION_RESOLVER):  # in every process that resolves a job's folder (workers too)
    OmegaConf.register_new_resolver(VERSION_RESOLVER, version_folder)


def job_seeds(cfg: DictConfig) -> list[int] | None:
    """The seeds this job runs one after the other, or ``None`` for the single run of ``seed``.

    ``control.seeds`` lists them (a single number is a list of one); else ``control.runs=N`` gives N seeds
    counted up from ``seed`` (as Bench-MR's ``benchmark.runs``). Setting both is an error: an experiment file's
    ``control.seeds`` would silently beat a ``control.runs`` given on the command line.
    """
    seeds = cfg.control.seeds
    runs = cfg.control.runs
    if seeds is not None:
        if runs != 1:
            raise ConfigError(f"control.runs={runs!r} has no effect: control.seeds is set (to {seeds!r}, e.g. by the "
                              "experiment file); give the seeds as control.seeds=[...] instead")
        values = [seeds] if isinstance(seeds, int) else list(seeds)
        if not values or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in values):
            raise ConfigError(f"control.seeds: expected a list of integers >= 0, got {seeds!r}")
        return [int(v) for v in values]
    if not isinstance(runs, int) or isinstance(runs, bool) or runs < 1:
        raise ConfigError(f"control.runs: expected an integer >= 1, got {runs!r}")
    seed = run_seed(cfg)
    return None if runs == 1 else list(range(seed, seed + runs))


def job_part(cfg: DictConfig) -> tuple[int, int]:
    """``control.part`` as (index, count): the sweeper splits a job's seeds over several launches ("i/n")."""
    part = OmegaConf.select(cfg, "control.part")
    if part is None:
        return 0, 1
    index, _, count = str(part).partition("/")
    try:
        i, n = int(index), int(count)
    except ValueError:
        i, n = -1, 0
    if not 0 <= i < n:
        raise ConfigError(f"control.part: expected 'i/n' with 0 <= i < n, got {part!r}")
    return i, n


def job_runs(cfg: DictConfig, output_dir: Path) -> list[tuple[int, Path]]:
    """Every (seed, folder) of the job (all its parts)."""
    seeds = job_seeds(cfg)
    return [(run_seed(cfg), output_dir)] if seeds is None else [(s, output_dir / f"seed={s}") for s in seeds]


def known_keys_violation(cfg: DictConfig) -> str | None:
    """A key that nothing reads (``+time_limt=2``, ``+isolation.gracee=1``), or None. Component groups are checked
    when they are built; ``experiment`` is free-form (experiment files keep their scales there)."""
    primary = _primary_keys()
    for key in cfg:
        name = str(key)
        if name in GROUPS or name in ("hydra", "experiment"):
            continue
        if name not in primary:
            return (f"{name}: no such key in benchmr's config (conf/config.yaml); valid top-level keys: "
                    f"{', '.join(sorted(set(primary) | set(GROUPS)))}")
        section = primary[name]
        node = cfg[name]
        if isinstance(section, dict) and isinstance(node, DictConfig):
            for inner in map(str, node):
                if inner not in section:
                    return f"{name}.{inner}: no such key in {name} (valid: {', '.join(sorted(section))})"
    return None


def data_dirs_violation(cfg: DictConfig) -> str | None:
    """Why ``control.data_dirs`` is refused, or None: its value must be what the command line gave (what
    :func:`main` read from ``sys.argv``), never one that a config file set."""
    value = OmegaConf.select(cfg, DATA_DIRS_KEY, default=None)
    folders = [] if value is None else [value] if isinstance(value, str) else value
    if (not OmegaConf.is_list(folders) and not isinstance(folders, list)) \
            or not all(isinstance(folder, str) for folder in folders):
        return f"{DATA_DIRS_KEY}: expected a list of folders, got {value!r}"
    given = {Path(str(folder)).expanduser().resolve() for folder in folders}
    if not given <= set(command_line_data_dirs()):
        return (f"{DATA_DIRS_KEY}: only the command line may name folders to read data from "
                f"({DATA_DIRS_KEY}=[FOLDER,...]); a config file (an experiment file or a component YAML) set it to "
                f"{OmegaConf.to_container(folders) if OmegaConf.is_list(folders) else folders!r}")
    return None


@cache
def _primary_keys() -> dict[str, Any]:
    plain = OmegaConf.to_container(OmegaConf.load(CONF_DIR / "config.yaml"), resolve=False)
    assert isinstance(plain, dict)
    return {str(k): v for k, v in plain.items() if k not in ("defaults", "hydra")}


#: hands out the indices of a job's runs (given their number) to this process, one at a time: a launcher that
#: shares a job's runs between its workers passes one (hydra_plugins.benchmr_plugins.launcher)
Claim = Callable[[int], Iterator[int]]


def run_job(cfg: DictConfig, choices: dict[str, str], output_dir: Path,
            claim: Claim | None = None) -> list[dict[str, Any]]:
    """Run the job's runs: one per seed (see :func:`job_seeds`), one record each; those of its ``control.part``,
    or those that ``claim`` hands out."""
    violation = known_keys_violation(cfg) or data_dirs_violation(cfg)
    if violation is not None:
        raise ConfigError(violation)
    runs = job_runs(cfg, output_dir)
    if claim is None:
        index, count = job_part(cfg)
        order: Iterable[int] = range(index, len(runs), count)
    else:
        order = claim(len(runs))
    quiet = cfg.control.quiet or os.environ.get("BENCHMR_PROGRESS") == "bar"
    records = []
    first_seed = cfg.seed
    identity = SeedIdentity(cfg)
    runner = Runner() if _reuse_process(cfg) else None
    try:
        for position in order:
            seed, folder = runs[position]
            records.append(_run_or_skip(cfg, choices, seed, folder, len(runs), quiet, identity, runner))
    finally:
        if runner is not None:
            runner.close()
        with open_dict(cfg):
            cfg.seed = first_seed  # the job's config is used for each run (no copy per run): give it back intact
    return records


def _reuse_process(cfg: DictConfig) -> bool:
    """``control.reuse_process``: run the job's runs of benchmr's own components in one process (a
    :class:`~benchmr.isolation.Runner`) instead of a fork per run."""
    value = OmegaConf.select(cfg, "control.reuse_process", default=True)
    if not isinstance(value, bool):
        raise ConfigError(f"control.reuse_process: expected true or false, got {value!r}")
    return value


def _run_or_skip(cfg: DictConfig, choices: dict[str, str], seed: int, folder: Path, runs: int,
                 quiet: bool, identity_of: SeedIdentity, runner: Runner | None) -> dict[str, Any]:
    with open_dict(cfg):
        cfg.seed = seed
    _remove_temporary_files(folder)
    identity = identity_of(cfg)
    inputs = run_inputs(identity)
    existing = _existing_record(folder)
    # A record of the same run (id and inputs) is kept, unless it is an error (a configuration or input problem,
    # cheap to retry once fixed outside the config, e.g. a missing map file). Any other record that is not an
    # error is moved aside before the run writes its own: results are never silently overwritten.
    if existing is not None and existing.get("status") != "error":
        why = stale_reason(existing, identity, choices, inputs)
        if why is None and cfg.control.skip_existing:
            _sweep_progress(runs, skipped=True)
            return existing
        kept = supersede(folder, why or "control.skip_existing=false")
        if not quiet:
            print(f"[benchmr] {folder / RECORD_FILE}: re-run ({why or 'control.skip_existing=false'}); the old "
                  f"record is kept as {kept}", flush=True)
    record = run(cfg, choices, folder, identity, runner, inputs)
    progress = _sweep_progress(runs)
    if not quiet:
        print(summary_line(record, folder / RECORD_FILE) + progress, flush=True)
    return record


def _remove_temporary_files(folder: Path) -> None:
    """Remove what an interrupted record write left behind (``.record-*.tmp``; the folder is the run's own)."""
    if folder.is_dir():
        for leftover in folder.glob(".record-*.tmp"):
            leftover.unlink(missing_ok=True)


def write_job_marker(cfg: DictConfig, output_dir: Path, overrides: list[str], fingerprint: str) -> bool:
    """Write the job's marker when every run of the job (all its parts) has a record that is not an error, so that
    a rerun skips the job; the state of a sweep is on disk as each job finishes. Returns whether it wrote it."""
    runs = job_runs(cfg, output_dir)
    records = []
    inputs: list[Any] = []
    for _, folder in runs:
        path = folder / RECORD_FILE
        try:
            record = json.loads(path.read_text())
            status = record.get("status")
        except (OSError, json.JSONDecodeError, AttributeError):
            return False
        if status == "error":
            return False  # no marker: the next invocation retries the runs that ended in an error
        records.append(str(path.relative_to(output_dir)))
        inputs.append((record.get("provenance") or {}).get("inputs"))
    sync_files(folder / RECORD_FILE for _, folder in runs)  # on disk before the marker claims them
    marker = {"fingerprint": fingerprint, "overrides": sorted(overrides), "records": sorted(records),
              "inputs": job_inputs(inputs)}
    temporary = output_dir / f"{JOB_MARKER}.{os.getpid()}.tmp"
    temporary.write_text(json.dumps(marker))
    os.replace(temporary, output_dir / JOB_MARKER)
    return True


def job_inputs(inputs: list[Any]) -> dict[str, Any] | None:
    """The inputs of a job's runs in one (:func:`~benchmr.inputs.run_inputs`): benchmr's code digest (null when
    the runs differ in it) and every file's digest; None when a record has none (written by an older benchmr)."""
    if not inputs or any(not isinstance(entry, dict) for entry in inputs):
        return None
    codes = {entry.get("benchmr") for entry in inputs}
    files: dict[str, Any] = {}
    for entry in inputs:
        for name, digest in (entry.get("files") or {}).items():
            files[name] = digest if files.get(name, digest) == digest else None
    return {"benchmr": codes.pop() if len(codes) == 1 else None, "files": dict(sorted(files.items()))}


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
    total = int(os.environ.get("BENCHMR_SWEEP_RUNS", "0")) or \
        int(os.environ.get("BENCHMR_SWEEP_JOBS", "1")) * runs_per_job
    return "  " + progress_text(marks, total, float(os.environ.get("BENCHMR_SWEEP_START", time.time())))


def progress_text(marks: bytes, total: int, started: float) -> str:
    """``[done/total runs, elapsed, ETA]`` from the progress file's bytes (the ETA uses the runs that ran, and is
    left out until one has)."""
    done, ran = len(marks), marks.count(b".")
    total = max(done, total)
    elapsed = time.time() - started
    if not ran:  # no run has ended yet (or only skipped ones): nothing to estimate from
        return f"[{done}/{total} runs, {_clock(elapsed)} elapsed]"
    eta = elapsed / ran * (total - done)
    return f"[{done}/{total} runs, {_clock(elapsed)} elapsed, ETA {_clock(eta)}]"


def _clock(seconds: float) -> str:
    minutes, secs = divmod(int(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"


def default_sweep_dir(arguments: list[str]) -> str:
    """A stable sweep folder named from the command line and the experiment's version, so that running the same
    sweep again resumes it and a new ``experiment.version`` starts a new folder.

    ``+sweep=NAME`` gives ``outputs/sweeps/NAME/v<experiment.version>`` (``outputs/sweeps/NAME`` when the
    experiment has no version); further overrides (but ``experiment.version``) add a short hash of them. The
    version is left to Hydra to resolve (:data:`VERSION_RESOLVER`): the experiment file or the command line sets it.
    """
    name = "cli"
    others = []
    for argument in arguments:
        key, _, value = argument.lstrip("+~").partition("=")
        if key == "sweep":
            name = value
        elif not argument.startswith("-") and key != "experiment.version" \
                and not key.startswith(("hydra.", "hydra/", "control.", "report.")):
            others.append(argument)
    if others or name == "cli":
        name += "-" + hashlib.sha256("\n".join(sorted(others)).encode()).hexdigest()[:8]
    return f"outputs/sweeps/{name}${{{VERSION_RESOLVER}:${{experiment.version}}}}"


def _existing_record(folder: Path) -> dict[str, Any] | None:
    """The record in ``folder``, None when there is none or it is unreadable (a torn file is run again)."""
    path = folder / RECORD_FILE
    if not path.is_file():
        return None
    try:
        record = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    return record if isinstance(record, dict) else None


def stale_reason(record: dict[str, Any], identity: dict[str, Any], choices: dict[str, str],
                 inputs: dict[str, Any]) -> str | None:
    """Why an existing record is not the result of this run (its config, option names or inputs changed), or
    None when it is. A record written before benchmr stored its inputs (no ``provenance.inputs``) is this run's
    when its id is the old formula's (:func:`~benchmr.records.legacy_run_id`) and its option names are
    ``choices``: an old sweep resumes without re-running, although what it read was not recorded."""
    stored = (record.get("provenance") or {}).get("inputs")
    names = {group: ((record.get("components") or {}).get(group) or {}).get("name") for group in choices}
    if stored is None:
        if record.get("run_id") == legacy_run_id(identity) and names == choices:
            return None
    elif record.get("run_id") == compute_run_id(identity, choices):
        changed = changed_inputs(stored, inputs)
        return f"changed: {', '.join(changed)}" if changed else None
    renamed = [f"{group} {names[group]} -> {choices[group]}" for group in choices if names[group] != choices[group]]
    keys = _changed_keys(record.get("config") or {}, identity)
    parts = renamed + ([f"config: {', '.join(keys[:3])}{' ...' if len(keys) > 3 else ''}"] if keys else [])
    return f"changed: {'; '.join(parts) or 'its run id'}"


def _changed_keys(old: Any, new: Any, prefix: str = "") -> list[str]:
    """The dotted keys whose values differ between two plain configs."""
    if isinstance(old, dict) and isinstance(new, dict):
        return [key for name in sorted(set(old) | set(new), key=str)
                for key in _changed_keys(old.get(name), new.get(name), f"{prefix}{name}.")]
    return [] if old == new else [prefix.rstrip(".")]


def superseded_dir(root: Path, started: float) -> Path:
    """Where the records that a sweep (or run) started at ``started`` (epoch s) replaced are kept."""
    return root / SUPERSEDED / time.strftime("%Y-%m-%dT%H-%M-%SZ", time.gmtime(started))


def supersede(folder: Path, why: str) -> Path:
    """Move ``folder``'s record aside, to ``<sweep>/superseded/<UTC start of this sweep>/<its path in the sweep>/``
    (outside a sweep, below ``folder`` itself), and note why in ``reasons.txt`` there. Returns the new path."""
    sweep = os.environ.get("BENCHMR_SWEEP_DIR")
    root = Path(sweep) if sweep and folder.resolve().is_relative_to(Path(sweep).resolve()) else folder
    started = float(os.environ.get("BENCHMR_SWEEP_START", time.time())) if sweep else time.time()
    aside = superseded_dir(root, started)
    target = aside / folder.resolve().relative_to(root.resolve()) / RECORD_FILE
    target.parent.mkdir(parents=True, exist_ok=True)
    number = 1
    while target.exists():  # a second rerun within the same second
        number += 1
        target = target.with_name(f"record-{number}.json")
    os.replace(folder / RECORD_FILE, target)
    line = f"{target.relative_to(aside)}: {why}\n"
    descriptor = os.open(aside / "reasons.txt", os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(descriptor, line.encode())
    finally:
        os.close(descriptor)
    return target


def _number(value: Any, spec: str) -> str:
    """``value`` formatted with ``spec``, or ``-`` when it is not a finite number."""
    if isinstance(value, bool) or not isinstance(value, int | float) or value != value or abs(value) == float("inf"):
        return "-"
    return format(value, spec)


def summary_line(record: dict[str, Any], path: Path) -> str:
    """A one-line summary of a run's outcome and where its record is (never raises on missing numbers)."""
    names = record["components"]
    raw = record["metrics"]["raw"]
    parts = [f"[{record['status']}]", f"{names['planner']['name']}+{names['steer']['name']}",
             f"on {names['env']['name']} ({names['robot']['name']}) seed {record['seed']}"]
    if raw.get("found"):
        parts.append(f"length {_number(raw['path_length'], '.2f')} m, {_number(raw['planning_time'], '.3f')} s,"
                     f" cusps {raw['cusps']}, collision-free {raw['collision_free']}")
        smoothed = record["metrics"]["smoothed"]
        if smoothed and smoothed.get("found"):
            parts.append(f"| {names['smoother']['name']}: {_number(smoothed['path_length'], '.2f')} m in "
                         f"{_number(smoothed['smoothing_time'], '.3f')} s, cusps {smoothed['cusps']}, "
                         f"collision-free {smoothed['collision_free']}")
    elif record["message"]:
        parts.append(f"- {record['message'].splitlines()[0]}")
    parts.append(f"-> {path}")
    return " ".join(parts)


def _watch_sweep_parent() -> None:
    """End this worker when the sweep's main process ends, however it ends (a SIGKILL included): a thread notices
    that the process was re-parented and exits; the run's child has PR_SET_PDEATHSIG and dies with it. Only for
    a direct child of the sweep's process (local workers), not for a cluster job, which runs on by design."""
    global _watching
    parent = os.environ.get("BENCHMR_SWEEP_PID")
    if _watching or parent is None or str(os.getppid()) != parent:
        return
    _watching = True

    def watch() -> None:
        while os.getppid() == int(parent):
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="benchmr-sweep-watch", daemon=True).start()


_watching = False


def _error_line(exc: Exception) -> str:
    """One line for a configuration error (OmegaConf's and Hydra's messages span several lines)."""
    return hydra_error_line(exc)


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")
def _hydra_main(cfg: DictConfig, claim: Claim | None = None) -> Any:
    hydra_cfg = HydraConfig.get()
    import_from_working_directory(hydra_cfg.runtime.cwd)  # a sweep's worker, a cluster job: the user's folder
    choices = {group: str(hydra_cfg.runtime.choices.get(group)) for group in GROUPS}
    output_dir = Path(hydra_cfg.runtime.output_dir)
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    if multirun:
        _watch_sweep_parent()
        if os.environ.get("SUBMITIT_EXECUTOR") and threading.current_thread() is threading.main_thread():
            # a cluster job: submitit ignores SIGTERM ("Bypassing signal SIGTERM"), so scancel would wait for
            # Slurm's SIGKILL; end at once instead (the run's child dies with its group, records stay whole)
            signal.signal(signal.SIGTERM, _terminate)
    try:
        records = run_job(cfg, choices, output_dir, claim)
        fingerprint = os.environ.get("BENCHMR_SWEEP_FINGERPRINT")
        if multirun and fingerprint:
            overrides = [o for o in hydra_cfg.overrides.task if not o.startswith("control.part=")]
            write_job_marker(cfg, output_dir, overrides, fingerprint)
    except (ConfigError, OmegaConfBaseException) as exc:
        if multirun:
            return {"config_error": _error_line(exc)}  # the sweeper reports it with the job
        print(f"benchmr: {_error_line(exc)}", file=sys.stderr)
        raise SystemExit(2) from None
    if hydra_cfg.mode == RunMode.RUN and any(record["status"] == "error" for record in records):
        raise SystemExit(2)  # a single run with a configuration or input error
    return [{"status": r["status"], "message": (r["message"] or "").split("\n", 1)[0]} for r in records]


def _terminate(signum: int, frame: Any) -> None:
    """SIGTERM (scancel, kill, a closed session) and Ctrl-C: end a sweep or a run with KeyboardInterrupt; while
    Hydra composes the config (nothing written yet), end the process at once (see benchmr.trust.end_composition)."""
    end_composition(frame, "interrupted while composing the config", 130)
    raise KeyboardInterrupt


#: ``benchmr -m ... --dry-run``: print the sweep's jobs, runs and CPU-hours and run nothing
DRY_RUN_FLAG = "--dry-run"


def main() -> None:
    """Console entry point. A multirun without ``hydra.sweep.dir`` gets a stable folder (see default_sweep_dir)."""
    arguments = sys.argv[1:]
    answer_help_and_version("benchmr", "", arguments, hydra_help=True)
    import_from_working_directory()
    multirun = any(a in ("-m", "--multirun") for a in arguments)
    if DRY_RUN_FLAG in arguments:  # Hydra's parser does not know it: the sweeper's option instead
        if not multirun:
            print(f"benchmr: {DRY_RUN_FLAG} plans a sweep: add -m (benchmr -m +sweep=NAME {DRY_RUN_FLAG})",
                  file=sys.stderr)
            raise SystemExit(2)
        sys.argv = [a for a in sys.argv if a != DRY_RUN_FLAG] + ["hydra.sweeper.dry_run=true"]
        arguments = sys.argv[1:]
    if multirun and not any(a.startswith("hydra.sweep.dir=") for a in arguments):
        # beside the other overrides, so that Hydra's argument parser reads it with them
        overrides = [i for i, a in enumerate(arguments) if "=" in a and not a.startswith("-")]
        position = overrides[-1] + 2 if overrides else len(sys.argv)
        folder = default_sweep_dir(arguments).replace("\\", "\\\\").replace("'", "\\'")
        sys.argv.insert(position, f"hydra.sweep.dir='{folder}'")  # quoted: Hydra resolves the version in it
    refused = read_data_dirs(arguments)  # the only source of control.data_dirs
    if refused is not None:
        print(f"benchmr: {refused}", file=sys.stderr)
        raise SystemExit(2)
    signal.signal(signal.SIGTERM, _terminate)
    signal.signal(signal.SIGINT, _terminate)
    try:
        with composition_deadline(), config_errors_exit_2("benchmr"):
            _hydra_main()
    except RefusedConfig as exc:
        print(f"benchmr: {exc}", file=sys.stderr)  # a config file outside the trust boundary (benchmr/trust.py)
        raise SystemExit(2) from None
    except KeyboardInterrupt:
        print("\nbenchmr: interrupted. Every finished run's record is kept; run the same command again to resume.",
              file=sys.stderr)
        raise SystemExit(130) from None
    sys.stdout.flush()


if __name__ == "__main__":
    main()
