"""POSQ (Palmieri & Arras 2014): a closed-loop extend function for differential-drive robots. A bidirectional
control law drives a simulated unicycle from one pose towards the other; the curve is the roll-out, integrated
with differential-drive odometry at the time step ``dt``.

The gains, time step and wheel base are Bench-MR's (``steer.posq.*``). Each step: ρ = ‖goal − p‖,
fρ = min(ρ, v_max / K_ρ); α = wrap(bearing − θ), flipped by π (with fρ negated) when the goal is behind, so the
robot may reverse; φ = wrap(θ_goal − θ), β = wrap(φ − α), kept at its last value when it jumps by more than π;
v = K_ρ·tanh(K_v·fρ), ω = K_α·α + K_β·β; the wheel speeds v ∓ ωB/2 are clipped to ±v_max.

Fixed against Bench-MR (see the inventory): the roll-out stops when ρ < ``rho_end`` (Bench-MR compared the
integer part of ρ, so it stopped within 1 m); the distance is the length of the whole roll-out (Bench-MR counted
the last step only); the loop is bounded by ``max_steps`` (Bench-MR's was unbounded). A roll-out that hits the
bound has no curve: its distance is ``inf``. The curve is the roll-out's states joined by straight segments
(heading turned along the shortest arc), closed by the last segment to the goal pose (shorter than ``rho_end``),
so it ends exactly at the goal. Units: metres, radians, seconds.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.steering.base import CompiledSteer, CurvePieces, NearestMetric, PosePiece, SteerKernel, as_pose

# params layout
K_ALPHA, K_BETA, K_RHO, K_V, V_MAX, RHO_END, DT, AXIS, MAX_STEPS = range(9)


@njit(cache=True)
def _wrap(angle: float) -> float:
    """``angle`` (rad) in [-π, π): ``(angle + π) mod 2π − π``, the modulo by one exact subtraction or the same
    rounded addition when ``angle`` is within 3π of 0 (the same value either way)."""
    shifted = angle + math.pi
    if 0.0 <= shifted < 2.0 * math.pi:
        return shifted - math.pi
    if 2.0 * math.pi <= shifted < 4.0 * math.pi:  # exact (Sterbenz), as fmod is
        return shifted - 2.0 * math.pi - math.pi
    if -2.0 * math.pi <= shifted < 0.0:  # fmod leaves it, the modulo adds 2 pi
        return shifted + 2.0 * math.pi - math.pi
    return shifted % (2.0 * math.pi) - math.pi


@njit(cache=True)
def _rollout(a: np.ndarray, b: np.ndarray, params: np.ndarray, keep: bool) -> tuple:
    """Roll POSQ out from ``a`` towards ``b``: ``(states, length m, reached, last x, last y)``; ``states``
    (f8[N, 4]: x, y, yaw, direction) only when ``keep``, else empty. Each step computes ρ's root only when the
    comparisons with ``rho_end`` and ``v_max / K_ρ`` need it, and tanh only when fρ changes (the same values)."""
    k_alpha, k_beta, k_rho, k_v = params[K_ALPHA], params[K_BETA], params[K_RHO], params[K_V]
    v_max, rho_end, dt, axis = params[V_MAX], params[RHO_END], params[DT], params[AXIS]
    max_steps = int(params[MAX_STEPS])
    cap = v_max / k_rho
    # rho is surely above both when its square exceeds theirs by far more than rounding
    clear = max(cap, rho_end) ** 2 * (1.0 + 1e-9)
    capacity = 64 if keep else 1
    states = np.empty((capacity, 4))
    x, y, yaw = a[0], a[1], a[2]
    states[0, 0], states[0, 1], states[0, 2], states[0, 3] = x, y, yaw, 1.0
    count = 1
    first_direction = 1.0
    length = 0.0
    beta_old = 0.0
    last_f_rho, last_v = math.nan, 0.0
    reached = False
    for step in range(max_steps + 1):
        dx, dy = b[0] - x, b[1] - y
        if dx * dx + dy * dy > clear:
            f_rho = cap
        else:
            rho = math.hypot(dx, dy)
            if rho < rho_end:
                reached = True
                break
            f_rho = min(rho, cap)
        if step == max_steps:
            break
        alpha = _wrap(math.atan2(dy, dx) - yaw)
        if alpha > 0.5 * math.pi:
            f_rho, alpha = -f_rho, alpha - math.pi
        elif alpha <= -0.5 * math.pi:
            f_rho, alpha = -f_rho, alpha + math.pi
        phi = _wrap(b[2] - yaw)
        beta = _wrap(phi - alpha)
        if step > 0 and abs(beta_old - beta) > math.pi:
            beta = beta_old
        beta_old = beta
        if f_rho != last_f_rho:
            last_f_rho, last_v = f_rho, k_rho * math.tanh(k_v * f_rho)
        v = last_v
        omega = k_alpha * alpha + k_beta * beta
        v_left = min(max(v - 0.5 * omega * axis, -v_max), v_max)
        v_right = min(max(v + 0.5 * omega * axis, -v_max), v_max)
        d_left, d_right = dt * v_left, dt * v_right
        d_mid = 0.5 * (d_left + d_right)
        d_turn = (d_right - d_left) / axis
        x += d_mid * math.cos(yaw + 0.5 * d_turn)
        y += d_mid * math.sin(yaw + 0.5 * d_turn)
        yaw = _wrap(yaw + d_turn)
        length += abs(d_mid)
        if count == 1:
            first_direction = 1.0 if d_mid >= 0.0 else -1.0
        if keep:
            if count == capacity:
                grown = np.empty((2 * capacity, 4))
                grown[:capacity] = states
                states, capacity = grown, 2 * capacity
            states[count, 0], states[count, 1], states[count, 2] = x, y, yaw
            states[count, 3] = 1.0 if d_mid >= 0.0 else -1.0
        count += 1
    states[0, 3] = first_direction
    return states[:count] if keep else states[:0], length, reached, x, y


@njit(cache=True)
def posq_rollout(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> tuple:
    """Roll POSQ out from ``a`` towards ``b``: ``(states f8[N, 4] (x, y, yaw, direction), length m, reached)``.

    The states start with ``a``; they do not include ``b`` (the last one is within ``rho_end`` of it when
    ``reached``).
    """
    states, length, reached, _, _ = _rollout(a, b, params, True)
    return states, length, reached


@njit(cache=True)
def posq_distance(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> float:
    """Length (m) of the roll-out a→b plus its closing segment; ``inf`` when it hits the step bound."""
    _, length, reached, x, y = _rollout(a, b, params, False)
    if not reached:
        return math.inf
    return length + math.hypot(b[0] - x, b[1] - y)


@njit(cache=True)
def _polyline(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> tuple:
    """The roll-out's states with the goal appended (rows x, y, yaw, direction) and the cumulative lengths."""
    states, _, _ = posq_rollout(a, b, params)
    n = states.shape[0]
    points = np.empty((n + 1, 4))
    points[:n] = states
    points[n, 0], points[n, 1], points[n, 2] = b[0], b[1], b[2]
    points[n, 3] = states[n - 1, 3]
    cumulative = np.zeros(n + 1)
    for i in range(1, n + 1):
        cumulative[i] = cumulative[i - 1] + math.hypot(points[i, 0] - points[i - 1, 0],
                                                       points[i, 1] - points[i - 1, 1])
    return points, cumulative


@njit(cache=True)
def _between(p: np.ndarray, q: np.ndarray, t: float, out: np.ndarray, row: int) -> None:
    out[row, 0] = p[0] + t * (q[0] - p[0])
    out[row, 1] = p[1] + t * (q[1] - p[1])
    out[row, 2] = _wrap(p[2] + t * _wrap(q[2] - p[2]))


@njit(cache=True)
def posq_interpolate(a: np.ndarray, b: np.ndarray, fractions: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Poses at ``fractions`` of the curve's length (blended between roll-out states); the ends exactly a, b."""
    points, cumulative = _polyline(a, b, params)
    total = cumulative[cumulative.shape[0] - 1]
    out = np.empty((fractions.shape[0], 3))
    for i in range(fractions.shape[0]):
        f = fractions[i]
        if f <= 0.0:
            out[i, 0], out[i, 1], out[i, 2] = a[0], a[1], a[2]
        elif f >= 1.0 or total == 0.0:
            out[i, 0], out[i, 1], out[i, 2] = b[0], b[1], b[2]
        else:
            s = f * total
            j = min(max(np.searchsorted(cumulative, s) - 1, 0), cumulative.shape[0] - 2)
            piece = cumulative[j + 1] - cumulative[j]
            _between(points[j], points[j + 1], 0.0 if piece == 0.0 else (s - cumulative[j]) / piece, out, i)
    return out


@njit(cache=True)
def posq_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float,
                params: np.ndarray) -> np.ndarray:
    """The curve a→b with every roll-out segment split so that consecutive poses are at most ``max_step`` (m) of
    ‖Δp‖ + rotation_radius·|Δθ| apart; rows ``(x, y, yaw, direction)``, first exactly a, last exactly b."""
    points, cumulative = _polyline(a, b, params)
    n = points.shape[0]
    splits = np.ones(n, dtype=np.int64)
    total = 1
    for i in range(1, n):
        turn = abs(_wrap(points[i, 2] - points[i - 1, 2]))
        step = cumulative[i] - cumulative[i - 1] + rotation_radius * turn
        splits[i] = max(1, math.ceil(step / max_step)) if step > 0.0 else 0
        total += splits[i]
    out = np.empty((total, 4))
    out[0, 0], out[0, 1], out[0, 2], out[0, 3] = a[0], a[1], a[2], points[0, 3]
    row = 1
    for i in range(1, n):
        for k in range(1, splits[i] + 1):
            _between(points[i - 1], points[i], k / splits[i], out, row)
            out[row, 3] = points[i, 3]
            row += 1
    out[total - 1, 0], out[total - 1, 1], out[total - 1, 2] = b[0], b[1], b[2]
    return out


class PosqSteer(CompiledSteer):
    """POSQ with Bench-MR's gains (``steer.posq.*``); ``distance`` is the roll-out's length (m).

    Args:
        k_alpha, k_beta, k_rho, k_v: the control law's gains (Bench-MR: alpha 3, phi -1, rho 1, v 1).
        v_max: the largest wheel speed (m/s).
        rho_end: the roll-out stops once the goal is nearer than this (m).
        dt: the integration time step (s).
        axis_length: the distance between the wheels (m).
        max_steps: the bound on integration steps; a roll-out that reaches it has no curve.
    """

    name = "posq"
    reverses = True
    symmetric = False

    def __init__(self, k_alpha: float = 3.0, k_beta: float = -1.0, k_rho: float = 1.0, k_v: float = 1.0,
                 v_max: float = 1.0, rho_end: float = 0.005, dt: float = 0.1, axis_length: float = 0.54,
                 max_steps: int = 20000) -> None:
        values = {"k_alpha": k_alpha, "k_beta": k_beta, "k_rho": k_rho, "k_v": k_v, "v_max": v_max,
                  "rho_end": rho_end, "dt": dt, "axis_length": axis_length}
        for key, value in values.items():
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise ValueError(f"steer {self.name}: {key} must be a finite number, got {value!r}")
            if key not in ("k_alpha", "k_beta") and not value > 0:
                raise ValueError(f"steer {self.name}: {key} must be > 0, got {value!r}")
        if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
            raise ValueError(f"steer {self.name}: max_steps must be an integer >= 1, got {max_steps!r}")
        # Palmieri & Arras' stability conditions (Bench-MR warns; an unstable law would not reach its goal)
        if not (k_alpha + k_beta - k_rho * k_v > 0 and k_alpha + 2 * k_beta - 2 / math.pi * k_rho * k_v > 0):
            raise ValueError(f"steer {self.name}: gains violate POSQ's stability conditions "
                             "(k_alpha + k_beta - k_rho k_v > 0 and k_alpha + 2 k_beta - 2/pi k_rho k_v > 0)")
        self.max_steps = int(max_steps)
        params = np.array([k_alpha, k_beta, k_rho, k_v, v_max, rho_end, dt, axis_length, float(max_steps)],
                          dtype=np.float64)
        self._kernel = SteerKernel(posq_distance, posq_interpolate, posq_sample, params)

    def kernel(self) -> SteerKernel:
        return self._kernel

    def pieces(self, a: np.ndarray, b: np.ndarray) -> CurvePieces | None:
        """The roll-out a→b as one blend per integration step, then the closing blend to ``b``; None when the
        roll-out hits ``max_steps`` (no curve)."""
        start, end = as_pose(a), as_pose(b)
        params = self._kernel.params
        if not np.isfinite(posq_distance(start, end, params)):
            return None
        points, _ = _polyline(start, end, params)
        states = [(float(x), float(y), float(yaw)) for x, y, yaw in points[1:-1, :3]]
        ends = (*states, (float(end[0]), float(end[1]), float(end[2])))
        names = ("k_alpha", "k_beta", "k_rho", "k_v", "v_max", "rho_end", "dt", "axis_length", "max_steps")
        parameters = {name: float(value) for name, value in zip(names, params, strict=True)}
        return CurvePieces(None, [PosePiece(ends)], parameters)

    @property
    def nearest_metric(self) -> NearestMetric:
        return NearestMetric("se2")

    def rollout(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, float, bool]:
        """The raw roll-out a→b: ``(states (x, y, yaw, direction), length m, reached)``."""
        states, length, reached = posq_rollout(np.ascontiguousarray(a, dtype=float),
                                               np.ascontiguousarray(b, dtype=float), self._kernel.params)
        return np.asarray(states), float(length), bool(reached)
