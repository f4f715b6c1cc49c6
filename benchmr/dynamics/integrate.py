"""Fixed-step integration of a model's ODE with the classical fourth-order Runge-Kutta method (RK4), compiled.

A model is its ``kind`` (:mod:`benchmr.dynamics.equations`): ``derivative(kind, state, control, params)``, the
state's time derivative, and ``bound(kind, state, params)``, applied after every step (wraps the heading into
[-π, π) and keeps bounded state components inside their bounds). SI units: m, rad, s.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.dynamics.equations import CAR, SINGLE_TRACK, bound, derivative, wrap


@njit(cache=True)
def _single_track_rates(yaw: float, v: float, delta: float, control: np.ndarray,
                        params: np.ndarray) -> tuple[float, float, float, float, float]:
    """:func:`~benchmr.dynamics.equations.single_track_derivative` on scalars (no array)."""
    rate_v = control[0]
    if (v >= params[2] and rate_v > 0.0) or (v <= params[1] and rate_v < 0.0):
        rate_v = 0.0
    rate_delta = control[1]
    if (delta >= params[4] and rate_delta > 0.0) or (delta <= params[3] and rate_delta < 0.0):
        rate_delta = 0.0
    return v * math.cos(yaw), v * math.sin(yaw), v * math.tan(delta) / params[0], rate_v, rate_delta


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
    """The RK4 step of the kinematic single-track model on scalars."""
    x, y, yaw, v, delta = state[0], state[1], state[2], state[3], state[4]
    a = _single_track_rates(yaw, v, delta, control, params)
    b = _single_track_rates(yaw + 0.5 * dt * a[2], v + 0.5 * dt * a[3], delta + 0.5 * dt * a[4], control, params)
    c = _single_track_rates(yaw + 0.5 * dt * b[2], v + 0.5 * dt * b[3], delta + 0.5 * dt * b[4], control, params)
    d = _single_track_rates(yaw + dt * c[2], v + dt * c[3], delta + dt * c[4], control, params)
    out = np.empty(5)
    out[0] = x + (dt / 6.0) * (a[0] + 2.0 * b[0] + 2.0 * c[0] + d[0])
    out[1] = y + (dt / 6.0) * (a[1] + 2.0 * b[1] + 2.0 * c[1] + d[1])
    out[2] = yaw + (dt / 6.0) * (a[2] + 2.0 * b[2] + 2.0 * c[2] + d[2])
    out[3] = v + (dt / 6.0) * (a[3] + 2.0 * b[3] + 2.0 * c[3] + d[3])
    out[4] = delta + (dt / 6.0) * (a[4] + 2.0 * b[4] + 2.0 * c[4] + d[4])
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
