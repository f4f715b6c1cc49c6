"""The Halton sequence as Bench-MR samples SE(2): the radical inverses of the sample index in the first primes
(2 for x, 3 for y, 5 for the heading), scaled to the bounds. OMPL's ``HaltonSequence`` starts at index 1; benchmr
adds a seedable index offset so that runs of different seeds draw different (still low-discrepancy) points.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: the first primes: the bases of x, y, heading (and more dimensions)
PRIMES = (2, 3, 5, 7, 11, 13)


@njit(cache=True)
def radical_inverse(index: int, base: int) -> float:
    """Φ_b(i): the digits of ``index`` in ``base`` mirrored at the radix point, in [0, 1)."""
    result = 0.0
    fraction = 1.0 / base
    i = index
    while i > 0:
        result += fraction * (i % base)
        i //= base
        fraction /= base
    return result


@njit(cache=True)
def halton_points(first: int, count: int, bases: np.ndarray) -> np.ndarray:
    """``count`` Halton points of indices ``first, first + 1, ...`` in [0, 1)^len(bases)."""
    points = np.empty((count, bases.shape[0]))
    for row in range(count):
        for column in range(bases.shape[0]):
            points[row, column] = radical_inverse(first + row, bases[column])
    return points


def warm_up() -> None:
    """Compile (or load from numba's cache) :func:`halton_points` in this process, once."""
    if not halton_points.signatures:
        halton_points(1, 1, np.array(PRIMES[:3], dtype=np.int64))


def seed_offset(seed: int) -> int:
    """The index offset of ``seed``: 0 for seed 0 (OMPL's sequence), a seeded integer below 2^20 otherwise."""
    if seed == 0:
        return 0
    return int(np.random.default_rng(seed).integers(1, 1 << 20))


class HaltonSequence:
    """SE(2) Halton samples in ``[x_min, x_max) × [y_min, y_max) × [−π, π)``, indices from ``1 + offset`` on."""

    def __init__(self, x_range: tuple[float, float], y_range: tuple[float, float], offset: int = 0) -> None:
        if isinstance(offset, bool) or not isinstance(offset, int) or offset < 0:
            raise ValueError(f"halton: offset must be an integer >= 0, got {offset!r}")
        self.low = np.array([x_range[0], y_range[0], -math.pi])
        self.span = np.array([x_range[1] - x_range[0], y_range[1] - y_range[0], 2.0 * math.pi])
        self.offset = offset
        self.index = offset  # the last index drawn
        self._bases = np.array(PRIMES[:3], dtype=np.int64)

    def next(self) -> np.ndarray:
        """The next pose ``(x, y, yaw)``."""
        self.index += 1
        return self.low + self.span * halton_points(self.index, 1, self._bases)[0]

    def take(self, count: int) -> np.ndarray:
        """The next ``count`` poses ``(count, 3)``."""
        points = halton_points(self.index + 1, count, self._bases)
        self.index += count
        return self.low + self.span * points


def l2_star_discrepancy(points: np.ndarray) -> float:
    """Warnock's exact L2-star discrepancy of ``(N, d)`` points in [0, 1)^d (lower: more uniform)."""
    x = np.asarray(points, dtype=float)
    count, dims = x.shape
    first = 3.0 ** -dims
    second = 2.0 ** (1 - dims) / count * float(np.sum(np.prod(1.0 - x**2, axis=1)))
    pair = np.ones((count, count))
    for k in range(dims):
        pair *= 1.0 - np.maximum(x[:, None, k], x[None, :, k])
    third = float(pair.sum()) / count**2
    return math.sqrt(max(first - second + third, 0.0))
