"""OMPL state spaces for benchmr's steer functions: a planner of the OMPL backend samples and searches nearest
neighbours in the OMPL space that matches the steer function's :class:`~benchmr.steering.base.NearestMetric`
(SE(2), Dubins or Reeds-Shepp), and checks every motion along the steer function's own curve (the bridge).
Units: metres and radians.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from ompl import base as ob

from benchmr.steering.base import NearestMetric, SteerFunction

if TYPE_CHECKING:
    from benchmr.environments.base import Bounds


def ompl_yaw(yaw: float) -> float:
    """``yaw`` (rad) wrapped to OMPL's SO(2) range [-pi, pi); OMPL rejects +pi as out of bounds."""
    wrapped = math.remainder(float(yaw), 2.0 * math.pi)
    return -math.pi if wrapped >= math.pi else wrapped


def set_pose(state: Any, pose: np.ndarray) -> Any:
    """Write pose ``(x m, y m, yaw rad)`` into an OMPL SE2 state (yaw wrapped to [-pi, pi)); returns the state."""
    state.setX(float(pose[0]))
    state.setY(float(pose[1]))
    state.setYaw(ompl_yaw(pose[2]))
    return state


def get_pose(state: Any) -> tuple[float, float, float]:
    """The ``(x m, y m, yaw rad)`` of an OMPL SE2 state, yaw wrapped to [-pi, pi)."""
    return state.getX(), state.getY(), ompl_yaw(state.getYaw())


def pose_array(state: Any) -> np.ndarray:
    """The pose of an OMPL SE2 state as a float64 ``(3,)`` array (yaw as OMPL holds it, in [-pi, pi])."""
    return np.array((state.getX(), state.getY(), state.getYaw()))


def metric_space(metric: NearestMetric) -> Any:
    """A new OMPL state space (without bounds) measuring distances as ``metric`` says."""
    if metric.kind == "se2":
        return ob.SE2StateSpace()
    radius = metric.turning_radius
    if radius is None or not (math.isfinite(radius) and radius > 0):
        raise ValueError(f"nearest metric {metric.kind}: needs a finite turning radius > 0 (m), got {radius!r}")
    if metric.kind == "dubins":
        return ob.DubinsStateSpace(float(radius), False)
    if metric.kind == "reeds_shepp":
        return ob.ReedsSheppStateSpace(float(radius))
    raise ValueError(f"nearest metric: unknown kind {metric.kind!r}; expected se2, dubins or reeds_shepp")


def state_space(steer: SteerFunction, bounds: Bounds | None = None) -> Any:
    """A new OMPL space of ``steer``'s nearest-neighbour metric, with x/y bounds (m) set when given.

    Each call returns a fresh space. Call it only inside the run's child process.
    """
    space = metric_space(steer.nearest_metric)
    if bounds is not None:
        if not (bounds.x_max > bounds.x_min and bounds.y_max > bounds.y_min):
            raise ValueError(f"steer {steer.name}: state-space bounds must have positive extent, got {bounds}")
        real_bounds = ob.RealVectorBounds(2)
        real_bounds.setLow(0, bounds.x_min)
        real_bounds.setHigh(0, bounds.x_max)
        real_bounds.setLow(1, bounds.y_min)
        real_bounds.setHigh(1, bounds.y_max)
        space.setBounds(real_bounds)
    return space
