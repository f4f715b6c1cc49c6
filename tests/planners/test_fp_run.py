"""Forward-propagation planners end to end: a run writes a trajectory record, re-checked, with cusps from v."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import Composer

from benchmr.records import read_record
from benchmr.run import run


@pytest.mark.parametrize(("planner", "steer"), [("fp_sst", "kinematic_car"), ("fp_pdst", "kinematic_single_track"),
                                                ("fp_rrt", "kinematic_car")])
def test_a_run_records_the_integrated_trajectory(compose_run: Composer, tmp_path: Path, planner: str,
                                                 steer: str) -> None:
    cfg, choices = compose_run(f"planner={planner}", f"steer={steer}", "robot=car", "env=random_indoor",
                               "time_limit=1", "seed=1")
    record = run(cfg, choices, tmp_path)
    assert record["status"] in ("solved", "approximate"), record["message"]
    path = read_record(tmp_path / "record.json")["paths"]["raw"]
    assert path["kind"] == "trajectory" and path["waypoints"] == []
    directions = np.array(path["directions"])
    assert len(directions) == len(path["trajectory"]) > 2
    metrics = record["metrics"]["raw"]
    assert metrics["collision_free"] is True
    assert metrics["cusps"] == int(np.count_nonzero(np.diff(directions) != 0))


def test_a_geometric_planner_plans_the_car_models_own_curves(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run("planner=rrt", "steer=kinematic_car", "robot=car", "env=random_indoor",
                               "time_limit=1", "seed=1")
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "solved", record["message"]
    assert record["paths"]["raw"]["kind"] == "waypoints" and record["metrics"]["raw"]["collision_free"] is True


def test_a_forward_propagation_planner_refuses_a_steer_function_in_one_line(compose_run: Composer,
                                                                            tmp_path: Path) -> None:
    cfg, choices = compose_run("planner=fp_sst", "steer=reeds_shepp", "time_limit=1")
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "error" and "steer=kinematic_car" in record["message"]
    assert "\n" not in record["message"]
