"""Tests of the benchmr-metrics command (benchmr.metrics.cli): input parsing, errors naming the key, grid scenarios."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from benchmr import metrics
from benchmr.metrics import names
from benchmr.metrics.cli import main
from benchmr.metrics.formulas import densify_straight

KEYS = list(names(source="path"))


def write(tmp_path: Path, content: object, name: str = "path.json") -> Path:
    file = tmp_path / name
    file.write_text(content if isinstance(content, str) else json.dumps(content))
    return file


def run_cli(capsys: pytest.CaptureFixture[str], file: Path) -> tuple[int, dict[str, Any] | None, str]:
    code = main([str(file)])
    captured = capsys.readouterr()
    return code, (json.loads(captured.out) if code == 0 else None), captured.err


def test_cli_path_only(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    file = write(tmp_path, {"states": [[0, 0, 0], [3, 0, 0], [3, 4, 1.57]]})
    code, result, err = run_cli(capsys, file)
    assert code == 0 and err == ""
    assert result is not None and list(result) == KEYS
    assert result["path_length"] == pytest.approx(7.0)
    assert result["aol"] == pytest.approx(math.pi / 2 / 7.0)
    assert result["collision_free"] is None and result["exact"] is None


def test_cli_help(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    assert "states" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("content", "key"),
    [
        ("{not json", "invalid JSON"),
        ([[0, 0, 0]], "'states'"),
        ({"path": []}, "'path'"),
        ({"robot": "point"}, "'states'"),
        ({"states": {"x": 1}}, "'states'"),
        ({"states": [[0, 0, 0], [1, 2]]}, "'states[1]'"),
        ({"states": [[0, 0, 0], [1, "a", 0]]}, "'states[1]'"),
        ({"states": [[0, 0, 0]], "robot": "tank"}, "'robot'"),
        ({"states": [[0, 0, 0]], "robot": ["car"]}, "'robot'"),
        ('{"states": [[0, 0, NaN]]}', "'states[0]'"),
        ({"states": [[0, 0, 0]], "grid": "map.png"}, "'grid'"),
        ({"states": [[0, 0, 0]], "goal": [1, 2]}, "'goal'"),
        ({"states": [[0, 0, 0]], "start": "here"}, "'start'"),
        ({"states": [[0, 0, 0]], "goal_tolerance": {"position": -1}}, "'goal_tolerance.position'"),
        ({"states": [[0, 0, 0]], "goal_tolerance": {"radius": 1}}, "'goal_tolerance.radius'"),
        ({"states": [[0, 0, 0]], "grid": {"width": 2, "height": 1}}, "'occupied'"),
        ({"states": [[0, 0, 0]], "grid": {"width": 2, "height": 1, "occupied": [[0, 0, 0]]}},
         "'grid.occupied[0]'"),
        ({"states": [[0, 0, 0]], "grid": {"width": 2, "height": 2, "occupied": [[0, 0]]}}, "'grid.occupied'"),
        ({"states": [[0, 0, 0]], "grid": {"width": 2, "height": 1, "occupied": [[0, 2]]}},
         "'grid.occupied[0][1]'"),
        ({"states": [[0, 0, 0]], "grid": {"width": 0, "height": 1, "occupied": [[]]}}, "'grid.width'"),
        ({"states": [[0, 0, 0]], "grid": {"width": 1, "height": 1, "cell_size": 0, "occupied": [[0]]}},
         "'grid.cell_size'"),
    ],
)
def test_cli_malformed_input_exits_2_naming_the_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: object, key: str
) -> None:
    file = write(tmp_path, content)
    code, _, err = run_cli(capsys, file)
    assert code == 2
    assert str(file) in err and key in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_cli_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, tmp_path / "absent.json")
    assert code == 2 and "absent.json" in err and "no such file" in err


# a 5 x 3 grid of 1 m cells with the single obstacle cell (column 2, row 1), i.e. [2, 3) x [1, 2). Its distance
# field (cell centre to the obstacle's centre, cells): row 1 = 2, 1, 0, 1, 2; rows 0 and 2 = √5, √2, 1, √2, √5
SMALL_GRID = {"width": 5, "height": 3, "cell_size": 1.0,
              "occupied": [[0, 0, 0, 0, 0], [0, 0, 1, 0, 0], [False, False, False, False, False]]}


def test_cli_grid_clearance_checked_by_hand(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    states = [[0.5, 0.5, 0.0], [1.0, 0.5, 0.0], [2.5, 0.5, 0.0], [4.5, 0.5, 0.0]]
    file = write(tmp_path, {"states": states, "grid": SMALL_GRID, "goal": [4.5, 0.5, 0.0]})
    code, result, err = run_cli(capsys, file)
    assert code == 0, err
    assert result is not None
    # along y = 0.5 the clearance runs linearly between the cell centres: √5 at x = 0.5, √2 at 1.5, 1 at 2.5 (below
    # the obstacle), √2 at 3.5, √5 at 4.5; the mean is over the path sampled every 0.1 m (a tenth of a cell)
    centres = [0.5, 1.5, 2.5, 3.5, 4.5]
    along = [math.sqrt(5), math.sqrt(2), 1.0, math.sqrt(2), math.sqrt(5)]
    samples = np.interp(np.linspace(0.5, 4.5, 41), centres, along)
    assert result["min_clearance"] == pytest.approx(1.0)
    assert result["max_clearance"] == pytest.approx(math.sqrt(5))
    assert result["mean_clearance"] == pytest.approx(float(np.mean(samples)), rel=1e-9)
    assert result["collision_free"] is True
    assert result["exact"] is True
    assert result["path_length"] == pytest.approx(4.0)


def test_cli_collision_between_two_free_states(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # both states are free; the segment between them crosses the obstacle cell [2, 3) x [1, 2)
    file = write(tmp_path, {"states": [[0.5, 1.5, 0.0], [4.5, 1.5, 0.0]], "grid": SMALL_GRID})
    code, result, err = run_cli(capsys, file)
    assert code == 0, err
    assert result is not None
    assert result["collision_free"] is False
    assert result["exact"] is None  # no goal given
    assert result["min_clearance"] == 0.0  # the segment's points inside the obstacle cell (both states: 2.0)


#: a wall: column x = 5 of a 10 x 6 grid, all rows but the top one
WALL = {"width": 10, "height": 6, "occupied": [[int(x == 5) for x in range(10)] for _ in range(5)] + [[0] * 10]}


@pytest.mark.parametrize("y", [0.5, 1.5, 2.37, 4.99])
def test_a_two_pose_path_through_a_wall_reports_no_positive_clearance(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], y: float) -> None:
    code, result, err = run_cli(capsys, write(tmp_path, {"states": [[1.0, y, 0.0], [9.0, y, 0.0]], "grid": WALL}))
    assert code == 0, err
    assert result is not None and result["collision_free"] is False
    assert result["min_clearance"] == 0.0
    assert 0.0 < result["mean_clearance"] < result["max_clearance"]


def test_a_segment_clipping_a_cell_corner_reports_zero_clearance(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # along y = x − 0.007 the segment cuts the corner (2, 2) of SMALL_GRID's occupied cell [2, 3) x [1, 2) for 7 mm
    # (x from 2 to 2.007); its samples 0.07 m apart (a tenth of a cell or less) land at x = 1.966 and 2.035, outside
    states = [[1.2, 1.193, 0.0], [2.8, 2.793, 0.0]]
    dense = densify_straight(np.array(states), 0.1)
    assert not np.any((dense[:, 0] > 2) & (dense[:, 0] < 3) & (dense[:, 1] > 1) & (dense[:, 1] < 2))
    code, result, err = run_cli(capsys, write(tmp_path, {"states": states, "grid": SMALL_GRID}))
    assert code == 0, err
    assert result is not None and result["min_clearance"] == 0.0


def test_a_free_path_s_clearance_is_not_changed_by_splitting_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sparse = {"states": [[0.5, 0.5, 0.0], [4.5, 0.5, 0.0]], "grid": SMALL_GRID}
    split = {"states": [[0.5, 0.5, 0.0], [2.5, 0.5, 0.0], [4.5, 0.5, 0.0]], "grid": SMALL_GRID}
    results = []
    for content in (sparse, split):
        code, result, err = run_cli(capsys, write(tmp_path, content))
        assert code == 0 and result is not None, err
        results.append(result)
    # the obstacle's cell centre is 1 m above (2.5, 0.5): the sparse path's states alone (√5 each) miss it
    for key in ("min_clearance", "max_clearance", "mean_clearance"):
        assert results[0][key] == pytest.approx(results[1][key], rel=1e-9), key
    assert results[0]["min_clearance"] == pytest.approx(1.0)


def test_cli_exact_with_goal_tolerance(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base = {"states": [[0.5, 0.5, 0.0], [4.5, 0.5, 0.0]], "grid": SMALL_GRID, "goal": [4.5, 0.7, 0.3]}
    code, result, _ = run_cli(capsys, write(tmp_path, base))
    assert code == 0 and result is not None and result["exact"] is False  # default tolerance 0.1 m, 0.1 rad
    loose = dict(base, goal_tolerance={"position": 0.25, "heading": 0.35})
    code, result, _ = run_cli(capsys, write(tmp_path, loose))
    assert code == 0 and result is not None and result["exact"] is True


def test_cli_empty_path_on_grid(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, result, err = run_cli(capsys, write(tmp_path, {"states": [], "grid": SMALL_GRID, "goal": [1, 1, 0]}))
    assert code == 0, err
    assert result is not None
    assert result["found"] is False and result["exact"] is False and result["collision_free"] is False
    assert result["max_curvature"] is None and result["mean_clearance"] is None


def test_cli_car_footprint_is_checked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("benchmr.svg")
    # 20 x 10 grid, one obstacle cell [10, 11) x [6, 7); the path runs along y = 5: a point passes, the car
    # (car.svg, about 4.25 m x 2.43 m, so it reaches y = 6.22) does not
    occupied = [[0] * 20 for _ in range(10)]
    occupied[6][10] = 1
    grid = {"width": 20, "height": 10, "occupied": occupied}
    states = [[3.0, 5.0, 0.0], [17.0, 5.0, 0.0]]
    for robot, free in (("point", True), ("car", False)):
        code, result, err = run_cli(capsys, write(tmp_path, {"states": states, "grid": grid, "robot": robot}))
        assert code == 0, err
        assert result is not None and result["collision_free"] is free, robot


def test_the_package_keeps_main_for_old_console_scripts(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    file = write(tmp_path, {"states": [[0, 0, 0], [1, 0, 0]]})
    assert metrics.main([str(file)]) == 0
    assert list(json.loads(capsys.readouterr().out)) == KEYS


def test_help_lists_every_output_key(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert all(f"{key} (" in out for key in KEYS)


def test_module_runs_as_the_command(tmp_path: Path) -> None:
    file = write(tmp_path, {"states": [[0, 0, 0], [2, 0, 0]]})
    out = subprocess.run([sys.executable, "-m", "benchmr.metrics.cli", str(file)], capture_output=True, text=True,
                         check=True).stdout
    assert json.loads(out)["path_length"] == 2.0
