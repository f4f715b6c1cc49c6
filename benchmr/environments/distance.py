"""The exact Euclidean distance transform of an occupancy grid, compiled (Felzenszwalb & Huttenlocher, 2012).

For every cell, the distance (cells) from its centre to the nearest occupied cell's centre: two passes of the
1-D squared distance transform (the lower envelope of parabolas rooted at the occupied cells), along the rows,
then along the columns, then a square root. The squared distances are integers, held exactly in float64, so the
result equals ``scipy.ndimage.distance_transform_edt(~occupied)`` bit for bit (tests/environments/test_distance.py);
it is here so that a sweep's workers do not import ``scipy.ndimage`` (~0.27 s each).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


def distance_field(occupied: np.ndarray) -> np.ndarray:
    """``(H, W)`` distance (cells) from each cell centre to the nearest occupied cell centre (0 on occupied
    cells); infinity everywhere when no cell is occupied."""
    grid = np.ascontiguousarray(occupied, dtype=np.bool_)
    if grid.ndim != 2:
        raise ValueError(f"distance_field: expected a 2-D occupancy grid, got shape {grid.shape}")
    return _distance_field(grid)


@njit(cache=True)
def _distance_field(occupied: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    height, width = occupied.shape
    size = max(height, width)
    line = np.empty(size)
    out = np.empty(size)
    sites = np.empty(size, dtype=np.int64)
    bounds = np.empty(size + 1)
    squared = np.empty((height, width))
    for j in range(height):
        for i in range(width):
            line[i] = 0.0 if occupied[j, i] else math.inf
        _squared_1d(line, width, out, sites, bounds)
        squared[j, :] = out[:width]
    for i in range(width):
        for j in range(height):
            line[j] = squared[j, i]
        _squared_1d(line, height, out, sites, bounds)
        for j in range(height):
            squared[j, i] = math.sqrt(out[j])
    return squared


@njit(cache=True)
def _squared_1d(f: np.ndarray, n: int, d: np.ndarray, sites: np.ndarray,
                bounds: np.ndarray) -> None:  # pragma: no cover - compiled
    """``d[q] = min_p (q - p)² + f[p]`` over the sites ``p`` with a finite ``f[p]`` (infinity without any)."""
    k = -1
    for q in range(n):
        if f[q] == math.inf:
            continue
        if k < 0:
            k = 0
            sites[0] = q
            bounds[0] = -math.inf
            bounds[1] = math.inf
            continue
        s = ((f[q] + q * q) - (f[sites[k]] + sites[k] * sites[k])) / (2.0 * (q - sites[k]))
        while s <= bounds[k]:  # bounds[0] is -inf: the first site is never removed
            k -= 1
            s = ((f[q] + q * q) - (f[sites[k]] + sites[k] * sites[k])) / (2.0 * (q - sites[k]))
        k += 1
        sites[k] = q
        bounds[k] = s
        bounds[k + 1] = math.inf
    if k < 0:
        for q in range(n):
            d[q] = math.inf
        return
    j = 0
    for q in range(n):
        while bounds[j + 1] < q:
            j += 1
        offset = q - sites[j]
        d[q] = offset * offset + f[sites[j]]
