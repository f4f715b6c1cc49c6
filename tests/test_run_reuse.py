"""Runs that share one process (control.reuse_process) give the records of a fresh fork per run: OMPL is
reseeded per run and nothing of a run survives into the next; failures still end as records."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import Composer
from omegaconf import OmegaConf, open_dict

import benchmr.run
from benchmr.app import run_job
from benchmr.isolation import Runner, run_isolated
from benchmr.run import reusable, run

#: OMPL's geometric planners that benchmr runs (PRM and PRM* solve without Python's lock, with a timed
#: condition only, so they cannot stop after a fixed number of iterations; they are seeded the same way)
OMPL_PLANNERS = ("RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "FMT", "BFMT",
                 "KPIECE1", "BKPIECE1", "LBKPIECE1")


def ompl_plan(argument: tuple[str, int, int]) -> np.ndarray:
    """Seed OMPL, plan a small Reeds-Shepp problem for a fixed number of iterations, return the path (or [])."""
    from ompl import base as ob
    from ompl import geometric as og

    from benchmr.backends.ompl.setup import seed_ompl

    name, seed, iterations = argument
    seed_ompl(seed, "none")
    space = ob.ReedsSheppStateSpace(1.0)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(10.0)
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    setup.setStateValidityChecker(lambda s: not (4.0 < s.getX() < 6.0 and s.getY() < 8.0))
    start, goal = space.allocState(), space.allocState()
    for state, x in ((start, 1.0), (goal, 9.0)):
        state.setX(x)
        state.setY(1.0)
        state.setYaw(0.0)
    setup.setStartAndGoalStates(start, goal, 0.1)
    setup.setPlanner(getattr(og, name)(setup.getSpaceInformation()))
    polls = [0]

    def stop() -> bool:
        polls[0] += 1
        return polls[0] > iterations

    setup.solve(ob.PlannerTerminationCondition(stop))
    if not setup.haveSolutionPath():
        return np.zeros((0, 3))
    return np.array([[s.getX(), s.getY(), s.getYaw()] for s in setup.getSolutionPath().getStates()])


@pytest.mark.parametrize("name", OMPL_PLANNERS)
def test_an_ompl_planner_plans_in_a_used_process_as_in_a_fresh_one(name: str) -> None:
    iterations = 3000 if name in ("BITstar", "FMT", "BFMT") else 400
    fresh = run_isolated(lambda: ompl_plan((name, 5, iterations)), hard_limit_s=60)
    with Runner() as runner:
        for other in ("RRT", "KPIECE1", "BITstar", name):  # other planners and seeds first, in the same process
            for seed in (3, 7):
                assert runner.call(ompl_plan, (other, seed, 300), 60).status == "ok"
        used = runner.call(ompl_plan, (name, 5, iterations), 60)
        assert runner.started == 1
    assert fresh.status == used.status == "ok"
    assert fresh.value is not None and len(fresh.value) > 0, f"{name} found no path: the test shows nothing"
    np.testing.assert_array_equal(used.value, fresh.value)


QUICK = ("env=random_indoor", "robot=car", "steer=reeds_shepp", "env.corridor_radius=3", "control.runs=4",
         "control.quiet=true")


def _comparable(record: dict[str, Any]) -> tuple[Any, ...]:
    raw = record["metrics"]["raw"]
    return record["run_id"], record["status"], record["paths"], raw["path_length"], raw["collision_checks"]


@pytest.mark.parametrize("planner", ["rrt", "kpiece", "native_rrt", "arastar"])
def test_a_job_in_one_process_writes_the_records_of_a_fork_per_run(compose_run: Composer, tmp_path: Path,
                                                                  planner: str) -> None:
    records = {}
    for reuse in (True, False):  # a generous limit: each planner ends on its own (first path; ARA*: ε = 1)
        cfg, choices = compose_run(*QUICK, f"planner={planner}", "time_limit=10",
                                   f"control.reuse_process={str(reuse).lower()}")
        records[reuse] = run_job(cfg, choices, tmp_path / str(reuse))
    assert all(r["status"] == "solved" for r in records[False])
    assert [_comparable(r) for r in records[True]] == [_comparable(r) for r in records[False]]


def test_only_benchmrs_own_components_share_a_process(compose_run: Composer) -> None:
    cfg, _ = compose_run(*QUICK, "planner=rrt", "smoother=grips", "time_limit=1")
    plain = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(plain, dict) and reusable(plain)
    plain["planner"] = {"_target_": "fakes.RaisingPlanner"}
    assert not reusable(plain)


@pytest.mark.parametrize(("planner", "status", "words"), [
    ("fakes.SegfaultingConstructorPlanner", "crashed", "SIGSEGV"),
    ("fakes.HangingPlanner", "timeout", "hard limit"),
    ("fakes.RaisingPlanner", "error", "planner exploded"),
    ("fakes.NanTimePlanner", "error", "planning_time_s"),
])
def test_a_misbehaving_run_in_a_shared_process_ends_as_its_record_and_the_next_run_is_whole(
        compose_run: Composer, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, planner: str, status: str,
        words: str) -> None:
    monkeypatch.setattr(benchmr.run, "reusable", lambda config: True)  # the fakes are not benchmr's own
    good, choices = compose_run(*QUICK, "planner=rrt", "time_limit=60", "isolation.grace=0.5")
    bad, _ = compose_run(*QUICK, "planner=rrt", "time_limit=0.2", "isolation.grace=0.5")
    with open_dict(bad):
        bad.planner = OmegaConf.create({"_target_": planner})
    with Runner() as runner:
        before = run(good, choices, tmp_path / "before", runner=runner)
        record = run(bad, choices, tmp_path / "bad", runner=runner)
        after = run(good, choices, tmp_path / "after", runner=runner)
    assert record["status"] == status and words in record["message"]
    assert record["scenario"]["start"] == before["scenario"]["start"]  # recorded however the run ended
    assert before["status"] == after["status"] == "solved"
    assert before["paths"] == after["paths"]


def test_a_shared_process_stopped_from_outside_stops_the_job_without_a_record(
        compose_run: Composer, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """scancel or kill SIGTERMs every process of a job: the run was interrupted, not crashed (as with a fork)."""
    import os
    import signal
    import threading
    import time

    monkeypatch.setattr(benchmr.run, "reusable", lambda config: True)
    cfg, choices = compose_run(*QUICK, "planner=rrt", "time_limit=30")
    with open_dict(cfg):
        cfg.planner = OmegaConf.create({"_target_": "fakes.HangingPlanner"})
    with Runner() as runner:
        def stop() -> None:
            for _ in range(100):
                if runner._pid is not None:
                    time.sleep(0.5)
                    os.kill(runner._pid, signal.SIGTERM)
                    return
                time.sleep(0.05)

        threading.Thread(target=stop, daemon=True).start()
        with pytest.raises(KeyboardInterrupt, match="SIGTERM"):
            run(cfg, choices, tmp_path, runner=runner)
    assert not (tmp_path / "record.json").exists()
