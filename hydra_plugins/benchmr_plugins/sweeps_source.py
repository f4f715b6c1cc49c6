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
"""

from __future__ import annotations

import os
from pathlib import Path

from hydra._internal.core_plugins.file_config_source import FileConfigSource
from hydra.core.config_search_path import ConfigSearchPath, SearchPathQuery
from hydra.core.object_type import ObjectType
from hydra.plugins.config_source import ConfigResult
from hydra.plugins.search_path_plugin import SearchPathPlugin

from benchmr.components import CONF_DIR, SWEEPS_DIR, user_folder

GROUP = "sweep"


class SweepsConfigSource(FileConfigSource):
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
        return super().load_config(inside if inside is not None else f"../{config_path}")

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


class UserConfConfigSource(FileConfigSource):
    """The working directory's ``conf/`` folder: its subfolders' files as options of those config groups.

    Top-level files are not served, so a ``config.yaml`` there cannot replace benchmr's primary config.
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
        return super().load_config(config_path)

    def is_config(self, config_path: str) -> bool:
        return self._in_group(config_path) and super().is_config(config_path)

    def list(self, config_path: str, results_filter: ObjectType | None) -> list[str]:
        if config_path.strip("/") == "":
            return super().list(config_path, ObjectType.GROUP) if results_filter != ObjectType.CONFIG else []
        return super().list(config_path, results_filter)


def _is_benchmr_app(search_path: ConfigSearchPath) -> bool:
    """Whether the app's primary config folder is benchmr's (shipped) ``conf/``."""
    for element in search_path.get_path():
        if element.provider == "main" and element.path:
            path = element.path.partition("://")[2] if "://" in element.path else element.path
            try:
                return Path(path).resolve() == CONF_DIR.resolve()
            except OSError:
                return False
    return False


class SweepsSearchPath(SearchPathPlugin):
    """Adds the user's ``conf/`` (before benchmr's, so that its files win) and the working directory's and
    benchmr's ``sweeps/`` folders to the search path of benchmr's apps."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        if not _is_benchmr_app(search_path):
            return
        conf = user_folder("conf")
        if conf is not None:
            search_path.prepend(provider="benchmr-user-conf", path=f"benchmr-user-conf://{conf}",
                                anchor=SearchPathQuery(provider="main"))
        sweeps = user_folder("sweeps")
        if sweeps is not None:
            search_path.append(provider="benchmr-user-sweeps", path=f"benchmr-sweeps://{sweeps}")
        search_path.append(provider="benchmr-sweeps", path=f"benchmr-sweeps://{SWEEPS_DIR}")
