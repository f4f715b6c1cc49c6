"""Bench-MR's two forward-propagation models (``forwardpropagation``), with their bounds and defaults.

* **kinematic car**: state (x m, y m, θ rad), controls (v m/s, δ rad): ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan δ / L.
* **kinematic single track** (CommonRoad KS): state (x, y, θ, v m/s, δ rad), controls (a m/s², δ̇ rad/s):
  the same kinematics, with v̇ = a and δ̇ integrated from the controls; v and δ stay inside their bounds at every
  instant (an actuator at its limit stops: the derivative pushing outwards is 0). The integrator solves v and δ
  exactly at every RK4 stage and splits a step where one reaches its bound, so no stage drives faster or steers
  harder than the bounds allow (:func:`benchmr.dynamics.integrate.rk4_step`).

Bench-MR's defaults: every control (and the single-track's v and δ) in [-1.5, 1.5], wheelbase L = 1.1 m (the
car robot's), OMPL's ODE integration step 0.01 s. Each model is integrated with RK4 at that fixed step
(:mod:`benchmr.dynamics.integrate`), compiled with numba.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from benchmr.dynamics.equations import CAR, SINGLE_TRACK
from benchmr.dynamics.integrate import integrate

#: Bench-MR's bound of every control and of the single-track's v and δ
BENCHMR_BOUND = 1.5
#: OMPL's default ODE integration step (s), which Bench-MR keeps
INTEGRATION_STEP = 0.01


class ModelKernel(NamedTuple):
    """A model's compiled form, for native planners (see :mod:`benchmr.dynamics.integrate`).

    Attributes:
        kind: the model's equations (:data:`~benchmr.dynamics.equations.CAR` or ``SINGLE_TRACK``).
        params: the model's parameters (wheelbase first).
        control_low, control_high: the control bounds (one value per control).
        integration_step: the fixed RK4 step (s).
        state_dim: the number of state components (3 or 5).
    """

    kind: int
    params: np.ndarray
    control_low: np.ndarray
    control_high: np.ndarray
    integration_step: float
    state_dim: int


def _interval(value: Sequence[float], what: str, model: str) -> tuple[float, float]:
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"model {model}: {what} must be [low, high], got {value!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"model {model}: {what} must be finite with low < high, got {value!r}")
    return low, high


class Model:
    """A forward-propagation model: state and control names, bounds and the compiled integrator.

    Attributes:
        name: the model's public name.
        state_names, control_names: what each component is, with its unit.
        wheelbase: L (m).
        integration_step: the fixed RK4 step (s).
    """

    name = "abstract"
    state_names: tuple[str, ...] = ()
    control_names: tuple[str, ...] = ()

    def __init__(self, wheelbase: float, integration_step: float, control_low: np.ndarray,
                 control_high: np.ndarray, params: np.ndarray, kind: int) -> None:
        if not (math.isfinite(wheelbase) and wheelbase > 0):
            raise ValueError(f"model {self.name}: wheelbase must be a finite number > 0 (m), got {wheelbase!r}")
        if not (math.isfinite(integration_step) and integration_step > 0):
            raise ValueError(f"model {self.name}: integration_step must be a finite number > 0 (s), "
                             f"got {integration_step!r}")
        self.wheelbase = float(wheelbase)
        self.integration_step = float(integration_step)
        self._kernel = ModelKernel(kind, params, control_low, control_high, self.integration_step,
                                   len(self.state_names))

    @property
    def state_dim(self) -> int:
        return len(self.state_names)

    @property
    def control_dim(self) -> int:
        return len(self.control_names)

    @property
    def control_low(self) -> np.ndarray:
        return self._kernel.control_low

    @property
    def control_high(self) -> np.ndarray:
        return self._kernel.control_high

    @property
    def max_steering_angle(self) -> float:
        """The largest |δ| the model can hold (rad)."""
        raise NotImplementedError

    @property
    def min_turning_radius(self) -> float:
        """L / tan(max |δ|) (m): the tightest circle the model drives."""
        return self.wheelbase / math.tan(self.max_steering_angle)

    def kernel(self) -> ModelKernel:
        return self._kernel

    def initial_state(self, pose: Sequence[float] | np.ndarray) -> np.ndarray:
        """The state at rest at ``pose`` (x, y, θ): further components 0 (as Bench-MR sets start and goal)."""
        state = np.zeros(self.state_dim)
        state[:3] = np.asarray(pose, dtype=float)[:3]
        return state

    def speeds(self, states: np.ndarray, control: np.ndarray) -> np.ndarray:
        """The signed speed v (m/s) at each of ``states`` ``(N, dim)`` under ``control`` (its sign is the
        driving direction)."""
        raise NotImplementedError

    def propagate(self, state: Sequence[float] | np.ndarray, control: Sequence[float] | np.ndarray,
                  duration: float) -> np.ndarray:
        """The states ``(n + 1, dim)`` of ``duration`` s under constant ``control`` (RK4 at the integration step;
        row 0 is ``state``). Controls outside their bounds are refused (``ValueError``)."""
        u = np.ascontiguousarray(control, dtype=np.float64)
        x = np.ascontiguousarray(state, dtype=np.float64)
        if u.shape != (self.control_dim,) or x.shape != (self.state_dim,):
            raise ValueError(f"model {self.name}: state has {self.state_dim} and control {self.control_dim} "
                             f"components, got {x.shape} and {u.shape}")
        if np.any(u < self.control_low) or np.any(u > self.control_high):
            raise ValueError(f"model {self.name}: control {u.tolist()} outside its bounds "
                             f"[{self.control_low.tolist()}, {self.control_high.tolist()}]")
        if not (math.isfinite(duration) and duration > 0):
            raise ValueError(f"model {self.name}: duration must be > 0 s, got {duration!r}")
        k = self._kernel
        return np.asarray(integrate(k.kind, x, u, float(duration), k.integration_step, k.params))

    def describe(self) -> dict[str, Any]:
        """The model's configuration, for records."""
        return {"model": self.name, "wheelbase": self.wheelbase, "integration_step": self.integration_step,
                "state": list(self.state_names), "controls": list(self.control_names),
                "control_low": self.control_low.tolist(), "control_high": self.control_high.tolist()}


class KinematicCarModel(Model):
    """The kinematic car: state (x, y, θ), controls (v, δ) within ``speed`` and ``steering_angle``."""

    name = "kinematic_car"
    state_names = ("x m", "y m", "yaw rad")
    control_names = ("v m/s", "delta rad")

    def __init__(self, wheelbase: float = 1.1, speed: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 steering_angle: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 integration_step: float = INTEGRATION_STEP) -> None:
        v = _interval(speed, "speed", self.name)
        delta = _interval(steering_angle, "steering_angle", self.name)
        if not max(abs(delta[0]), abs(delta[1])) < math.pi / 2:
            raise ValueError(f"model {self.name}: steering_angle must lie inside (-pi/2, pi/2) rad, got "
                             f"{list(steering_angle)!r}")
        super().__init__(float(wheelbase), float(integration_step), np.array([v[0], delta[0]]),
                         np.array([v[1], delta[1]]), np.array([float(wheelbase)]), CAR)

    @property
    def max_steering_angle(self) -> float:
        return float(max(abs(self.control_low[1]), abs(self.control_high[1])))

    def speeds(self, states: np.ndarray, control: np.ndarray) -> np.ndarray:
        return np.full(len(states), float(control[0]))


class KinematicSingleTrackModel(Model):
    """The kinematic single-track model: state (x, y, θ, v, δ) with v within ``speed`` and δ within
    ``steering_angle``; controls (a, δ̇) within ``acceleration`` and ``steering_rate``."""

    name = "kinematic_single_track"
    state_names = ("x m", "y m", "yaw rad", "v m/s", "delta rad")
    control_names = ("a m/s^2", "delta_rate rad/s")

    def __init__(self, wheelbase: float = 1.1, speed: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 steering_angle: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 acceleration: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 steering_rate: Sequence[float] = (-BENCHMR_BOUND, BENCHMR_BOUND),
                 integration_step: float = INTEGRATION_STEP) -> None:
        v = _interval(speed, "speed", self.name)
        delta = _interval(steering_angle, "steering_angle", self.name)
        a = _interval(acceleration, "acceleration", self.name)
        rate = _interval(steering_rate, "steering_rate", self.name)
        if not max(abs(delta[0]), abs(delta[1])) < math.pi / 2:
            raise ValueError(f"model {self.name}: steering_angle must lie inside (-pi/2, pi/2) rad, got "
                             f"{list(steering_angle)!r}")
        if not (v[0] <= 0.0 <= v[1] and delta[0] <= 0.0 <= delta[1]):
            raise ValueError(f"model {self.name}: speed and steering_angle must include 0 (the state at rest), "
                             f"got {list(speed)!r} and {list(steering_angle)!r}")
        self.speed_bounds = v
        self.steering_bounds = delta
        params = np.array([float(wheelbase), v[0], v[1], delta[0], delta[1]])
        super().__init__(float(wheelbase), float(integration_step), np.array([a[0], rate[0]]),
                         np.array([a[1], rate[1]]), params, SINGLE_TRACK)

    @property
    def max_steering_angle(self) -> float:
        return float(max(abs(self.steering_bounds[0]), abs(self.steering_bounds[1])))

    def speeds(self, states: np.ndarray, control: np.ndarray) -> np.ndarray:
        return np.asarray(states, dtype=float)[:, 3].copy()

    def describe(self) -> dict[str, Any]:
        described = super().describe()
        described.update(speed=list(self.speed_bounds), steering_angle=list(self.steering_bounds))
        return described
