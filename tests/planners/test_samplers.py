"""The ``sampler`` choice of benchmr's own planners: with ``halton`` the state samples native RRT/RRT* and fp_sst
draw are exactly the Halton points of indices offset + 1, offset + 2, ... (the offset from the seed), seeds differ,
paths stay collision-free; planners that cannot honour it refuse it in one line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import Composer
from dynamics.problems import trivial_problem

from benchmr.check import trivial_scenario
from benchmr.core.problem import Problem
from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer
from benchmr.objectives.path_length import PathLength
from benchmr.planners.fp_pdst import FpPdst
from benchmr.planners.fp_sst import FpSst
from benchmr.planners.native_rrt import RECORDED_SAMPLES, NativeRRT, NativeRRTStar
from benchmr.planners.propagation import SAMPLES, state_bounds
from benchmr.run import run
from benchmr.sampling.halton import halton_points, seed_offset
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def _rrt_problem(seed: int, time_limit: float = 0.3) -> Problem:
    scenario = trivial_scenario()
    return Problem(scenario, ReedsSheppSteer(4.0), scenario.collision_checker, PathLength(), time_limit, 0.1, seed)


def _scaled_halton(first: int, count: int, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Halton points of indices ``first, first + 1, ...`` in the first primes, scaled to the box [low, high]."""
    bases = np.array([2, 3, 5, 7, 11][: len(low)])
    return low + (high - low) * halton_points(first, count, bases)


def _check_collision_free(result: object, problem: Problem) -> None:
    waypoints = result.waypoints  # type: ignore[attr-defined]
    assert result.status == "exact"  # type: ignore[attr-defined]
    dense = problem.steer.densify(waypoints, 0.05, problem.rotation_radius)
    assert np.all(problem.scenario.collision_checker.are_free(dense))


@pytest.mark.parametrize("planner_class", [NativeRRT, NativeRRTStar], ids=["native_rrt", "native_rrt_star"])
@pytest.mark.parametrize("seed", [0, 4])
def test_native_halton_samples_are_the_halton_points_of_the_seeds_offset(planner_class: type[NativeRRT],
                                                                         seed: int) -> None:
    problem = _rrt_problem(seed)
    planner = planner_class(sampler="halton")
    result = planner.solve(problem)
    _check_collision_free(result, problem)
    box = problem.scenario.environment.bounds
    drawn = planner.last_samples
    assert 3 <= len(drawn) <= RECORDED_SAMPLES
    expected = _scaled_halton(seed_offset(seed) + 1, len(drawn), np.array([box.x_min, box.y_min, -math.pi]),
                              np.array([box.x_max, box.y_max, math.pi]))
    assert np.allclose(drawn, expected, rtol=0, atol=1e-12)
    assert result.parameters["sampler"] == "halton" and result.parameters["halton_offset"] == seed_offset(seed)
    assert f"sampler halton, index offset {seed_offset(seed)} (from seed {seed})" in result.message


def test_native_uniform_samples_are_not_halton_points() -> None:
    problem = _rrt_problem(4)
    planner = NativeRRTStar()
    result = planner.solve(problem)
    box = problem.scenario.environment.bounds
    expected = _scaled_halton(seed_offset(4) + 1, len(planner.last_samples),
                              np.array([box.x_min, box.y_min, -math.pi]), np.array([box.x_max, box.y_max, math.pi]))
    assert not np.allclose(planner.last_samples, expected, atol=1e-3)
    assert result.parameters["sampler"] == "uniform" and "halton_offset" not in result.parameters


def test_native_halton_same_seed_same_path_other_seed_other_path() -> None:
    paths = [NativeRRT(sampler="halton").solve(_rrt_problem(seed)) for seed in (3, 3, 8)]
    for result, seed in zip(paths, (3, 3, 8), strict=True):
        _check_collision_free(result, _rrt_problem(seed))
    assert np.array_equal(paths[0].waypoints, paths[1].waypoints) and paths[0].nodes == paths[1].nodes
    assert seed_offset(3) != seed_offset(8)
    assert not np.array_equal(paths[0].waypoints, paths[2].waypoints)
    # RRT* keeps improving until the time limit; its first solution is the same for the same seed
    first = [NativeRRTStar(sampler="halton").solve(_rrt_problem(3)).progress[0][1] for _ in range(2)]
    assert first[0] == first[1]


@pytest.mark.parametrize("steer", [KinematicCarSteer(), KinematicSingleTrackSteer()], ids=lambda s: s.name)
def test_sst_halton_samples_are_the_halton_points_of_the_seeds_offset(steer: KinematicCarSteer) -> None:
    problem = trivial_problem(steer, seed=6)
    planner = FpSst(sampler="halton", max_iterations=2000)
    result = planner.solve(problem)
    tree = planner.last_tree
    assert tree is not None and int(tree.counts[SAMPLES]) > RECORDED_SAMPLES
    low, high = state_bounds(problem, steer.model)
    expected = _scaled_halton(seed_offset(6) + 1, RECORDED_SAMPLES, low, high)
    assert np.allclose(tree.drawn, expected, rtol=0, atol=1e-12)
    assert result.parameters["sampler"] == "halton" and result.parameters["halton_offset"] == seed_offset(6)
    assert "sampler halton, index offset" in result.message
    dense = result.path.densify(steer, 0.05, 0.0)
    assert problem.scenario.collision_checker.are_free(dense).all()


def test_sst_halton_same_seed_same_path_other_seed_other_path() -> None:
    steer = KinematicCarSteer()
    results = [FpSst(sampler="halton", max_iterations=3000).solve(trivial_problem(steer, seed=seed))
               for seed in (5, 5, 6)]
    assert np.array_equal(results[0].path.poses, results[1].path.poses)
    assert not np.array_equal(results[0].path.poses, results[2].path.poses)
    uniform = FpSst(max_iterations=3000).solve(trivial_problem(steer, seed=5))
    assert not np.array_equal(results[0].path.poses, uniform.path.poses)


@pytest.mark.parametrize("build", [
    lambda s: NativeRRT(sampler=s), lambda s: NativeRRTStar(sampler=s), lambda s: FpSst(sampler=s),
    lambda s: FpPdst(sampler=s)], ids=["native_rrt", "native_rrt_star", "fp_sst", "fp_pdst"])
def test_an_unknown_sampler_fails_in_one_line_naming_the_planner_and_the_choices(build: object) -> None:
    with pytest.raises(ValueError, match=r"^planner \w+: sampler must be one of uniform, halton, got 'sobol'$"):
        build("sobol")  # type: ignore[operator]


def test_pdst_refuses_halton_with_the_reason() -> None:
    with pytest.raises(ValueError, match="planner fp_pdst: sampler 'halton' is not possible: PDST draws no states"):
        FpPdst(sampler="halton")


@pytest.mark.parametrize(("planner", "why"), [("fp_rrt", "cannot replace"), ("fp_est", "would change nothing"),
                                              ("fp_kpiece", "draws no states")])
def test_ompl_control_planners_refuse_a_halton_override_in_one_line(compose_run: Composer, tmp_path: Path,
                                                                    planner: str, why: str) -> None:
    cfg, choices = compose_run(f"planner={planner}", "planner.sampler=halton", "steer=kinematic_car", "time_limit=1")
    record = run(cfg, choices, tmp_path)
    assert record["status"] == "error" and "\n" not in record["message"]
    assert "sampler 'halton' is not possible" in record["message"] and why in record["message"]


@pytest.mark.parametrize(("planner", "steer", "env"), [
    ("native_rrt_star", "reeds_shepp", "random_indoor"), ("native_rrt_star", "reeds_shepp", "random_polygons"),
    ("fp_sst", "kinematic_car", "random_indoor"), ("fp_sst", "kinematic_car", "random_polygons")])
def test_a_halton_run_records_its_sampler(compose_run: Composer, tmp_path: Path, planner: str, steer: str,
                                          env: str) -> None:
    cfg, choices = compose_run(f"planner={planner}", "planner.sampler=halton", f"steer={steer}", "robot=car",
                               f"env={env}", "time_limit=2", "seed=2")
    record = run(cfg, choices, tmp_path)
    assert record["status"] in ("solved", "approximate", "failed"), record["message"]
    assert record["components"]["planner"]["params"]["sampler"] == "halton"
    assert record["planner_parameters"]["sampler"] == "halton"
    assert record["planner_parameters"]["halton_offset"] == seed_offset(2)
    if record["status"] == "solved":
        assert record["metrics"]["raw"]["collision_free"] is True

