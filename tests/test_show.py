"""Scenario pictures: draw_scenario writes a PNG; benchmr-show composes the config and writes scenario.png."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.robots import point_robot, polygon_robot
from benchmr.scenario import Scenario
from benchmr.show import draw_scenario, main

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _scenario(point: bool) -> Scenario:
    occupied = np.zeros((12, 20), dtype=bool)
    occupied[3:9, 9:11] = True
    environment = GridEnvironment(occupied, cell_size=0.5, name="wall")
    robot = point_robot() if point else polygon_robot("box", [[-0.4, -0.25], [0.4, -0.25], [0.4, 0.25], [-0.4, 0.25]])
    return Scenario(environment, robot, Pose(1.0, 3.0, 0.0), Pose(9.0, 3.0, np.pi / 2))


def _assert_png(path: Path) -> None:
    assert path.is_file()
    assert path.read_bytes()[:8] == PNG_SIGNATURE
    with Image.open(path) as image:
        assert image.width > 100 and image.height > 100


@pytest.mark.parametrize("point", [True, False])
def test_draw_scenario_writes_a_png(tmp_path: Path, point: bool) -> None:
    path_xy = np.array([[1.0, 3.0, 0.0], [4.0, 5.5, 0.5], [6.0, 5.5, -0.5], [9.0, 3.0, np.pi / 2]])
    written = draw_scenario(_scenario(point), tmp_path / "sub" / "scenario.png", paths={"planner": path_xy})
    assert written == tmp_path / "sub" / "scenario.png"
    _assert_png(written)


def test_draw_scenario_without_paths(tmp_path: Path) -> None:
    _assert_png(draw_scenario(_scenario(False), tmp_path / "plain.png"))


def test_bad_path_array_is_rejected(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"\[x, y, yaw\] rows"):
        draw_scenario(_scenario(True), tmp_path / "bad.png", paths={"bad": np.zeros((4, 2))})


def test_benchmr_show_writes_into_the_hydra_output_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(
        sys, "argv", ["benchmr-show", "env=moving_ai", "env.scenario=-2", "robot=point", f"hydra.run.dir={tmp_path}"]
    )
    main()
    written = tmp_path / "scenario.png"
    _assert_png(written)
    assert str(written) in capsys.readouterr().out


def test_benchmr_show_output_override(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "pictures" / "intel.png"
    monkeypatch.setattr(
        sys,
        "argv",
        ["benchmr-show", "env=intel_lab", "robot=car", f"show.output={target}", f"hydra.run.dir={tmp_path / 'run'}"],
    )
    main()
    _assert_png(target)
    assert str(target) in capsys.readouterr().out
