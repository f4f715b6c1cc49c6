"""The Halton sequence: radical inverses in the first primes, low discrepancy, seedable offsets."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.sampling.halton import HaltonSequence, halton_points, l2_star_discrepancy, radical_inverse, seed_offset


def test_radical_inverse_mirrors_the_digits() -> None:
    # base 2: 1 -> 0.1b, 2 -> 0.01b, 3 -> 0.11b, 6 = 110b -> 0.011b
    assert [radical_inverse(i, 2) for i in (0, 1, 2, 3, 6)] == [0.0, 0.5, 0.25, 0.75, 0.375]
    # base 3: 3 = 10_3 -> 0.01_3 = 1/9; 5 = 12_3 -> 0.21_3 = 2/3 + 1/9; base 5: 7 = 12_5 -> 0.21_5
    assert radical_inverse(3, 3) == pytest.approx(1 / 9)
    assert radical_inverse(5, 3) == pytest.approx(2 / 3 + 1 / 9)
    assert radical_inverse(7, 5) == pytest.approx(2 / 5 + 1 / 25)


def test_points_are_the_radical_inverses_in_bases_2_3_5() -> None:
    points = halton_points(1, 50, np.array([2, 3, 5]))
    for row, index in enumerate(range(1, 51)):
        assert tuple(points[row]) == (radical_inverse(index, 2), radical_inverse(index, 3), radical_inverse(index, 5))


def test_se2_samples_are_scaled_to_the_bounds_and_offsets_shift_the_indices() -> None:
    sequence = HaltonSequence((10.0, 30.0), (0.0, 5.0))
    first = sequence.next()
    assert first == pytest.approx([10.0 + 20.0 * 0.5, 5.0 / 3.0, -math.pi + 2 * math.pi * 0.2])
    shifted = HaltonSequence((10.0, 30.0), (0.0, 5.0), offset=4)
    assert shifted.next() == pytest.approx(HaltonSequence((10.0, 30.0), (0.0, 5.0)).take(5)[4])
    assert seed_offset(0) == 0 and seed_offset(1) != seed_offset(2) and seed_offset(3) == seed_offset(3)
    with pytest.raises(ValueError, match="offset must be an integer >= 0"):
        HaltonSequence((0.0, 1.0), (0.0, 1.0), offset=-1)


def test_halton_fills_the_space_better_than_uniform_random_on_1000_samples() -> None:
    halton = halton_points(1, 1000, np.array([2, 3, 5]))
    random = [l2_star_discrepancy(np.random.default_rng(seed).random((1000, 3))) for seed in range(10)]
    # every one of ten uniform draws is more discrepant than the Halton points, with or without an offset
    assert l2_star_discrepancy(halton) < min(random)
    assert l2_star_discrepancy(halton_points(1 + seed_offset(7), 1000, np.array([2, 3, 5]))) < min(random)


def test_discrepancy_of_known_point_sets() -> None:
    # one point at the origin of [0,1): T^2 = 1/3 - (1 - 0) + 1 = 1/3
    assert l2_star_discrepancy(np.zeros((1, 1))) == pytest.approx(math.sqrt(1 / 3))
    # the centred grid of N points in 1-D: T^2 = 1 / (12 N^2)
    grid = ((np.arange(10) + 0.5) / 10)[:, None]
    assert l2_star_discrepancy(grid) == pytest.approx(math.sqrt(1 / (12 * 100)))
