"""Path kinds: waypoints joined by a steer function, and dense trajectories evaluated as they are."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import Composer
from omegaconf import open_dict

from benchmr.core.path import EVALUATION_STATES, Trajectory, WaypointPath
from benchmr.records import read_record
from benchmr.run import run
from benchmr.steering.base import max_step
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def test_a_waypoint_path_is_densified_and_resampled_by_its_steer_function() -> None:
    steer = ReedsSheppSteer(2.0)
    path = WaypointPath(np.array([[0.0, 0.0, 0.0], [5.0, 3.0, 1.0], [2.0, 8.0, 3.0]]))
    dense = path.densify(steer, 0.1, 1.5)
    assert max_step(dense, 1.5) <= 0.1 + 1e-12
    np.testing.assert_array_equal(dense[0], path.waypoints[0])
    np.testing.assert_array_equal(dense[-1], path.waypoints[-1])
    assert len(path.evaluation_states(steer)) == EVALUATION_STATES


def test_a_trajectory_is_evaluated_as_it_is_and_densified_by_straight_steps() -> None:
    poses = np.column_stack([np.linspace(0, 10, 11), np.zeros(11), np.linspace(0, 1, 11)])
    trajectory = Trajectory(poses, np.ones(11))
    np.testing.assert_array_equal(trajectory.evaluation_states(ReedsSheppSteer(1.0)), poses)  # never re-steered
    dense = trajectory.densify(ReedsSheppSteer(1.0), 0.05, 2.0)
    assert max_step(dense, 2.0) <= 0.05 + 1e-12
    assert {tuple(p) for p in poses} <= {tuple(p) for p in dense}  # every pose of it is re-checked


def test_trajectory_directions_are_checked() -> None:
    poses = np.zeros((3, 3))
    assert Trajectory(poses).directions.tolist() == [1.0, 1.0, 1.0]  # type: ignore[union-attr]
    with pytest.raises(ValueError, match="directions must be 3 values of \\+1 or -1"):
        Trajectory(poses, np.array([1.0, 0.0, 1.0]))


def test_a_run_records_and_evaluates_a_trajectory(compose_run: Composer, tmp_path: Path) -> None:
    cfg, choices = compose_run("env=random_outdoor", "env.obstacle_ratio=0.0", "robot=point", "planner=rrt")
    with open_dict(cfg):
        cfg.planner = {"_target_": "fakes.ArcPlanner"}
    record = run(cfg, {**choices, "planner": "arc"}, tmp_path)
    assert read_record(tmp_path / "record.json") == record
    path = record["paths"]["raw"]
    assert path["kind"] == "trajectory" and path["waypoints"] == []
    assert len(path["trajectory"]) == 200 and path["directions"] == [-1.0] * 200
    raw = record["metrics"]["raw"]
    assert raw["found"] and raw["cusps"] == 0  # backwards all the way: no change of direction
    assert raw["path_length"] == pytest.approx(5.0 * math.pi / 2, rel=1e-4)  # the arc itself, not re-steered
    assert raw["collision_free"] is not None


def test_evaluation_states_are_computed_once_per_steer_function_and_stay_out_of_pickles() -> None:
    """A planner's final cost and the record's metrics read the same resampled states: computed once."""
    import pickle

    steer, other = ReedsSheppSteer(2.0), ReedsSheppSteer(3.0)
    path = WaypointPath(np.array([[0.0, 0.0, 0.0], [5.0, 3.0, 1.0], [2.0, 8.0, 3.0]]))
    states = path.evaluation_states(steer)
    assert path.evaluation_states(steer) is states and not states.flags.writeable
    np.testing.assert_array_equal(states, steer.resample(path.waypoints, EVALUATION_STATES))
    assert not np.array_equal(path.evaluation_states(other), states)  # another turning radius, other curves
    copied = pickle.loads(pickle.dumps(path))
    assert copied._evaluated == [] and np.array_equal(copied.waypoints, path.waypoints)
