"""benchmr's compiled SPARS and SPARS2 on the papers' properties: coverage guards that see each other are at least
Δ apart (the visibility criterion), the roadmap's path between two of its nodes is within the stretch factor of the
optimum (a Dijkstra on a fine lattice) plus the discretisation bound 4Δ, the roadmap ends connected, the same seed
gives the same roadmap, and every path re-checks collision free.

The default run uses the core's own kernels (straight-line steering, a point on a grid: one compile); the car with
Reeds-Shepp and Dubins curves and a polygon world are ``slow``. Every run stops by ``max_failures`` (counts), its
time limit far above need."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from limits import UNREACHED_LIMIT_S
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from benchmr.core.problem import Problem
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.geometry import Pose
from benchmr.objectives.path_length import PathLength
from benchmr.planners import spars_core
from benchmr.planners.base import PlanResult
from benchmr.planners.spars import NativeSPARS, NativeSPARS2
from benchmr.robots import point_robot, polygon_robot
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import CompiledSteer
from benchmr.steering.dubins import DubinsSteer
from benchmr.steering.linear import HEADING_WEIGHT, LinearSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer

PLANNERS = {"spars": NativeSPARS, "spars2": NativeSPARS2}
#: the walled map: 40 × 40 m, 1 m cells, a wall x 19-21 m from y 0 to 28 m; start and goal either side of it
OCCUPIED = np.zeros((40, 40), dtype=bool)
OCCUPIED[:28, 19:21] = True


def _walled(steer: CompiledSteer, seed: int = 0, car: bool = False) -> Problem:
    robot = (polygon_robot("box", footprint=[[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]], turning_radius=4.0)
             if car else point_robot())
    grid = GridEnvironment(OCCUPIED, cell_size=1.0, start=[8.0, 6.0, 0.0], goal=[32.0, 6.0, 0.0], name="walled")
    scenario = Scenario(grid, robot, Pose(8.0, 6.0, 0.0), Pose(32.0, 6.0, 0.0), GoalTolerance(0.1, 0.1))
    return Problem(scenario, steer, scenario.collision_checker, PathLength(), UNREACHED_LIMIT_S, 0.1, seed)


def _recheck(result: PlanResult, problem: Problem) -> None:
    """An independent re-check, as a run's record judges a path (``collision_free``): starts at the start, ends in
    the goal region, free at the environment's dense check step, cost adds up."""
    waypoints = result.waypoints
    scenario = problem.scenario
    assert result.status == "exact", result.message
    assert np.array_equal(waypoints[0], np.asarray(scenario.start, dtype=float))
    assert scenario.reaches_goal(waypoints[-1])
    dense = problem.steer.densify(waypoints, scenario.environment.dense_check_step, problem.rotation_radius)
    assert np.all(scenario.collision_checker.are_free(dense))
    length = sum(problem.steer.distance(a, b) for a, b in itertools.pairwise(waypoints))
    assert result.cost == pytest.approx(length, rel=1e-9)


def _solved(name: str, problem: Problem, **options: float) -> tuple[NativeSPARS, PlanResult]:
    planner = PLANNERS[name](max_failures=int(options.pop("max_failures", 500)), **options)
    result = planner.solve(problem)
    assert planner.roadmap()["stopped_by"] == "max_failures consecutive failures", result.message
    return planner, result


def _lattice_distances(sources: np.ndarray, cell: float = 0.25) -> np.ndarray:
    """Shortest planar path lengths (m) from each of ``sources`` (x, y) to every free node of an 8-connected lattice
    of ``cell`` m over the walled map's free space, one row per source; an upper bound of the Euclidean shortest
    path between cell centres (the lattice's own path is a path)."""
    n = int(40 / cell)
    xs = (np.arange(n) + 0.5) * cell
    free = ~OCCUPIED[(xs[:, None] // 1).astype(int), (xs[None, :] // 1).astype(int)]  # [row = y, col = x]
    index = np.arange(n * n).reshape(n, n)
    rows, cols, weights = [], [], []
    for dy, dx in ((0, 1), (1, 0), (1, 1), (1, -1)):
        a = free[max(0, -dy): n - max(0, dy), max(0, -dx): n - max(0, dx)]
        b = free[max(0, dy): n - max(0, -dy) or None, max(0, dx): n - max(0, -dx) or None]
        both = a & b
        ia = index[max(0, -dy): n - max(0, dy), max(0, -dx): n - max(0, dx)][both]
        ib = index[max(0, dy): n - max(0, -dy) or None, max(0, dx): n - max(0, -dx) or None][both]
        rows += [ia, ib]
        cols += [ib, ia]
        weights += [np.full(ia.shape, cell * math.hypot(dx, dy))] * 2
    graph = coo_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n * n, n * n))
    nodes = [index[min(int(y / cell), n - 1), min(int(x / cell), n - 1)] for x, y in sources]
    return np.asarray(dijkstra(graph.tocsr(), indices=nodes)[:, nodes])


def _coverage_pairs_ok(planner: NativeSPARS, problem: Problem, delta: float) -> tuple[int, int]:
    """(coverage guards, pairs of them within Δ); fails when two coverage guards within Δ see each other."""
    poses, kinds = planner.last_roadmap[0], planner.last_roadmap[1]
    guards = np.flatnonzero(kinds == spars_core.COVERAGE_GUARD)
    close = 0
    for a, b in itertools.combinations(guards, 2):
        if problem.steer.distance(poses[a], poses[b]) < delta:
            close += 1
            assert not (problem.motion_free(poses[a], poses[b]) and problem.motion_free(poses[b], poses[a])), \
                f"coverage guards {a} and {b} see each other within Δ = {delta:.3f} m"
    return len(guards), close


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_coverage_guards_that_see_each_other_are_at_least_delta_apart(name: str) -> None:
    problem = _walled(LinearSteer())
    planner, result = _solved(name, problem, sparse_delta_fraction=0.1)
    guards, close = _coverage_pairs_ok(planner, problem, planner.deltas(problem)[0])
    assert guards >= 10 and result.status == "exact"
    # the visibility criterion is about sight, not distance: some guards are within Δ, behind the wall
    assert close >= 1


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_roadmap_paths_are_within_the_stretch_of_the_optimum_plus_four_delta(name: str) -> None:
    """For every two sparse nodes, the roadmap's shortest path ≤ t · c* + 4Δ (the papers' bound), with c* bounded
    from above by the lattice's planar shortest path plus the heading weight times the heading change (a path can
    keep its heading to its last edge). The roadmap ends in one component (the free space is connected)."""
    problem = _walled(LinearSteer())
    stretch = 1.5
    planner, _ = _solved(name, problem, stretch_factor=stretch, sparse_delta_fraction=0.1, max_failures=1000)
    poses = planner.last_roadmap[0]
    delta = planner.deltas(problem)[0]
    planar = _lattice_distances(poses[:, :2])
    worst = 0.0
    for a, b in itertools.combinations(range(poses.shape[0]), 2):
        _, cost = planner.roadmap_path(a, b)
        assert cost is not None, f"sparse nodes {a} and {b} are not connected"
        turn = abs((poses[b, 2] - poses[a, 2] + math.pi) % (2 * math.pi) - math.pi)
        optimum_bound = planar[a, b] + HEADING_WEIGHT * turn
        assert cost <= stretch * optimum_bound + 4 * delta, (a, b, cost, optimum_bound)
        worst = max(worst, (cost - 4 * delta) / optimum_bound)
    assert worst > 0.5  # the pairs include long paths: the bound was tested where it binds


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_the_same_seed_gives_the_same_roadmap(name: str) -> None:
    first, a = _solved(name, _walled(LinearSteer(), seed=5))
    second, b = _solved(name, _walled(LinearSteer(), seed=5))
    third, _ = _solved(name, _walled(LinearSteer(), seed=6))
    assert np.array_equal(first.last_roadmap[0], second.last_roadmap[0])
    assert np.array_equal(a.waypoints, b.waypoints)
    timeless = [{k: v for k, v in r.parameters["roadmap"].items() if k != "connected_after_s"} for r in (a, b)]
    assert timeless[0] == timeless[1]
    assert not np.array_equal(first.last_roadmap[0], third.last_roadmap[0])


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_every_path_rechecks_free_and_the_record_keeps_the_roadmap(name: str) -> None:
    problem = _walled(LinearSteer(), seed=2)
    planner, result = _solved(name, problem)
    _recheck(result, problem)
    assert all(problem.motion_free(a, b) for a, b in itertools.pairwise(result.waypoints))
    roadmap = result.parameters["roadmap"]
    poses, _, head, to = planner.last_roadmap[:4]
    assert roadmap["sparse_nodes"] == poses.shape[0] and roadmap["sparse_edges"] * 2 == to.shape[0]
    assert sum(roadmap["guards"].values()) + 2 == poses.shape[0]  # start and goal are the other two
    assert (roadmap["dense_nodes"] > roadmap["sparse_nodes"]) == (name == "spars")
    assert result.nodes == roadmap["sparse_nodes"] + roadmap["dense_nodes"]
    # every sparse edge is a free motion both ways
    for u in range(poses.shape[0]):
        e = int(head[u])
        while e >= 0:
            v = int(to[e])
            assert problem.motion_free(poses[u], poses[v]) and problem.motion_free(poses[v], poses[u])
            e = int(planner.last_roadmap[5][e])


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_the_quality_criterion_adds_only_free_edges(name: str) -> None:
    """The quality (spanner) criterion fires (SPARS: with δ = 0.02 of the extent, its dense graph's interfaces
    are wide enough; at OMPL's 0.001 they rarely are), and every sparse edge it leaves is a free motion both ways;
    stopped by an iteration count."""
    problem = _walled(LinearSteer(), seed=4)
    planner = PLANNERS[name](stretch_factor=1.5, sparse_delta_fraction=0.1, dense_delta_fraction=0.02,
                             max_iterations=2500)
    result = planner.solve(problem)
    _recheck(result, problem)
    assert planner.roadmap()["additions"]["quality"] > 0
    poses, _, head, to, _, nxt = planner.last_roadmap[:6]
    for u in range(poses.shape[0]):
        e = int(head[u])
        while e >= 0:
            v = int(to[e])
            assert problem.motion_free(poses[u], poses[v]) and problem.motion_free(poses[v], poses[u]), (u, v)
            e = int(nxt[e])


def test_stop_at_first_solution_stops_when_start_and_goal_connect() -> None:
    problem = _walled(LinearSteer(), seed=1)
    problem.objective.stop_at_first_solution = True
    planner = NativeSPARS2()
    result = planner.solve(problem)
    assert result.status == "exact" and planner.roadmap()["stopped_by"].startswith("start and goal connected")
    assert planner.roadmap()["iterations"] == planner.roadmap()["connected_at_iteration"]


def test_halton_sampling_is_deterministic_and_reported() -> None:
    results = [NativeSPARS2(sampler="halton", max_failures=300).solve(_walled(LinearSteer(), seed=3))
               for _ in range(2)]
    assert results[0].parameters["sampler"] == "halton" and "halton_offset" in results[0].parameters
    assert np.array_equal(results[0].waypoints, results[1].waypoints)


def test_bad_parameters_name_the_key() -> None:
    with pytest.raises(ValueError, match="stretch_factor must be > 1"):
        NativeSPARS(stretch_factor=1.0)
    with pytest.raises(ValueError, match="sparse_delta_fraction"):
        NativeSPARS2(sparse_delta_fraction=0.0)
    with pytest.raises(ValueError, match="max_failures"):
        NativeSPARS(max_failures=0)
    with pytest.raises(ValueError, match="dense_delta_fraction"):
        NativeSPARS(dense_delta_fraction=2.0)
    assert NativeSPARS().max_failures == 1000 and NativeSPARS2().max_failures == 5000  # OMPL's defaults


def _polygons(steer: CompiledSteer, seed: int) -> Problem:
    world = PolygonEnvironment([[[18.0, 0.0], [22.0, 0.0], [22.0, 14.0], [18.0, 14.0]]], bounds=[0, 0, 40, 20],
                               start=[6.0, 5.0, 0.0], goal=[34.0, 5.0, 0.0])
    robot = polygon_robot("box", footprint=[[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]], turning_radius=3.0)
    scenario = Scenario(world, robot, Pose(6.0, 5.0, 0.0), Pose(34.0, 5.0, 0.0), GoalTolerance(0.1, 0.1))
    return Problem(scenario, steer, scenario.collision_checker, PathLength(), UNREACHED_LIMIT_S, 0.1, seed)


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_one_way_steer_functions_are_refused_with_the_reason(name: str) -> None:
    with pytest.raises(ValueError, match=r"undirected roadmap.*'dubins'.*steer=reeds_shepp"):
        PLANNERS[name]().check_compatible(DubinsSteer(4.0))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_the_car_plans_free_paths_on_grids_and_polygons(name: str) -> None:
    """Reeds-Shepp curves with the box robot, on the walled grid and on a polygon world; the coverage guards keep
    the visibility criterion."""
    steer = ReedsSheppSteer(4.0)
    for problem in (_walled(steer, seed=0, car=True), _polygons(steer, seed=0)):
        planner = PLANNERS[name](max_iterations=1500)  # with the car, coverage saturates slowly: stop by count
        result = planner.solve(problem)
        _recheck(result, problem)
        assert all(problem.motion_free(a, b) for a, b in itertools.pairwise(result.waypoints))
        _coverage_pairs_ok(planner, problem, planner.deltas(problem)[0])
