"""The ``sweep`` config group: experiment files kept in ``sweeps/`` folders.

``benchmr -m +sweep=quickstart`` loads ``sweeps/quickstart.yaml``, looked up first in the ``sweeps/`` folder of
the working directory (so users keep their own experiment files next to their papers) and then in the
repository's ``sweeps/`` folder.
"""

from __future__ import annotations

import os
from pathlib import Path

from hydra._internal.core_plugins.file_config_source import FileConfigSource
from hydra.core.config_search_path import ConfigSearchPath
from hydra.core.object_type import ObjectType
from hydra.plugins.config_source import ConfigResult
from hydra.plugins.search_path_plugin import SearchPathPlugin

GROUP = "sweep"
REPOSITORY_SWEEPS = Path(__file__).resolve().parents[2] / "sweeps"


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


class SweepsSearchPath(SearchPathPlugin):
    """Adds the working directory's and the repository's ``sweeps/`` folders to Hydra's search path."""

    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        local = Path.cwd() / "sweeps"
        if local.is_dir() and local.resolve() != REPOSITORY_SWEEPS:
            search_path.append(provider="benchmr-user-sweeps", path=f"benchmr-sweeps://{local.resolve()}")
        search_path.append(provider="benchmr-sweeps", path=f"benchmr-sweeps://{REPOSITORY_SWEEPS}")
