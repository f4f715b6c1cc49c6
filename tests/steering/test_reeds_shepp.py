"""benchmr's compiled Reeds-Shepp steering against OMPL's ``ReedsSheppStateSpace``, and its sampling.

OMPL is the reference only (see ``steering/ompl_reference.py``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from steering.ompl_reference import FRACTIONS, TOLERANCE, angle_error, edge_pairs, ompl_reference, random_pairs

from benchmr.steering.base import NearestMetric, max_step
from benchmr.steering.dubins import dubins_distance
from benchmr.steering.reeds_shepp import (
    ATAN_ERROR,
    WORD_NAMES,
    ZERO,
    ReedsSheppSteer,
    _atan2_near,
    reeds_shepp_distance,
    reeds_shepp_interpolate,
    reeds_shepp_sample,
    reeds_shepp_word,
    search_words,
)


def assert_equal_to_ompl(radius: float, pairs: np.ndarray) -> None:
    expected_distance, expected_poses = ompl_reference("reeds_shepp", radius, pairs, FRACTIONS)
    params = np.array([radius])
    for i, (a, b) in enumerate(pairs):
        distance = reeds_shepp_distance(a, b, params)
        poses = reeds_shepp_interpolate(a, b, FRACTIONS, params)
        where = f"pair {i}: {a.tolist()} -> {b.tolist()}, word {WORD_NAMES[reeds_shepp_word(a, b, radius)[0]]}"
        assert abs(distance - expected_distance[i]) <= TOLERANCE, where
        assert np.max(np.abs(poses[:, :2] - expected_poses[i, :, :2])) <= TOLERANCE, where
        assert np.max(angle_error(poses[:, 2], expected_poses[i, :, 2])) <= TOLERANCE, where
        assert np.all((-np.pi <= poses[1:-1, 2]) & (poses[1:-1, 2] < np.pi)), where
        assert np.array_equal(poses[0], a) and np.array_equal(poses[-1], b), where


def cusps(a: np.ndarray, b: np.ndarray, radius: float) -> list[float]:
    """Arc lengths (turning radii) along the word a→b where the driving direction changes."""
    lengths = [length for length in reeds_shepp_word(a, b, radius)[1:6] if abs(length) > ZERO]
    ends = np.cumsum(np.abs(lengths))
    return [float(ends[i]) for i in range(len(lengths) - 1) if (lengths[i] > 0) != (lengths[i + 1] > 0)]


def test_flags_and_metric() -> None:
    steer = ReedsSheppSteer(2.5)
    assert (steer.name, steer.reverses, steer.symmetric) == ("reeds_shepp", True, True)
    assert steer.nearest_metric == NearestMetric("reeds_shepp", 2.5, exact=True)
    assert steer.kernel().params.tolist() == [2.5]


@pytest.mark.parametrize("radius", [0.0, -1.0, math.nan, math.inf])
def test_turning_radius_must_be_positive(radius: float) -> None:
    with pytest.raises(ValueError, match="steer reeds_shepp: turning_radius must be a finite number > 0"):
        ReedsSheppSteer(radius)


@pytest.mark.parametrize(("radius", "seed"), [(5.0, 1), (0.8, 2)])
def test_equal_to_ompl_on_random_pairs(radius: float, seed: int) -> None:
    assert_equal_to_ompl(radius, random_pairs(seed, 2000, radius))


@pytest.mark.parametrize("radius", [1.0, 5.0])
def test_equal_to_ompl_on_edge_cases(radius: float) -> None:
    assert_equal_to_ompl(radius, edge_pairs(radius))


def test_every_formula_family_occurs() -> None:
    """The random and edge pairs exercise all 18 word types (so the equality tests cover every formula)."""
    radius = 1.0
    pairs = np.concatenate([random_pairs(5, 4000, radius), edge_pairs(radius)])
    seen = {WORD_NAMES[reeds_shepp_word(a, b, radius)[0]] for a, b in pairs}
    assert seen == set(WORD_NAMES)


def test_identical_poses() -> None:
    params = np.array([2.0])
    a = np.array([3.0, -1.0, 0.4])
    assert reeds_shepp_distance(a, a, params) == 0.0
    assert np.array_equal(reeds_shepp_interpolate(a, a, FRACTIONS, params), np.tile(a, (len(FRACTIONS), 1)))
    samples = reeds_shepp_sample(a, a, 0.1, 1.0, params)
    assert samples.tolist() == [[*a, 1.0], [*a, 1.0]]


def test_symmetric_and_never_longer_than_dubins() -> None:
    radius = 2.0
    params = np.array([radius])
    for a, b in np.concatenate([random_pairs(6, 2000, radius), edge_pairs(radius)[::5]]):
        distance = reeds_shepp_distance(a, b, params)
        assert abs(distance - reeds_shepp_distance(b, a, params)) <= TOLERANCE
        # OMPL's Dubins space calls poses less than 1e-6 r apart with headings within 1e-6 rad a straight line
        nearly_equal = math.hypot(*(b[:2] - a[:2])) < 1e-6 * radius and angle_error(a[2], b[2]) < 1e-6
        assert nearly_equal or distance <= dubins_distance(a, b, params) + TOLERANCE
        assert distance >= math.hypot(*(b[:2] - a[:2])) - TOLERANCE
        assert math.isfinite(distance)


@pytest.mark.parametrize(("step", "rotation_radius"), [(0.5, 0.0), (0.2, 1.5), (3.0, 0.4)])
def test_sample(step: float, rotation_radius: float) -> None:
    radius = 2.0
    params = np.array([radius])
    pairs = np.concatenate([random_pairs(7, 200, radius), edge_pairs(radius)[::7]])
    for a, b in pairs:
        samples = reeds_shepp_sample(a, b, step, rotation_radius, params)
        length = reeds_shepp_distance(a, b, params)
        count = max(1, math.ceil(length * (1.0 + rotation_radius / radius) / step)) if length > 0 else 1
        assert samples.shape == (count + 1, 4)
        assert np.array_equal(samples[0, :3], a) and np.array_equal(samples[-1, :3], b)
        assert max_step(samples[:, :3], rotation_radius) <= step * (1.0 + 1e-9) + 1e-12
        inner = np.arange(1, count) / count
        assert np.array_equal(samples[1:-1, :3], reeds_shepp_interpolate(a, b, inner, params)[:, :3])
        assert set(samples[:, 3].tolist()) <= {1.0, -1.0}


def test_sample_directions_flip_only_at_cusps() -> None:
    radius = 2.0
    params = np.array([radius])
    step = 0.05
    flipped_words = 0
    for a, b in random_pairs(8, 300, radius):
        samples = reeds_shepp_sample(a, b, step, 0.0, params)
        count = len(samples) - 1
        arc = np.arange(count + 1) / count * reeds_shepp_word(a, b, radius)[6]  # turning radii
        where = cusps(a, b, radius)
        flips = np.flatnonzero(samples[1:, 3] != samples[:-1, 3]) + 1
        for i in flips:  # a cusp lies on the step that ends at each flip
            assert any(arc[i - 1] - 1e-12 < c <= arc[i] + 1e-12 for c in where)
        assert len(flips) <= len(where)
        first = next(length for length in reeds_shepp_word(a, b, radius)[1:6] if abs(length) > ZERO)
        assert samples[0, 3] == (1.0 if first > 0 else -1.0)
        # between cusps the car moves along its heading when driving forwards, against it in reverse
        moves = samples[1:, :2] - samples[:-1, :2]
        along = moves[:, 0] * np.cos(samples[:-1, 2]) + moves[:, 1] * np.sin(samples[:-1, 2])
        steady = (samples[1:, 3] == samples[:-1, 3]) & (np.hypot(moves[:, 0], moves[:, 1]) > 1e-6)
        assert np.all(np.sign(along[steady]) == samples[1:, 3][steady])
        flipped_words += len(flips) > 0
    assert flipped_words > 30  # many of the words have cusps


def test_compiled_steer_methods() -> None:
    steer = ReedsSheppSteer(1.5)
    a, b = [0.0, 0.0, 0.0], [-4.0, 3.0, 1.0]
    params = np.array([1.5])
    assert steer.distance(a, b) == reeds_shepp_distance(np.array(a), np.array(b), params)
    assert steer.distance(a, b) == pytest.approx(steer.distance(b, a), abs=TOLERANCE)
    curve = steer.curve(a, b, 0.1, 0.5)
    assert np.array_equal(curve, reeds_shepp_sample(np.array(a), np.array(b), 0.1, 0.5, params)[:, :3])
    assert steer.interpolate(a, b, [0.0, 1.0]).tolist() == [a, b]


def search_inputs(seed: int, count: int) -> np.ndarray:
    """``(count, 3)`` normalised goals ``(x, y, phi)`` (turning radii, rad) for the search: a third within 12 radii,
    a third within 2 (where the CCC and CCCC words win), a third on the lines and headings where words tie."""
    rng = np.random.default_rng(seed)
    goals = np.column_stack([rng.uniform(-12, 12, count), rng.uniform(-12, 12, count),
                             rng.uniform(-2 * np.pi, 2 * np.pi, count)])
    near = np.arange(count) % 3 == 1
    goals[near, :2] *= 1 / 6
    ties = np.arange(count) % 3 == 2
    goals[ties, 2] = rng.integers(-4, 5, int(ties.sum())) * 0.5 * np.pi
    goals[ties & (np.arange(count) % 2 == 0), 1] = 0.0
    goals[ties & (np.arange(count) % 4 == 1), 0] = 0.0
    return goals


def test_the_pruned_search_returns_the_whole_searchs_word() -> None:
    """Skipping candidates by lower bounds changes nothing: the same word, segments and length, to the bit, as
    solving all 44 candidates (so a bound that ever exceeds its candidate's length fails here)."""
    pairs = random_pairs(9, 1000, 1.0)
    normalised = [reeds_shepp_word_inputs(a, b) for a, b in np.concatenate([pairs, edge_pairs(1.0)])]
    for x, y, phi in np.concatenate([search_inputs(10, 3000), np.array(normalised)]):
        assert search_words(x, y, phi, True) == search_words(x, y, phi, False), (x, y, phi)


def reeds_shepp_word_inputs(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    """The goal ``(x, y, phi)`` that :func:`reeds_shepp_word` hands the search for a→b at radius 1 (to rounding)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return c * dx + s * dy, -s * dx + c * dy, float(b[2] - a[2])


def test_the_polynomial_arctangent_is_within_its_error() -> None:
    angles = np.linspace(-np.pi, np.pi, 20001)
    for radius in (1e-3, 1.0, 7.0):
        for angle in angles:
            y, x = radius * math.sin(angle), radius * math.cos(angle)
            error = abs(_atan2_near(y, x) - math.atan2(y, x))
            assert min(error, abs(error - 2 * math.pi)) <= ATAN_ERROR / 5, (y, x)
    assert math.isnan(_atan2_near(0.0, 0.0))
