"""Conformance: every YAML file of every component group composes, builds its component and honours the
family's interface; adding a component is one class plus one YAML file."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import Composer

from benchmr.components import CONF_DIR, ConfigError, build
from benchmr.environments.base import Environment
from benchmr.objectives.base import Objective
from benchmr.planners.base import Planner
from benchmr.robots import Robot
from benchmr.smoothers.base import Smoother
from benchmr.steering.base import SteerFunction

INTERFACES = {"env": Environment, "robot": Robot, "planner": Planner, "steer": SteerFunction,
              "smoother": Smoother, "objective": Objective}


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


CASES = [(group, name) for group in INTERFACES for name in options(group)]


def test_every_group_has_options() -> None:
    assert all(options(group) for group in INTERFACES)
    assert {"random_outdoor", "random_indoor", "moving_ai", "intel_lab", "freiburg", "parking1", "parking2",
            "parking3", "warehouse", "warehouse2", "random_polygons"} <= set(options("env"))
    assert set(options("planner")) >= {"rrt", "rrt_connect", "rrt_star", "informed_rrt_star", "sorrt_star",
                                       "bit_star", "fmt", "bfmt", "prm", "prm_star", "kpiece", "bkpiece",
                                       "lbkpiece"}
    assert set(options("steer")) >= {"linear", "dubins", "reeds_shepp"}
    assert set(options("smoother")) >= {"none", "shortcut", "simplify_max", "bspline", "reduce_vertices"}


@pytest.mark.parametrize(("group", "name"), CASES)
def test_option_builds_its_component(compose_run: Composer, group: str, name: str) -> None:
    robot = "warehouse_robot" if name.startswith("warehouse") and group == "env" else "point"
    cfg, choices = compose_run(f"{group}={name}", *([] if group == "robot" else [f"robot={robot}"]))
    assert choices[group] == name
    component = build(cfg[group], group, name)
    assert isinstance(component, INTERFACES[group])
    if group == "env":
        bounds = component.bounds
        assert bounds.width > 0 and bounds.height > 0 and component.resolution > 0
        description = component.describe()
        assert description["kind"] == component.kind
        robot_object = build(cfg.robot, "robot", choices["robot"])
        start, goal = component.start_goal(robot_object)
        assert len(start) == 3 and len(goal) == 3
        clearance = component.clearance(np.array([[start[0], start[1]], [goal[0], goal[1]]]))
        assert clearance.shape == (2,) and np.all(clearance >= 0)
        free = component.collision_checker(robot_object).are_free(np.array([start, goal], dtype=float))
        assert free.dtype == bool
    if group == "steer" and hasattr(component, "turning_radius"):
        assert component.turning_radius == cfg.robot.turning_radius


def test_steer_turning_radius_comes_from_the_robot(compose_run: Composer) -> None:
    cfg, _ = compose_run("robot=car", "robot.turning_radius=2.5", "steer=dubins")
    assert math.isclose(build(cfg.steer, "steer").turning_radius, 2.5)


def test_unknown_key_in_a_component_file_names_file_and_keys(compose_run: Composer, tmp_path: Path) -> None:
    cfg, _ = compose_run("planner=rrt")
    node = cfg.planner.copy()
    node._set_flag("struct", False)
    node.ranges = 3
    with pytest.raises(ConfigError, match=r"planner/rrt\.yaml.*unknown key 'ranges'.*valid keys are"):
        build(node, "planner", "rrt")


def test_unknown_planner_parameter_lists_valid_ones(compose_run: Composer) -> None:
    cfg, _ = compose_run("planner=rrt")
    node = cfg.planner.copy()
    node._set_flag("struct", False)
    node.params.rang = 3
    with pytest.raises(ConfigError, match=r"rang.*goal_bias"):
        build(node, "planner", "rrt")


def test_the_public_name_is_the_file_name(compose_run: Composer) -> None:
    cfg, choices = compose_run("robot=car", "planner=rrt_star", "env=parking2")
    assert build(cfg.robot, "robot", choices["robot"]).name == "car"
    assert build(cfg.planner, "planner", choices["planner"]).name == "rrt_star"
    assert build(cfg.env, "env", choices["env"]).describe()["name"] == "parking2"
    assert not [p for p in CONF_DIR.rglob("*.yaml") if p.read_text().startswith("name:")
                or "\nname: " in p.read_text()], "names come from file names, not from a key in the file"
