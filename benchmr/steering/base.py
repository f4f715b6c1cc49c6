"""The steer-function interface: the local curve (extend function) between two poses.

Units: metres and radians. A curve is sampled as an ``(N, 3)`` array of poses, both ends included.
"""

from __future__ import annotations

import itertools
import math
from abc import ABC, abstractmethod

import numpy as np

from benchmr.geometry import as_path


class SteerFunction(ABC):
    """A steer function. ``name`` is the public name (the YAML file's name)."""

    name: str = "abstract"
    #: whether curves may drive backwards (cusps are possible)
    reverses: bool = False
    #: whether ``distance(a, b) == distance(b, a)`` and the curve b→a is the reversed curve a→b
    symmetric: bool = True

    @abstractmethod
    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        """Length of the curve from pose ``a`` to pose ``b`` (the planner's metric)."""

    @abstractmethod
    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        """Poses at the given fractions in [0, 1] of the curve from ``a`` to ``b``; ``(len(fractions), 3)``."""

    def curve(self, a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float = 0.0) -> np.ndarray:
        """The curve a→b sampled so that consecutive poses differ by at most ``max_step`` (m).

        The spacing counts the position change plus ``rotation_radius`` × the heading change, so that a
        footprint's farthest vertex also moves at most ``max_step`` between samples.
        """
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        length = self.distance(a, b)
        count = max(1, math.ceil(length / max_step)) if math.isfinite(length) else 1
        for _ in range(8):
            poses = self.interpolate(a, b, np.linspace(0.0, 1.0, count + 1))
            step = _max_step(poses, rotation_radius)
            if step <= max_step * (1 + 1e-9):
                return poses
            count = math.ceil(count * step / max_step * 1.05) + 1
        return poses

    def densify(self, waypoints: np.ndarray, max_step: float, rotation_radius: float = 0.0) -> np.ndarray:
        """A whole path through ``waypoints`` sampled with at most ``max_step`` between poses (see :meth:`curve`)."""
        waypoints = as_path(waypoints)
        if len(waypoints) < 2:
            return waypoints.copy()
        pieces = [waypoints[:1]]
        for a, b in itertools.pairwise(waypoints):
            pieces.append(self.curve(a, b, max_step, rotation_radius)[1:])
        return np.concatenate(pieces)

    def resample(self, waypoints: np.ndarray, count: int) -> np.ndarray:
        """About ``count`` poses spread over the segments in proportion to their length, waypoints kept.

        This follows OMPL's ``PathGeometric::interpolate(count)`` step by step, which Bench-MR evaluates its
        metrics on; a path with more than ``count`` waypoints is returned unchanged.
        """
        waypoints = as_path(waypoints)
        n_states = len(waypoints)
        if n_states < 2 or count < n_states:
            return waypoints.copy()
        lengths = [self.distance(a, b) for a, b in itertools.pairwise(waypoints)]
        remaining_length = float(sum(lengths))
        remaining = count
        last = n_states - 1
        pieces: list[np.ndarray] = []
        for i in range(last):
            pieces.append(waypoints[i : i + 1])
            max_new = remaining + i - n_states
            if max_new > 0:
                if i + 1 == last:
                    per_segment = max_new + 2
                elif remaining_length > 0:
                    per_segment = math.floor(0.5 + remaining * lengths[i] / remaining_length) + 1
                else:
                    per_segment = 0
                inner = min(per_segment - 2, max_new) if per_segment > 2 else 0
                if inner > 0:
                    fractions = np.arange(1, inner + 1) / (inner + 1)
                    pieces.append(self.interpolate(waypoints[i], waypoints[i + 1], fractions))
                remaining -= inner + 1
                remaining_length -= lengths[i]
            else:
                remaining -= 1
        pieces.append(waypoints[last:])
        return np.concatenate(pieces)


def _max_step(poses: np.ndarray, rotation_radius: float) -> float:
    if len(poses) < 2:
        return 0.0
    delta = np.diff(poses, axis=0)
    turn = np.abs((delta[:, 2] + np.pi) % (2 * np.pi) - np.pi)
    return float(np.max(np.hypot(delta[:, 0], delta[:, 1]) + rotation_radius * turn))
