"""Components written the way a user writes a plug-in (importable as ``plugins``): a steer function compiled with
numba, outside benchmr's package, whose curves no OMPL space has."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.steering.base import CompiledSteer, SteerKernel


@njit(cache=True)
def _manhattan_distance(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> float:
    return abs(b[0] - a[0]) + abs(b[1] - a[1])


@njit(cache=True)
def _manhattan_pose(a: np.ndarray, b: np.ndarray, t: float) -> tuple[float, float, float]:
    """The pose at fraction ``t`` of the L-shaped curve: along x first, then along y; heading jumps at the end."""
    dx = b[0] - a[0]
    dy = b[1] - a[1]
    total = abs(dx) + abs(dy)
    if t >= 1.0 or total == 0.0:
        return b[0], b[1], b[2] if t >= 1.0 else a[2]
    travelled = t * total
    if travelled <= abs(dx):
        return a[0] + math.copysign(travelled, dx), a[1], a[2]
    return b[0], a[1] + math.copysign(travelled - abs(dx), dy), a[2]


@njit(cache=True)
def _manhattan_interpolate(a: np.ndarray, b: np.ndarray, fractions: np.ndarray, params: np.ndarray) -> np.ndarray:
    out = np.empty((fractions.shape[0], 3))
    for i in range(fractions.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = _manhattan_pose(a, b, fractions[i])
    return out


@njit(cache=True)
def _manhattan_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float,
                      params: np.ndarray) -> np.ndarray:
    total = abs(b[0] - a[0]) + abs(b[1] - a[1])
    count = max(1, math.ceil(total / max_step))
    out = np.empty((count + 1, 4))
    for i in range(count + 1):
        out[i, 0], out[i, 1], out[i, 2] = _manhattan_pose(a, b, i / count)
        out[i, 3] = 1.0
    return out


class ManhattanSteer(CompiledSteer):
    """A point robot's L-shaped curves (x first, then y): every motion differs from OMPL's straight SE(2) lines."""

    name = "manhattan"
    reverses = False
    symmetric = False

    def __init__(self) -> None:
        self._kernel = SteerKernel(_manhattan_distance, _manhattan_interpolate, _manhattan_sample, np.zeros(1))

    def kernel(self) -> SteerKernel:
        return self._kernel
