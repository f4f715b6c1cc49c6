"""POSQ: reaches its goal on random pose pairs within its end condition and its step bound; the distance is the
whole roll-out's length; the ends are exact."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.steering.posq import PosqSteer


def test_posq_reaches_random_goals_within_rho_end_without_hitting_its_bound() -> None:
    steer = PosqSteer()
    rng = np.random.default_rng(0)
    for _ in range(300):
        a = np.r_[rng.uniform(0, 50, 2), rng.uniform(-math.pi, math.pi)]
        b = np.r_[rng.uniform(0, 50, 2), rng.uniform(-math.pi, math.pi)]
        states, length, reached = steer.rollout(a, b)
        assert reached and len(states) < steer.max_steps
        assert math.hypot(*(states[-1, :2] - b[:2])) < 0.005
        # the distance is the length of the whole roll-out (Bench-MR counted only its last step)
        travelled = np.sum(np.hypot(*np.diff(states[:, :2], axis=0).T))
        assert length == pytest.approx(travelled, rel=1e-9)
        assert steer.distance(a, b) == pytest.approx(length + math.hypot(*(states[-1, :2] - b[:2])), rel=1e-12)
        assert steer.distance(a, b) >= math.hypot(*(b[:2] - a[:2])) - 1e-9
        curve = steer.curve(a, b, 0.2, 1.0)
        assert np.array_equal(curve[0], a) and np.array_equal(curve[-1], b)


def test_posq_drives_backwards_to_a_goal_behind() -> None:
    steer = PosqSteer()
    samples = steer.kernel().sample(np.array([0.0, 0.0, 0.0]), np.array([-3.0, 0.0, 0.0]), 0.1, 0.0,
                                    steer.kernel().params)
    assert np.all(samples[:, 3] == -1.0)
    assert steer.distance(np.zeros(3), np.array([-3.0, 0.0, 0.0])) == pytest.approx(3.0, abs=1e-3)


def test_the_step_bound_ends_a_roll_out_without_a_curve() -> None:
    steer = PosqSteer(max_steps=5)
    a, b = np.zeros(3), np.array([40.0, 0.0, 0.0])
    _states, _length, reached = steer.rollout(a, b)
    assert not reached and math.isinf(steer.distance(a, b))


def test_identical_poses_have_distance_zero() -> None:
    steer = PosqSteer()
    a = np.array([1.0, 2.0, 0.3])
    assert steer.distance(a, a) == 0.0


def test_unstable_gains_are_refused() -> None:
    with pytest.raises(ValueError, match="stability"):
        PosqSteer(k_alpha=0.5)
    with pytest.raises(ValueError, match="dt"):
        PosqSteer(dt=0.0)


def test_the_fast_wrap_is_the_modulo_to_the_bit() -> None:
    """The roll-out's wrap skips the modulo within 3 pi of 0; its values are the modulo's exactly."""
    from benchmr.steering.posq import _wrap

    rng = np.random.default_rng(1)
    edges = [k * math.pi + d for k in range(-5, 6) for d in (0.0, 1e-15, -1e-15)]
    edges += [math.nextafter(k * math.pi, s) for k in range(-5, 6) for s in (-math.inf, math.inf)] + [-0.0]
    for angle in [*rng.uniform(-5 * math.pi, 5 * math.pi, 20000), *edges]:
        expected = (angle + math.pi) % (2.0 * math.pi) - math.pi
        assert _wrap(angle) == expected and math.copysign(1, _wrap(angle)) == math.copysign(1, expected), angle


def test_the_distance_is_the_stored_roll_outs_length() -> None:
    """The distance's roll-out (no states kept) and the stored one agree: its length plus the closing segment."""
    steer = PosqSteer()
    rng = np.random.default_rng(2)
    for _ in range(200):
        a = np.r_[rng.uniform(0, 20, 2), rng.uniform(-math.pi, math.pi)]
        b = np.r_[rng.uniform(0, 20, 2), rng.uniform(-math.pi, math.pi)]
        states, length, reached = steer.rollout(a, b)
        assert reached
        assert steer.distance(a, b) == length + math.hypot(*(b[:2] - states[-1, :2]))
