"""What every measurement shares: composing a run's config as ``benchmr`` does, random poses, call rates."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, open_dict

from benchmr.components import CONF_DIR, GROUPS
from benchmr.scenario import Scenario


def compose_run(overrides: Sequence[str]) -> tuple[DictConfig, dict[str, str]]:
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=list(overrides), return_hydra_config=True)
    choices = {group: str(cfg.hydra.runtime.choices[group]) for group in GROUPS}
    with open_dict(cfg):
        del cfg["hydra"]
    return cfg, choices


def random_poses(scenario: Scenario, count: int, seed: int = 0) -> np.ndarray:
    """``count`` uniformly random poses inside the environment's bounds."""
    bounds = scenario.environment.bounds
    generator = np.random.default_rng(seed)
    return np.column_stack([generator.uniform(bounds.x_min, bounds.x_max, count),
                            generator.uniform(bounds.y_min, bounds.y_max, count),
                            generator.uniform(-np.pi, np.pi, count)])


def rate(function: Callable[[], object], calls: int) -> float:
    started = time.perf_counter()
    function()
    return calls / (time.perf_counter() - started)
