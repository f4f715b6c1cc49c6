"""benchmr-choose: its settings, the candidates that suit a robot, the ranking's rules, and the whole command on a
ROS map.yaml + PGM and a YAML footprint made here, from an empty folder, within its budget."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from benchmr.choose import (
    Candidate,
    ChooseError,
    confirmation,
    pareto_front,
    parse_arguments,
    recommend,
    steer_options,
)

NAN3 = (math.nan, math.nan, math.nan)


def candidate(planner: str, successes: int, runs: int, time_s: float, length: float) -> Candidate:
    from benchmr.report.statistics import wilson_interval

    low, high = wilson_interval(successes, runs)
    return Candidate(planner, "dubins", "none", runs, successes, low, high,
                     {"time": (time_s, math.nan, math.nan), "length": (length, math.nan, math.nan),
                      "curvature": NAN3, "cusps": (0.0, math.nan, math.nan)})


def test_settings_and_bad_keys() -> None:
    settings = parse_arguments(["map=./m.yaml", "budget_minutes=2", "robot.reverse=false", "planners=[rrt]"])
    assert settings["budget_minutes"] == 2 and settings["robot"]["reverse"] is False
    assert settings["planners"] == ["rrt"]
    with pytest.raises(ChooseError, match="budgt_minutes: no such key of benchmr-choose"):
        parse_arguments(["map=./m.yaml", "budgt_minutes=2"])
    with pytest.raises(ChooseError, match=r"^map: expected a map"):
        parse_arguments([])
    with pytest.raises(ChooseError, match="budget_minutes: expected a number > 0"):
        parse_arguments(["map=x.yaml", "budget_minutes=0"])
    with pytest.raises(ChooseError, match="metrics: unknown"):
        parse_arguments(["map=x.yaml", "metrics=[speed]"])


def test_forward_only_robots_get_no_reversing_steer_functions() -> None:
    forward = parse_arguments(["map=x.yaml", "robot.reverse=false"])
    assert steer_options(forward) == ["dubins"]
    assert "reeds_shepp" in steer_options(parse_arguments(["map=x.yaml"]))
    with pytest.raises(ChooseError, match="drive backwards"):
        steer_options(parse_arguments(["map=x.yaml", "robot.reverse=false", "steers=[reeds_shepp]"]))


def test_pareto_front_recommendation_and_confirmation() -> None:
    fast = candidate("fast", 9, 10, 0.1, 30.0)
    short = candidate("short", 10, 10, 0.5, 20.0)
    worse = candidate("worse", 9, 10, 0.6, 31.0)  # dominated by fast
    none = candidate("none", 0, 10, math.nan, math.nan)
    front = pareto_front([fast, short, worse, none], ["success", "time", "length"])
    assert {c.planner for c in front} == {"fast", "short"}
    # 10/10 vouches for more success (Wilson's lower bound) than 9/10, even if slower
    assert recommend([fast, short, worse], front, ["success", "time", "length"]) is short
    # equal success: the first named metric decides
    quick = candidate("quick", 10, 10, 0.2, 25.0)
    both = pareto_front([short, quick], ["success", "time", "length"])
    assert recommend([short, quick], both, ["success", "time", "length"]) is quick
    assert recommend([short, quick], both, ["success", "length"]) is short
    # a candidate with fewer runs (the budget cut it short) is chosen only when no complete one is on the front
    lucky = candidate("lucky", 2, 2, 0.01, 10.0)
    assert recommend([short, lucky], pareto_front([short, lucky], ["success", "time"]), ["success", "time"]) is short
    assert confirmation(fast, [candidate("fast", 4, 4, 0.1, 30.0)])["confirmed"] is True
    held = [candidate("short", 10, 10, 0.5, 20.0), candidate("fast", 0, 10, 0.1, 30.0)]
    assert confirmation(fast, held)["confirmed"] is False
    assert confirmation(fast, [])["confirmed"] is None


def make_user_files(folder: Path) -> None:
    """A 6 m x 4 m room at 0.1 m with a wall from the top (a ROS map made here, not shipped) and a footprint."""
    pixels = np.full((40, 60), 254, dtype=np.uint8)
    pixels[0, :] = pixels[-1, :] = pixels[:, 0] = pixels[:, -1] = 0
    pixels[0:28, 30] = 0
    (folder / "map.pgm").write_bytes(b"P5\n60 40\n255\n" + pixels.tobytes())
    (folder / "map.yaml").write_text("image: map.pgm\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    (folder / "footprint.yaml").write_text("footprint: [[0.15, 0.1], [-0.15, 0.1], [-0.15, -0.1], [0.15, -0.1]]\n")


def run_choose(folder: Path, *arguments: str, timeout: float = 600.0) -> tuple[subprocess.CompletedProcess[str], float]:
    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).parents[1]), environment.get("PYTHONPATH", "")])
    environment.pop("BENCHMR_DATA_DIRS", None)
    started = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "benchmr.choose", *arguments], cwd=folder, env=environment,
                          capture_output=True, text=True, timeout=timeout)
    return done, time.monotonic() - started


def test_bad_map_is_one_line(tmp_path: Path) -> None:
    (tmp_path / "map.yaml").write_text("image: nothing.pgm\nresolution: 0.1\n")
    done, _ = run_choose(tmp_path, "map=./map.yaml", "budget_minutes=1")
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0 and "map.yaml: image: 'nothing.pgm': no such file" in done.stderr


def test_choose_end_to_end_on_a_user_ros_map_within_its_budget(tmp_path: Path) -> None:
    make_user_files(tmp_path)
    budget_s = 60.0
    done, seconds = run_choose(tmp_path, "map=./map.yaml", "robot.footprint=./footprint.yaml",
                               "robot.turning_radius=0.3", "budget_minutes=1", "pairs=3", "held_out=2", "seeds=1",
                               "planners=[rrt,rrt_star]", "smoothers=[none]", "cores=2")
    assert done.returncode == 0, done.stderr[-2000:]
    assert seconds <= budget_s + 60.0  # the command's own start-up (imports, slow on a busy machine) comes first
    output = tmp_path / "outputs" / "choose" / "map"
    result = json.loads((output / "recommendation.json").read_text())
    page = (output / "index.html").read_text()
    assert result["elapsed_s"] <= budget_s
    assert result["recommended"] is not None and result["recommended"]["successes"] > 0
    assert result["candidates"]["steers"] == ["reeds_shepp", "dubins"]
    assert "confirmed" in result["confirmation"] and "Held-out confirmation" in page
    # a minute on two cores: fewer pairs rather than time limits below min_time_limit (0.5 s)
    assert 2 <= result["pairs"]["choose"] <= 3 and 1 <= result["pairs"]["held_out"] <= 2
    assert result["time_limit"] >= 0.5 or result["pairs"] == {"choose": 2, "held_out": 1}
    assert all(s["split"] in ("choose", "held_out") for s in result["scenarios"])
    assert result["examples"] and all((output / name).is_file() for name in result["examples"])
    records = list((output / "sweep").rglob("record.json"))
    assert records
    block = json.loads(records[0].read_text())["scenario"]
    assert block["id"] in {s["id"] for s in result["scenarios"]} and block["difficulty"]["ratio"] >= 1.0


def test_maps_by_kind() -> None:
    from benchmr.choose import map_overrides

    settings = parse_arguments(["map=./floor.png", "map_cell_size=0.1"])
    option, overrides, name = map_overrides(settings)
    assert option == "intel_lab" and "env.cell_size=0.1" in overrides and "env.start=null" in overrides
    assert name == "floor"
    assert map_overrides(parse_arguments(["map=./m.yaml"]))[0] == "ros_map"
    assert map_overrides(parse_arguments(["map=warehouse"])) == ("warehouse", [], "warehouse")
    assert map_overrides(parse_arguments(["map=intel_lab"]))[1] == ["env.start=null", "env.goal=null"]
    with pytest.raises(ChooseError, match="draws or reads its own start and goal"):
        map_overrides(parse_arguments(["map=berlin_0_256"]))
    with pytest.raises(ChooseError, match=r"expected a ROS map\.yaml"):
        map_overrides(parse_arguments(["map=./notes.txt"]))


def test_a_smoothed_candidates_runs_without_a_path_count_as_its_failures(tmp_path: Path) -> None:
    """Every counted run is one row of its candidate: a run configured with a smoother whose planner found nothing
    (no smoothed path) is a failure of that candidate, not left out (which inflated its success share)."""
    from report.report_records import write_sweep

    from benchmr.choose import result_rows
    from benchmr.report.runs_table import collect, counted, succeeded, variant_view

    sweep = write_sweep(tmp_path / "sweep")
    runs, _ = collect(sweep)
    raw = counted(runs[runs["variant"] == "raw"])
    assert (raw["smoother"] == "shortcut").all() and not succeeded(raw).all()  # some runs found no path
    rows = result_rows(sweep)
    assert len(rows) == len(raw) and set(rows["run_id"]) == set(raw["run_id"])
    assert rows["success"].sum() == succeeded(variant_view(runs, "smoothed")).sum() < len(rows)
