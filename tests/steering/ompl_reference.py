"""What the Dubins and Reeds-Shepp tests share: pose pairs (random and edge cases) and OMPL's spaces as the
reference (importable as ``steering.ompl_reference``). OMPL objects are created only in a forked child, which sends
back plain arrays of distances and poses.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from benchmr.isolation import run_isolated
from benchmr.steering.base import MetricKind, NearestMetric

FRACTIONS = np.array([0.0, 1e-6, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0 - 1e-6, 1.0])
TOLERANCE = 1e-9  # m and rad


def random_pairs(seed: int, count: int, radius: float) -> np.ndarray:
    """``(count, 2, 3)`` pose pairs: half anywhere in a 50 × 50 m area, half within a few turning radii."""
    rng = np.random.default_rng(seed)
    a = np.column_stack([rng.uniform(0, 50, count), rng.uniform(0, 50, count), rng.uniform(-np.pi, np.pi, count)])
    b = np.column_stack([rng.uniform(0, 50, count), rng.uniform(0, 50, count), rng.uniform(-np.pi, np.pi, count)])
    near = np.arange(count) % 2 == 1
    b[near, :2] = a[near, :2] + rng.normal(0.0, 2.0 * radius, (int(near.sum()), 2))
    return np.stack([a, b], axis=1)


def edge_pairs(radius: float) -> np.ndarray:
    """Identical poses, poses a hair apart, rotations in place, opposite headings, collinear poses, yaw ±pi."""
    yaws = [0.0, 0.5 * math.pi, -0.5 * math.pi, 0.75 * math.pi, math.pi, -math.pi, 1e-9, -1e-9,
            math.nextafter(-math.pi, 0.0), math.nextafter(math.pi, 0.0), 1.0]
    offsets = [(0.0, 0.0), (1e-12, 0.0), (1e-9, 0.0), (0.0, 1e-9), (1e-7, -2e-7), (1e-4, 0.0), (10.0, 0.0),
               (-10.0, 0.0), (0.0, 10.0), (0.0, -2.0 * radius), (2.0 * radius, 0.0), (4.0 * radius, 0.0),
               (3.0, 3.0), (-7.0, 7.0), (0.5 * radius, 0.0)]
    pairs = []
    for (ya, yb), (dx, dy), origin in itertools.product(itertools.product(yaws, yaws), offsets,
                                                        [(0.0, 0.0), (13.7, -2.1)]):
        pairs.append([[origin[0], origin[1], ya], [origin[0] + dx, origin[1] + dy, yb]])
    for yaw in yaws:  # collinear along the heading, ahead and behind
        c, s = math.cos(yaw), math.sin(yaw)
        for step in (0.3, 5.0, -5.0, 40.0):
            pairs.append([[1.0, 2.0, yaw], [1.0 + step * c, 2.0 + step * s, yaw]])
            pairs.append([[1.0, 2.0, yaw], [1.0 + step * c, 2.0 + step * s, yaw + math.pi]])
    return np.array(pairs)


def ompl_reference(kind: MetricKind, radius: float, pairs: np.ndarray,
                   fractions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """OMPL's distances ``(N,)`` and interpolated poses ``(N, K, 3)`` in its ``kind`` space, from a forked child."""

    def target() -> tuple[np.ndarray, np.ndarray]:
        from benchmr.backends.ompl.steering import metric_space

        return _reference(metric_space(NearestMetric(kind, radius)), pairs, fractions)

    outcome = run_isolated(target, hard_limit_s=120.0)
    assert outcome.status == "ok", outcome.message
    return outcome.value  # type: ignore[return-value]


def _reference(space: object, pairs: np.ndarray, fractions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    start, goal, out = space.allocState(), space.allocState(), space.allocState()  # type: ignore[attr-defined]
    distances = np.empty(len(pairs))
    poses = np.empty((len(pairs), len(fractions), 3))
    from benchmr.backends.ompl.steering import ompl_yaw

    for i, (a, b) in enumerate(pairs):
        for state, pose in ((start, a), (goal, b)):
            state.setX(float(pose[0]))
            state.setY(float(pose[1]))
            state.setYaw(ompl_yaw(pose[2]))
        distances[i] = space.distance(start, goal)  # type: ignore[attr-defined]
        for k, fraction in enumerate(fractions):
            space.interpolate(start, goal, float(fraction), out)  # type: ignore[attr-defined]
            poses[i, k] = out.getX(), out.getY(), out.getYaw()
    return distances, poses


def angle_error(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs((a - b + np.pi) % (2.0 * np.pi) - np.pi)
