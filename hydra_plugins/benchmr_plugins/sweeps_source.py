"""Where benchmr's configs are found: the ``sweep`` config group and the user's own ``conf/`` folder.

- ``benchmr -m +sweep=quickstart`` loads ``sweeps/quickstart.yaml``, looked up first in the ``sweeps/`` folder of
  the working directory (so users keep their own experiment files next to their papers) and then in benchmr's
  shipped ``sweeps/`` folder.
- A ``conf/`` folder in the working directory adds options to benchmr's config groups:
  ``./conf/planner/my_planner.yaml`` is ``planner=my_planner``. A user's file of the same name as a shipped one
  wins (``./conf/planner/rrt.yaml`` replaces benchmr's ``rrt``); files at the top of ``./conf/`` (a
  ``config.yaml``) are ignored: benchmr's primary config stays.

Both apply to benchmr's own apps only (those whose primary config folder is benchmr's), not to other Hydra apps
of the same environment. The shipped folders come from :func:`benchmr.components.shipped_folder`.

Every file of these folders (and of benchmr's shipped ``conf/``) is read through :mod:`benchmr.trust`: with bounds,
and, for experiment files and component YAMLs, with the checks of a shared file (only the sweep's ``hydra`` keys,
defaults that stay inside the config folders, no resolver that reads the machine), before Hydra merges or
instantiates anything. A config path that leaves the config folders (``..``) is refused by a guard at the front of
the search path, before any source (Hydra's own ``pkg://`` one included) could read it.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from hydra._internal.core_plugins.file_config_source import FileConfigSource
from hydra.core.config_search_path import ConfigSearchPath, SearchPathQuery
from hydra.core.object_type import ObjectType
from hydra.plugins.config_source import ConfigLoadError, ConfigResult, ConfigSource
from hydra.plugins.search_path_plugin import SearchPathPlugin

from benchmr.components import CONF_DIR, SWEEPS_DIR, user_folder
from benchmr.trust import RefusedConfig, read_config_file, shown

GROUP = "sweep"


def _leaves(config_path: str) -> bool:
    """Whether a config path names a file outside the folder it is looked up in (a ``..`` step)."""
    return ".." in config_path.replace("\\", "/").split("/")


class _BoundedFileSource(FileConfigSource):
    """A folder of config files, each read through :func:`benchmr.trust.read_config_file` (bounded; checked as a
    shared file unless :meth:`_shared` says it is benchmr's primary config or one of Hydra's groups)."""

    @staticmethod
    def scheme() -> str:
        return "benchmr-file"

    def _shared(self, config_path: str) -> bool:
        return True

    def _read(self, config_path: str) -> ConfigResult:
        normalized = self._normalize_file_name(config_path)
        root = os.path.realpath(self.path)
        full_path = os.path.realpath(os.path.join(self.path, normalized))
        if not os.path.exists(full_path):
            raise ConfigLoadError(f"Config not found : {full_path}")
        if os.path.commonpath([root, full_path]) != root:
            raise RefusedConfig(f"{shown(Path(self.path) / normalized)}: refused: it leads outside {shown(Path(root))} "
                                "(a symbolic link): config files are read only inside their config folders")
        cfg, header = read_config_file(Path(full_path), self._shared(config_path))
        return ConfigResult(config=cfg, path=f"{self.scheme()}://{self.path}", provider=self.provider, header=header)

    def load_config(self, config_path: str) -> ConfigResult:
        return self._read(config_path)


class BenchmrConfConfigSource(_BoundedFileSource):
    """benchmr's shipped ``conf/`` (the primary config folder of benchmr's apps): ``config.yaml`` and benchmr's
    Hydra group files (``hydra/launcher/slurm.yaml``) are benchmr's own; its component YAMLs are checked as shared
    files, as a user's are."""

    @staticmethod
    def scheme() -> str:
        return "benchmr-conf"

    def _shared(self, config_path: str) -> bool:
        path = config_path.strip("/")
        return "/" in path and not path.startswith("hydra/")


class GuardConfigSource(ConfigSource):
    """First in benchmr's search path: claims every config path that leaves the config folders (``..``) and
    refuses it, so that no source reads a file outside them."""

    @staticmethod
    def scheme() -> str:
        return "benchmr-guard"

    def load_config(self, config_path: str) -> ConfigResult:
        raise RefusedConfig(f"{config_path}: refused: a defaults entry or option may not leave the config folders "
                            "(..); name a config group and option inside them")

    def available(self) -> bool:
        return True

    def is_group(self, config_path: str) -> bool:
        return False

    def is_config(self, config_path: str) -> bool:
        return _leaves(config_path)

    def list(self, config_path: str, results_filter: ObjectType | None) -> list[str]:
        return []


class SweepsConfigSource(_BoundedFileSource):
    """A folder of experiment files served as the config group ``sweep``."""

    @staticmethod
    def scheme() -> str:
        return "benchmr-sweeps"

    def _inside(self, config_path: str) -> str | None:
        config_path = config_path.strip("/")
        if config_path == GROUP:
            return ""
        if config_path.startswith(GROUP + "/"):
            return config_path[len(GROUP) + 1 :]
        return None

    def load_config(self, config_path: str) -> ConfigResult:
        inside = self._inside(config_path)
        if inside is None:
            raise ConfigLoadError(f"{config_path}: not an experiment file (sweep/NAME)")
        return self._read(inside)

    def available(self) -> bool:
        return os.path.isdir(self.path)

    def is_group(self, config_path: str) -> bool:
        if config_path.strip("/") == "":
            return self.available()
        inside = self._inside(config_path)
        return inside is not None and super().is_group(inside)

    def is_config(self, config_path: str) -> bool:
        inside = self._inside(config_path)
        return inside is not None and inside != "" and super().is_config(inside)

    def list(self, config_path: str, results_filter: ObjectType | None) -> list[str]:
        """The experiment names (file names without ``.yaml``) of the group, or the group itself at the root."""
        if config_path.strip("/") == "":
            return [GROUP] if results_filter in (None, ObjectType.GROUP) and self.available() else []
        inside = self._inside(config_path)
        if inside is None or results_filter == ObjectType.GROUP or not os.path.isdir(os.path.join(self.path, inside)):
            return []
        folder = os.path.join(self.path, inside)
        return sorted(name[: -len(".yaml")] for name in os.listdir(folder)
                      if name.endswith(".yaml") and os.path.isfile(os.path.join(folder, name)))


class UserConfConfigSource(_BoundedFileSource):
    """The working directory's ``conf/`` folder: its subfolders' files as options of those config groups.

    Top-level files are not served, so a ``config.yaml`` there cannot replace benchmr's primary config; nor are
    Hydra's own groups (``hydra/...``: callbacks, logging, launchers): a file there is refused when it is chosen.
    """

    @staticmethod
    def scheme() -> str:
        return "benchmr-user-conf"

    @staticmethod
    def _in_group(config_path: str) -> bool:
        return "/" in config_path.strip("/")

    def available(self) -> bool:
        return os.path.isdir(self.path)

    def load_config(self, config_path: str) -> ConfigResult:
        if not self._in_group(config_path):
            raise FileNotFoundError(f"{config_path}: benchmr serves only config group options from {self.path}")
        if config_path.strip("/").startswith("hydra/"):
            raise RefusedConfig(f"{shown(Path(self.path) / self._normalize_file_name(config_path))}: refused: "
                                "Hydra's own config groups (hydra/...) are not read from ./conf; choose Hydra's "
                                "settings on the command line")
        return self._read(config_path)

    def is_config(self, config_path: str) -> bool:
        return self._in_group(config_path) and super().is_config(config_path)

    def list(self, config_path: str, results_filter: ObjectType | None) -> list[str]:
        if config_path.strip("/") == "":
            return super().list(config_path, ObjectType.GROUP) if results_filter != ObjectType.CONFIG else []
        return super().list(config_path, results_filter)


def _main_element(search_path: ConfigSearchPath) -> Any:
    """The search path's element of the app's primary config folder when it is benchmr's (shipped) ``conf/``."""
    for element in search_path.get_path():
        if element.provider == "main" and element.path:
            path = element.path.partition("://")[2] if "://" in element.path else element.path
            try:
                return element if Path(path).resolve() == CONF_DIR.resolve() else None
            except OSError:
                return None
    return None


class SweepsSearchPath(SearchPathPlugin):
    """Adds the user's ``conf/`` (before benchmr's, so that its files win) and the working directory's and
    benchmr's ``sweeps/`` folders to the search path of benchmr's apps."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        main = _main_element(search_path)
        if main is None:
            return
        main.path = f"benchmr-conf://{CONF_DIR}"
        search_path.prepend(provider="benchmr-guard", path="benchmr-guard://")
        conf = user_folder("conf")
        if conf is not None:
            search_path.prepend(provider="benchmr-user-conf", path=f"benchmr-user-conf://{conf}",
                                anchor=SearchPathQuery(provider="main"))
        sweeps = user_folder("sweeps")
        if sweeps is not None:
            search_path.append(provider="benchmr-user-sweeps", path=f"benchmr-sweeps://{sweeps}")
        search_path.append(provider="benchmr-sweeps", path=f"benchmr-sweeps://{SWEEPS_DIR}")
