"""Fixed-step integration of a model's ODE with the classical fourth-order Runge-Kutta method (RK4), compiled.

A model is its ``kind`` (:mod:`benchmr.dynamics.equations`): ``derivative(kind, state, control, params)``, the
state's time derivative, and ``bound(kind, state, params)``, applied after every step (wraps the heading into
[-π, π) and keeps bounded state components inside their bounds). The two shipped models keep their bounds inside
every step, not only between steps: the car's controls are constant and within bounds, and the single track's
saturated speed and steering angle are solved exactly at every RK4 stage (:func:`_single_track_rk4`), so the
integrated poses obey the curvature and speed bounds up to RK4's error. SI units: m, rad, s.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.dynamics.equations import CAR, SINGLE_TRACK, bound, derivative, ramp, saturation_time, wrap


@njit(cache=True)
def _single_track_rates(yaw: float, v: float, delta: float, wheelbase: float) -> tuple[float, float, float]:
    """(ẋ, ẏ, θ̇) of the kinematic single track at heading ``yaw``, speed ``v`` and steering angle ``delta``."""
    return v * math.cos(yaw), v * math.sin(yaw), v * math.tan(delta) / wheelbase


@njit(cache=True)
def _car_rk4(state: np.ndarray, control: np.ndarray, dt: float, params: np.ndarray) -> np.ndarray:
    """The RK4 step of the kinematic car on scalars: θ̇ = v tan δ / L is constant over the step."""
    v = control[0]
    rate = v * math.tan(control[1]) / params[0]
    yaw = state[2]
    half = yaw + 0.5 * dt * rate
    full = yaw + dt * rate
    out = np.empty(3)
    out[0] = state[0] + (dt / 6.0) * (v * math.cos(yaw) + 2.0 * v * math.cos(half) + 2.0 * v * math.cos(half)
                                      + v * math.cos(full))
    out[1] = state[1] + (dt / 6.0) * (v * math.sin(yaw) + 2.0 * v * math.sin(half) + 2.0 * v * math.sin(half)
                                      + v * math.sin(full))
    out[2] = yaw + (dt / 6.0) * (6.0 * rate)
    return out


@njit(cache=True)
def _single_track_rk4(state: np.ndarray, control: np.ndarray, dt: float, params: np.ndarray) -> np.ndarray:
    """The step of the kinematic single-track model on scalars, with its bounds inside the step.

    v and δ are the saturated actuators' exact solutions (:func:`~benchmr.dynamics.equations.ramp`: linear in time
    until a bound, then constant), evaluated at every RK4 stage time, so no stage drives faster than the speed
    bound or steers beyond the steering bound. (x, y, θ) are integrated with RK4 over those inputs, in pieces split
    where v or δ reaches its bound (at most three pieces), so that the inputs are smooth inside each piece and RK4
    keeps its order."""
    x, y, yaw, v0, delta0 = state[0], state[1], state[2], state[3], state[4]
    wheelbase, v_low, v_high, delta_low, delta_high = params[0], params[1], params[2], params[3], params[4]
    accel, rate = control[0], control[1]
    first = min(saturation_time(v0, accel, v_low, v_high), saturation_time(delta0, rate, delta_low, delta_high))
    last = max(saturation_time(v0, accel, v_low, v_high), saturation_time(delta0, rate, delta_low, delta_high))
    breaks = (first if first < dt else dt, last if last < dt else dt, dt)
    begin = 0.0
    for end in breaks:
        h = end - begin
        if h <= 0.0:
            continue
        middle = begin + 0.5 * h
        v_a = ramp(v0, accel, v_low, v_high, begin)
        v_m = ramp(v0, accel, v_low, v_high, middle)
        v_e = ramp(v0, accel, v_low, v_high, end)
        d_a = ramp(delta0, rate, delta_low, delta_high, begin)
        d_m = ramp(delta0, rate, delta_low, delta_high, middle)
        d_e = ramp(delta0, rate, delta_low, delta_high, end)
        a = _single_track_rates(yaw, v_a, d_a, wheelbase)
        b = _single_track_rates(yaw + 0.5 * h * a[2], v_m, d_m, wheelbase)
        c = _single_track_rates(yaw + 0.5 * h * b[2], v_m, d_m, wheelbase)
        d = _single_track_rates(yaw + h * c[2], v_e, d_e, wheelbase)
        x += (h / 6.0) * (a[0] + 2.0 * b[0] + 2.0 * c[0] + d[0])
        y += (h / 6.0) * (a[1] + 2.0 * b[1] + 2.0 * c[1] + d[1])
        yaw += (h / 6.0) * (a[2] + 2.0 * b[2] + 2.0 * c[2] + d[2])
        begin = end
    out = np.empty(5)
    out[0], out[1], out[2] = x, y, yaw
    out[3] = ramp(v0, accel, v_low, v_high, dt)
    out[4] = ramp(delta0, rate, delta_low, delta_high, dt)
    return out


@njit(cache=True)
def rk4_step(kind: int, state: np.ndarray, control: np.ndarray, dt: float, params: np.ndarray) -> np.ndarray:
    """One RK4 step of ``dt`` seconds from ``state`` under the constant ``control``; a new array.

    The two models take scalar forms of the same arithmetic (no temporary arrays); any other kind the generic
    form over :func:`~benchmr.dynamics.equations.derivative`."""
    if kind == CAR:
        return _car_rk4(state, control, dt, params)
    if kind == SINGLE_TRACK:
        return _single_track_rk4(state, control, dt, params)
    n = state.shape[0]
    probe = np.empty(n)
    k1 = derivative(kind, state, control, params)
    for i in range(n):
        probe[i] = state[i] + 0.5 * dt * k1[i]
    k2 = derivative(kind, probe, control, params)
    for i in range(n):
        probe[i] = state[i] + 0.5 * dt * k2[i]
    k3 = derivative(kind, probe, control, params)
    for i in range(n):
        probe[i] = state[i] + dt * k3[i]
    k4 = derivative(kind, probe, control, params)
    out = np.empty(n)
    for i in range(n):
        out[i] = state[i] + (dt / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return out


@njit(cache=True)
def step_count(duration: float, step: float) -> int:
    """The number of equal integration steps, none longer than ``step`` s, that cover ``duration`` s (>= 1)."""
    return max(1, math.ceil(duration / step - 1e-9))


@njit(cache=True)
def integrate(kind: int, state: np.ndarray, control: np.ndarray, duration: float, step: float,
              params: np.ndarray) -> np.ndarray:
    """The states ``(n + 1, dim)`` of ``duration`` s under constant ``control``, in ``n`` equal RK4 steps of at
    most ``step`` s (see :func:`step_count`); row 0 is ``state``, each row after the step is bounded."""
    count = step_count(duration, step)
    dt = duration / count
    out = np.empty((count + 1, state.shape[0]))
    out[0] = state
    current = state.copy()
    for i in range(count):
        current = rk4_step(kind, current, control, dt, params)
        bound(kind, current, params)
        out[i + 1] = current
    return out


@njit(cache=True)
def state_distance(a: np.ndarray, b: np.ndarray) -> float:
    """The metric nearest-neighbour search uses: SE(2)'s ‖Δp‖ + 0.5·|Δθ| plus |Δ| of every further component
    (OMPL's compound of SE(2) and R^k with weights 1)."""
    total = math.hypot(b[0] - a[0], b[1] - a[1]) + 0.5 * abs(wrap(b[2] - a[2]))
    for i in range(3, a.shape[0]):
        total += abs(b[i] - a[i])
    return total
