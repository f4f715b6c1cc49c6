"""What a planner returns as its path, in one of two kinds, and how each kind is densified and evaluated.

* :class:`WaypointPath`: poses joined by the run's steer function (sampling-based planners). Densified by
  sampling the steer function's curve between consecutive waypoints; evaluated on the path resampled as
  OMPL's ``PathGeometric::interpolate(500)`` does, as Bench-MR evaluates its metrics.
* :class:`Trajectory`: a dense sequence of poses with a driving direction each (lattice primitives,
  forward-propagated controls), evaluated as it is, never re-steered. Densified by straight segments between
  consecutive poses (heading turned along the shortest arc).

A waypoint path's record also stores each edge's curve (:func:`edge_records`): the steer function's word and
pieces between the exact waypoints, so that the stored path is the path that was checked.

Units: metres and radians; a pose is a row ``(x, y, yaw)``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from benchmr.geometry import as_path
from benchmr.steering.base import SteerFunction
from benchmr.steering.linear import LinearSteer

#: Bench-MR evaluates its metrics on the path interpolated to this many states (``PathGeometric::interpolate``)
EVALUATION_STATES = 500

PathKind = Literal["waypoints", "trajectory"]


@dataclass(frozen=True, eq=False)
class WaypointPath:
    """Waypoints ``(N, 3)`` joined by the run's steer function."""

    waypoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    kind: PathKind = field(default="waypoints", init=False)
    #: the last steer function's evaluation states (read-only), computed once: a planner's final cost and the
    #: record's metrics are both taken on them
    _evaluated: list[tuple[SteerFunction, np.ndarray]] = field(default_factory=list, init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "waypoints", as_path(self.waypoints))

    def __getstate__(self) -> dict[str, object]:
        return {**self.__dict__, "_evaluated": []}  # a path crosses processes without the steer function

    @property
    def poses(self) -> np.ndarray:
        """The poses that define the path (its waypoints)."""
        return self.waypoints

    def densify(self, steer: SteerFunction, max_step: float, rotation_radius: float) -> np.ndarray:
        return steer.densify(self.waypoints, max_step, rotation_radius)

    def evaluation_states(self, steer: SteerFunction) -> np.ndarray:
        """The path resampled along ``steer`` to about 500 states (read-only; computed once per steer function)."""
        for known, states in self._evaluated:
            if known is steer:
                return states
        states = steer.resample(self.waypoints, EVALUATION_STATES)
        states.setflags(write=False)
        self._evaluated[:] = [(steer, states)]
        return states


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A dense ``(N, 3)`` pose sequence with a driving direction (+1 forward, −1 reverse) per pose."""

    poses: np.ndarray
    directions: np.ndarray | None = None
    kind: PathKind = field(default="trajectory", init=False)

    def __post_init__(self) -> None:
        poses = as_path(self.poses)
        object.__setattr__(self, "poses", poses)
        directions = np.ones(len(poses)) if self.directions is None else np.asarray(self.directions, dtype=float)
        if directions.shape != (len(poses),) or not np.all(np.abs(directions) == 1.0):
            raise ValueError(f"trajectory: directions must be {len(poses)} values of +1 or -1, got {directions!r}")
        object.__setattr__(self, "directions", directions)

    def densify(self, steer: SteerFunction, max_step: float, rotation_radius: float) -> np.ndarray:
        """Straight segments between consecutive poses, sampled rotation-aware; ``steer`` is not used."""
        return _STRAIGHT.densify(self.poses, max_step, rotation_radius)

    def evaluation_states(self, steer: SteerFunction) -> np.ndarray:
        """The trajectory itself; ``steer`` is not used."""
        return self.poses.copy()


Path = WaypointPath | Trajectory

def describes_its_curves(steer: SteerFunction) -> bool:
    """Whether ``steer``'s :meth:`~SteerFunction.pieces` describe the curves it samples: defined, and by a class at
    least as derived as those of the methods that define its curves (a plug-in subclass that changes its curves
    but inherits ``pieces`` does not)."""
    cls = type(steer)

    def owner(name: str) -> type:
        return next(k for k in cls.__mro__ if name in vars(k))

    pieces = owner("pieces")
    curve_methods = [name for name in ("kernel", "distance", "interpolate", "curve") if hasattr(cls, name)]
    return pieces is not SteerFunction and all(issubclass(pieces, owner(name)) for name in curve_methods)


def edge_records(steer: SteerFunction, waypoints: np.ndarray) -> list[dict[str, Any]] | None:
    """Each edge's curve between consecutive ``waypoints`` (exact, not rounded) as the record stores it.

    An edge is ``{steer, start, end, distance, word, parameters, pieces}``: the steer function's name, the exact
    end poses, its distance (m; null when infinite), and :meth:`SteerFunction.pieces` (``word`` and ``pieces``
    null for an edge without a curve). None when the steer function does not describe its curves (a plug-in's
    default): then the record's trajectory is the authoritative path.
    """
    if not describes_its_curves(steer):
        return None
    waypoints = as_path(waypoints)
    edges = []
    for a, b in itertools.pairwise(waypoints):
        curve = steer.pieces(a, b)
        distance = float(steer.distance(a, b))
        edges.append({
            "steer": steer.name,
            "start": [float(v) for v in a],
            "end": [float(v) for v in b],
            "distance": distance if math.isfinite(distance) else None,
            "word": None if curve is None else curve.word,
            "parameters": None if curve is None else {k: float(v) for k, v in curve.parameters.items()},
            "pieces": None if curve is None else [piece.to_record() for piece in curve.pieces],
        })
    return edges


_STRAIGHT = LinearSteer()
