"""CForest (Otte & Correll 2013), native, on its paper's properties: the best cost never rises; a solution one tree
found reaches the others; with one thread it is one pruned RRT* (without focus exactly ``native_rrt_star`` on the
same seed), and the same seed gives the same result; pruning removes only nodes outside the informed set of the
best cost; every path re-checks collision free, on a grid and in a polygon world, with a clothoid steer function;
its threads plan in parallel (the GIL released) and none is left behind. Runs stop at ``max_nodes`` (time limits
far above need), so no verdict depends on the machine's speed."""

from __future__ import annotations

import itertools
import math
import os
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import Composer
from limits import UNREACHED_LIMIT_S

from benchmr.check import trivial_scenario
from benchmr.core.problem import Problem
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.geometry import Pose
from benchmr.objectives.path_length import PathLength
from benchmr.planners.cforest import CForest
from benchmr.planners.native_rrt import NativeRRTStar
from benchmr.planners.rrt_core import BEST, NODES, PROGRESS, PRUNED, SHARED_IN
from benchmr.records import read_record
from benchmr.robots import point_robot
from benchmr.run import run
from benchmr.scenario import GoalTolerance, Scenario
from benchmr.steering.base import CompiledSteer
from benchmr.steering.cc_reeds_shepp import CCReedsSheppSteer
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def _problem(seed: int = 3, steer: CompiledSteer | None = None, scenario: Scenario | None = None) -> Problem:
    scenario = scenario or trivial_scenario()
    return Problem(scenario, steer or ReedsSheppSteer(4.0), scenario.collision_checker, PathLength(),
                   UNREACHED_LIMIT_S, 0.1, seed)


def _check_path(result: Any, problem: Problem) -> None:
    """Exact, from the start into the goal region, collision free re-checked densely, cost = its steer length."""
    waypoints = result.waypoints
    scenario = problem.scenario
    assert result.status == "exact"
    assert np.array_equal(waypoints[0], np.asarray(scenario.start, dtype=float))
    assert scenario.reaches_goal(waypoints[-1])
    dense = problem.steer.densify(waypoints, 0.05, problem.rotation_radius)
    assert np.all(scenario.collision_checker.are_free(dense))
    length = sum(problem.steer.distance(a, b) for a, b in itertools.pairwise(waypoints))
    assert result.cost == pytest.approx(length, rel=1e-9)


def _never_rises(result: Any, planner: CForest) -> None:
    """The merged progress and every tree's own: strictly falling costs in time order, ending at the result."""
    costs = [c for _, c in result.progress]
    times = [t for t, _ in result.progress]
    assert costs and all(later < earlier for earlier, later in itertools.pairwise(costs))
    assert all(later >= earlier for earlier, later in itertools.pairwise(times))
    assert result.cost == pytest.approx(costs[-1])
    for _, _, _, progress, counters in planner.last_trees:
        own = progress[: int(counters[PROGRESS])]
        assert all(later < earlier for earlier, later in itertools.pairwise(own[:, 1]))
        assert all(c >= result.cost - 1e-9 for c in own[:, 1])


def test_one_thread_without_focus_is_native_rrt_star_on_the_same_seed() -> None:
    expected = NativeRRTStar(max_nodes=600).solve(_problem())
    planner = CForest(num_threads=1, focus_search=False, max_nodes=600)
    result = planner.solve(_problem())
    assert np.array_equal(result.waypoints, expected.waypoints)
    assert result.cost == expected.cost and result.nodes == expected.nodes
    assert [c for _, c in result.progress] == [c for _, c in expected.progress]
    assert result.threads == 1 and result.parameters["num_threads"] == 1


def test_one_thread_is_a_pruned_rrt_star_and_the_same_seed_repeats() -> None:
    planner = CForest(num_threads=1, max_nodes=800)
    problem = _problem()
    first = planner.solve(problem)
    poses, parent, _, _, counters = planner.last_trees[0]
    _check_path(first, problem)
    _never_rises(first, planner)
    # pruning happened and removed only nodes outside the informed set of the final best cost (each was pruned at a
    # cost at least the final one): start → node → goal region is at least that cost
    assert counters[PRUNED] > 0
    scenario = problem.scenario
    start, goal = np.asarray(scenario.start, float), np.asarray(scenario.goal, float)
    radius = 4.0
    for node in np.nonzero(parent[: counters[NODES]] == -2)[0]:
        turn = abs((poses[node, 2] - start[2] + math.pi) % (2 * math.pi) - math.pi)
        dx, dy = poses[node, :2] - start[:2]
        # the farther end's offset from the other's heading line: a curve of curvature <= 1/radius needs at least
        # radius·acos(1 - offset/radius) to reach it (offset + (π/2 - 1)·radius beyond one radius)
        offset = max(abs(dy * math.cos(start[2]) - dx * math.sin(start[2])),
                     abs(dy * math.cos(poses[node, 2]) - dx * math.sin(poses[node, 2])))
        lateral = radius * math.acos(1 - offset / radius) if offset <= radius else offset + (math.pi / 2 - 1) * radius
        come = max(math.hypot(dx, dy), radius * turn, lateral)
        go = max(0.0, math.hypot(*(goal[:2] - poses[node, :2])) - scenario.goal_tolerance.position)
        assert come + go >= first.cost - 1e-9
    # the live nodes form one tree from the root, the best path's nodes among them
    live = parent[: counters[NODES]]
    assert all(live[p] != -2 for p in live if p >= 0)
    assert first.nodes == counters[NODES] - counters[PRUNED]
    node = int(counters[BEST])
    while node > 0:
        assert live[node] >= 0
        node = int(live[node])
    second = CForest(num_threads=1, max_nodes=800).solve(_problem())
    assert np.array_equal(first.waypoints, second.waypoints)
    assert [c for _, c in first.progress] == [c for _, c in second.progress]
    other = CForest(num_threads=1, max_nodes=800).solve(_problem(seed=4))
    assert not np.array_equal(first.waypoints, other.waypoints)


class _Captured(CForest):
    """A CForest that keeps the arguments of its compiled trees (to grow one by hand)."""

    def _grow(self, core: Any, head: tuple, nearest: tuple, clock: tuple) -> tuple:
        self.captured = (core, head, nearest, clock)
        return super()._grow(core, head, nearest, clock)


def test_a_solution_one_tree_found_reaches_the_other() -> None:
    """Tree 0's path written on the board; tree 1, given room for just that many nodes and no goal bias, samples
    those states first and ends with a solution at most as costly."""
    planner = _Captured(num_threads=1, focus_search=False, max_nodes=400, range=100.0)
    shared = planner.solve(_problem())
    core, head, nearest, clock = planner.captured
    poses, parent, _, _, counters = planner.last_trees[0]
    chain = [int(counters[BEST])]
    while parent[chain[-1]] > 0:
        chain.append(int(parent[chain[-1]]))
    path = poses[chain[::-1]]
    board = core.board(2, 64)
    board[0][0], board[1][0, : len(path)], board[2][0], board[3][0] = shared.cost, path, len(path), 2
    head = (*head[:-1], 0.0)  # no goal bias: every sample is a shared state or a uniform one
    own = (np.zeros((100, 2)), np.zeros_like(clock[8]), np.zeros((0, 3)))
    tree = core.grow_shared(*head, True, 1.1, *nearest, clock[0], False, -math.inf, 99, False, 0, len(path) + 1,
                            *own, 1, *board, False, 0.05, 0)
    assert own[1][SHARED_IN] == len(path)
    best = int(own[1][BEST])
    assert best >= 0 and tree[2][best] <= shared.cost * (1 + 1e-9)
    assert board[3][1] == 0 or tree[2][best] < shared.cost  # it wrote on the board only a better path


def test_two_threads_plan_in_parallel_share_and_join() -> None:
    """The GIL is released while the trees grow (a Python thread keeps running), both trees grow, their best costs
    never rise, and no thread is left when solve returns."""
    before = set(threading.enumerate())
    stamps: list[float] = []
    done = threading.Event()

    def stamp() -> None:
        while not done.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.001)

    planner = CForest(num_threads=2, max_nodes=2500)
    problem = _problem(seed=5)
    planner.solve(problem)  # compile (or load) before the clock
    stamper = threading.Thread(target=stamp)
    stamper.start()
    began = time.perf_counter()
    result = planner.solve(problem)
    ended = time.perf_counter()
    done.set()
    stamper.join()
    _check_path(result, problem)
    _never_rises(result, planner)
    assert result.threads == 2 and len(planner.last_trees) == 2
    assert all(t[4][NODES] == 2500 for t in planner.last_trees)  # each tree grew to its capacity
    inside = [began, *(s for s in stamps if began <= s <= ended), ended]
    assert max(b - a for a, b in itertools.pairwise(inside)) < 0.75 * (ended - began)
    assert set(threading.enumerate()) == before


def test_polygon_world_with_a_clothoid_steer_function() -> None:
    world = PolygonEnvironment([[[9, 0], [11, 0], [11, 14], [9, 14]]], bounds=[0, 0, 20, 20], resolution=0.25)
    scenario = Scenario(world, point_robot(), Pose(4.0, 4.0, 0.0), Pose(16.0, 4.0, 0.0), GoalTolerance(0.5, 0.3))
    problem = _problem(seed=1, steer=CCReedsSheppSteer(kappa=0.25), scenario=scenario)
    planner = CForest(num_threads=2, max_nodes=1500)
    result = planner.solve(problem)
    _check_path(result, problem)
    _never_rises(result, planner)


def test_bad_parameters_are_named() -> None:
    for key, value in (("num_threads", -1), ("num_threads", 1.5), ("focus_search", "yes"), ("prune_threshold", 2),
                       ("shared_states", 0)):
        with pytest.raises(ValueError, match=f"planner cforest: {key}"):
            CForest(**{key: value})
    assert CForest().num_threads >= 1


class _Failing(CForest):
    """A CForest whose second tree fails (as a tree that reaches the memory limit does)."""

    def _grow(self, core: Any, head: tuple, nearest: tuple, clock: tuple) -> tuple:
        class Core:
            board = core.board

            @staticmethod
            def grow_shared(*arguments: Any) -> tuple:
                if threading.current_thread().name == "cforest-tree-1":
                    raise MemoryError("tree 1")
                return core.grow_shared(*arguments)  # type: ignore[no-any-return]

        return super()._grow(Core, head, nearest, clock)


def test_a_failing_tree_fails_the_solve_and_leaves_no_thread() -> None:
    before = set(threading.enumerate())
    with pytest.raises(MemoryError, match="tree 1"):
        _Failing(num_threads=3, max_nodes=300).solve(_problem())
    assert set(threading.enumerate()) == before


def test_the_record_keeps_threads_cpu_time_and_shared_cores(compose_run: Composer, tmp_path: Path,
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    """In a sweep with twice as many workers as cores, a two-thread run says that its cores were shared."""
    monkeypatch.delenv("SLURM_JOB_ID", raising=False)
    monkeypatch.setenv("BENCHMR_SWEEP_WORKERS", str(2 * len(os.sched_getaffinity(0))))
    cfg, choices = compose_run("env=random_outdoor", "env.width=30", "env.height=30", "env.obstacle_ratio=0.05",
                               "robot=point", "planner=cforest", "planner.num_threads=2", "steer=reeds_shepp",
                               "time_limit=0.5", "seed=2")
    record = run(cfg, choices, tmp_path)
    assert read_record(tmp_path / "record.json") == record
    assert record["status"] == "solved", record["message"]
    resources = record["provenance"]["resources"]
    assert resources["threads"] == 2 and record["planner_parameters"]["num_threads"] == 2
    assert resources["cores_shared"] is True and resources["cores_per_worker"] == 0.5
    assert resources["cpu_time"] > 0 and resources["wall_time"] >= record["metrics"]["raw"]["planning_time"]
