"""The path-length objective and its OMPL counterpart's cost threshold."""

from __future__ import annotations

import math

import numpy as np
import pytest
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.isolation import run_isolated
from benchmr.objectives.path_length import PathLength
from benchmr.ompl_setup import cost_threshold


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


def test_cost_threshold_rules() -> None:
    assert cost_threshold(PathLength()) == 0.0  # no path length is below 0: never satisfied
    assert cost_threshold(PathLength(stop_at_first_solution=True)) == math.inf
    assert cost_threshold(PathLength(cost_threshold=50.0, stop_at_first_solution=True)) == math.inf
    above = cost_threshold(PathLength(cost_threshold=50.0))
    assert above > 50.0 and math.nextafter(above, 0.0) == 50.0  # OMPL's strict "<" becomes "at or below"
    with pytest.raises(ValueError, match="cost_threshold must be >= 0 or null"):
        PathLength(cost_threshold=-1.0)


def test_ompl_objective_carries_the_threshold() -> None:
    def target() -> tuple[float, float, bool, bool]:
        from ompl import base as ob

        space_information = ob.SpaceInformation(ob.SE2StateSpace())
        objective = PathLength(cost_threshold=50.0).ompl_objective(space_information)
        never = PathLength().ompl_objective(space_information)
        return (objective.getCostThreshold().value(), never.getCostThreshold().value(),
                objective.isSatisfied(ob.Cost(50.0)), never.isSatisfied(ob.Cost(1e-9)))

    outcome = run_isolated(target, hard_limit_s=30.0)
    assert outcome.status == "ok", outcome.message
    threshold, never_threshold, satisfied_at_50, never_satisfied = outcome.value  # type: ignore[misc]
    assert threshold == pytest.approx(50.0) and never_threshold == 0.0
    assert satisfied_at_50 and not never_satisfied


def test_yaml_builds() -> None:
    objective = build(OmegaConf.load(CONF_DIR / "objective" / "path_length.yaml"), "objective", "path_length")
    assert isinstance(objective, PathLength) and objective.name == "path_length"
    assert objective.cost_threshold is None and objective.stop_at_first_solution is False
