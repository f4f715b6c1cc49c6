"""Shared fixtures: composing benchmr's config the way the app does, without running Hydra's app."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import DictConfig, open_dict

from benchmr.components import CONF_DIR, GROUPS
from benchmr.data_files import DATA_DIRS_VARIABLE

Composer = Callable[..., tuple[DictConfig, dict[str, str]]]


@pytest.fixture
def compose_run() -> Composer:
    """Compose the primary config with overrides; return (config without hydra, group choices)."""

    def _compose(*overrides: str) -> tuple[DictConfig, dict[str, str]]:
        GlobalHydra.instance().clear()
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            cfg = compose(config_name="config", overrides=list(overrides), return_hydra_config=True)
        choices = {group: str(cfg.hydra.runtime.choices[group]) for group in GROUPS}
        with open_dict(cfg):
            del cfg["hydra"]
        GlobalHydra.instance().clear()
        return cfg, choices

    return _compose


@pytest.fixture
def data_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """``tmp_path``, named as a folder runs may read data files from (as ``control.data_dirs`` on the command
    line does): files a test writes there load as a user's own data."""
    monkeypatch.setenv(DATA_DIRS_VARIABLE, json.dumps([str(tmp_path.resolve())]))
    return tmp_path
