"""What every console script shares: ``--version``, ``--help`` before Hydra, the working directory on
``sys.path``, and Hydra's composition errors as one line with exit code 2.

Each of benchmr's six commands (``benchmr``, ``benchmr-metrics``, ``benchmr-show``, ``benchmr-report``,
``benchmr-bench``, ``benchmr-check``) answers ``--help`` and ``--version``; the Hydra-based ones (``benchmr``,
``benchmr-show``, ``benchmr-check``) read these before Hydra parses the command line.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from importlib import metadata
from typing import Any, NoReturn

#: exit code of a configuration error (a typo in a group option or key, a bad value), as the README documents
CONFIG_ERROR_EXIT = 2


def version_text(program: str) -> str:
    """``PROGRAM benchmr X (Hydra Y, OMPL Z, Python V)``: what ``--version`` prints."""
    def installed(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "not installed"

    python = ".".join(map(str, sys.version_info[:3]))
    return (f"{program} (benchmr {installed('benchmr')}; hydra-core {installed('hydra-core')}, "
            f"ompl {installed('ompl')}, Python {python})")


def add_version(parser: argparse.ArgumentParser) -> None:
    """Give an argparse command ``--version``."""
    parser.add_argument("--version", action="version", version=version_text(parser.prog))


def import_from_working_directory(folder: str | None = None) -> None:
    """Put ``folder`` (default: the working directory) first on ``sys.path``, so that a paper folder's own
    package (``mypackage/planners.py``) is importable for ``_target_: mypackage.planners.MyPlanner`` without
    ``PYTHONPATH=.``. A console script's ``sys.path[0]`` is its ``bin/`` folder, not the working directory."""
    path = os.path.abspath(folder if folder is not None else os.getcwd())
    if path not in sys.path:
        sys.path.insert(0, path)


def answer_help_and_version(program: str, usage: str, arguments: list[str],
                            hydra_help: bool = False) -> None:
    """For a Hydra-based command: print ``usage`` for ``-h``/``--help`` (unless ``hydra_help``: Hydra's own help,
    which lists the config groups, is the command's), the version for ``--version``, and exit 0."""
    if "--version" in arguments:
        print(version_text(program))
        raise SystemExit(0)
    if not hydra_help and any(a in ("-h", "--help") for a in arguments):
        print(usage.strip("\n"))
        raise SystemExit(0)


def hydra_error_line(exc: BaseException) -> str:
    """One line for an error of Hydra's composition or OmegaConf (theirs span several lines): the first line, the
    OmegaConf cause, and a group's available options joined by commas."""
    text = str(exc)
    head, _, options = text.partition("Available options in")
    lines = [line.strip() for line in head.splitlines() if line.strip() and not line.startswith("To append")]
    line = lines[0].rstrip(".") if lines else type(exc).__name__
    from hydra.errors import HydraException

    cause = exc.__cause__
    if isinstance(exc, HydraException) and cause is not None and str(cause).strip():
        line += ": " + str(cause).strip().splitlines()[0]
    if options:
        names = [n.strip() for n in options.split("Config search path:", 1)[0].splitlines()[1:] if n.strip()]
        line += f" (available: {', '.join(names)})"
    override = getattr(exc, "override", None)
    if isinstance(override, str) and override:
        line = f"override {override!r}: {line}"
    key = getattr(exc, "full_key", None)
    return f"{key}: {line}" if key and not line.startswith(str(key)) else line


def _is_config_error(exc: BaseException) -> bool:
    from hydra.errors import ConfigCompositionException, MissingConfigException, OverrideParseException
    from omegaconf.errors import OmegaConfBaseException

    from benchmr.components import ConfigError

    return isinstance(exc, ConfigCompositionException | MissingConfigException | OverrideParseException
                      | OmegaConfBaseException | ConfigError)


@contextmanager
def config_errors_exit_2(program: str) -> Iterator[None]:
    """Inside, Hydra's report of a composition error (``planner=rtt``, ``planner.params.rnge=5``, a bad override)
    is one line on stderr and exit code 2 (Hydra's own: a multi-line message and exit 1); other exceptions are
    reported by Hydra as before. ``HYDRA_FULL_ERROR=1`` still shows the full trace."""
    from hydra._internal import utils

    original: Callable[[Any], Any] = utils.run_and_report

    def run_and_report(func: Any) -> Any:
        try:
            return func()
        except Exception as exc:
            if _is_config_error(exc) and not os.environ.get("HYDRA_FULL_ERROR"):
                _exit_config_error(program, exc)
            error = exc
            return original(lambda: _reraise(error))

    setattr(utils, "run_and_report", run_and_report)  # noqa: B010 (read by name inside Hydra's _run_hydra)
    try:
        yield
    finally:
        setattr(utils, "run_and_report", original)  # noqa: B010


def _reraise(exc: BaseException) -> NoReturn:
    raise exc


def _exit_config_error(program: str, exc: BaseException) -> NoReturn:
    print(f"{program}: {hydra_error_line(exc)}", file=sys.stderr)
    raise SystemExit(CONFIG_ERROR_EXIT)
