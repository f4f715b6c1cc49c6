"""The models' equations by model kind, compiled: one ``derivative`` and one ``bound`` for every model, chosen by an
integer ``kind`` (:data:`CAR`, :data:`SINGLE_TRACK`) rather than passed as functions, so that every compiled
function that integrates a model is cached on disk across processes (numba cannot cache a function that takes
another compiled function as an argument: it would compile again in every run's child).

Units: m, rad, s. See :mod:`benchmr.dynamics.models` for the models.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: model kinds
CAR = 0
SINGLE_TRACK = 1


@njit(cache=True)
def wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into [-π, π)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def car_derivative(state: np.ndarray, control: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Kinematic car; params[0] = wheelbase L (m)."""
    out = np.empty(3)
    v = control[0]
    out[0] = v * math.cos(state[2])
    out[1] = v * math.sin(state[2])
    out[2] = v * math.tan(control[1]) / params[0]
    return out


@njit(cache=True)
def car_bound(state: np.ndarray, params: np.ndarray) -> None:
    state[2] = wrap(state[2])


@njit(cache=True)
def _saturated(rate: float, value: float, low: float, high: float) -> float:
    if (value >= high and rate > 0.0) or (value <= low and rate < 0.0):
        return 0.0
    return rate


@njit(cache=True)
def ramp(value: float, rate: float, low: float, high: float, t: float) -> float:
    """The exact solution after ``t`` s of the saturated actuator ``value' = rate`` (0 once ``value`` reaches the
    bound it moves towards): ``value + rate·t`` stopped at ``high`` (rate > 0) or ``low`` (rate < 0). A value
    already beyond that bound stays where it is (it moves inwards only)."""
    if rate > 0.0:
        return min(value + rate * t, max(value, high))
    if rate < 0.0:
        return max(value + rate * t, min(value, low))
    return value


@njit(cache=True)
def saturation_time(value: float, rate: float, low: float, high: float) -> float:
    """When (s from now) :func:`ramp` reaches its bound and stops; ``inf`` when it never does (or already has)."""
    if rate > 0.0 and value < high:
        return (high - value) / rate
    if rate < 0.0 and value > low:
        return (low - value) / rate
    return math.inf


@njit(cache=True)
def single_track_derivative(state: np.ndarray, control: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Kinematic single track; params = [L, v_min, v_max, δ_min, δ_max]. The actuators (v, δ) saturate: a rate
    pushing outwards at a bound is 0. (The integrator solves v and δ exactly, :func:`ramp`, rather than
    integrating these two rates, so that no RK4 stage sees v or δ beyond its bound.)"""
    out = np.empty(5)
    v = state[3]
    out[0] = v * math.cos(state[2])
    out[1] = v * math.sin(state[2])
    out[2] = v * math.tan(state[4]) / params[0]
    out[3] = _saturated(control[0], v, params[1], params[2])
    out[4] = _saturated(control[1], state[4], params[3], params[4])
    return out


@njit(cache=True)
def single_track_bound(state: np.ndarray, params: np.ndarray) -> None:
    state[2] = wrap(state[2])
    state[3] = min(max(state[3], params[1]), params[2])
    state[4] = min(max(state[4], params[3]), params[4])


@njit(cache=True)
def derivative(kind: int, state: np.ndarray, control: np.ndarray, params: np.ndarray) -> np.ndarray:
    """The state's time derivative under ``control`` for the model ``kind``."""
    if kind == CAR:
        return car_derivative(state, control, params)
    return single_track_derivative(state, control, params)


@njit(cache=True)
def bound(kind: int, state: np.ndarray, params: np.ndarray) -> None:
    """Wrap the heading and keep bounded components inside their bounds (in place), for the model ``kind``."""
    if kind == CAR:
        car_bound(state, params)
    else:
        single_track_bound(state, params)
