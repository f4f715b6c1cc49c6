"""Steer functions backed by OMPL's SE(2)-type state spaces: linear (SE2), Dubins and Reeds-Shepp.

``distance`` and ``interpolate`` call the OMPL state space itself, so they agree exactly with what the OMPL
planners and the PathSimplifier compute. The OMPL space is created lazily on first use and never pickled: a steer
function is built in the parent process from YAML, and the parent must not create OMPL objects (a forked child
could then not seed OMPL). Units: metres and radians.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from typing import TYPE_CHECKING, Any

import numpy as np

from benchmr.steering.base import SteerFunction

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


class OmplSteerFunction(SteerFunction):
    """A steer function whose curves are those of an OMPL state space (a subclass of ``SE2StateSpace``)."""

    def __init__(self) -> None:
        self._space: Any = None

    @abstractmethod
    def _new_space(self) -> Any:
        """A new OMPL state space of this steer function, without bounds."""

    def ompl_state_space(self, bounds: Bounds | None = None) -> Any:
        """A new OMPL state space for a planner or smoother, with x/y bounds (m) set when given.

        Each call returns a fresh space (never the steer function's private one), so a planner's bounds never
        leak into ``distance``/``interpolate``. Call it only inside the run's child process.
        """
        from ompl import base as ob

        space = self._new_space()
        if bounds is not None:
            if not (bounds.x_max > bounds.x_min and bounds.y_max > bounds.y_min):
                raise ValueError(f"steer {self.name}: state-space bounds must have positive extent, got {bounds}")
            real_bounds = ob.RealVectorBounds(2)
            real_bounds.setLow(0, bounds.x_min)
            real_bounds.setHigh(0, bounds.x_max)
            real_bounds.setLow(1, bounds.y_min)
            real_bounds.setHigh(1, bounds.y_max)
            space.setBounds(real_bounds)
        return space

    @property
    def _own_space(self) -> Any:
        if self._space is None:
            self._space = self._new_space()
        return self._space

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        """OMPL's state-space distance from pose ``a`` to pose ``b`` (m for Dubins/Reeds-Shepp; see each class)."""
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


class LinearSteer(OmplSteerFunction):
    """Straight lines with the heading turned along the shortest arc (OMPL ``SE2StateSpace``).

    ``distance`` is OMPL's weighted SE(2) metric ``‖Δp‖ + 0.5·|Δθ|`` (m + 0.5 m/rad × rad), not a path length.
    """

    name = "linear"
    reverses = False
    symmetric = True

    def _new_space(self) -> Any:
        from ompl import base as ob

        return ob.SE2StateSpace()


class _TurningRadiusSteer(OmplSteerFunction):
    def __init__(self, turning_radius: float) -> None:
        super().__init__()
        radius = float(turning_radius)
        if not (math.isfinite(radius) and radius > 0):
            raise ValueError(
                f"steer {self.name}: turning_radius must be a finite number > 0 (m), got {turning_radius!r}"
            )
        self.turning_radius = radius


class DubinsSteer(_TurningRadiusSteer):
    """Forward-only Dubins curves of minimum turning radius ``turning_radius`` (m) (OMPL ``DubinsStateSpace``).

    The distance is asymmetric: ``distance(a, b)`` is the shortest forward path a→b (m).
    """

    name = "dubins"
    reverses = False
    symmetric = False

    def _new_space(self) -> Any:
        from ompl import base as ob

        return ob.DubinsStateSpace(self.turning_radius, False)


class ReedsSheppSteer(_TurningRadiusSteer):
    """Reeds-Shepp curves (forward and reverse) of minimum turning radius ``turning_radius`` (m).

    Uses OMPL ``ReedsSheppStateSpace``; ``distance`` is the path length in metres.
    """

    name = "reeds_shepp"
    reverses = True
    symmetric = True

    def _new_space(self) -> Any:
        from ompl import base as ob

        return ob.ReedsSheppStateSpace(self.turning_radius)
