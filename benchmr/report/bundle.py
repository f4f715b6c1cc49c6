"""A result bundle: one folder (or ``.tar.gz``) a reader can check every number of a sweep with, without the
author's machine (``benchmr-report SWEEP_DIR --bundle OUT``).

The bundle is a sweep folder itself, so ``benchmr-report <bundle>`` redraws it:

- the job folders with every record (``record.json``: each run's resolved config, seed, inputs' digests, metrics),
  the records that reruns replaced (``superseded/`` and its ``reasons.txt``), the job markers and Hydra's job
  configs (``.hydra/*.yaml``) and the sweep's ``multirun.yaml``;
- ``experiment/<name>.yaml``: the experiment file the sweep ran (when it can be found);
- ``requirements.lock``: Python's version and platform, and every installed distribution as ``name==version``
  (``importlib.metadata``: what ``pip freeze`` lists);
- ``report/``: the report (``index.html``, tables, figures) drawn from the bundle's own records;
- ``plannerarena.db``: OMPL's benchmark database of the same runs (Planner Arena, ``ompl_benchmark_statistics``);
- ``BUNDLE.md``: what is where, and the commands to redraw.

A ``.tar.gz`` given to ``benchmr-report`` is unpacked beside it (``x.tar.gz`` -> ``x/``, never outside that
folder) and reported from there.
"""

from __future__ import annotations

import platform
import shutil
import sys
import tarfile
from importlib import metadata
from pathlib import Path

#: the bundle's files besides the sweep's own
LOCK_FILE = "requirements.lock"
DATABASE_FILE = "plannerarena.db"
README_FILE = "BUNDLE.md"
EXPERIMENT_FOLDER = "experiment"
ARCHIVE_SUFFIX = ".tar.gz"
#: the sweep's files a bundle copies (besides ``record*.json``): names, and suffixes inside ``.hydra`` folders
_COPIED_NAMES = ("multirun.yaml", "reasons.txt", ".benchmr-job.json")


def package_lock() -> str:
    """Python's version and platform, then every installed distribution as ``name==version``, sorted by name."""
    versions: dict[str, str] = {}
    for distribution in metadata.distributions():
        name = distribution.name  # the metadata's Name (None for a broken installation)
        if name:
            versions.setdefault(str(name).lower().replace("_", "-"), f"{name}=={distribution.version}")
    header = [f"# python {platform.python_version()} ({sys.implementation.name}) on {platform.platform()}",
              "# every installed distribution (importlib.metadata), as pip freeze lists them"]
    return "\n".join([*header, *(versions[name] for name in sorted(versions))]) + "\n"


def _copied(relative: Path) -> bool:
    """Whether a file of the sweep folder (path relative to it) goes into the bundle: records, the reasons of
    superseded ones, job markers, Hydra's configs; never an earlier report, lock, progress file or cache."""
    parts = relative.parts
    if parts[0].startswith("report") or parts[0] in (".lock", ".progress", "plan.json") or \
            parts[0].startswith(".benchmr-"):
        return False
    name = relative.name
    if name.startswith("record") and name.endswith(".json"):
        return True
    if name in _COPIED_NAMES:
        return True
    return ".hydra" in parts[:-1] and name.endswith(".yaml")


def bundle_folder(target: Path) -> Path:
    """The folder a bundle is written into: ``target``, or ``target`` without ``.tar.gz`` for an archive."""
    return target.with_name(target.name[: -len(ARCHIVE_SUFFIX)]) if target.name.endswith(ARCHIVE_SUFFIX) else target


def copy_sweep(sweep_dir: Path, folder: Path) -> int:
    """Copy the sweep's records, markers and configs into ``folder`` (see :func:`_copied`); the number of files."""
    count = 0
    for path in sorted(sweep_dir.rglob("*")):
        relative = path.relative_to(sweep_dir)
        if not path.is_file() or path.is_symlink() or not _copied(relative):
            continue
        target = folder / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(path, target)
        count += 1
    return count


def copy_experiment(sweep_dir: Path, folder: Path) -> Path | None:
    """Copy the experiment file the sweep ran (from its ``multirun.yaml``) to ``folder/experiment/``."""
    from benchmr.report.html import sweep_command

    _, experiment = sweep_command(sweep_dir)
    if experiment is None:
        return None
    target = folder / EXPERIMENT_FOLDER / experiment.name
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(experiment, target)
    return target


def readme(sweep_dir: Path, files: int, experiment: Path | None, archive: bool) -> str:
    """The bundle's ``BUNDLE.md``: what is where, and how to redraw and re-check."""
    experiment_line = (f"- `{EXPERIMENT_FOLDER}/{experiment.name}`: the experiment file the sweep ran."
                       if experiment is not None else "- no experiment file: the sweep ran from the command line "
                       "(the command is in `multirun.yaml` and in the report).")
    return "\n".join([
        f"# Result bundle of `{sweep_dir}`",
        "",
        f"- {files} files of the sweep: the job folders with every `record.json` (each run's resolved config, seed, "
        "the digests of what it read, its metrics), `superseded/` (records that reruns replaced, with "
        "`reasons.txt`), the job markers and `.hydra/` configs, and `multirun.yaml`.",
        experiment_line,
        f"- `{LOCK_FILE}`: Python's version and every installed distribution (`pip install -r {LOCK_FILE}` "
        "rebuilds the environment).",
        "- `report/index.html`: the report drawn from these records (tables, figures, tests).",
        f"- `{DATABASE_FILE}`: OMPL's benchmark database of the same runs (Planner Arena, "
        "`ompl_benchmark_statistics`).",
        "",
        "Redraw the report from the records alone:",
        "",
        "```bash",
        f"benchmr-report {'<this archive>.tar.gz' if archive else '<this folder>'}",
        "```",
        "",
    ])


def write_bundle(sweep_dir: Path, target: Path) -> tuple[Path, int, Path | None]:
    """Copy a sweep's records, configs and experiment file and the package lock into ``bundle_folder(target)``
    (which must not exist or be empty, and not lie inside the sweep); the report and database are the caller's.
    Returns (the folder, the files copied, the experiment file's copy or None)."""
    folder = bundle_folder(target)
    if folder.resolve().is_relative_to(sweep_dir.resolve()):
        raise ValueError(f"--bundle {target}: the bundle must lie outside the sweep folder {sweep_dir}")
    if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
        raise ValueError(f"--bundle {target}: {folder} exists and is not an empty folder; give a new path")
    if target.name.endswith(ARCHIVE_SUFFIX) and target.exists():
        raise ValueError(f"--bundle {target}: the archive exists; give a new path")
    folder.mkdir(parents=True, exist_ok=True)
    files = copy_sweep(sweep_dir, folder)
    experiment = copy_experiment(sweep_dir, folder)
    (folder / LOCK_FILE).write_text(package_lock())
    (folder / README_FILE).write_text(readme(sweep_dir, files, experiment, target.name.endswith(ARCHIVE_SUFFIX)))
    return folder, files, experiment


def pack(folder: Path, target: Path) -> Path:
    """Write ``folder`` as the archive ``target`` (its members below ``folder``'s name) and remove the folder."""
    with tarfile.open(target, "w:gz") as archive:
        archive.add(folder, arcname=folder.name)
    shutil.rmtree(folder)
    return target


def unpack(archive: Path) -> Path:
    """The folder of a bundle archive: unpacked beside it (``x.tar.gz`` -> ``x/``) unless that folder exists; only
    regular files and folders below it (``tarfile``'s ``data`` filter)."""
    folder = bundle_folder(archive)
    if folder.is_dir():
        if not (folder / README_FILE).is_file():
            raise ValueError(f"{archive}: {folder} exists and is not this bundle's folder; move it away first")
        return folder
    with tarfile.open(archive, "r:gz") as opened:
        tops = {Path(name).parts[0] for name in opened.getnames() if Path(name).parts}
        if len(tops) != 1:
            raise ValueError(f"{archive}: not a benchmr bundle (expected every member below one folder)")
        unpacking = folder.with_name(f".{folder.name}.unpacking")
        shutil.rmtree(unpacking, ignore_errors=True)
        opened.extractall(unpacking, filter="data")
    top = unpacking / tops.pop()
    if not (top / README_FILE).is_file():
        shutil.rmtree(unpacking)
        raise ValueError(f"{archive}: not a benchmr bundle (no {README_FILE} in it)")
    top.rename(folder)  # named after the archive, whatever the author's folder was called
    shutil.rmtree(unpacking)
    return folder
