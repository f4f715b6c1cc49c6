"""The curvature objective: κ_norm is the total turning of the driving direction over cusp-free pieces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.objectives.curvature import MinCurvature
from benchmr.steering.reeds_shepp import ReedsSheppSteer


def arc(radius: float, angle: float, count: int = 400) -> np.ndarray:
    t = np.linspace(0.0, angle, count)
    return np.column_stack([radius * np.sin(t), radius * (1 - np.cos(t)), t])


@pytest.mark.parametrize(("radius", "angle"), [(1.0, math.pi / 2), (4.0, math.pi), (10.0, 0.3)])
def test_an_arc_turns_by_its_angle_whatever_its_radius(radius: float, angle: float) -> None:
    # the chords of 400 samples turn by the angle less one sampling step (399 chords, 398 turns)
    assert MinCurvature().path_cost(arc(radius, angle)) == pytest.approx(angle * 398 / 399, rel=1e-9)


def test_straight_lines_cost_nothing_and_a_cusp_adds_nothing() -> None:
    line = np.column_stack([np.linspace(0, 10, 50), np.zeros(50), np.zeros(50)])
    assert MinCurvature().path_cost(line) == 0.0
    back = np.column_stack([np.linspace(10, 0, 50), np.zeros(50), np.zeros(50)])  # reversing, heading kept
    assert MinCurvature().path_cost(np.concatenate([line, back[1:]])) == 0.0


def test_a_polyline_corner_counts_its_turning_angle() -> None:
    corner = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    assert MinCurvature().path_cost(corner) == pytest.approx(math.pi / 2)


def test_reeds_shepp_curve_turning_is_its_heading_change_without_cusps() -> None:
    steer = ReedsSheppSteer(4.0)
    a, b = np.array([0.0, 0.0, 0.0]), np.array([6.0, 5.0, math.pi / 2])
    curve = steer.curve(a, b, 0.01)
    yaw_turning = float(np.sum(np.abs(np.diff(np.unwrap(curve[:, 2])))))
    assert MinCurvature().path_cost(curve) == pytest.approx(yaw_turning, rel=1e-2)
