"""Robot footprints from a YAML file in ROS's convention (footprint: [[x, y], ...], its string form, nav2's
nesting, robot_radius) and from a radius; bad input is one line naming the file and the key."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from benchmr.robots import circle_footprint, polygon_robot

SQUARE = [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]


@pytest.fixture
def folder(data_dir: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(data_dir)
    return data_dir


@pytest.mark.parametrize("text", [
    "footprint: [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]\n",
    'footprint: "[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]"\n',  # nav2 writes a string
    "local_costmap:\n  local_costmap:\n    ros__parameters:\n"
    '      footprint: "[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]"\n      robot_radius: 0.9\n',
])
def test_polygon_footprint_yaml(folder: Path, text: str) -> None:
    (folder / "footprint.yaml").write_text(text)
    robot = polygon_robot("mine", "./footprint.yaml", turning_radius=1.5)
    assert robot.footprint is not None
    assert sorted(map(tuple, robot.footprint.tolist())) == sorted(map(tuple, SQUARE))
    assert robot.turning_radius == 1.5
    assert math.isclose(robot.circumscribed_radius, math.hypot(0.3, 0.2))


def test_radius_footprint_circumscribes_the_circle(folder: Path) -> None:
    (folder / "round.yaml").write_text("robot_radius: 0.25\n")
    robot = polygon_robot("round", "./round.yaml")
    assert robot.footprint is not None and len(robot.footprint) == 16
    # every edge's distance from the centre is the radius: the polygon holds the circle, as tightly as it can
    a, b = robot.footprint, np.roll(robot.footprint, -1, axis=0)
    mid = 0.5 * (a + b)
    assert np.allclose(np.hypot(mid[:, 0], mid[:, 1]), 0.25)
    assert np.allclose(polygon_robot("r", 0.25).footprint, circle_footprint(0.25))  # type: ignore[arg-type]


@pytest.mark.parametrize(("text", "expected"), [
    ("wheels: 4\n", "footprint: no 'footprint' or 'robot_radius' key"),
    ("footprint: [[0, 0], [1, 0]]\n", "footprint: expected a polygon [[x, y], ...] of at least 3 vertices"),
    ("robot_radius: -1\n", "robot_radius: expected a radius > 0"),
    ("footprint: [[0, 0], [1, 0\n", "not a YAML file"),
])
def test_bad_footprint_is_one_line(folder: Path, text: str, expected: str) -> None:
    (folder / "bad.yaml").write_text(text)
    with pytest.raises(ValueError) as caught:
        polygon_robot("bad", "./bad.yaml")
    assert expected in str(caught.value) and "bad.yaml" in str(caught.value) and "\n" not in str(caught.value)


def test_footprint_outside_the_data_roots_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from benchmr.data_files import DataPathError

    (tmp_path / "f.yaml").write_text("robot_radius: 0.2\n")
    monkeypatch.chdir(Path(__file__).parent)
    with pytest.raises(DataPathError, match="outside the folders benchmr reads data from"):
        polygon_robot("x", str(tmp_path / "f.yaml"))
