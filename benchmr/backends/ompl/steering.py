"""OMPL state spaces for benchmr's steer functions, and the OMPL-backed steer functions.

A planner of the OMPL backend samples and searches nearest neighbours in the OMPL space that matches the steer
function's :class:`~benchmr.steering.base.NearestMetric` (SE(2), Dubins or Reeds-Shepp). An
:class:`OmplSteerFunction` is a steer function whose curves *are* those of an OMPL space (its ``distance`` and
``interpolate`` call the space); the OMPL space is created lazily on first use and never pickled (a steer function
is built in the parent process from YAML, and the parent must not create OMPL objects: a forked child could then
not seed OMPL). Units: metres and radians.
"""

from __future__ import annotations

import math
from abc import abstractmethod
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
    """A new OMPL space for a planner or smoother using ``steer``, with x/y bounds (m) set when given.

    An :class:`OmplSteerFunction` brings its own space; any other steer function gets the space of its
    nearest-neighbour metric. Each call returns a fresh space. Call it only inside the run's child process.
    """
    space = steer.new_space() if isinstance(steer, OmplSteerFunction) else metric_space(steer.nearest_metric)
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


class OmplSteerFunction(SteerFunction):
    """A steer function whose curves are those of an OMPL state space (a subclass of ``SE2StateSpace``)."""

    def __init__(self) -> None:
        self._space: Any = None

    @abstractmethod
    def new_space(self) -> Any:
        """A new OMPL state space of this steer function, without bounds."""

    @property
    def _own_space(self) -> Any:
        if self._space is None:
            self._space = self.new_space()
        return self._space

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        """OMPL's state-space distance from pose ``a`` to pose ``b`` (m for Dubins/Reeds-Shepp)."""
        space = self._own_space
        return float(space.distance(set_pose(space.allocState(), a), set_pose(space.allocState(), b)))

    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        """Poses at ``fractions`` in [0, 1] along OMPL's curve a→b, yaw wrapped to [-pi, pi); ``(K, 3)``."""
        space = self._own_space
        start = set_pose(space.allocState(), a)
        end = set_pose(space.allocState(), b)
        out = space.allocState()
        fractions = np.asarray(fractions, dtype=float).reshape(-1)
        poses = np.empty((len(fractions), 3))
        for i, fraction in enumerate(fractions):
            space.interpolate(start, end, float(fraction), out)
            poses[i] = get_pose(out)
        return poses

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_space"] = None  # OMPL objects cannot be pickled; the copy re-creates its space lazily
        return state


class _TurningRadiusSteer(OmplSteerFunction):
    def __init__(self, turning_radius: float) -> None:
        super().__init__()
        radius = float(turning_radius)
        if not (math.isfinite(radius) and radius > 0):
            raise ValueError(
                f"steer {self.name}: turning_radius must be a finite number > 0 (m), got {turning_radius!r}"
            )
        self.turning_radius = radius


class OmplDubinsSteer(_TurningRadiusSteer):
    """Forward-only Dubins curves of minimum turning radius ``turning_radius`` (m) (OMPL ``DubinsStateSpace``).

    The distance is asymmetric: ``distance(a, b)`` is the shortest forward path a→b (m).
    """

    name = "dubins"
    reverses = False
    symmetric = False

    @property
    def nearest_metric(self) -> NearestMetric:
        return NearestMetric("dubins", self.turning_radius, exact=True)

    def new_space(self) -> Any:
        return ob.DubinsStateSpace(self.turning_radius, False)


class OmplReedsSheppSteer(_TurningRadiusSteer):
    """Reeds-Shepp curves (forward and reverse) of minimum turning radius ``turning_radius`` (m).

    Uses OMPL ``ReedsSheppStateSpace``; ``distance`` is the path length in metres.
    """

    name = "reeds_shepp"
    reverses = True
    symmetric = True

    @property
    def nearest_metric(self) -> NearestMetric:
        return NearestMetric("reeds_shepp", self.turning_radius, exact=True)

    def new_space(self) -> Any:
        return ob.ReedsSheppStateSpace(self.turning_radius)
