"""An independent rebuild of a record's edges (importable as ``steering.rebuild_edges``): it shares no code with
benchmr's kernels. Arcs and straights in closed form, clothoids by adaptive quadrature (scipy), pose blends by
linear interpolation. Units: metres and radians.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.integrate import quad

from benchmr.steering.reeds_shepp import ZERO

#: the sampling step (m) the comparisons sample the motion check's curves at
STEP = 0.25

Pose = tuple[float, float, float]


def wrap(angle: Any) -> Any:
    """``angle`` (rad) in [-π, π)."""
    return (np.asarray(angle) + math.pi) % (2 * math.pi) - math.pi


# --- the independent rebuild --------------------------------------------------------------------------------------


def _drive(pose: Pose, piece: dict[str, Any], s: float) -> Pose:
    """The pose after driving ``s`` m (0 ≤ s ≤ |length|) into a curvature piece from ``pose``."""
    x0, y0, th0 = pose
    d = -1.0 if piece["length"] < 0 else 1.0
    k0, sharp = piece["curvature"], piece["sharpness"]

    def heading(w: float) -> float:
        return th0 + d * (k0 * w + 0.5 * sharp * w * w)

    th = heading(s)
    if sharp == 0.0 and k0 == 0.0:
        return x0 + d * s * math.cos(th0), y0 + d * s * math.sin(th0), th
    if sharp == 0.0:
        return x0 + (math.sin(th) - math.sin(th0)) / k0, y0 - (math.cos(th) - math.cos(th0)) / k0, th
    cx = quad(lambda w: math.cos(heading(w)), 0.0, s, epsabs=1e-11, epsrel=1e-11, limit=200)[0]
    cy = quad(lambda w: math.sin(heading(w)), 0.0, s, epsabs=1e-11, epsrel=1e-11, limit=200)[0]
    return x0 + d * cx, y0 + d * cy, th


def _blend(p: Sequence[float], q: Sequence[float], t: float) -> Pose:
    return p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * float(wrap(q[2] - p[2]))


class Rebuilt:
    """One stored edge, rebuilt from its start pose and pieces alone."""

    def __init__(self, edge: dict[str, Any]) -> None:
        self.start: Pose = tuple(edge["start"])  # type: ignore[assignment]
        self.pieces: list[dict[str, Any]] = edge["pieces"]
        self.radius = float((edge["parameters"] or {}).get("turning_radius", 0.0))
        self.blends = bool(self.pieces) and self.pieces[0]["type"] == "poses"
        if self.blends:  # one piece of blends; below, each blend counts as a piece
            [piece] = self.pieces
            self.joints = [self.start, *(tuple(end) for end in piece["ends"])]
            self.spans = [math.hypot(q[0] - p[0], q[1] - p[1]) for p, q in itertools.pairwise(self.joints)]
        else:
            self.spans = [abs(p["length"]) for p in self.pieces]
            self.joints = [self.start]
            for piece, span in zip(self.pieces, self.spans, strict=True):
                self.joints.append(_drive(self.joints[-1], piece, span))

    def at(self, piece: int, t: float) -> Pose:
        """The pose at fraction ``t`` of piece ``piece``."""
        if self.blends:
            return _blend(self.joints[piece], self.joints[piece + 1], t)
        return _drive(self.joints[piece], self.pieces[piece], t * self.spans[piece])

    def at_fractions(self, fractions: Sequence[float] | np.ndarray) -> np.ndarray:
        """Poses at fractions of the whole curve (the pieces share it by their lengths; one blend: by t)."""
        total = sum(self.spans)
        if not self.pieces:
            return np.array([self.start] * len(fractions))
        if total == 0.0:
            return np.array([self.at(0, f) for f in fractions])
        out = []
        for f in fractions:
            s, j = f * total, 0
            while j < len(self.spans) - 1 and s > self.spans[j]:
                s -= self.spans[j]
                j += 1
            out.append(self.at(j, min(s / self.spans[j], 1.0) if self.spans[j] > 0 else 0.0))
        return np.array(out)

    def sampled_as_checked(self, piecewise: bool, count: int) -> np.ndarray:
        """The poses the motion check samples: ``count`` equal steps of the curve, or each piece in steps of at
        most STEP (skipping pieces no longer than OMPL's zero, in turning radii); a curve of length 0 has its
        two ends."""
        if not piecewise or (not self.blends and sum(self.spans) == 0.0):
            return self.at_fractions(np.arange(count + 1) / count)
        shortest = 0.0 if self.blends else ZERO * self.radius
        poses = [self.start]
        for j, span in enumerate(self.spans):
            if span > shortest:
                steps = max(1, math.ceil(span / STEP))
                poses.extend(self.at(j, k / steps) for k in range(1, steps + 1))
        return np.array(poses)


def pose_error(p: np.ndarray, q: np.ndarray) -> float:
    """The largest position (m) or heading (rad) difference between two pose sequences."""
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    assert p.shape == q.shape, (p.shape, q.shape)
    return max(float(np.max(np.hypot(p[:, 0] - q[:, 0], p[:, 1] - q[:, 1]))),
               float(np.max(np.abs(wrap(p[:, 2] - q[:, 2])))))
