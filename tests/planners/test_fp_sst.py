"""fp_sst: SST with forward propagation, on the checker's trivial scenario."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from dynamics.problems import replayed_end, trivial_problem

from benchmr.dynamics.integrate import state_distance
from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer
from benchmr.planners.fp_sst import NODES, WITNESSES, FpSst
from benchmr.planners.propagation import grid_cell, grid_insert, grid_nearest, make_grid
from benchmr.steering.linear import LinearSteer

STEERS = [KinematicCarSteer(), KinematicSingleTrackSteer()]


@pytest.mark.parametrize("steer", STEERS, ids=lambda s: s.name)
def test_path_is_the_integrated_controls_and_is_collision_free(steer: KinematicCarSteer) -> None:
    problem = trivial_problem(steer, time_limit=1.0)
    result = FpSst().solve(problem)
    assert result.status in ("exact", "approximate")
    poses = result.path.poses
    assert np.allclose(poses[0], problem.scenario.start)
    assert np.allclose(replayed_end(steer, problem, result)[:3], poses[-1], atol=1e-9)
    controls = result.controls
    assert controls is not None and np.all(controls[:, -1] >= 0.2 - 1e-12) and np.all(controls[:, -1] <= 1.0 + 1e-12)
    assert np.all(controls[:, :-1] >= steer.model.control_low) and np.all(controls[:, :-1] <= steer.model.control_high)
    dense = result.path.densify(steer, 0.05, 0.0)
    assert problem.scenario.collision_checker.are_free(dense).all()
    if result.status == "exact":
        assert problem.scenario.reaches_goal(poses[-1])


def test_cost_never_rises_and_each_witness_keeps_at_most_one_active_node() -> None:
    steer = KinematicSingleTrackSteer()
    planner = FpSst(selection_radius=1.0, pruning_radius=0.5, max_iterations=40_000)  # large radii: prunes often
    result = planner.solve(trivial_problem(steer, time_limit=60.0, tolerance=0.5))
    costs = [cost for _, cost in result.progress]
    assert len(costs) >= 2 and all(b <= a for a, b in itertools.pairwise(costs))
    tree = planner.last_tree
    assert tree is not None
    nodes, witnesses = int(tree.counts[NODES]), int(tree.counts[WITNESSES])
    active = set(np.flatnonzero(tree.active[:nodes]).tolist())
    representatives = tree.witness_node[:witnesses]
    assert len(active) == int(np.count_nonzero(representatives >= 0))  # one active node per represented witness
    assert active == set(representatives[representatives >= 0].tolist())
    assert np.count_nonzero(tree.in_tree[:nodes]) < nodes  # dominated leaves were removed
    removed = np.flatnonzero(~tree.in_tree[:nodes])
    assert not np.any(tree.active[removed])


def test_same_seed_same_path() -> None:
    steer = KinematicCarSteer()
    paths = [FpSst(max_iterations=3000).solve(trivial_problem(steer, seed=seed)).path.poses for seed in (5, 5, 6)]
    assert np.array_equal(paths[0], paths[1])
    assert not np.array_equal(paths[0], paths[2])


def test_refuses_a_pose_to_pose_steer_function_in_one_line() -> None:
    with pytest.raises(ValueError, match="choose steer=kinematic_car") as error:
        FpSst().check_compatible(LinearSteer())
    assert "\n" not in str(error.value)
    with pytest.raises(ValueError, match="min_control_duration"):
        FpSst(min_control_duration=0)
    with pytest.raises(ValueError, match="exceeds"):
        FpSst(min_control_duration=5, max_control_duration=3)


def test_grid_nearest_is_exact() -> None:
    problem = trivial_problem(KinematicSingleTrackSteer())
    grid = make_grid(problem, cells=16)
    rng = np.random.default_rng(1)
    states = np.column_stack([rng.uniform(0, 20, (300, 2)), rng.uniform(-3, 3, 300), rng.uniform(-1.5, 1.5, (300, 2))])
    usable = rng.random(300) < 0.7
    head = np.full(int(grid[3] * grid[4]), -1, dtype=np.int64)
    following = np.full(300, -1, dtype=np.int64)
    for i, state in enumerate(states):
        grid_insert(head, following, i, grid_cell(state, grid))
    queries = np.column_stack([rng.uniform(-2, 22, (50, 2)), rng.uniform(-3, 3, 50), rng.uniform(-1.5, 1.5, (50, 2))])
    for query in queries:
        found, distance = grid_nearest(query, grid, head, following, states, usable)
        brute = [state_distance(s, query) if u else np.inf for s, u in zip(states, usable, strict=True)]
        assert found == int(np.argmin(brute)) and distance == pytest.approx(min(brute))


@pytest.mark.slow
def test_the_backend_compiles_every_shipped_collision_kernel_in_the_parent() -> None:
    from benchmr.planners import propagation

    propagation.PROPAGATION.prepare_parent()
    assert propagation._WARM and len(propagation._SPECIALIZED) >= 3  # grid point, grid footprint, polygon
