"""The steer-function interface: the local curve (extend function) between two poses.

Units: metres and radians. A curve is sampled as an ``(N, 3)`` array of poses, both ends included.

Two layers:

* :class:`SteerFunction` is what every part of benchmr sees: ``distance``, ``interpolate`` and the sampling built
  on them (``curve``, ``densify``, ``resample``).
* :class:`CompiledSteer` is a steer function of benchmr's own whose curves come from numba kernels
  (:class:`SteerKernel`); native planners and the planning core's motion check call those kernels from compiled
  code, never Python per state.

A steer function of benchmr's own also says what its curve a→b *is* (:meth:`SteerFunction.pieces`): the word and
its pieces (:class:`CurvaturePiece`, :class:`PosePiece`) that an independent tool integrates to rebuild the same
curve, computed by the same kernels the motion check samples; the run record stores them per edge.

Every steer function names the OMPL-free description of the metric an OMPL planner should sample and search
nearest neighbours in (:class:`NearestMetric`); only the OMPL backend turns it into an OMPL state space.
"""

from __future__ import annotations

import itertools
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import Any, Literal, NamedTuple

import numpy as np

from benchmr.geometry import as_path

#: the state spaces a sampling backend may search nearest neighbours in
MetricKind = Literal["se2", "dubins", "reeds_shepp"]


class NearestMetric(NamedTuple):
    """The metric a sampling-based backend samples and searches nearest neighbours in, for one steer function.

    Attributes:
        kind: ``se2`` (‖Δp‖ + 0.5·|Δθ|), ``dubins`` (forward shortest paths) or ``reeds_shepp``.
        turning_radius: for ``dubins`` and ``reeds_shepp`` (m); ``None`` for ``se2``.
        exact: whether this metric *is* the steer function's ``distance`` (then a backend may compute motion
            costs with its own implementation of the metric).
    """

    kind: MetricKind
    turning_radius: float | None = None
    exact: bool = False

    def describe(self) -> str:
        """E.g. ``reeds_shepp(r=4 m, exact)``, for records."""
        radius = "" if self.turning_radius is None else f"r={self.turning_radius:g} m"
        parts = [p for p in (radius, "exact" if self.exact else "approximates the steer distance") if p]
        return f"{self.kind}({', '.join(parts)})"


PieceType = Literal["L", "S", "R", "clothoid"]


class CurvaturePiece(NamedTuple):
    """A piece of a curve along which the curvature changes linearly with the distance driven.

    With ``s`` the distance driven into the piece (0 ≤ s ≤ |length|) and ``d`` the sign of ``length``, the pose
    follows ``x' = d·cos θ``, ``y' = d·sin θ``, ``θ' = d·κ(s)`` with ``κ(s) = curvature + sharpness·s``: a circular
    arc (``L``/``R``: sharpness 0), a straight (``S``: curvature and sharpness 0) or a clothoid.

    Attributes:
        type: ``L`` (left arc), ``S`` (straight), ``R`` (right arc) or ``clothoid``.
        length: the distance driven (m), negative when driven in reverse.
        curvature: the signed steering curvature at the piece's start (1/m, + left): a reversing left arc turns
            the heading clockwise.
        sharpness: the curvature's change per metre driven (1/m²).
    """

    type: PieceType
    length: float
    curvature: float
    sharpness: float = 0.0

    def to_record(self) -> dict[str, Any]:
        """The piece as the record stores it."""
        return {"type": self.type, "length": float(self.length), "curvature": float(self.curvature),
                "sharpness": float(self.sharpness)}


class PosePiece(NamedTuple):
    """Pose blends from the previous pose through each of ``ends`` in turn: in each, the position on a straight
    segment and the heading along its shortest arc, both at constant rates; the piece's fractions are shared among
    the blends in proportion to their straight lengths (one blend: the fraction is the blend's). ``linear``: one
    blend to the end pose; ``posq``: one blend per roll-out step, then the closing one to the end pose.

    Attributes:
        ends: the poses ``(x m, y m, yaw rad)`` the blends end at, the last one the curve's end.
    """

    ends: tuple[tuple[float, float, float], ...]

    def to_record(self) -> dict[str, Any]:
        """The piece as the record stores it."""
        return {"type": "poses", "ends": [[float(v) for v in end] for end in self.ends]}


Piece = CurvaturePiece | PosePiece


class CurvePieces(NamedTuple):
    """What a steer function's curve a→b is: driven from ``a``, its pieces in order end at ``b`` (to rounding; the
    kernels then set the last pose to ``b`` exactly, as OMPL does).

    Attributes:
        word: the steer function's name of the curve's word (e.g. Reeds-Shepp ``L+R-S-L-``), or None.
        pieces: the pieces (see :class:`CurvaturePiece`, :class:`PosePiece`).
        parameters: the values that define the curve family (turning radius m, κ 1/m, σ 1/m², gains, ...).
    """

    word: str | None
    pieces: Sequence[Piece]
    parameters: dict[str, float]


class SteerKernel(NamedTuple):
    """The compiled form of a steer function: numba ``@njit`` functions over float64 arrays (m, rad).

    Attributes:
        distance: ``(a f8[3], b f8[3], params f8[:]) -> float``, the length of the curve a→b (m); ``inf`` when
            there is none.
        interpolate: ``(a, b, fractions f8[:], params) -> f8[:, 3]``, the poses at the given fractions in
            [0, 1] of the curve's length; fraction 0 is exactly ``a`` and 1 exactly ``b``.
        sample: ``(a, b, max_step, rotation_radius, params) -> f8[:, 4]``, the curve sampled so that
            consecutive poses differ by at most ``max_step`` (m) of position change plus ``rotation_radius`` (m)
            × heading change (rad); rows ``(x, y, yaw, direction)``, direction +1 forward or −1 reverse (the
            direction of travel arriving at the pose; the first row takes the first piece's); first row exactly
            ``a``, last exactly ``b``.
        params: the parameters the three functions receive (turning radius, ...).
    """

    distance: Any
    interpolate: Any
    sample: Any
    params: np.ndarray


class SteerFunction(ABC):
    """A steer function. ``name`` is the public name (the YAML file's name)."""

    name: str = "abstract"
    #: whether curves may drive backwards (cusps are possible)
    reverses: bool = False
    #: whether ``distance(a, b) == distance(b, a)`` and the curve b→a is the reversed curve a→b
    symmetric: bool = True
    #: weight (m/rad) of heading change in ``distance``: 0 when the distance is the curve's path length
    heading_weight: float = 0.0

    @property
    def nearest_metric(self) -> NearestMetric:
        """The metric a sampling backend searches nearest neighbours in (default: SE(2), not exact)."""
        return NearestMetric("se2")

    @abstractmethod
    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        """Length of the curve from pose ``a`` to pose ``b`` (the planner's metric)."""

    @abstractmethod
    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        """Poses at the given fractions in [0, 1] of the curve from ``a`` to ``b``; ``(len(fractions), 3)``."""

    def pieces(self, a: np.ndarray, b: np.ndarray) -> CurvePieces | None:
        """The curve a→b as pieces an independent tool can drive (see :class:`CurvePieces`), computed by the same
        function the motion check samples; None when this steer function does not say (a plug-in's default) or
        when there is no curve a→b."""
        return None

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


class CompiledSteer(SteerFunction):
    """A steer function of benchmr's own: every method runs its numba kernels (see :class:`SteerKernel`).

    Subclasses implement :meth:`kernel`; ``distance``, ``interpolate`` and ``curve`` follow from it.
    """

    @abstractmethod
    def kernel(self) -> SteerKernel:
        """The compiled kernels and their parameters (cheap: called once per problem)."""

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        kernel = self.kernel()
        return float(kernel.distance(as_pose(a), as_pose(b), kernel.params))

    def interpolate(self, a: np.ndarray, b: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        kernel = self.kernel()
        fractions = np.ascontiguousarray(np.asarray(fractions, dtype=float).reshape(-1))
        return np.asarray(kernel.interpolate(as_pose(a), as_pose(b), fractions, kernel.params))

    def curve(self, a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float = 0.0) -> np.ndarray:
        """The kernel's own sampling (one curve computation), poses only."""
        kernel = self.kernel()
        samples = kernel.sample(as_pose(a), as_pose(b), float(max_step), float(rotation_radius), kernel.params)
        return np.ascontiguousarray(samples[:, :3])


def positive_length(value: object, key: str, who: str) -> float:
    """``value`` as a finite length > 0 (m); ``ValueError`` naming ``who`` and ``key`` otherwise."""
    try:
        length = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        length = math.nan
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"steer {who}: {key} must be a finite number > 0 (m), got {value!r}")
    return length


def as_pose(value: np.ndarray) -> np.ndarray:
    """``value`` as a contiguous float64 pose ``[x m, y m, yaw rad]``; ``ValueError`` for another shape."""
    pose = np.ascontiguousarray(value, dtype=np.float64).reshape(-1)
    if pose.shape != (3,):
        raise ValueError(f"a pose is [x, y, yaw] (m, m, rad), got shape {np.shape(value)}")
    return pose


def max_step(poses: np.ndarray, rotation_radius: float) -> float:
    """The largest rotation-aware step between consecutive poses: ‖Δp‖ + ``rotation_radius``·|Δθ| (m)."""
    return _max_step(np.asarray(poses, dtype=float), rotation_radius)


def _max_step(poses: np.ndarray, rotation_radius: float) -> float:
    if len(poses) < 2:
        return 0.0
    delta = np.diff(poses, axis=0)
    turn = np.abs((delta[:, 2] + np.pi) % (2 * np.pi) - np.pi)
    return float(np.max(np.hypot(delta[:, 0], delta[:, 1]) + rotation_radius * turn))
