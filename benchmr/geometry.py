"""Poses and angles shared by every component family.

Conventions: positions in metres, headings (yaw) in radians measured counter-clockwise from the x axis,
wrapped to [-pi, pi). A path is an ``(N, 3)`` float array of ``(x, y, yaw)`` rows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np


class Pose(NamedTuple):
    """A planar pose: position (m) and heading (rad)."""

    x: float
    y: float
    yaw: float


def wrap_angle(angle: float) -> float:
    """Wrap an angle (rad) to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def wrap_angles(angles: np.ndarray) -> np.ndarray:
    """Vectorised :func:`wrap_angle`."""
    return (np.asarray(angles, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi


def as_path(states: object) -> np.ndarray:
    """Return ``states`` as a contiguous ``(N, 3)`` float array; raise ``ValueError`` otherwise."""
    array = np.asarray(states, dtype=float)
    if array.size == 0:
        return np.zeros((0, 3))
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"a path must be a list of [x, y, yaw] rows, got an array of shape {array.shape}")
    return np.ascontiguousarray(array)


def parse_pose(value: Sequence[float] | Pose | None, key: str) -> Pose | None:
    """Parse an optional ``[x, y, yaw]`` (m, m, rad), or ``[x, y]`` with yaw 0, into a :class:`Pose`.

    Raises ``ValueError`` naming ``key`` and what was expected.
    """
    if value is None:
        return None
    try:
        numbers = [float(v) for v in value]
    except (TypeError, ValueError) as error:
        raise ValueError(f"{key}: expected [x, y, yaw] in metres and radians, got {value!r}") from error
    if len(numbers) not in (2, 3) or not all(math.isfinite(v) for v in numbers):
        raise ValueError(f"{key}: expected [x, y, yaw] of finite numbers (m, m, rad), got {value!r}")
    if len(numbers) == 2:
        numbers.append(0.0)
    return Pose(*numbers)
