"""The compiled distance transform equals scipy's exact Euclidean distance transform, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.ndimage import distance_transform_edt

from benchmr.environments.distance import distance_field


def test_random_grids_equal_scipys_edt_bit_for_bit() -> None:
    rng = np.random.default_rng(0)
    for _ in range(600):
        height, width = rng.integers(1, 48, size=2)
        occupied = rng.random((height, width)) < rng.choice([0.002, 0.02, 0.2, 0.6, 0.97])
        if occupied.any():
            np.testing.assert_array_equal(distance_field(occupied), distance_transform_edt(~occupied))


def test_known_distances() -> None:
    occupied = np.zeros((5, 7), dtype=bool)
    occupied[0, 0] = True
    field = distance_field(occupied)
    np.testing.assert_array_equal(field[0], np.arange(7.0))  # along the first row
    assert field[4, 3] == 5.0 and field[4, 6] == np.hypot(4, 6)  # a 3-4-5 triangle, and the far corner
    occupied[:, 6] = True  # a wall on the right: cells near it now count to it
    assert distance_field(occupied)[2, 5] == 1.0


def test_no_obstacle_is_infinite_everywhere_and_bad_shapes_are_refused() -> None:
    assert np.all(np.isinf(distance_field(np.zeros((3, 4), dtype=bool))))
    assert np.all(distance_field(np.ones((2, 2), dtype=bool)) == 0.0)
    with pytest.raises(ValueError, match="2-D occupancy grid"):
        distance_field(np.zeros(5, dtype=bool))
