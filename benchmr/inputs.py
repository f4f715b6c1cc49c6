"""What a run reads besides its config, and digests of it: benchmr's own code, the data files its config names
(maps, scenario files, images, SVG worlds and footprints, motion primitives) and the source of its plug-ins.

A record keeps these digests (``provenance.inputs``); a rerun re-runs a run whose inputs changed and keeps the old
record aside (:mod:`benchmr.app`), and a job's marker keeps the union over its runs, so that the sweeper sees a
changed map or a changed plug-in without composing the job (:mod:`hydra_plugins.benchmr_plugins.sweeper`).

Cost: benchmr's code is hashed once per process (~0.8 MB, a few ms); a file once per process while its size and
modification time stay the same; which file a config string names is looked up once per string.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
from collections.abc import Iterator, Mapping
from functools import cache
from pathlib import Path
from typing import Any

from benchmr.data_files import DATA_DIR

#: benchmr's package folder; its source files (but ``report/``, which only reads records) make the code digest
PACKAGE_DIR = Path(__file__).resolve().parent
#: a label of a shipped file starts with this (``benchmr:data/moving_ai_scenarios/Berlin_0_256.map``)
SHIPPED = "benchmr:"
#: the label of benchmr's own code in :func:`run_inputs`
CODE = "benchmr"
#: the digest of a file that is missing or unreadable
MISSING = "missing"

_file_digests: dict[str, tuple[tuple[int, int, int], str]] = {}
_named: dict[tuple[str, str], tuple[Path, ...]] = {}
_modules: dict[str, Path | None] = {}
_labels: dict[tuple[str, str], str] = {}


@cache
def code_digest() -> str:
    """SHA-256 (16 hex digits) of benchmr's source files (``*.py`` below the package, ``report/`` left out): once
    per process."""
    digest = hashlib.sha256()
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        relative = path.relative_to(PACKAGE_DIR)
        if relative.parts[0] in ("report",) or "__pycache__" in relative.parts:
            continue
        digest.update(relative.as_posix().encode() + b"\0")
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def file_digest(path: Path) -> str:
    """SHA-256 (16 hex digits) of a file's content (read in 1 MiB chunks), :data:`MISSING` when it cannot be read;
    computed again only when the file's size, modification time or inode change."""
    key = str(path)
    try:
        status = os.stat(path)
    except OSError:
        return MISSING
    stamp = (status.st_size, status.st_mtime_ns, status.st_ino)
    known = _file_digests.get(key)
    if known is not None and known[0] == stamp:
        return known[1]
    hasher = hashlib.sha256()
    if status.st_size > 0:  # /proc files say 0 and may block when read: their digest is the empty file's
        try:
            with open(path, "rb") as file:
                while chunk := file.read(1 << 20):
                    hasher.update(chunk)
        except OSError:
            return MISSING
    digest = hasher.hexdigest()[:16]
    _file_digests[key] = (stamp, digest)
    return digest


def label(path: Path) -> str:
    """How :func:`run_inputs` names a file: ``benchmr:<path in the package>`` for a shipped file, the path relative
    to the working directory below it, else the absolute path (:func:`labelled_path` reverses it)."""
    key = (str(path), os.getcwd())
    known = _labels.get(key)
    if known is None:
        known = _labels[key] = _label(path)
    return known


def _label(path: Path) -> str:
    resolved = path.resolve()
    if resolved.is_relative_to(PACKAGE_DIR):
        return SHIPPED + resolved.relative_to(PACKAGE_DIR).as_posix()
    cwd = Path.cwd()
    return resolved.relative_to(cwd).as_posix() if resolved.is_relative_to(cwd) else str(resolved)


def labelled_path(name: str) -> Path:
    """The file that :func:`label` named ``name``."""
    if name.startswith(SHIPPED):
        return PACKAGE_DIR / name[len(SHIPPED):]
    return Path(name) if Path(name).is_absolute() else Path.cwd() / name


def named_files(value: str) -> tuple[Path, ...]:
    """The data files that a config string names, as benchmr's readers find them (:func:`benchmr.data_files.
    resolve_data_file`, :func:`benchmr.lattice.primitives.load_primitives`): a bare name of a shipped file, else an
    existing file path; a ``.map`` brings its scenario file (``<map>.scen`` beside it, else shipped). Empty for
    any other string. Looked up once per string and working directory."""
    if not value or len(value) > 1024 or "\0" in value or "\n" in value or "${" in value:
        return ()
    key = (value, os.getcwd())
    found = _named.get(key)
    if found is None:
        found = _lookup(value)
        _named[key] = found
    return found


def _lookup(value: str) -> tuple[Path, ...]:
    given = Path(value).expanduser()
    path: Path | None = None
    if given.name == value:  # a bare name of a shipped file means the shipped file, in any of the data folders
        path = next((folder / value for folder in _data_folders() if (folder / value).is_file()), None)
    if path is None:
        try:
            path = given.resolve() if given.is_file() else None
        except OSError:
            path = None
    if path is None or path.parts[1:2] in (("proc",), ("sys",), ("dev",)):  # the machine's state, not data
        return ()
    if path.suffix == ".map":
        from benchmr.environments.moving_ai import scenarios_path

        scenarios = scenarios_path(path, None)
        return (path,) if scenarios is None else (path, scenarios)
    return (path,)


@cache
def _data_folders() -> tuple[Path, ...]:
    """The folders of shipped data files (maps, images, SVG worlds, motion primitives)."""
    return tuple(sorted(folder for folder in DATA_DIR.iterdir() if folder.is_dir()))


def plugin_module(target: str) -> Path | None:
    """The source file of the module that holds a ``_target_`` outside benchmr, or None (benchmr's own, or a
    module without a source file). Looked up once per target per process."""
    if target in _modules:
        return _modules[target]
    found: Path | None = None
    module = target
    while "." in module and found is None:
        module = module.rpartition(".")[0]
        if module == "benchmr" or module.startswith("benchmr."):
            break
        try:
            spec = importlib.util.find_spec(module)
        except Exception:  # a module that fails to import: the run's build reports it
            spec = None
        if spec is not None and spec.origin and spec.origin.endswith(".py") and Path(spec.origin).is_file():
            found = Path(spec.origin)
    _modules[target] = found
    return found


def _strings(value: Any) -> Iterator[tuple[str, str]]:
    """Every (key, string) leaf of a plain tree of dicts and lists (a list item's key is its list's)."""
    if isinstance(value, Mapping):
        for key, item in value.items():
            if isinstance(item, str):
                yield str(key), item
            else:
                yield from _strings(item)
    elif isinstance(value, list):
        for item in value:
            if isinstance(item, str):
                yield "", item
            else:
                yield from _strings(item)


def run_inputs(config: Mapping[str, Any]) -> dict[str, Any]:
    """The digests of what the run of the resolved ``config`` reads besides it: ``{"benchmr": code digest,
    "files": {label: digest}}``, the files being the data files its strings name and the modules of its
    ``_target_``\\ s outside benchmr (see :func:`label`)."""
    files: dict[str, str] = {}
    for key, value in _strings(config):
        paths = named_files(value) if key != "_target_" else ()
        if key == "_target_":
            module = plugin_module(value)
            paths = () if module is None else (module,)
        for path in paths:
            files[label(path)] = file_digest(path)
    return {CODE: code_digest(), "files": dict(sorted(files.items()))}


def changed_inputs(before: Mapping[str, Any], now: Mapping[str, Any]) -> list[str]:
    """What differs between two :func:`run_inputs`: ``benchmr's code`` and the labels of the changed, added or
    removed files."""
    changed = ["benchmr's code"] if before.get(CODE) != now.get(CODE) else []
    old, new = before.get("files") or {}, now.get("files") or {}
    changed += sorted(name for name in set(old) | set(new) if old.get(name) != new.get(name))
    return changed


def current_digests(files: Mapping[str, str]) -> dict[str, str]:
    """The digests the labelled ``files`` have now (:data:`MISSING` for a file that is gone)."""
    return {name: file_digest(labelled_path(name)) for name in files}
