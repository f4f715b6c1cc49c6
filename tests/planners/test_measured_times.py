"""benchmr's own planners (and OMPL's control planners) measure their collision-check and steering time; a time
that is not measured is null in the record, never 0.0 (issue 18, item 6)."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import Composer
from dynamics.problems import trivial_problem
from omegaconf import OmegaConf, open_dict

from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer
from benchmr.isolation import run_isolated
from benchmr.lattice.warm import warm_problem
from benchmr.planners.base import Planner, PlanResult
from benchmr.planners.fp_pdst import FpPdst
from benchmr.planners.fp_sst import FpSst
from benchmr.planners.grid import GridSearchPlanner
from benchmr.planners.lattice import ADStar, ANAStar, ARAStar, MHAStar
from benchmr.run import run


def assert_measured(result: PlanResult, steering: bool) -> None:
    """collision_time (and with ``steering`` steer_time) a positive number <= planning_time; else steer null."""
    assert result.collision_checks is not None and result.collision_checks > 0, result.message
    assert result.collision_time_s is not None and 0.0 < result.collision_time_s <= result.planning_time_s
    if steering:
        assert result.steer_calls is not None and result.steer_calls > 0
        assert result.steer_time_s is not None and 0.0 < result.steer_time_s <= result.planning_time_s
        assert result.collision_time_s + result.steer_time_s <= result.planning_time_s
    else:
        assert result.steer_calls is None and result.steer_time_s is None


SEARCHES: list[Planner] = [ARAStar(), ADStar(), ANAStar(), MHAStar(), GridSearchPlanner(),
                           GridSearchPlanner(name="thetastar", any_angle=True)]


@pytest.mark.parametrize("planner", SEARCHES, ids=lambda p: p.name)
def test_lattice_and_grid_planners_measure_their_collision_time(planner: Planner) -> None:
    problem = warm_problem()
    assert_measured(planner.solve(problem), steering=False)


@pytest.mark.parametrize("steer", [KinematicCarSteer(), KinematicSingleTrackSteer()], ids=lambda s: s.name)
@pytest.mark.parametrize("planner", [FpSst(max_iterations=500), FpPdst(max_iterations=500)], ids=lambda p: p.name)
def test_propagation_planners_measure_collision_and_integration_time(planner: Planner,
                                                                      steer: KinematicCarSteer) -> None:
    problem = trivial_problem(steer, time_limit=60.0)
    assert_measured(planner.solve(problem), steering=True)


@pytest.mark.parametrize("ompl_name", ["RRT", "EST", "KPIECE1"])
def test_ompl_control_planners_measure_collision_and_propagation_time(ompl_name: str) -> None:
    """Solved in a forked child (as every OMPL test): the pytest process never starts OMPL's random generator,
    which would make every later run's ``seed_ompl`` in this process refuse."""
    from benchmr.backends.ompl.control import OmplControlPlanner
    from benchmr.backends.ompl.setup import seed_ompl

    def solve() -> PlanResult:
        seed_ompl(0, "error")
        return OmplControlPlanner(ompl_name).solve(trivial_problem(KinematicCarSteer(), time_limit=0.3))

    outcome = run_isolated(solve, hard_limit_s=120.0)
    assert outcome.status == "ok", outcome.message
    assert_measured(outcome.value, steering=True)


def test_a_record_keeps_a_measured_collision_time(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run("env=random_outdoor", "env.width=30", "env.height=30", "env.obstacle_ratio=0.05",
                               "robot=point", "planner=mhastar", "time_limit=1", "seed=2")
    record = run(cfg, choices, tmp_path)
    raw = record["metrics"]["raw"]
    assert raw["collision_checks"] > 0
    assert raw["collision_time"] is not None and 0.0 < raw["collision_time"] <= raw["planning_time"]
    assert raw["steer_time"] is None


def test_a_time_that_is_not_measured_is_null_in_the_record(compose_run: Composer, tmp_path: Path) -> None:
    """Before: run.py wrote 0.0 for a planner's unmeasured collision and steer times."""
    cfg, choices = compose_run("env=random_outdoor", "env.width=30", "env.height=30", "robot=point",
                               "time_limit=1", "seed=2")
    with open_dict(cfg):
        cfg.planner = OmegaConf.create({"_target_": "fakes.UntimedPlanner"})
    record = run(cfg, choices, tmp_path)
    raw = record["metrics"]["raw"]
    assert raw["collision_checks"] == 200 and raw["steer_calls"] == 10, record["message"]
    assert raw["collision_time"] is None and raw["steer_time"] is None
