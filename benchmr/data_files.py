"""Locating the data files a run reads (maps, scenarios, images, SVG worlds, footprints, motion primitives).

A data file must lie inside one of the folders benchmr reads data from: the working directory (the paper's
repository a sweep runs in), the data benchmr ships (``benchmr/data``) and the folders the user names on the
command line with ``control.data_dirs=[FOLDER,...]`` (never from a config file: see :func:`set_data_dirs`).
Symbolic links are followed before the check, so a link inside the repository that points out is refused. A
refusal names the file and the key and quotes nothing of the file.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

DATA_DIR = Path(__file__).resolve().parent / "data"

#: the run-control key that names folders a run may read data files from besides the working directory and the
#: shipped data; only the command line may set it (a shared experiment file or component YAML must not widen it)
DATA_DIRS_KEY = "control.data_dirs"

#: the environment variable that carries ``control.data_dirs`` from the command line to a sweep's workers (a JSON
#: list of absolute folders); benchmr's ``main`` sets it from ``sys.argv`` only
DATA_DIRS_VARIABLE = "BENCHMR_DATA_DIRS"


class DataPathError(ValueError):
    """A data file outside the folders benchmr reads data from; ``key`` is the component's parameter
    (``map``, ``primitives``) when the caller names it, ``value`` the value given."""

    def __init__(self, message: str, key: str | None = None, value: object = None) -> None:
        super().__init__(message)
        self.key = key
        self.value = value


def command_line_data_dirs() -> tuple[Path, ...]:
    """The folders named with ``control.data_dirs`` on the command line (from :data:`DATA_DIRS_VARIABLE`)."""
    text = os.environ.get(DATA_DIRS_VARIABLE)
    if not text:
        return ()
    try:
        folders = json.loads(text)
    except json.JSONDecodeError:
        return ()
    if not isinstance(folders, list):
        return ()
    return tuple(Path(str(folder)).resolve() for folder in folders)


def set_data_dirs(folders: Iterable[str | Path]) -> None:
    """Record the folders the command line names (``control.data_dirs``) for this process and the processes it
    starts (a sweep's workers, cluster jobs): called by benchmr's ``main`` with what ``sys.argv`` holds."""
    os.environ[DATA_DIRS_VARIABLE] = json.dumps([str(Path(folder).expanduser().resolve()) for folder in folders])


def read_data_dirs(arguments: Sequence[str]) -> str | None:
    """Take ``control.data_dirs=[...]`` from the command line ``arguments`` (``sys.argv[1:]`` of benchmr's
    commands) for this process and those it starts (:func:`set_data_dirs`; none given: none); return why its value
    is refused (one line), else None. A sweep of folders (``a,b``) is refused: give a list, ``[a,b]``."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    wanted = [a for a in arguments if a.lstrip("+~").partition("=")[0] == DATA_DIRS_KEY]
    folders: object = []
    if wanted:
        try:
            override = OverridesParser.create().parse_overrides(wanted[-1:])[0]
        except HydraException as exc:
            return f"{DATA_DIRS_KEY}: {str(exc).splitlines()[0]}"
        value = None if override.is_sweep_override() else override.value()
        folders = [value] if isinstance(value, str) else value
    if not isinstance(folders, list) or not all(isinstance(folder, str) for folder in folders):
        return (f"{DATA_DIRS_KEY}: expected a folder or a list of folders ({DATA_DIRS_KEY}=[A,B]), got "
                f"{wanted[-1].partition('=')[2]!r}")
    set_data_dirs(folders)
    return None


def data_roots() -> tuple[Path, ...]:
    """The folders a data file may lie in: the working directory, the shipped data, ``control.data_dirs``."""
    return (Path.cwd().resolve(), DATA_DIR, *command_line_data_dirs())


def _inside(path: Path, roots: Iterable[Path]) -> bool:
    return any(path == root or path.is_relative_to(root) for root in roots)


def checked_data_file(path: str | Path, key: str | None = None, value: object = None) -> Path:
    """``path`` with its symbolic links resolved, if it lies inside :func:`data_roots`; else
    :class:`DataPathError` (a file that does not exist is refused the same way: existence outside is not told)."""
    given = Path(path).expanduser()
    resolved = given.resolve()
    roots = data_roots()
    if _inside(resolved, roots):
        return resolved
    shown = str(value if value is not None else path)
    via = f" (through a symbolic link: it resolves to {resolved})" \
        if Path(os.path.normpath(given.absolute())) != resolved else ""
    extra = command_line_data_dirs()
    named = f", control.data_dirs ({', '.join(map(str, extra))})" if extra else ""
    raise DataPathError(
        f"{shown!r}{via} is outside the folders benchmr reads data from (the working directory {roots[0]}, "
        f"benchmr's shipped data{named}); expected a file inside one of them (name another folder on the "
        "command line: control.data_dirs=[FOLDER])", key, value)


def resolve_data_file(name: str | Path, folder: str, key: str | None = None) -> Path:
    """Return a shipped file's path (``data/<folder>/<name>``) for a bare shipped name, else ``name`` as a path
    inside :func:`data_roots` (symbolic links resolved).

    A bare name (no folder part) of a shipped file always means the shipped file, so that a stray file of the
    same name in the working directory cannot replace it; write ``./name`` to use a local file. ``key`` names the
    component's parameter in messages. Raises :class:`DataPathError` for a file outside those folders and
    ``FileNotFoundError`` naming both places looked at.
    """
    given = Path(name).expanduser()
    shipped = DATA_DIR / folder / str(name)
    if given.name == str(name) and shipped.is_file():
        return checked_data_file(shipped, key, name)
    path = checked_data_file(given, key, name)
    if path.is_file():
        return path
    available = sorted(p.name for p in (DATA_DIR / folder).glob("*")) if (DATA_DIR / folder).is_dir() else []
    raise FileNotFoundError(
        f"{name}: no such file (looked for it as a path and as a shipped file in {folder}/; "
        f"shipped files there: {', '.join(available) or 'none'})"
    )
