"""Segment tests on a raster and the compiled A*/Theta* against the exact grid A*."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.search.anyangle import grid_search, segment_free
from benchmr.search.grid import grid_astar


def free_of(occupied: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(~occupied, dtype=np.uint8)


def test_a_diagonal_move_is_blocked_by_either_orthogonal_cell() -> None:
    occupied = np.zeros((2, 2), dtype=bool)
    assert segment_free(free_of(occupied), 0.0, 0.0, 1.0, 1.0, 0.0)
    occupied[0, 1] = True
    assert not segment_free(free_of(occupied), 0.0, 0.0, 1.0, 1.0, 0.0)


def test_a_radius_widens_the_checked_band() -> None:
    occupied = np.zeros((7, 7), dtype=bool)
    occupied[5, 3] = True
    free = free_of(occupied)
    assert segment_free(free, 1.0, 3.0, 5.0, 3.0, 1.0)  # 2 rows away: outside a radius of 1 (+ half a cell)
    assert not segment_free(free, 0.0, 3.0, 6.0, 3.0, 1.0)  # the band leaves the raster at the ends
    assert not segment_free(free, 1.0, 3.0, 5.0, 3.0, 1.6)
    assert not segment_free(free, 0.0, 0.0, 7.0, 0.0, 0.0)  # leaves the raster


@pytest.mark.parametrize("seed", range(6))
def test_astar_equals_the_exact_grid_astar_and_thetastar_is_not_longer(seed: int) -> None:
    rng = np.random.default_rng(seed)
    occupied = rng.random((30, 30)) < 0.25
    occupied[0, 0] = occupied[-1, -1] = False
    free = free_of(occupied)
    reference, _ = grid_astar(occupied, (0, 0), (29, 29))
    counters = np.zeros(3, dtype=np.int64)  # [expansions, checks, ticks]
    g, _ = grid_search(free, 0, 30 * 30 - 1, 0.0, False, counters)
    g_theta, _ = grid_search(free, 0, 30 * 30 - 1, 0.0, True, counters)
    if math.isinf(reference):
        assert math.isinf(g[-1]) and math.isinf(g_theta[-1])
    else:
        assert g[-1] == pytest.approx(reference, abs=1e-9)
        assert g_theta[-1] <= g[-1] + 1e-9
        assert g_theta[-1] >= math.hypot(29, 29) - 1e-9
