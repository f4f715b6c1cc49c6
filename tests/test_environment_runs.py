"""Every environment class of the paper runs end to end with RRT and Reeds-Shepp, with its intended robot."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import Composer

from benchmr.run import run

CASES = [
    ("berlin_0_256", "point", []),
    ("intel_lab", "point", []),
    ("random_outdoor", "car", ["env.obstacle_ratio=0.05", "seed=1"]),
    ("random_indoor", "car", []),
    ("random_polygons", "car", []),
    ("parking1", "car", ["env.scenario=0"]),
    ("parking3", "car", ["env.scenario=1"]),
    ("warehouse2", "warehouse_robot", ["env.scenario=0"]),
]


@pytest.mark.parametrize(("env", "robot", "extra"), CASES)
def test_rrt_reeds_shepp_runs(compose_run: Composer, tmp_path: Path, env: str, robot: str, extra: list[str]) -> None:
    cfg, choices = compose_run(f"env={env}", f"robot={robot}", "planner=rrt", "steer=reeds_shepp", "time_limit=3",
                               *extra)
    record = run(cfg, choices, tmp_path)
    assert record["status"] in ("solved", "approximate"), record["message"]
    raw = record["metrics"]["raw"]
    assert raw["found"] and raw["path_length"] > 0
    assert raw["mean_clearance"] is not None and raw["min_clearance"] >= 0
    assert record["scenario"]["environment"]["kind"] in ("grid", "polygon")
    if env == "berlin_0_256":
        assert record["scenario"]["reference_length"] == pytest.approx(369.4457428)


@pytest.mark.slow
def test_quickstart_sweep_end_to_end(tmp_path: Path) -> None:
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-c", "from benchmr.app import main; main()", "-m", "+sweep=quickstart",
                             "hydra.sweep.dir=sweep"], capture_output=True, text=True, cwd=tmp_path, timeout=900,
                            check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    assert len(list((tmp_path / "sweep").rglob("record.json"))) == 60
    assert (tmp_path / "sweep" / "report" / "index.md").is_file()
