"""Fixed-step integration of a model's ODE with the classical fourth-order Runge-Kutta method (RK4), compiled.

A model is its ``kind`` (:mod:`benchmr.dynamics.equations`): ``derivative(kind, state, control, params)``, the
state's time derivative, and ``bound(kind, state, params)``, applied after every step (wraps the heading into
[-π, π) and keeps bounded state components inside their bounds). SI units: m, rad, s.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.dynamics.equations import bound, derivative, wrap


@njit(cache=True)
def rk4_step(kind: int, state: np.ndarray, control: np.ndarray, dt: float, params: np.ndarray) -> np.ndarray:
    """One RK4 step of ``dt`` seconds from ``state`` under the constant ``control``; a new array."""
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
