"""benchmr's compiled RRT# and SST, on their papers' properties: SST keeps at most one active node per witness and
RRT# keeps the vertices of its path consistent; both never make their best cost worse, give the same path for the
same seed, and return paths that re-check collision free. And the bucket grid's nearest neighbours are exact.
Runs stop at ``max_nodes`` (time limits far above need), so they do not depend on the machine's speed."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from benchmr.check import trivial_scenario
from benchmr.core.problem import Problem
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose
from benchmr.objectives.path_length import PathLength
from benchmr.planners.native_optimal import NativeRRTSharp, NativeSST
from benchmr.planners.native_rrt import NativeRRT, specialized_core
from benchmr.robots import point_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import CompiledSteer
from benchmr.steering.cc_dubins import CCDubinsSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.hc_reeds_shepp import HCReedsSheppSteer
from benchmr.steering.linear import LinearSteer
from benchmr.steering.posq import PosqSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def _walled(steer: CompiledSteer, seed: int = 0, time_limit: float = 60.0) -> Problem:
    """A 30 m square with a wall across most of its middle: the goal is behind it."""
    occupied = np.zeros((30, 30), dtype=bool)
    occupied[:20, 14:16] = True
    grid = GridEnvironment(occupied, cell_size=1.0, start=[5.0, 5.0, 0.0], goal=[25.0, 5.0, 0.0], name="walled")
    scenario = Scenario(grid, point_robot(), Pose(5.0, 5.0, 0.0), Pose(25.0, 5.0, 0.0), GoalTolerance(0.5, 0.3))
    return Problem(scenario, steer, scenario.collision_checker, PathLength(), time_limit, 0.1, seed)


def _check_path(result: object, problem: Problem) -> None:
    """Exact, from the start into the goal region, collision free re-checked densely, cost = its steer length."""
    waypoints = result.waypoints  # type: ignore[attr-defined]
    scenario = problem.scenario
    assert result.status == "exact"  # type: ignore[attr-defined]
    assert np.array_equal(waypoints[0], np.asarray(scenario.start, dtype=float))
    assert scenario.reaches_goal(waypoints[-1])
    dense = problem.steer.densify(waypoints, 0.05, problem.rotation_radius)
    assert np.all(scenario.collision_checker.are_free(dense))
    length = sum(problem.steer.distance(a, b) for a, b in itertools.pairwise(waypoints))
    assert result.cost == pytest.approx(length, rel=1e-9)  # type: ignore[attr-defined]


def _never_worse(result: object) -> None:
    costs = [c for _, c in result.progress]  # type: ignore[attr-defined]
    times = [t for t, _ in result.progress]  # type: ignore[attr-defined]
    assert costs and all(later < earlier for earlier, later in itertools.pairwise(costs))
    assert all(later >= earlier for earlier, later in itertools.pairwise(times))
    assert result.cost == pytest.approx(costs[-1])  # type: ignore[attr-defined]


@pytest.mark.parametrize("steer", [LinearSteer(), ReedsSheppSteer(4.0), CCReedsSheppSteer(kappa=0.25)],
                         ids=["linear", "reeds_shepp", "cc_reeds_shepp"])
def test_the_bucket_grid_finds_the_exact_nearest_within_a_limit(steer: CompiledSteer) -> None:
    """Against brute force, with nodes outside the grid's bounds (clamped into its border buckets)."""
    scenario = trivial_scenario()
    kernel = steer.kernel()
    core = specialized_core(kernel, scenario.collision_checker.kernel())
    metric = steer.nearest_metric
    radius = float(metric.turning_radius or 0.0) if metric.kind in ("dubins", "reeds_shepp") else 0.0
    bound = 0 if metric.exact or radius == 0.0 else 2
    rng = np.random.default_rng(1)
    poses = np.column_stack([rng.uniform(-3, 23, (600, 2)), rng.uniform(-math.pi, math.pi, 600)])
    bounds = np.array([0.0, 0.0, 20.0, 20.0])
    side = 16
    cell_next = np.empty(len(poses), dtype=np.int64)
    cell_head = core.index_rebuild(poses, np.arange(len(poses)), bounds, side, cell_next)
    counters = np.zeros(core.COUNTERS, dtype=np.int64)
    for trial in range(40):
        query = np.r_[rng.uniform(-2, 22, 2), rng.uniform(-math.pi, math.pi)]
        limit = math.inf if trial % 2 else 4.0
        found, dists = core.near_nodes(poses, query, 9, limit, kernel.params, radius, steer.heading_weight, bound,
                                       np.array([radius]), bounds, side, cell_head, cell_next, counters)
        brute = np.array([steer.distance(p, query) for p in poses])
        expected = np.sort(brute[brute < limit])[:9]
        assert np.allclose(dists, expected, rtol=1e-12) and len(found) == len(expected)
        assert np.allclose(brute[found], dists, rtol=1e-12)
    assert counters[core.STEER_CALLS] < 40 * len(poses) / 4  # the grid spared most steer calls


@pytest.mark.parametrize("steer", [DubinsSteer(4.0), ReedsSheppSteer(4.0), CCDubinsSteer(kappa=0.25),
                                   CCReedsSheppSteer(kappa=0.25), HCReedsSheppSteer(kappa=0.25)],
                         ids=["dubins", "reeds_shepp", "cc_dubins", "cc_reeds_shepp", "hc_reeds_shepp"])
def test_the_lower_bound_stays_below_the_steer_distance(steer: CompiledSteer) -> None:
    """The neighbour search's lower bound (straight line, turning, lateral offset) never exceeds the steer
    distance, and its lateral part is tighter than the straight line and the turn on many pairs."""
    from benchmr.planners import rrt_core

    metric = steer.nearest_metric
    radius = float(metric.turning_radius or 0.0)
    assert radius > 0.0
    rng = np.random.default_rng(4)
    tighter = 0
    for _ in range(600):
        a = np.r_[rng.uniform(0, 10, 2), rng.uniform(-math.pi, math.pi)]
        b = np.r_[a[:2] + rng.normal(0.0, rng.choice([0.5, 2.0, 6.0]), 2), rng.uniform(-math.pi, math.pi)]
        bound = rrt_core.lower_bound(a, b, radius, steer.heading_weight)
        assert bound <= steer.distance(a, b) + 1e-9
        turn = abs(rrt_core._wrap(b[2] - a[2]))
        tighter += bound > max(math.hypot(*(b[:2] - a[:2])), radius * turn) + steer.heading_weight * turn + 1e-9
    assert tighter > 600 // 4


def test_the_k_nearest_measure_few_steer_distances() -> None:
    """Reeds-Shepp, r = 4 m, 3,000 random poses in 20 m: a 30-nearest search computes fewer than 2.5 k steer
    distances (measured 50; with the bound of the straight line and the turn alone, 110 nodes lie below the k-th
    distance, and each of them is measured)."""
    steer = ReedsSheppSteer(4.0)
    kernel = steer.kernel()
    core = specialized_core(kernel, trivial_scenario().collision_checker.kernel())
    rng = np.random.default_rng(1)
    poses = np.column_stack([rng.uniform(0, 20, (3000, 2)), rng.uniform(-math.pi, math.pi, 3000)])
    bounds = np.array([0.0, 0.0, 20.0, 20.0])
    cell_next = np.empty(len(poses), dtype=np.int64)
    cell_head = core.index_rebuild(poses, np.arange(len(poses)), bounds, 16, cell_next)
    counters = np.zeros(core.COUNTERS, dtype=np.int64)
    for _ in range(40):
        query = np.r_[rng.uniform(2, 18, 2), rng.uniform(-math.pi, math.pi)]
        found, _ = core.near_nodes(poses, query, 30, math.inf, kernel.params, 4.0, 0.0, 0, np.array([4.0]), bounds,
                                   16, cell_head, cell_next, counters)
        assert len(found) == 30
    assert counters[core.STEER_CALLS] < 40 * 2.5 * 30


def test_sst_keeps_one_active_node_per_witness_and_never_worsens() -> None:
    steer = ReedsSheppSteer(4.0)
    problem = _walled(steer)
    planner = NativeSST(selection_radius=6.0, pruning_radius=3.0, max_nodes=3000)
    result = planner.solve(problem)
    _check_path(result, problem)
    _never_worse(result)
    poses, parent, cost, active, rep, witnesses = planner.last_tree
    count = result.nodes
    assert count == 3000 and "the tree is full" in result.message
    assert len(rep) == len(set(rep.tolist())) and np.all(rep >= 0)  # one node per witness, each has one
    assert set(np.nonzero(active == 1)[0].tolist()) == set(rep.tolist())  # the active nodes are the witnesses'
    assert np.count_nonzero(active != 1) > count // 4  # the witnesses replaced (and pruned) many nodes
    assert np.count_nonzero(active == 2) > 0
    for w, node in enumerate(rep):
        assert node == 0 or steer.distance(witnesses[w], poses[node]) <= 3.0 + 1e-9
    for node in range(1, count):
        assert cost[node] == pytest.approx(cost[parent[node]] + steer.distance(poses[parent[node]], poses[node]))
        assert active[parent[node]] != 2 or active[node] == 2  # a pruned node has only pruned children


def test_sst_with_ompls_defaults_prunes_on_an_open_map() -> None:
    """OMPL's SST defaults (selection 5 m, pruning 3 m; range 5 m, OMPL's; 0.2 and 0.1 m before, with which every
    node had a witness of its own) on an open 50 m map: at most one active node per witness, and many nodes
    replaced (inactive) or pruned."""
    grid = GridEnvironment(np.zeros((50, 50), dtype=bool), cell_size=1.0, start=[5.0, 5.0, 0.0],
                           goal=[45.0, 45.0, 0.0], name="open")
    scenario = Scenario(grid, point_robot(), Pose(5.0, 5.0, 0.0), Pose(45.0, 45.0, 0.0), GoalTolerance(0.5, 0.3))
    problem = Problem(scenario, ReedsSheppSteer(4.0), scenario.collision_checker, PathLength(), 60.0, 0.1, 0)
    planner = NativeSST(range=5.0, max_nodes=2000)  # OMPL's fixed range too
    assert (planner.selection_radius, planner.pruning_radius, planner.goal_bias) == (5.0, 3.0, 0.05)
    result = planner.solve(problem)
    active, rep, witnesses = planner.last_tree[3:]
    count = result.nodes
    assert count == 2000
    reps = rep[rep >= 0].tolist()
    assert len(reps) == len(set(reps))  # a node represents at most one witness
    assert set(np.nonzero(active == 1)[0].tolist()) == set(reps)  # every active node is a witness's one
    assert 0 < len(witnesses) < 0.9 * count  # measured 1,512 (with 0.2 / 0.1 m: 2,000)
    assert np.count_nonzero(active != 1) > count // 5 and np.count_nonzero(active == 2) > 0  # 488 and 322 (0, 0)


def test_rrt_sharp_keeps_its_path_consistent_and_never_worsens() -> None:
    steer = ReedsSheppSteer(4.0)
    problem = _walled(steer)
    planner = NativeRRTSharp(max_nodes=2000)
    result = planner.solve(problem)
    _check_path(result, problem)
    _never_worse(result)
    assert len(result.progress) >= 2
    poses, parent, g = planner.last_tree[:3]
    chain = [planner.last_best]
    while parent[chain[-1]] >= 0:
        chain.append(int(parent[chain[-1]]))
    assert chain[-1] == 0 and g[0] == 0.0 and np.array_equal(poses[chain[::-1]], result.waypoints)
    for child, up in itertools.pairwise(chain):
        assert g[child] == pytest.approx(g[up] + steer.distance(poses[up], poses[child]), rel=1e-12)
    assert g[chain[0]] == pytest.approx(result.cost, rel=1e-12)


@pytest.mark.parametrize("planner", [NativeRRTSharp(max_nodes=800), NativeSST(max_nodes=1500,
                                                                             selection_radius=2.0,
                                                                             pruning_radius=1.0)],
                         ids=["rrt_sharp", "sst"])
def test_the_same_seed_gives_the_same_path(planner: NativeRRT) -> None:
    first = planner.solve(_walled(CCReedsSheppSteer(kappa=0.25), seed=3))
    second = planner.solve(_walled(CCReedsSheppSteer(kappa=0.25), seed=3))
    assert first.status == "exact" and np.array_equal(first.waypoints, second.waypoints)
    assert first.nodes == second.nodes and first.progress[-1][1] == second.progress[-1][1]


def test_halton_sampling_and_bad_parameters() -> None:
    planner = NativeSST(sampler="halton", max_nodes=400, selection_radius=2.0, pruning_radius=1.0)
    result = planner.solve(_walled(LinearSteer(), seed=2))
    assert result.parameters["sampler"] == "halton" and len(planner.last_samples) > 0
    with pytest.raises(ValueError, match="pruning_radius"):
        NativeSST(pruning_radius=0.0)
    with pytest.raises(ValueError, match="rewire_factor"):
        NativeRRTSharp(rewire_factor=0.5)


@pytest.mark.slow
@pytest.mark.parametrize(("steer", "seed"), [(DubinsSteer(4.0), 1), (CCDubinsSteer(kappa=0.25), 2),
                                             (HCReedsSheppSteer(kappa=0.25), 1), (PosqSteer(), 1),
                                             (LinearSteer(), 1)],
                         ids=["dubins", "cc_dubins", "hc_reeds_shepp", "posq", "linear"])
@pytest.mark.parametrize("planner", [NativeRRTSharp(max_nodes=1500), NativeSST(max_nodes=3000)],
                         ids=["rrt_sharp", "sst"])
def test_every_steer_function_plans_collision_free_paths(steer: CompiledSteer, seed: int, planner: NativeRRT) -> None:
    """(CC-Dubins, forward only with a 0.3 rad heading tolerance, needs ~2,800 nodes of plain RRT on seed 1: seed 2
    keeps the case short.)"""
    problem = _walled(steer, seed=seed)
    result = planner.solve(problem)
    _check_path(result, problem)
    _never_worse(result)
