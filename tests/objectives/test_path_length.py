"""The path-length objective (its OMPL translation: tests/backends/ompl/test_objectives.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.objectives.path_length import PathLength


def test_path_cost_is_the_euclidean_length_of_the_xy_steps() -> None:
    states = np.array([[0.0, 0.0, 0.0], [3.0, 4.0, 2.0], [3.0, 4.0, -1.0], [3.0, 10.0, 0.0]])
    assert PathLength().path_cost(states) == pytest.approx(5.0 + 0.0 + 6.0)  # headings do not count
    circle = np.column_stack([np.cos(np.linspace(0, 2 * math.pi, 2001)), np.sin(np.linspace(0, 2 * math.pi, 2001)),
                              np.zeros(2001)])
    assert PathLength().path_cost(circle) == pytest.approx(2 * math.pi, rel=1e-6)
    assert PathLength().path_cost(np.zeros((0, 3))) == 0.0
    assert PathLength().path_cost(np.array([[1.0, 1.0, 0.0]])) == 0.0
    with pytest.raises(ValueError, match="list of"):
        PathLength().path_cost(np.zeros((3, 2)))


def test_yaml_builds() -> None:
    objective = build(OmegaConf.load(CONF_DIR / "objective" / "path_length.yaml"), "objective", "path_length")
    assert isinstance(objective, PathLength) and objective.name == "path_length"
    assert objective.cost_threshold is None and objective.stop_at_first_solution is False
