"""Measurements of OMPL itself for ``benchmr-bench`` (reached through :meth:`OmplBackend.measure`, so that no module
outside the backend imports OMPL): how fast OMPL's own state spaces steer, called through the wheel.

OMPL is called from Python through the wheel, so every time includes the binding's cost of each call; the same
loop over OMPL's ``SE2StateSpace.distance`` (a few arithmetic operations) measures that cost in the same run.
"""

from __future__ import annotations

import math
import time
from typing import NamedTuple

import numpy as np
from ompl import base as ob

from benchmr.backends.ompl.steering import set_pose

#: the wheel's spaces that ``steer_times`` measures, by name
SPACES = ("dubins", "reeds_shepp", "se2 (binding cost)")


class Timing(NamedTuple):
    """One timed loop: ``calls`` calls took ``cpu_s`` of this process's CPU time and ``wall_s`` of wall-clock time;
    ``poses`` poses were made (0 for distances)."""

    calls: int
    cpu_s: float
    wall_s: float
    poses: int = 0


def _space(name: str, turning_radius: float) -> object:
    if name == "dubins":
        return ob.DubinsStateSpace(float(turning_radius), False)
    if name == "reeds_shepp":
        return ob.ReedsSheppStateSpace(float(turning_radius))
    return ob.SE2StateSpace()


def steer_times(starts: np.ndarray, goals: np.ndarray, turning_radius: float, curves: int,
                step: float) -> dict[str, tuple[Timing, Timing | None]]:
    """For each of ``SPACES`` (Dubins forward only and Reeds-Shepp of ``turning_radius`` m, and SE(2)): the time of
    ``distance`` over the pose pairs ``starts[i]``→``goals[i]`` (rows x m, y m, yaw rad), and (not for SE(2)) of
    the curve of each of the first ``curves`` pairs sampled every ``step`` m (its length, then ``interpolate`` at
    each inner fraction, as a motion check through the wheel does); states are allocated before the clocks start."""
    times: dict[str, tuple[Timing, Timing | None]] = {}
    for name in SPACES:
        space = _space(name, turning_radius)
        pairs = [(set_pose(space.allocState(), a), set_pose(space.allocState(), b))  # type: ignore[attr-defined]
                 for a, b in zip(starts, goals, strict=True)]
        distance = space.distance  # type: ignore[attr-defined]
        distance(*pairs[0])
        cpu, wall = time.process_time(), time.perf_counter()
        for a, b in pairs:
            distance(a, b)
        distances = Timing(len(pairs), time.process_time() - cpu, time.perf_counter() - wall)
        sampled = None
        if name != "se2 (binding cost)":
            interpolate, out = space.interpolate, space.allocState()  # type: ignore[attr-defined]
            poses = 0
            cpu, wall = time.process_time(), time.perf_counter()
            for a, b in pairs[:curves]:
                count = max(1, math.ceil(distance(a, b) / step))
                for k in range(1, count):
                    interpolate(a, b, k / count, out)
                poses += count + 1
            sampled = Timing(min(curves, len(pairs)), time.process_time() - cpu, time.perf_counter() - wall, poses)
        times[name] = (distances, sampled)
    return times
