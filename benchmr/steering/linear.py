"""Straight-line steering in SE(2): the position moves on a straight segment, the heading turns along its
shortest arc, both at a constant rate (the same curves and metric as OMPL's ``SE2StateSpace``).

``distance`` is the SE(2) metric ``‖Δp‖ + 0.5·|Δθ|`` (m + 0.5 m/rad × rad), not a path length. Compiled with
numba; units metres and radians.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.steering.base import CompiledSteer, CurvePieces, NearestMetric, PosePiece, SteerKernel, as_pose

#: weight (m/rad) of the heading change in the SE(2) metric (OMPL's SE2StateSpace uses 0.5)
HEADING_WEIGHT = 0.5


@njit(cache=True)
def _wrap(angle: float) -> float:
    """``angle`` (rad) wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def _turn(a: np.ndarray, b: np.ndarray) -> float:
    """The shortest signed heading change (rad) from ``a`` to ``b``, in [-pi, pi)."""
    return _wrap(b[2] - a[2])


@njit(cache=True)
def linear_distance(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> float:
    """‖Δp‖ + params[0]·|Δθ| (m)."""
    return math.hypot(b[0] - a[0], b[1] - a[1]) + params[0] * abs(_turn(a, b))


@njit(cache=True)
def linear_interpolate(a: np.ndarray, b: np.ndarray, fractions: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Poses at ``fractions`` of the way from ``a`` to ``b``; the ends exactly ``a`` and ``b``."""
    turn = _turn(a, b)
    out = np.empty((fractions.shape[0], 3))
    for i in range(fractions.shape[0]):
        t = fractions[i]
        if t <= 0.0:
            out[i, 0], out[i, 1], out[i, 2] = a[0], a[1], a[2]
        elif t >= 1.0:
            out[i, 0], out[i, 1], out[i, 2] = b[0], b[1], b[2]
        else:
            out[i, 0] = a[0] + t * (b[0] - a[0])
            out[i, 1] = a[1] + t * (b[1] - a[1])
            out[i, 2] = _wrap(a[2] + t * turn)
    return out


@njit(cache=True)
def linear_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float,
                  params: np.ndarray) -> np.ndarray:
    """The segment a→b at equal steps of at most ``max_step`` (m) of ‖Δp‖ + rotation_radius·|Δθ|."""
    span = math.hypot(b[0] - a[0], b[1] - a[1]) + rotation_radius * abs(_turn(a, b))
    count = max(1, math.ceil(span / max_step)) if span > 0.0 else 1
    fractions = np.arange(count + 1) / count
    poses = linear_interpolate(a, b, fractions, params)
    out = np.empty((count + 1, 4))
    out[:, :3] = poses
    out[:, 3] = 1.0
    return out


class LinearSteer(CompiledSteer):
    """Straight lines with the heading turned along the shortest arc; forward only, symmetric."""

    name = "linear"
    reverses = False
    symmetric = True
    heading_weight = HEADING_WEIGHT

    def __init__(self) -> None:
        self._kernel = SteerKernel(linear_distance, linear_interpolate, linear_sample,
                                   np.array([HEADING_WEIGHT]))

    def kernel(self) -> SteerKernel:
        return self._kernel

    def pieces(self, a: np.ndarray, b: np.ndarray) -> CurvePieces | None:
        """One blend to ``b`` (the heading along the shortest arc)."""
        end = as_pose(b)
        return CurvePieces(None, [PosePiece(((float(end[0]), float(end[1]), float(end[2])),))],
                           {"heading_weight": HEADING_WEIGHT})

    @property
    def nearest_metric(self) -> NearestMetric:
        return NearestMetric("se2", None, exact=True)
