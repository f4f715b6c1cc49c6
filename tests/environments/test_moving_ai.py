"""Moving AI maps and scenarios: strict parsing, coordinates, and optimal lengths checked against the files."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from benchmr.data_files import DATA_DIR
from benchmr.environments.moving_ai import (
    MovingAiGrid,
    cell_centre,
    read_map,
    read_scenarios,
    select_scenario,
)
from benchmr.robots import point_robot
from benchmr.search.grid import grid_astar

FIXTURES = Path(__file__).resolve().parents[1] / "data" / "moving_ai"
SHIPPED = DATA_DIR / "moving_ai_scenarios"


def _spread(count: int, rows: int, last: int = 5) -> list[int]:
    """``count`` row indices spread evenly over ``rows``, plus the ``last`` rows (as negative indices)."""
    return sorted(set(np.linspace(0, rows - 1, count).astype(int).tolist())) + list(range(-last, 0))


def _cell_of(environment: MovingAiGrid, x: float, y: float) -> tuple[int, int]:
    """The ``(row, col)`` of the y-up occupancy grid that contains (x m, y m)."""
    return int(y // environment.cell_size), int(x // environment.cell_size)


# -- shipped files ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "size", "rows"),
    [("Berlin_0_256", 256, 930), ("Denver_1_256", 256, 830), ("Boston_1_1024", 1024, 3720)],
)
def test_shipped_maps_and_scenarios_parse(name: str, size: int, rows: int) -> None:
    grid = read_map(SHIPPED / f"{name}.map")
    assert (grid.height, grid.width) == (size, size)
    assert set(np.unique(grid.terrain)) == {".", "@"}
    assert np.array_equal(grid.passable, grid.terrain == ".")
    scenarios = read_scenarios(SHIPPED / f"{name}.map.scen")
    assert len(scenarios) == rows
    assert [s.index for s in scenarios] == list(range(rows))
    assert all(s.map_name == f"{name}.map" for s in scenarios)


@pytest.mark.parametrize(("name", "count"), [("Berlin_0_256", 20), ("Denver_1_256", 15)])
def test_astar_length_equals_the_scenario_files_optimal_length(name: str, count: int) -> None:
    """Parsing, passability and coordinates against an external reference: the .scen optimal lengths."""
    rows = len(read_scenarios(SHIPPED / f"{name}.map.scen"))
    indices = _spread(count, rows)
    assert len(indices) >= 15
    for index in indices:
        environment = MovingAiGrid(map=f"{name}.map", scenario=index)
        start, goal = environment.start_goal(point_robot())
        length, cells = grid_astar(
            environment.occupied, _cell_of(environment, start.x, start.y), _cell_of(environment, goal.x, goal.y)
        )
        assert environment.reference_length is not None
        assert length == pytest.approx(environment.reference_length, abs=1e-6), f"{name} row {index}"
        assert tuple(cells[0]) == _cell_of(environment, start.x, start.y)
        assert tuple(cells[-1]) == _cell_of(environment, goal.x, goal.y)


def test_point_robot_collision_agrees_with_passability_on_every_cell() -> None:
    environment = MovingAiGrid(map="Berlin_0_256.map")
    grid = environment.moving_ai_map
    rows, cols = np.mgrid[0 : grid.height, 0 : grid.width]
    # file cell (x = col, y = row from the top) has its centre at cell_centre(col, row)
    centres = np.array(
        [cell_centre(int(c), int(r), grid.height, 1.0) for r, c in zip(rows.ravel(), cols.ravel(), strict=True)]
    )
    states = np.column_stack([centres, np.zeros(len(centres))])
    free = environment.collision_checker(point_robot()).are_free(states)
    assert np.array_equal(free, grid.passable.ravel())
    assert 0 < free.sum() < free.size


def test_map_without_scenario_file_needs_explicit_poses() -> None:
    with pytest.raises(FileNotFoundError, match=r"Boston_2_512\.map: no scenario file"):
        MovingAiGrid(map="Boston_2_512.map")
    environment = MovingAiGrid(map="Boston_2_512.map", start=[1.5, 2.5, 0.0], goal=[3.5, 4.5, 1.0])
    assert environment.reference_length is None
    assert environment.start_goal(point_robot())[1].yaw == 1.0


# -- coordinates on a tiny map ---------------------------------------------------------------------------


def test_rows_are_flipped_and_poses_sit_at_cell_centres() -> None:
    environment = MovingAiGrid(map=str(FIXTURES / "tiny.map"), scenario=0, start_yaw=0.5, goal_yaw=-1.0)
    # tiny.map lines: "..@." (top), ".@..", "...." (bottom)
    expected = np.array([[False] * 4, [False, True, False, False], [False, False, True, False]])
    assert np.array_equal(environment.occupied, expected)
    start, goal = environment.start_goal(point_robot())
    assert tuple(start) == (0.5, 2.5, 0.5)  # file cell (0, 0): top-left
    assert tuple(goal) == (3.5, 2.5, -1.0)  # file cell (3, 0): top-right
    assert environment.reference_length == pytest.approx(5 + math.sqrt(2))
    assert environment.name == "tiny"
    assert environment.describe()["parameters"]["row"] == 0


def test_cell_size_scales_positions_and_reference_length() -> None:
    environment = MovingAiGrid(map=str(FIXTURES / "tiny.map"), scenario=1, cell_size=0.25)
    start, goal = environment.start_goal(point_robot())
    assert (start.x, start.y) == (3.5 * 0.25, 2.5 * 0.25)
    assert (goal.x, goal.y) == (0.5 * 0.25, 0.5 * 0.25)
    assert environment.reference_length == pytest.approx(0.25 * (3 + math.sqrt(2)))
    assert environment.bounds.x_max == 1.0


def test_border_pads_the_map_and_shifts_positions() -> None:
    plain = MovingAiGrid(map=str(FIXTURES / "tiny.map"), scenario=0)
    bordered = MovingAiGrid(map=str(FIXTURES / "tiny.map"), scenario=0, border=True)
    assert bordered.occupied.shape == (5, 6)
    assert bordered.occupied[0].all() and bordered.occupied[-1].all()
    assert bordered.occupied[:, 0].all() and bordered.occupied[:, -1].all()
    assert np.array_equal(bordered.occupied[1:-1, 1:-1], plain.occupied)
    start = bordered.start_goal(point_robot())[0]
    assert (start.x, start.y) == (1.5, 3.5)
    assert bordered.collision_checker(point_robot()).is_free(start.x, start.y, 0.0)
    assert bordered.reference_length == plain.reference_length


def test_scenario_selection_negative_and_by_bucket() -> None:
    rows = read_scenarios(FIXTURES / "tiny.map.scen")
    assert select_scenario(rows, -1, None, "tiny").index == 2
    assert select_scenario(rows, -3, None, "tiny").index == 0
    assert select_scenario(rows, 1, 0, "tiny").index == 1
    assert select_scenario(rows, 0, 1, "tiny").index == 2
    assert select_scenario(rows, -1, 0, "tiny").index == 1
    environment = MovingAiGrid(map=str(FIXTURES / "tiny.map"), scenario=0, bucket=1)
    assert environment.reference_length == 3.0


def test_scenario_file_beside_the_map_is_the_default(data_dir: Path) -> None:
    tmp_path = data_dir
    shutil.copy(FIXTURES / "tiny.map", tmp_path / "tiny.map")
    with pytest.raises(FileNotFoundError, match="no scenario file"):
        MovingAiGrid(map=str(tmp_path / "tiny.map"))
    shutil.copy(FIXTURES / "tiny.map.scen", tmp_path / "tiny.map.scen")
    assert MovingAiGrid(map=str(tmp_path / "tiny.map")).reference_length == 3.0


def test_terrain_passability_follows_the_format() -> None:
    grid = read_map(FIXTURES / "terrain.map")
    # ".GS." free; "TOW@" blocked
    assert grid.passable[0].tolist() == [True, True, True, True]
    assert grid.passable[1].tolist() == [False, False, False, False]


# -- malformed input -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("file", "message"),
    [
        ("truncated.map", r"truncated\.map: truncated map: the header says height 3 but only 2 rows"),
        ("wrong_type.map", r"wrong_type\.map: line 1: expected 'type octile'"),
        ("wrong_header.map", r"wrong_header\.map: line 2: expected 'height <value>'"),
        ("wrong_row_length.map", r"wrong_row_length\.map: line 6: a map row of 5 characters, expected width 4"),
        ("unknown_terrain.map", r"unknown_terrain\.map: line 6, column 3: unknown terrain character \(expected one of"),
        ("extra_rows.map", r"extra_rows\.map: line 8: more map rows than the header's height 3"),
    ],
)
def test_malformed_maps_name_file_and_problem(file: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        read_map(FIXTURES / file)


@pytest.mark.parametrize(
    ("file", "message"),
    [
        ("other_map.scen", r"other_map\.scen: line 2: the row is for another map, not 'tiny\.map'"),
        ("other_size.scen", r"other_size\.scen: line 2: the row gives a 5 x 3 map, but tiny\.map is 4 x 3"),
        ("wrong_version.scen", r"wrong_version\.scen: line 1: expected 'version 1'"),
        ("short_row.scen", r"short_row\.scen: line 2: expected 9 fields .* got 8"),
        ("blocked_start.scen", r"blocked_start\.scen: line 2: the start cell \(2, 0\) is not passable"),
    ],
)
def test_malformed_scenarios_name_file_and_problem(file: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        MovingAiGrid(map=str(FIXTURES / "tiny.map"), scenarios=str(FIXTURES / file), scenario=0)


def test_scenario_index_out_of_range_names_the_valid_range() -> None:
    tiny = str(FIXTURES / "tiny.map")
    with pytest.raises(ValueError, match=r"index 3 is out of range: the file has 3 rows, valid indices are -3\.\.2"):
        MovingAiGrid(map=tiny, scenario=3)
    with pytest.raises(ValueError, match=r"index -3 .* 2 rows of bucket 0, valid indices are -2\.\.1"):
        MovingAiGrid(map=tiny, scenario=-3, bucket=0)
    with pytest.raises(ValueError, match=r"no scenario in bucket 7"):
        MovingAiGrid(map=tiny, bucket=7)
    with pytest.raises(ValueError, match=r"env\.scenario must be an integer"):
        MovingAiGrid(map=tiny, scenario=True)


def test_missing_files_are_named() -> None:
    with pytest.raises(FileNotFoundError, match=r"nowhere\.map: no such file"):
        MovingAiGrid(map="nowhere.map")
    with pytest.raises(FileNotFoundError, match=r"nowhere\.scen: no such file"):
        MovingAiGrid(map=str(FIXTURES / "tiny.map"), scenarios="nowhere.scen")
    with pytest.raises(FileNotFoundError, match=r"missing\.map: no such Moving AI map file"):
        read_map(FIXTURES / "missing.map")


def test_start_and_goal_must_come_together() -> None:
    with pytest.raises(ValueError, match="both explicit poses or neither"):
        MovingAiGrid(map=str(FIXTURES / "tiny.map"), start=[0.5, 0.5, 0.0])


@pytest.mark.parametrize("path", sorted(SHIPPED.glob("*.map")), ids=lambda p: p.stem)
def test_every_shipped_map_loads(path: Path) -> None:
    grid = read_map(path)
    assert grid.height == grid.width and grid.height in (256, 512, 1024)
    assert 0.0 < float(np.mean(grid.passable)) < 1.0
