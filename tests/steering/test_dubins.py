"""benchmr's compiled Dubins steering against OMPL's ``DubinsStateSpace(r, False)``, and its sampling.

OMPL is the reference only (see ``steering/ompl_reference.py``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from steering.ompl_reference import FRACTIONS, TOLERANCE, angle_error, edge_pairs, ompl_reference, random_pairs

from benchmr.steering import dubins
from benchmr.steering.base import NearestMetric, max_step
from benchmr.steering.dubins import (
    WORDS,
    DubinsSteer,
    dubins_distance,
    dubins_interpolate,
    dubins_sample,
    dubins_word,
)


def assert_equal_to_ompl(radius: float, pairs: np.ndarray) -> None:
    expected_distance, expected_poses = ompl_reference("dubins", radius, pairs, FRACTIONS)
    params = np.array([radius])
    for i, (a, b) in enumerate(pairs):
        distance = dubins_distance(a, b, params)
        poses = dubins_interpolate(a, b, FRACTIONS, params)
        where = f"pair {i}: {a.tolist()} -> {b.tolist()}, word {WORDS[dubins_word(a, b, radius)[0]]}"
        assert abs(distance - expected_distance[i]) <= TOLERANCE, where
        assert np.max(np.abs(poses[:, :2] - expected_poses[i, :, :2])) <= TOLERANCE, where
        assert np.max(angle_error(poses[:, 2], expected_poses[i, :, 2])) <= TOLERANCE, where
        assert np.all((-np.pi <= poses[1:-1, 2]) & (poses[1:-1, 2] < np.pi)), where
        assert np.array_equal(poses[0], a) and np.array_equal(poses[-1], b), where


def test_flags_and_metric() -> None:
    steer = DubinsSteer(2.5)
    assert (steer.name, steer.reverses, steer.symmetric) == ("dubins", False, False)
    assert steer.nearest_metric == NearestMetric("dubins", 2.5, exact=True)
    assert steer.kernel().params.tolist() == [2.5]


@pytest.mark.parametrize("radius", [0.0, -1.0, math.nan, math.inf])
def test_turning_radius_must_be_positive(radius: float) -> None:
    with pytest.raises(ValueError, match="steer dubins: turning_radius must be a finite number > 0"):
        DubinsSteer(radius)


@pytest.mark.parametrize(("radius", "seed"), [(5.0, 1), (0.8, 2)])
def test_equal_to_ompl_on_random_pairs(radius: float, seed: int) -> None:
    assert_equal_to_ompl(radius, random_pairs(seed, 2000, radius))


@pytest.mark.parametrize("radius", [1.0, 5.0])
def test_equal_to_ompl_on_edge_cases(radius: float) -> None:
    assert_equal_to_ompl(radius, edge_pairs(radius))


def test_ties_follow_ompl_classification() -> None:
    """Both headings opposite to the way to the goal: LSL and RSR are equally long; OMPL's classification of long
    paths (class A22 of Shkel & Lumelsky) names RSR, where trying the words in order would keep LSL."""
    a, b = np.array([0.0, 0.0, math.pi]), np.array([10.0, 0.0, math.pi])
    word, t, p, q = dubins_word(a, b, 1.0)
    assert WORDS[word] == "RSR"
    assert (t, p, q) == pytest.approx((math.pi, 10.0, math.pi))
    middle = dubins_interpolate(a, b, np.array([0.5]), np.array([1.0]))[0]
    assert middle[1] > 1.0  # the right turn from heading pi goes up (+y) first


def test_single_precision_switching_like_ompl() -> None:
    """OMPL 2.0 evaluates the classification's switching functions in single precision (``sqrtf``, ``atan2f``).

    Both pairs are class A13 (alpha in the first quadrant, beta in the third), next to the switch s = t_RSR - pi
    between RSR and LSR. In the first, switching in double precision would keep RSR, 5e-7 r longer than OMPL's LSR;
    in the second, t_RSR is about to wrap from 2 pi to 0 and OMPL keeps RSR with a whole extra loop, 2 pi r longer
    than LSR. The kernels do exactly what OMPL does.
    """
    pairs = np.array([
        [[0.0, 0.0, 0.09680941520712273], [17.9476838352483, 0.0, 3.9838257054091306 - 2.0 * math.pi]],
        [[0.0, 0.0, 0.20008579720087982], [9.495678358060772, 0.0, 3.8210107437906853 - 2.0 * math.pi]],
    ])
    assert_equal_to_ompl(1.0, pairs)
    params = np.array([1.0])
    ours = [dubins_distance(a, b, params) for a, b in pairs]
    rsr, lsr = [], []
    for a, b in pairs:  # normalised problem: b lies on the x axis of a's frame
        d, alpha, beta = b[0], a[2], b[2] + 2.0 * math.pi
        args = (d, alpha, beta, math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta))
        rsr.append(sum(dubins._rsr(*args)[1:]))
        lsr.append(sum(dubins._lsr(*args)[1:]))
    assert ours[0] == lsr[0] and 1e-8 < rsr[0] - ours[0] < 1e-6
    assert ours[1] == rsr[1] and ours[1] - lsr[1] == pytest.approx(2.0 * math.pi)


def test_identical_and_nearly_identical_poses() -> None:
    params = np.array([2.0])
    a = np.array([3.0, -1.0, 0.4])
    assert dubins_distance(a, a, params) == 0.0
    assert np.array_equal(dubins_interpolate(a, a, FRACTIONS, params), np.tile(a, (len(FRACTIONS), 1)))
    b = a + np.array([1e-7 * math.cos(0.4), 1e-7 * math.sin(0.4), 0.0])
    assert dubins_distance(a, b, params) == pytest.approx(1e-7, rel=1e-6)  # OMPL's "straight" special case


def test_distance_is_at_least_the_euclidean_distance() -> None:
    params = np.array([3.0])
    for a, b in random_pairs(3, 2000, 3.0):
        distance = dubins_distance(a, b, params)
        assert distance >= math.hypot(*(b[:2] - a[:2])) - TOLERANCE
        assert math.isfinite(distance)


@pytest.mark.parametrize(("step", "rotation_radius"), [(0.5, 0.0), (0.2, 1.5), (3.0, 0.4)])
def test_sample(step: float, rotation_radius: float) -> None:
    radius = 2.0
    params = np.array([radius])
    pairs = np.concatenate([random_pairs(4, 200, radius), edge_pairs(radius)[::7]])
    for a, b in pairs:
        samples = dubins_sample(a, b, step, rotation_radius, params)
        length = dubins_distance(a, b, params)
        count = max(1, math.ceil(length * (1.0 + rotation_radius / radius) / step)) if length > 0 else 1
        assert samples.shape == (count + 1, 4)
        assert np.array_equal(samples[0, :3], a) and np.array_equal(samples[-1, :3], b)
        assert np.all(samples[:, 3] == 1.0)
        assert max_step(samples[:, :3], rotation_radius) <= step * (1.0 + 1e-9) + 1e-12
        inner = np.arange(1, count) / count
        assert np.array_equal(samples[1:-1, :3], dubins_interpolate(a, b, inner, params)[:, :3])


def test_compiled_steer_methods() -> None:
    steer = DubinsSteer(1.5)
    a, b = [0.0, 0.0, 0.0], [4.0, 3.0, 1.0]
    params = np.array([1.5])
    assert steer.distance(a, b) == dubins_distance(np.array(a), np.array(b), params)
    assert steer.distance(a, b) != pytest.approx(steer.distance(b, a))  # forward only: asymmetric
    curve = steer.curve(a, b, 0.1, 0.5)
    assert np.array_equal(curve, dubins_sample(np.array(a), np.array(b), 0.1, 0.5, params)[:, :3])
    assert steer.interpolate(a, b, [0.0, 1.0]).tolist() == [a, b]
