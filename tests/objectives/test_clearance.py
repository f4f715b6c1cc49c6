"""The max-min-clearance objective: its cost is the path's smallest clearance, the ``min_clearance`` metric."""

from __future__ import annotations

import numpy as np
import pytest
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.core.path import WaypointPath
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.metrics import evaluate
from benchmr.objectives.clearance import MaxMinClearance
from benchmr.robots import point_robot
from benchmr.scenario import Scenario
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def grid() -> GridEnvironment:
    occupied = np.zeros((20, 30), dtype=bool)
    occupied[8:12, 12:18] = True
    return GridEnvironment(occupied, start=[2.5, 2.5, 0.0], goal=[27.5, 17.5, 0.0])


def polygons() -> PolygonEnvironment:
    return PolygonEnvironment([[[12, 8], [18, 8], [18, 12], [12, 12]]], bounds=[0, 0, 30, 20],
                              start=[2.5, 2.5, 0.0], goal=[27.5, 17.5, 0.0])


@pytest.mark.parametrize("environment", [grid(), polygons()], ids=["grid", "polygon"])
def test_cost_equals_the_min_clearance_metric_of_the_evaluated_path(environment) -> None:  # type: ignore[no-untyped-def]
    scenario = Scenario(environment, point_robot(), *environment.start_goal(point_robot()))
    steer = ReedsSheppSteer(4.0)
    waypoints = np.array([[2.5, 2.5, 0.0], [14.0, 4.0, 0.0], [24.0, 6.0, 0.8], [27.5, 17.5, 1.5]])
    states = WaypointPath(waypoints).evaluation_states(steer)
    objective = MaxMinClearance()
    objective.bind(environment)
    cost = objective.path_cost(states)
    assert cost == evaluate(states, scenario)["min_clearance"]
    assert cost > 0.0  # the path passes below and right of the block


def test_polygon_clearance_is_the_exact_distance() -> None:
    objective = MaxMinClearance()
    objective.bind(polygons())
    # straight along y = 5: 3 m below the block's lower edge (y = 8); the closest point is under the block
    line = np.column_stack([np.linspace(2, 28, 261), np.full(261, 5.0), np.zeros(261)])
    assert objective.path_cost(line) == pytest.approx(3.0)


def test_unbound_objective_says_it_needs_an_environment() -> None:
    with pytest.raises(ValueError, match="needs an environment"):
        MaxMinClearance().path_cost(np.zeros((2, 3)))


def test_yaml_builds() -> None:
    node = OmegaConf.load(CONF_DIR / "objective" / "max_min_clearance.yaml")
    objective = build(node, "objective", "max_min_clearance")
    assert isinstance(objective, MaxMinClearance) and objective.maximize and objective.cost_threshold is None
