"""fp_pdst: PDST with forward propagation, on the checker's trivial scenario."""

from __future__ import annotations

import numpy as np
import pytest
from dynamics.problems import replayed_end, trivial_problem

from benchmr.dynamics.steer import KinematicCarSteer, KinematicSingleTrackSteer, PropagationSteer
from benchmr.planners.fp_pdst import FpPdst
from benchmr.planners.propagation import NODES, WITNESSES
from benchmr.steering.linear import LinearSteer


@pytest.mark.parametrize("steer", [KinematicCarSteer(), KinematicSingleTrackSteer()], ids=lambda s: s.name)
def test_reaches_a_wide_goal_along_its_integrated_controls_collision_free(steer: PropagationSteer) -> None:
    problem = trivial_problem(steer, time_limit=20.0, tolerance=0.5)
    planner = FpPdst(max_iterations=30_000)
    result = planner.solve(problem)
    assert result.status == "exact", result.message
    poses = result.path.poses
    assert np.allclose(poses[0], problem.scenario.start) and problem.scenario.reaches_goal(poses[-1])
    assert np.allclose(replayed_end(steer, problem, result)[:3], poses[-1], atol=1e-9)
    assert result.controls is not None
    assert np.all(result.controls[:, :-1] >= steer.model.control_low)
    assert np.all(result.controls[:, :-1] <= steer.model.control_high)
    assert problem.scenario.collision_checker.are_free(result.path.densify(steer, 0.05, 0.0)).all()
    tree = planner.last_tree
    assert tree is not None
    samples, cells = int(tree.counts[NODES]), int(tree.counts[WITNESSES])
    leaves = np.flatnonzero(tree.children[:cells] < 0)
    # the leaves partition the bounds: their areas add up to the environment's area
    boxes = tree.cells[leaves]
    assert np.sum((boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])) == pytest.approx(20.0 * 20.0)
    ends = tree.ends[:samples]
    owner = tree.cells[tree.cell_of[:samples]]
    assert np.all((owner[:, 0] <= ends[:, 0]) & (ends[:, 0] <= owner[:, 2]))
    assert np.all((owner[:, 1] <= ends[:, 1]) & (ends[:, 1] <= owner[:, 3]))


def test_same_seed_same_path() -> None:
    steer = KinematicSingleTrackSteer()
    paths = [FpPdst(max_iterations=2000).solve(trivial_problem(steer, time_limit=20.0, seed=s)).path.poses
             for s in (3, 3, 4)]
    assert np.array_equal(paths[0], paths[1]) and not np.array_equal(paths[0], paths[2])


def test_refuses_pose_to_pose_steering_and_bad_parameters_in_one_line() -> None:
    with pytest.raises(ValueError, match="steer=kinematic_car"):
        FpPdst().check_compatible(LinearSteer())
    with pytest.raises(ValueError, match="goal_bias"):
        FpPdst(goal_bias=1.5)
