"""The weighted sum of additive objectives."""

from __future__ import annotations

import math

import numpy as np
import pytest
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.objectives.weighted_sum import WeightedSum


def test_cost_is_the_weighted_sum_of_the_terms() -> None:
    corner = np.array([[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [3.0, 4.0, 0.0]])
    objective = WeightedSum({"path_length": 2.0, "min_curvature": 10.0})
    assert objective.path_cost(corner) == pytest.approx(2.0 * 7.0 + 10.0 * math.pi / 2)


def test_clearance_and_unknown_terms_and_bad_weights_are_refused() -> None:
    with pytest.raises(ValueError, match="max_min_clearance is not a summable objective"):
        WeightedSum({"max_min_clearance": 1.0})
    with pytest.raises(ValueError, match=r"weights\.length is not"):
        WeightedSum({"length": 1.0})
    with pytest.raises(ValueError, match=">= 0"):
        WeightedSum({"path_length": -1.0})
    with pytest.raises(ValueError, match="at least one term"):
        WeightedSum({})


def test_yaml_builds() -> None:
    objective = build(OmegaConf.load(CONF_DIR / "objective" / "weighted_sum.yaml"), "objective", "weighted_sum")
    assert isinstance(objective, WeightedSum) and set(objective.terms) == {"path_length", "min_curvature"}
