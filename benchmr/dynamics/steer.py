"""Forward-propagation models as options of the ``steer`` group.

A forward-propagation "steer" option is a model, not a two-pose steer function, but every part of benchmr that
sees the ``steer`` group expects a :class:`~benchmr.steering.base.SteerFunction`. So each model option is a
steer function that carries its model:

* its pose-to-pose curves are Reeds-Shepp curves of the model's minimum turning radius ``L / tan(max |δ|)``
  (compiled, as ``steer=reeds_shepp``, sampled piece by piece so that every cusp is a sample), with the
  Reeds-Shepp length as its distance. The kinematic car drives
  every such curve exactly (|v| at its bound, δ at 0 or ±max |δ|, v changing sign at a cusp), so a geometric
  planner with ``steer=kinematic_car`` plans paths the model can follow: it works meaningfully, with the
  model's turning radius. The single-track model cannot (its steering angle changes at a bounded rate, so it
  cannot follow a curvature jump): :attr:`PropagationSteer.drives_curves` is false, and geometric planners must
  refuse it (:func:`geometric_refusal`).
* ``model`` is the :class:`~benchmr.dynamics.models.Model` the forward-propagation planners (``fp_*``)
  integrate; their paths are :class:`~benchmr.core.path.Trajectory` objects of the integrated states, never
  re-steered, so the curves above play no part in them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit

from benchmr.dynamics.models import BENCHMR_BOUND, INTEGRATION_STEP, KinematicCarModel, KinematicSingleTrackModel, Model
from benchmr.steering.base import CompiledSteer, CurvePieces, NearestMetric, SteerFunction, SteerKernel
from benchmr.steering.reeds_shepp import (
    NO_PATH,
    ZERO,
    _pose_on,
    reeds_shepp_distance,
    reeds_shepp_interpolate,
    reeds_shepp_pieces,
    reeds_shepp_sample,
    reeds_shepp_word,
)


@njit(cache=True)
def piecewise_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float,
                     params: np.ndarray) -> np.ndarray:
    """The Reeds-Shepp curve a→b sampled piece by piece: every piece (arc or straight) in equal steps of at most
    ``max_step`` (m) of ‖Δp‖ + rotation_radius·|Δθ|, so that each joint between pieces, a cusp included, is a
    sample (the model's pose where it stops to reverse). Rows ``(x, y, yaw, direction)`` as
    :func:`~benchmr.steering.reeds_shepp.reeds_shepp_sample`, which it equals on single-piece curves."""
    radius = params[0]
    word_type, l0, l1, l2, l3, l4, total = reeds_shepp_word(a, b, radius)
    lengths = (l0, l1, l2, l3, l4)
    if not (total > 0.0 and total < NO_PATH):
        return reeds_shepp_sample(a, b, max_step, rotation_radius, params)
    counts = np.zeros(5, dtype=np.int64)
    for i in range(5):
        if abs(lengths[i]) > ZERO:
            counts[i] = max(1, math.ceil(abs(lengths[i]) * radius * (1.0 + rotation_radius / radius) / max_step))
    out = np.empty((counts.sum() + 1, 4))
    first = 1.0
    for i in range(5):
        if counts[i] > 0:
            first = 1.0 if lengths[i] > 0.0 else -1.0
            break
    out[0, 0], out[0, 1], out[0, 2], out[0, 3] = a[0], a[1], a[2], first
    row = 1
    done = 0.0
    for i in range(5):
        if counts[i] == 0:
            done += abs(lengths[i])
            continue
        for k in range(1, counts[i] + 1):
            fraction = (done + abs(lengths[i]) * k / counts[i]) / total
            out[row, 0], out[row, 1], out[row, 2], out[row, 3] = _pose_on(a, word_type, lengths, total,
                                                                          min(fraction, 1.0), radius)
            out[row, 3] = 1.0 if lengths[i] > 0.0 else -1.0
            row += 1
        done += abs(lengths[i])
    out[row - 1, 0], out[row - 1, 1], out[row - 1, 2] = b[0], b[1], b[2]
    return out


class PropagationSteer(CompiledSteer):
    """A forward-propagation model as a steer option (see the module doc).

    Its curves' radius is the model's (``curve_radius``, from the robot's wheelbase and the steering bound), not
    the robot's ``turning_radius``: the attribute has another name so that nothing mistakes one for the other.
    """

    name = "propagation"
    reverses = True
    symmetric = True
    #: whether the model can drive this steer function's curves (then geometric planners may plan with it)
    drives_curves = False

    def __init__(self, model: Model) -> None:
        self.model = model
        radius = model.min_turning_radius
        if not (math.isfinite(radius) and radius > 0):
            raise ValueError(f"steer {self.name}: the model's minimum turning radius L / tan(max |δ|) must be a "
                             f"finite number > 0 (m), got {radius!r}: give a steering_angle bound other than 0")
        self.curve_radius = float(radius)
        self._kernel = SteerKernel(reeds_shepp_distance, reeds_shepp_interpolate, piecewise_sample,
                                   np.array([self.curve_radius]))

    def kernel(self) -> SteerKernel:
        return self._kernel

    def pieces(self, a: np.ndarray, b: np.ndarray) -> CurvePieces | None:
        """The Reeds-Shepp word of radius ``curve_radius`` a geometric planner's motion a→b drives."""
        return reeds_shepp_pieces(a, b, self.curve_radius)

    @property
    def nearest_metric(self) -> NearestMetric:
        return NearestMetric("reeds_shepp", self.curve_radius, exact=True)


class KinematicCarSteer(PropagationSteer):
    """``steer=kinematic_car``: :class:`~benchmr.dynamics.models.KinematicCarModel`; curves it drives exactly."""

    name = "kinematic_car"
    drives_curves = True

    def __init__(self, wheelbase: float = 1.1, speed: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 steering_angle: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 integration_step: float = INTEGRATION_STEP) -> None:
        super().__init__(KinematicCarModel(wheelbase, speed, steering_angle, integration_step))


class KinematicSingleTrackSteer(PropagationSteer):
    """``steer=kinematic_single_track``: :class:`~benchmr.dynamics.models.KinematicSingleTrackModel`."""

    name = "kinematic_single_track"
    drives_curves = False

    def __init__(self, wheelbase: float = 1.1, speed: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 steering_angle: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 acceleration: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 steering_rate: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 integration_step: float = INTEGRATION_STEP) -> None:
        super().__init__(KinematicSingleTrackModel(wheelbase, speed, steering_angle, acceleration, steering_rate,
                                                   integration_step))


def propagation_model(steer: SteerFunction, planner: str) -> Model:
    """The model a forward-propagation planner integrates; ``ValueError`` (one line) for any other steer option."""
    if isinstance(steer, PropagationSteer):
        return steer.model
    raise ValueError(
        f"planner {planner} plans by forward propagation of a model: choose steer=kinematic_car or "
        f"steer=kinematic_single_track (got steer {steer.name!r}, a pose-to-pose steer function)"
    )


def geometric_refusal(steer: SteerFunction, planner: str) -> str | None:
    """Why a geometric (pose-to-pose) planner must refuse ``steer``, or None when it may plan with it."""
    if isinstance(steer, PropagationSteer) and not steer.drives_curves:
        return (f"planner {planner} joins poses by steer curves, which the {steer.model.name} model cannot drive "
                f"(its steering angle changes at a bounded rate): use a forward-propagation planner (fp_rrt, "
                f"fp_est, fp_kpiece, fp_sst, fp_pdst) with steer={steer.name}, or steer=kinematic_car")
    return None
