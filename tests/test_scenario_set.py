"""Scenarios as data: difficulty measures on analytic maps, stable ids, the fixed split, generated pairs."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from benchmr.collision.base import motion_check_margin
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.robots import point_robot, polygon_robot
from benchmr.scenario import Scenario
from benchmr.scenario_set import (
    HELD_OUT_PERCENT,
    difficulty_on,
    generate_pairs,
    inscribed_radius,
    map_digest,
    planning_grid,
    scenario_block,
    scenario_id,
    split_of,
)


def corridor(width_cells: int, length_cells: int = 40, cell: float = 0.5) -> GridEnvironment:
    """A straight corridor along x: ``width_cells`` free rows between two walls."""
    occupied = np.ones((width_cells + 2, length_cells), dtype=bool)
    occupied[1:-1, :] = False
    return GridEnvironment(occupied, cell_size=cell)


@pytest.mark.parametrize("width", [3, 5, 7])
def test_straight_corridor_ratio_one_clearance_half_width(width: int) -> None:
    env = corridor(width)
    grid = planning_grid(env, point_robot())
    middle = (1 + width / 2) * 0.5  # y of the corridor's centre line (m)
    difficulty, points = difficulty_on(grid, (1.25, middle), (18.25, middle))
    assert difficulty.ratio == 1.0
    assert difficulty.turns == 0
    assert math.isclose(difficulty.clearance, width * 0.5 / 2)  # half the corridor's width (m)
    assert math.isclose(difficulty.route_length, 17.0) and math.isclose(difficulty.straight_line, 17.0)
    assert len(points) == 2


def test_l_shaped_route_has_one_turn_and_a_detour() -> None:
    occupied = np.ones((20, 20), dtype=bool)
    occupied[2, 2:18] = False   # one cell wide along the bottom
    occupied[2:18, 17] = False  # and up the right side
    env = GridEnvironment(occupied, cell_size=1.0)
    difficulty, _ = difficulty_on(planning_grid(env, point_robot()), (2.5, 2.5), (17.5, 17.5))
    assert difficulty.turns == 1
    assert math.isclose(difficulty.ratio, 30.0 / math.hypot(15, 15))
    assert math.isclose(difficulty.clearance, 0.5)  # half the 1-cell corridor's width


def test_no_route_gives_null_measures() -> None:
    occupied = np.zeros((5, 9), dtype=bool)
    occupied[:, 4] = True
    difficulty, _ = difficulty_on(planning_grid(GridEnvironment(occupied), point_robot()), (1.5, 2.5), (7.5, 2.5))
    assert difficulty.ratio is None and difficulty.clearance is None and difficulty.turns is None


def test_inscribed_radius_of_a_rectangle() -> None:
    robot = polygon_robot("r", [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]])
    assert math.isclose(inscribed_radius(robot), 0.2)
    assert inscribed_radius(point_robot()) == 0.0


ID_SCRIPT = """
import numpy as np
from benchmr.environments.grid import GridEnvironment
from benchmr.robots import point_robot
from benchmr.scenario_set import map_digest, scenario_id
occupied = np.zeros((7, 42), dtype=bool); occupied[0] = occupied[-1] = True
print(scenario_id(map_digest(GridEnvironment(occupied, cell_size=0.5)), point_robot(), (1.25, 1.75, 0.0),
                  (18.25, 1.75, 0.0)))
"""


def test_ids_are_stable_across_processes_and_change_with_the_map() -> None:
    env = corridor(5, 42)
    here = scenario_id(map_digest(env), point_robot(), (1.25, 1.75, 0.0), (18.25, 1.75, 0.0))
    other = subprocess.run([sys.executable, "-c", ID_SCRIPT], capture_output=True, text=True, check=True,
                           env={"PYTHONPATH": str(Path(__file__).parents[1]), "PYTHONHASHSEED": "123",
                                "PATH": "/usr/bin:/bin"})
    assert other.stdout.strip() == here
    changed = env.occupied.copy()
    changed[3, 30] = True  # one cell more
    assert scenario_id(map_digest(GridEnvironment(changed, cell_size=0.5)), point_robot(), (1.25, 1.75, 0.0),
                       (18.25, 1.75, 0.0)) != here
    assert scenario_id(map_digest(env), point_robot(), (1.25, 1.75, 0.0), (18.25, 1.75, 0.1)) != here
    assert scenario_id(map_digest(env), point_robot(turning_radius=2.0), (1.25, 1.75, 0.0),
                       (18.25, 1.75, 0.0)) != here


def test_split_is_fixed_by_the_id() -> None:
    assert split_of("0000000000000000") == "held_out"
    assert split_of(f"{HELD_OUT_PERCENT:016x}") == "choose"
    ids = [scenario_id("m", point_robot(), (float(k), 0.0, 0.0), (0.0, 0.0, 0.0)) for k in range(400)]
    held = sum(split_of(i) == "held_out" for i in ids) / len(ids)
    assert abs(held - HELD_OUT_PERCENT / 100) < 0.08
    assert [split_of(i) for i in ids] == [split_of(i) for i in ids]


def test_generated_pairs_are_valid_with_the_margin_spread_and_reproducible() -> None:
    occupied = np.zeros((30, 40), dtype=bool)
    occupied[0] = occupied[-1] = occupied[:, 0] = occupied[:, -1] = True
    occupied[:22, 13] = True
    occupied[8:, 26] = True
    env = GridEnvironment(occupied, cell_size=0.25)
    robot = polygon_robot("r", [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]])
    pairs = generate_pairs(env, robot, 5, 3, seed=1)
    assert pairs == generate_pairs(env, robot, 5, 3, seed=1)
    assert [p.split for p in pairs].count("choose") == 5 and [p.split for p in pairs].count("held_out") == 3
    checker = env.collision_checker(robot)
    margin = motion_check_margin(env.motion_check_step, env.dense_check_step)
    for pair in pairs:
        assert checker.are_free(np.array([pair.start, pair.goal]), margin).all()
        assert pair.id == scenario_id(map_digest(env), robot, pair.start, pair.goal)
        assert pair.split == split_of(pair.id) and pair.difficulty.ratio is not None
    ratios = [p.difficulty.ratio for p in pairs if p.split == "choose"]
    assert ratios == sorted(ratios) and ratios[-1] > ratios[0]


def test_record_block_of_a_scenario() -> None:
    env = corridor(5)
    scenario = Scenario(env, point_robot(), Pose(1.25, 1.75, 0.0), Pose(18.25, 1.75, 0.0))
    block = scenario_block(scenario)
    assert block["id"] == scenario_id(map_digest(env), point_robot(), scenario.start, scenario.goal)
    assert block["split"] in ("choose", "held_out")
    assert block["difficulty"]["ratio"] == 1.0 and block["difficulty"]["turns"] == 0
