"""One run end to end: scenario, isolated planning, metrics, record; failures end as records."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import Composer
from limits import UNREACHED_LIMIT_S
from omegaconf import OmegaConf, open_dict

from benchmr.records import read_record, run_id
from benchmr.run import SeedIdentity, compose_scenario, identity_config, run

#: RRT stops at its first solution: the time limit is never reached, so no verdict depends on the machine's speed
QUICK = ("env=random_outdoor", "env.width=30", "env.height=30", "env.obstacle_ratio=0.05", "robot=point",
         "planner=rrt", "steer=reeds_shepp", f"time_limit={UNREACHED_LIMIT_S}", "seed=2")


def test_one_run_writes_a_valid_record(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK)
    record = run(cfg, choices, tmp_path)
    assert read_record(tmp_path / "record.json") == record
    assert record["status"] == "solved", record["message"]
    raw = record["metrics"]["raw"]
    assert raw["found"] and raw["exact"] and raw["collision_free"]
    assert raw["path_length"] > 0 and raw["planning_time"] > 0 and raw["collision_checks"] > 0
    assert record["components"]["planner"]["name"] == "rrt"
    assert record["metrics"]["smoothed"] is None
    waypoints = np.array(record["paths"]["raw"]["waypoints"])
    np.testing.assert_allclose(waypoints[0], record["scenario"]["start"], atol=1e-6)
    assert record["provenance"]["isolation_time"] is not None
    scenario = record["scenario"]  # the margins of the re-check and of the motion check (benchmr.collision.base)
    assert scenario["collision_margin"] == pytest.approx(0.5 * scenario["dense_check_step"])
    assert scenario["motion_check_margin"] == pytest.approx(0.5 * scenario["motion_check_step"]
                                                            + scenario["collision_margin"])
    # the scenario's stable id, split and difficulty (benchmr.scenario_set), the same as computed here
    from benchmr.run import compose_scenario
    from benchmr.scenario_set import scenario_block

    expected = scenario_block(compose_scenario(cfg, choices))
    assert {key: scenario[key] for key in ("id", "split", "difficulty")} == expected
    assert scenario["difficulty"]["ratio"] >= 1.0 and scenario["difficulty"]["turns"] >= 0


def test_same_seed_same_path(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK)
    first = run(cfg, choices, tmp_path / "a")
    second = run(cfg, choices, tmp_path / "b")
    assert first["run_id"] == second["run_id"]
    assert first["paths"]["raw"]["waypoints"] == second["paths"]["raw"]["waypoints"]
    other, _ = compose_run(*QUICK[:-1], "seed=3")
    assert run(other, choices, tmp_path / "c")["run_id"] != first["run_id"]


def test_smoother_adds_a_second_metric_block(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK, "smoother=simplify_max")
    record = run(cfg, choices, tmp_path)
    smoothed = record["metrics"]["smoothed"]
    assert smoothed is not None and smoothed["found"]
    assert smoothed["smoothing_time"] is not None
    assert smoothed["path_length"] <= record["metrics"]["raw"]["path_length"] + 1e-6
    # The smoother validates its shortcuts at the planners' resolution (half a cell); the dense re-check at a
    # tenth of a cell decides collision_free and may catch a clipped corner: it must be reported, either way.
    assert isinstance(smoothed["collision_free"], bool)
    assert len(record["paths"]["smoothed"]["waypoints"]) <= len(record["paths"]["raw"]["waypoints"])
    from benchmr.app import summary_line

    assert f"simplify_max: {smoothed['path_length']:.2f} m" in summary_line(record, tmp_path / "record.json")


@pytest.mark.parametrize(("planner", "status", "words"), [
    ("fakes.CrashingPlanner", "crashed", "SIGSEGV"),
    ("fakes.AbortingPlanner", "crashed", "SIGABRT"),
    ("fakes.HangingPlanner", "timeout", "hard limit"),
    ("fakes.RaisingPlanner", "error", "planner exploded"),
])
def test_misbehaving_planner_ends_as_a_record(compose_run: Composer, tmp_path: Path, planner: str, status: str,
                                              words: str) -> None:
    cfg, choices = compose_run(*QUICK, "time_limit=0.2", "isolation.grace=0.5")
    with open_dict(cfg):
        cfg.planner = OmegaConf.create({"_target_": planner})
    record = run(cfg, choices, tmp_path)
    assert record["status"] == status
    assert words in record["message"]
    assert json.loads((tmp_path / "record.json").read_text())["status"] == status


def test_invalid_start_is_reported_not_planned(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK, "env.start=[-5.0,-5.0,0.0]")
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "invalid_scenario"
    assert "start" in record["message"]
    assert record["metrics"]["raw"]["found"] is False


def test_refused_combination_is_an_error_record(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK[:-3], "planner=prm", "steer=dubins", "time_limit=0.2")
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "error"
    assert "dubins" in record["message"].lower()


def test_bad_component_key_is_an_error_record(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK)
    with open_dict(cfg):
        cfg.env.corridor_with = 3
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "error"
    assert "corridor_with" in record["message"] and "valid keys" in record["message"]


@pytest.mark.parametrize("limit", ["-1", "0", "abc"])
def test_bad_time_limit_is_an_error_record(compose_run: Composer, tmp_path: Path, limit: str) -> None:
    cfg, choices = compose_run(*QUICK)
    with open_dict(cfg):
        cfg.time_limit = limit
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "error"
    assert record["message"].startswith("time_limit: expected a positive number of seconds")


def _with_planner(cfg, target: str, **params: object):  # type: ignore[no-untyped-def]
    with open_dict(cfg):
        cfg.planner = OmegaConf.create({"_target_": target, **params})
    return cfg


@pytest.mark.parametrize(("planner", "status", "words"), [
    ("fakes.SegfaultingConstructorPlanner", "crashed", "SIGSEGV"),
    ("fakes.HangingConstructorPlanner", "timeout", "hard limit"),
    ("fakes.SegfaultingCheckPlanner", "crashed", "SIGSEGV"),
    ("fakes.HangingCheckPlanner", "timeout", "hard limit"),
])
def test_building_and_checking_the_planner_runs_in_the_child(compose_run: Composer, tmp_path: Path, planner: str,
                                                             status: str, words: str) -> None:
    cfg, choices = compose_run(*QUICK, "time_limit=0.2", "isolation.grace=0.5")
    record = run(_with_planner(cfg, planner), choices, tmp_path)
    assert record["status"] == status
    assert words in record["message"]
    assert read_record(tmp_path / "record.json")["status"] == status


def test_memory_hog_is_crashed_at_the_memory_limit(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK, "time_limit=0.2", "isolation.grace=120", "isolation.memory_limit=3")
    record = run(_with_planner(cfg, "fakes.MemoryHogPlanner"), choices, tmp_path)
    assert record["status"] == "crashed"
    assert "memory limit" in record["message"] and "3.00 GiB" in record["message"]


def test_helper_process_is_killed_with_the_run(compose_run: Composer, tmp_path: Path) -> None:
    import os
    import time

    pid_file = tmp_path / "helper.pid"
    cfg, choices = compose_run(*QUICK, "time_limit=0.2", "isolation.grace=1")
    record = run(_with_planner(cfg, "fakes.SpawningPlanner", pid_file=str(pid_file)), choices, tmp_path)
    assert record["status"] == "timeout"
    helper = int(pid_file.read_text())
    for _ in range(50):  # the helper was SIGKILLed; it is gone once init reaps it
        if not Path(f"/proc/{helper}").exists() or "State:\tZ" in Path(f"/proc/{helper}/status").read_text():
            break
        time.sleep(0.05)
    else:
        os.kill(helper, 9)
        raise AssertionError("the planner's helper process survived its run")


def test_nan_planning_time_is_an_error_naming_the_planner(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run(*QUICK)
    record = run(_with_planner(cfg, "fakes.NanTimePlanner"), choices, tmp_path)
    assert record["status"] == "error"
    assert "planner 'rrt' returned an invalid result: planning_time_s is nan" in record["message"]
    from benchmr.app import summary_line

    assert "[error]" in summary_line(record, tmp_path / "record.json")


def test_slow_post_processing_is_not_a_planner_timeout(compose_run: Composer, tmp_path: Path) -> None:
    # 200,000 waypoints take seconds to densify and evaluate: far beyond the 0.8 s hard limit of the planner,
    # which returned at once
    cfg, choices = compose_run(*QUICK, "time_limit=0.2", "isolation.grace=0.5")
    record = run(_with_planner(cfg, "fakes.HugePathPlanner", waypoints=200_000), choices, tmp_path)
    assert record["status"] == "approximate", record["message"]
    assert len(record["paths"]["raw"]["waypoints"]) == 200_000
    cfg, choices = compose_run(*QUICK, "time_limit=0.2", "isolation.grace=0.5", "isolation.post_limit=0.3")
    record = run(_with_planner(cfg, "fakes.HugePathPlanner", waypoints=200_000), choices, tmp_path / "short")
    assert record["status"] == "error"
    assert "returned within its time limit" in record["message"] and "isolation.post_limit" in record["message"]
    assert record["metrics"]["raw"]["planning_time"] == pytest.approx(0.01)


@pytest.mark.parametrize(("override", "key"), [
    ("time_limit=inf", "time_limit"), ("time_limit=nan", "time_limit"), ("time_limit=1e400", "time_limit"),
    ("seed=abc", "seed"), ("seed=-1", "seed"), ("isolation.grace=abc", "isolation.grace"),
    ("isolation.grace=-10", "isolation.grace"), ("isolation.grace_fraction=nan", "isolation.grace_fraction"),
    ("isolation.memory_limit=0", "isolation.memory_limit"), ("isolation.post_limit=-1", "isolation.post_limit"),
    ("motion_check_step=0", "motion_check_step"), ("motion_check_step=inf", "motion_check_step"),
    ("goal_tolerance.position=-0.1", "goal_tolerance.position"), ("goal_tolerance.heading=nan",
                                                                  "goal_tolerance.heading"),
])
def test_bad_value_is_an_error_record_naming_the_key(compose_run: Composer, tmp_path: Path, override: str,
                                                     key: str) -> None:
    cfg, choices = compose_run(*QUICK, override)
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "error"
    assert record["message"].startswith(f"{key}: expected"), record["message"]
    assert read_record(tmp_path / "record.json")["status"] == "error"


@pytest.mark.parametrize("overrides", [
    ("env=random_indoor", "steer=reeds_shepp", "robot=car"),
    ("env=random_polygons", "steer=dubins", "planner=prm_star", "objective=max_min_clearance"),
    ("+sweep=smoothers_grips",),  # nested interpolations (${experiment.scales.${experiment.scale}.size})
    ("+sweep=forward_propagation", "steer=kinematic_car", "planner=fp_sst"),
    ("env=random_indoor", "+env.note=seed ${seed} of ${time_limit}"),  # an interpolation inside a string
    ("env=random_indoor", "+experiment.base=${seed}", "+env.note=${experiment.base}"),  # through another key
    ("env=random_indoor", "+env.note=${oc.env:HOME}-${seed}"),  # a resolver call
])
def test_seed_identity_equals_resolving_each_seed(compose_run: Composer, overrides: tuple[str, ...]) -> None:
    """The per-job identity (resolved once, interpolations again per seed) is the whole config resolved per seed."""
    cfg, _ = compose_run(*overrides)
    identity_of = SeedIdentity(cfg)
    for seed in (0, 7, 123):
        with open_dict(cfg):
            cfg.seed = seed
        expected = identity_config(cfg)
        assert identity_of(cfg) == expected
        assert run_id(identity_of(cfg)) == run_id(expected)
    with open_dict(cfg):
        cfg.seed = 5
    first = identity_of(cfg)
    first["env"]["seed"] = -1  # a returned identity is a copy: changing it leaves the next one intact
    assert identity_of(cfg)["env"].get("seed", 5) != -1


def test_scenario_from_plain_config_equals_from_dict_config(compose_run: Composer) -> None:
    cfg, choices = compose_run("env=random_indoor", "robot=car", "seed=4")
    from_cfg = compose_scenario(cfg, choices)
    from_plain = compose_scenario(identity_config(cfg), choices)
    assert from_cfg.start == from_plain.start and from_cfg.goal == from_plain.goal
    np.testing.assert_array_equal(from_cfg.environment.occupied, from_plain.environment.occupied)


def test_evaluation_kernels_are_loaded_before_the_fork(compose_run: Composer) -> None:
    """The parent evaluates a short path once, so that no run's child loads the evaluation's compiled functions
    again (a numba function first called in a child is loaded from its cache there, in every run)."""
    from benchmr import run as run_module
    from benchmr.metrics import formulas

    cfg, choices = compose_run("env=random_indoor", "robot=car", "steer=reeds_shepp", "seed=1")
    config = identity_config(cfg)
    scenario = compose_scenario(config, choices)
    steer = run_module.build(config["steer"], "steer", "reeds_shepp")
    run_module._warmed.clear()
    run_module._warm_evaluation(scenario, steer)
    assert formulas._curvature_triples.signatures
    assert (type(scenario.environment), type(scenario.collision_checker), type(steer)) in run_module._warmed


@pytest.mark.parametrize(("raw", "status"), [
    ({"found": True, "exact": True, "collision_free": True}, "solved"),
    ({"found": True, "exact": True, "collision_free": False}, "colliding"),
    ({"found": True, "exact": False, "collision_free": False}, "approximate"),
    ({"found": False, "exact": None, "collision_free": None}, "failed"),
])
def test_an_exact_path_that_fails_the_re_check_is_colliding(raw: dict[str, object], status: str) -> None:
    from benchmr.planners.base import PlanResult
    from benchmr.run import _status

    assert _status(PlanResult("exact" if raw["found"] else "failed"), raw)[0] == status
