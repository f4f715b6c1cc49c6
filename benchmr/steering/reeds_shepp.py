"""Reeds-Shepp curves: the shortest paths of bounded curvature between two poses when the car may also reverse
(Reeds & Shepp 1990).

A word is up to five segments (left turn, straight, right turn), each driven forwards (positive length) or in
reverse (negative length). The kernels search the same formula families in the same order as OMPL's
``ReedsSheppStateSpace`` (OMPL 2.0): CSC (formulas 8.1, 8.2), CCC (8.3/8.4), CCCC (8.7, 8.8), CCSC (8.9, 8.10) and
CCSCC (8.11), each under the four symmetries identity, timeflip (drive it backwards), reflect (swap left and right)
and both, and CCC and CCSC also backwards in time: 44 candidate evaluations, OMPL's rendering of Reeds and
Shepp's 48 words. The first strictly shortest candidate wins, with OMPL's bookkeeping of the comparisons (each
family starts from the best length so far less its fixed quarter turns), so the word, its length and its poses are
OMPL's (bit for bit on every pair tested).

Segment lengths are in units of the turning radius; poses and distances in metres and radians.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.steering.base import (
    CompiledSteer,
    CurvaturePiece,
    CurvePieces,
    NearestMetric,
    SteerKernel,
    as_pose,
    positive_length,
)
from benchmr.steering.dubins import _ompl_yaw, _wrap

TWO_PI = 2.0 * math.pi
HALF_PI = 0.5 * math.pi
#: OMPL's tolerance below zero for a segment length's sign (10 machine epsilons, in turning radii)
ZERO = 10.0 * np.finfo(np.float64).eps
#: the length OMPL starts its search from (C's DBL_MAX, in turning radii)
NO_PATH = np.finfo(np.float64).max

#: OMPL's 18 word types: the curvature sign of each of five segments (+1 left, 0 straight or unused, -1 right)
TURNS = np.array([
    [1, -1, 1, 0, 0], [-1, 1, -1, 0, 0],
    [1, -1, 1, -1, 0], [-1, 1, -1, 1, 0],
    [1, -1, 0, 1, 0], [-1, 1, 0, -1, 0],
    [1, 0, -1, 1, 0], [-1, 0, 1, -1, 0],
    [1, -1, 0, -1, 0], [-1, 1, 0, 1, 0],
    [-1, 0, -1, 1, 0], [1, 0, 1, -1, 0],
    [1, 0, -1, 0, 0], [-1, 0, 1, 0, 0],
    [1, 0, 1, 0, 0], [-1, 0, -1, 0, 0],
    [1, -1, 0, 1, -1], [-1, 1, 0, -1, 1],
], dtype=np.int64)
#: word-type names, for messages and tests
WORD_NAMES = ("LRL", "RLR", "LRLR", "RLRL", "LRSL", "RLSR", "LSRL", "RSLR", "LRSR", "RLSL", "RSRL", "LSLR", "LSR",
              "RSL", "LSL", "RSR", "LRSLR", "RLSRL")

# The candidate groups in OMPL's order: (formula, backwards in time, word type, new family, family offset, layout).
# Formulas: 0 LpSpLp, 1 LpSpRp, 2 LpRmL, 3 LpRupLumRm, 4 LpRumLumRp, 5 LpRmSmLm, 6 LpRmSmRm, 7 LpRmSLmRp.
# Layouts place (t, u, v) into five segments: 0 (t,u,v), 1 (v,u,t), 2 (t,u,-u,v), 3 (t,u,u,v), 4 (t,-pi/2,u,v),
# 5 (v,u,-pi/2,t), 6 (t,-pi/2,u,-pi/2,v). A family's search starts from the best word's length minus the length
# of its fixed quarter turns, which the candidates' lengths leave out.
GROUPS = np.array([
    [0, 0, 14, 1, 0, 0], [1, 0, 12, 0, 0, 0],                          # CSC
    [2, 0, 0, 1, 0, 0], [2, 1, 0, 0, 0, 1],                            # CCC
    [3, 0, 2, 1, 0, 2], [4, 0, 2, 0, 0, 3],                            # CCCC
    [5, 0, 4, 1, 1, 4], [6, 0, 8, 0, 1, 4], [5, 1, 6, 0, 1, 5], [6, 1, 10, 0, 1, 5],  # CCSC
    [7, 0, 16, 1, 2, 6],                                               # CCSCC
], dtype=np.int64)


@njit(cache=True)
def _mod2pi(x: float) -> float:
    """``x`` (rad) in [-pi, pi] as OMPL's Reeds-Shepp code wraps angles (``fmod`` is exact, and ``x`` itself
    when ``|x| < 2 pi``)."""
    v = x if abs(x) < TWO_PI else np.fmod(x, TWO_PI)
    if v < -math.pi:
        v += TWO_PI
    elif v > math.pi:
        v -= TWO_PI
    return v


@njit(cache=True)
def _tau_omega(u: float, v: float, xi: float, eta: float, phi: float) -> tuple:
    """The first and last arc (tau, omega) of the CCCC words given the middle arcs ``u``, ``v`` (rad)."""
    delta = _mod2pi(u - v)
    big_a = math.sin(u) - math.sin(delta)
    big_b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * big_a - xi * big_b, xi * big_a + eta * big_b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = _mod2pi(t1 + math.pi) if t2 < 0.0 else _mod2pi(t1)
    return tau, _mod2pi(tau - u + v - phi)


@njit(cache=True)
def _lp_sp_lp(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula 8.1 (L+S+L+): (exists, t, u, v)."""
    xi, eta = x - sphi, y - 1.0 + cphi
    u, t = math.sqrt(xi * xi + eta * eta), math.atan2(eta, xi)
    if t >= -ZERO:
        v = _mod2pi(phi - t)
        if v >= -ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_sp_rp(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula 8.2 (L+S+R+)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    u1 = math.sqrt(xi * xi + eta * eta)
    t1 = math.atan2(eta, xi)
    u1 = u1 * u1
    if u1 >= 4.0:
        u = math.sqrt(u1 - 4.0)
        t = _mod2pi(t1 + math.atan2(2.0, u))
        v = _mod2pi(t - phi)
        return t >= -ZERO and v >= -ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_l(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formulas 8.3/8.4 (L+R-L), with OMPL's correction of the paper's typo."""
    xi, eta = x - sphi, y - 1.0 + cphi
    u1, theta = math.sqrt(xi * xi + eta * eta), math.atan2(eta, xi)
    if u1 <= 4.0:
        u = -2.0 * math.asin(0.25 * u1)
        t = _mod2pi(theta + 0.5 * u + math.pi)
        v = _mod2pi(phi - t + u)
        return t >= -ZERO and u <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rup_lum_rm(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula 8.7 (L+R+L-R-)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho = 0.25 * (2.0 + math.sqrt(xi * xi + eta * eta))
    if rho <= 1.0:
        u = math.acos(rho)
        t, v = _tau_omega(u, -u, xi, eta, phi)
        return t >= -ZERO and v <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rum_lum_rp(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula 8.8 (L+R-L-R+)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    if 0.0 <= rho <= 1.0:
        u = -math.acos(rho)
        if u >= -0.5 * math.pi:
            t, v = _tau_omega(u, u, xi, eta, phi)
            return t >= -ZERO and v >= -ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_sm_lm(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula 8.9 (L+R-(pi/2)S-L-)."""
    xi, eta = x - sphi, y - 1.0 + cphi
    rho, theta = math.sqrt(xi * xi + eta * eta), math.atan2(eta, xi)
    if rho >= 2.0:
        r = math.sqrt(rho * rho - 4.0)
        u = 2.0 - r
        t = _mod2pi(theta + math.atan2(r, -2.0))
        v = _mod2pi(phi - 0.5 * math.pi - t)
        return t >= -ZERO and u <= ZERO and v <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_sm_rm(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula 8.10 (L+R-(pi/2)S-R-)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho, theta = math.sqrt(eta * eta + xi * xi), math.atan2(xi, -eta)
    if rho >= 2.0:
        t = theta
        u = 2.0 - rho
        v = _mod2pi(t + 0.5 * math.pi - phi)
        return t >= -ZERO and u <= ZERO and v <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_s_lm_rp(x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula 8.11 (L+R-(pi/2)S-L-(pi/2)R+), with OMPL's correction of the paper's typo."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho = math.sqrt(xi * xi + eta * eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= ZERO:
            t = _mod2pi(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = _mod2pi(t - phi)
            return t >= -ZERO and v >= -ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _formula(kind: int, x: float, y: float, phi: float, sphi: float, cphi: float) -> tuple:
    """Formula ``kind`` (see ``GROUPS``) at the normalised goal ``(x, y, phi)``, ``sphi``/``cphi`` the sine and
    cosine of ``phi``: (exists, t, u, v)."""
    if kind == 0:
        return _lp_sp_lp(x, y, phi, sphi, cphi)
    if kind == 1:
        return _lp_sp_rp(x, y, phi, sphi, cphi)
    if kind == 2:
        return _lp_rm_l(x, y, phi, sphi, cphi)
    if kind == 3:
        return _lp_rup_lum_rm(x, y, phi, sphi, cphi)
    if kind == 4:
        return _lp_rum_lum_rp(x, y, phi, sphi, cphi)
    if kind == 5:
        return _lp_rm_sm_lm(x, y, phi, sphi, cphi)
    if kind == 6:
        return _lp_rm_sm_rm(x, y, phi, sphi, cphi)
    return _lp_rm_s_lm_rp(x, y, phi, sphi, cphi)


@njit(cache=True)
def _layout(kind: int, t: float, u: float, v: float) -> tuple:
    """The five segment lengths of layout ``kind`` (see ``GROUPS``)."""
    if kind == 0:
        return t, u, v, 0.0, 0.0
    if kind == 1:
        return v, u, t, 0.0, 0.0
    if kind == 2:
        return t, u, -u, v, 0.0
    if kind == 3:
        return t, u, u, v, 0.0
    if kind == 4:
        return t, -HALF_PI, u, v, 0.0
    if kind == 5:
        return v, u, -HALF_PI, t, 0.0
    return t, -HALF_PI, u, -HALF_PI, v


@njit(cache=True)
def reeds_shepp_search(x: float, y: float, phi: float) -> tuple:
    """OMPL's shortest Reeds-Shepp word to the goal ``(x, y, phi)`` (turning radii, rad) from the origin.

    Returns ``(word type, l0, l1, l2, l3, l4, total)``: segment lengths in turning radii, negative in reverse.
    """
    cphi, sphi = math.cos(phi), math.sin(phi)
    xb = x * cphi + y * sphi
    yb = x * sphi - y * cphi
    best_type, l0, l1, l2, l3, l4, total = 0, NO_PATH, 0.0, 0.0, 0.0, 0.0, NO_PATH
    lmin = total
    for g in range(GROUPS.shape[0]):
        formula, word_type, layout = GROUPS[g, 0], GROUPS[g, 2], GROUPS[g, 5]
        if GROUPS[g, 3]:
            lmin = total - GROUPS[g, 4] * HALF_PI
        gx, gy = (xb, yb) if GROUPS[g, 1] else (x, y)
        for symmetry in range(4):
            timeflip = symmetry == 1 or symmetry == 3
            reflect = symmetry >= 2
            flipped = timeflip != reflect  # then the goal heading is -phi: sin(-phi) = -sin(phi) exactly
            ok, t, u, v = _formula(formula, -gx if timeflip else gx, -gy if reflect else gy,
                                   -phi if flipped else phi, -sphi if flipped else sphi, cphi)
            if not ok:
                continue
            length = abs(t) + 2.0 * abs(u) + abs(v) if formula == 3 or formula == 4 else abs(t) + abs(u) + abs(v)
            if lmin > length:
                s0, s1, s2, s3, s4 = _layout(layout, t, u, v)
                if timeflip:
                    s0, s1, s2, s3, s4 = -s0, -s1, -s2, -s3, -s4
                best_type = word_type + 1 if reflect else word_type
                l0, l1, l2, l3, l4 = s0, s1, s2, s3, s4
                total = abs(s0) + abs(s1) + abs(s2) + abs(s3) + abs(s4)
                lmin = length
    return best_type, l0, l1, l2, l3, l4, total


@njit(cache=True)
def reeds_shepp_word(a: np.ndarray, b: np.ndarray, radius: float) -> tuple:
    """OMPL's Reeds-Shepp word a→b for turning radius ``radius`` (m); see :func:`reeds_shepp_search`."""
    th1 = _ompl_yaw(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(th1), math.sin(th1)
    x, y = c * dx + s * dy, -s * dx + c * dy
    return reeds_shepp_search(x / radius, y / radius, _ompl_yaw(b[2]) - th1)


@njit(cache=True)
def _pose_on(a: np.ndarray, word_type: int, lengths: tuple, total: float, fraction: float,
             radius: float) -> tuple:
    """``(x m, y m, yaw rad, direction)`` at ``fraction`` of the word's length ``total`` from ``a``, as OMPL
    computes it; ``lengths`` are the five signed segment lengths (turning radii).

    ``direction`` is the sign (+1/-1) of the last segment driven to get there (+1 if none); segments no longer
    than ``ZERO`` (OMPL's zero, left by rounding at the borders between words) do not count.
    """
    seg = fraction * total
    x, y, yaw = 0.0, 0.0, _ompl_yaw(a[2])
    direction = 1.0
    for i in range(5):
        if not seg > 0.0:
            break
        length = lengths[i]
        if length < 0.0:
            v = max(-seg, length)
            seg += v
        else:
            v = min(seg, length)
            seg -= v
        if v != 0.0 and abs(length) > ZERO:
            direction = 1.0 if v > 0.0 else -1.0
        phi = yaw
        sphi, cphi = math.sin(phi), math.cos(phi)
        turn = TURNS[word_type, i]
        if turn > 0:
            x, y, yaw = x + math.sin(phi + v) - sphi, y - math.cos(phi + v) + cphi, phi + v
        elif turn < 0:
            x, y, yaw = x - math.sin(phi - v) + sphi, y + math.cos(phi - v) - cphi, phi - v
        else:
            x, y = x + v * cphi, y + v * sphi
    return x * radius + a[0], y * radius + a[1], _wrap(yaw), direction


@njit(cache=True)
def reeds_shepp_distance(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> float:
    """Length (m) of the shortest Reeds-Shepp path a→b of turning radius ``params[0]`` (m)."""
    return params[0] * reeds_shepp_word(a, b, params[0])[6]


@njit(cache=True)
def reeds_shepp_interpolate(a: np.ndarray, b: np.ndarray, fractions: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Poses at ``fractions`` of the Reeds-Shepp path a→b's length; the ends exactly ``a`` and ``b``."""
    radius = params[0]
    word_type, l0, l1, l2, l3, l4, total = reeds_shepp_word(a, b, radius)
    lengths = (l0, l1, l2, l3, l4)
    out = np.empty((fractions.shape[0], 3))
    for i in range(fractions.shape[0]):
        f = fractions[i]
        if f <= 0.0:
            out[i, 0], out[i, 1], out[i, 2] = a[0], a[1], a[2]
        elif f >= 1.0:
            out[i, 0], out[i, 1], out[i, 2] = b[0], b[1], b[2]
        else:
            out[i, 0], out[i, 1], out[i, 2], _ = _pose_on(a, word_type, lengths, total, f, radius)
    return out


@njit(cache=True)
def reeds_shepp_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float,
                       params: np.ndarray) -> np.ndarray:
    """The Reeds-Shepp path a→b at equal arc-length steps of at most ``max_step`` (m) of ‖Δp‖ +
    rotation_radius·|Δθ|, with ``ceil(L (1 + rotation_radius / r) / max_step)`` steps.

    Rows ``(x, y, yaw, direction)``: direction +1 forward, -1 reverse, of the segment driven to reach the row (the
    first row takes the first segment's); segments of rounding-error length (``ZERO``) are not counted as driven.
    """
    radius = params[0]
    word_type, l0, l1, l2, l3, l4, total = reeds_shepp_word(a, b, radius)
    lengths = (l0, l1, l2, l3, l4)
    length = radius * total
    count = 1
    if length > 0.0 and total < NO_PATH:
        count = max(1, math.ceil(length * (1.0 + rotation_radius / radius) / max_step))
    out = np.empty((count + 1, 4))
    first = 1.0
    for i in range(5):
        if abs(lengths[i]) > ZERO:
            first = 1.0 if lengths[i] > 0.0 else -1.0
            break
    out[0, 0], out[0, 1], out[0, 2], out[0, 3] = a[0], a[1], a[2], first
    for i in range(1, count + 1):
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = _pose_on(a, word_type, lengths, total, i / count, radius)
    out[count, 0], out[count, 1], out[count, 2] = b[0], b[1], b[2]
    return out


def reeds_shepp_pieces(a: np.ndarray, b: np.ndarray, radius: float) -> CurvePieces | None:
    """OMPL's Reeds-Shepp word a→b for turning radius ``radius`` (m), the one the kernels sample, as its arcs and
    straights (signed lengths in metres; a word's zero-length segments are kept); None when there is no word."""
    word_type, *lengths, total = reeds_shepp_word(as_pose(a), as_pose(b), radius)
    if not total < NO_PATH:
        return None
    name = WORD_NAMES[word_type]
    pieces = [CurvaturePiece(letter, radius * lengths[i], float(TURNS[word_type, i]) / radius)  # type: ignore[arg-type]
              for i, letter in enumerate(name)]
    word = "".join(f"{piece.type}{'-' if piece.length < 0.0 else '+'}" for piece in pieces)
    return CurvePieces(word, pieces, {"turning_radius": radius})


class ReedsSheppSteer(CompiledSteer):
    """Reeds-Shepp curves (forward and reverse) of minimum turning radius ``turning_radius`` (m), equal to OMPL's
    ``ReedsSheppStateSpace(turning_radius)``; ``distance`` is the path length (m)."""

    name = "reeds_shepp"
    reverses = True
    symmetric = True

    def __init__(self, turning_radius: float) -> None:
        radius = positive_length(turning_radius, "turning_radius", self.name)
        self.turning_radius = radius
        self._kernel = SteerKernel(reeds_shepp_distance, reeds_shepp_interpolate, reeds_shepp_sample,
                                   np.array([radius]))

    def kernel(self) -> SteerKernel:
        return self._kernel

    def pieces(self, a: np.ndarray, b: np.ndarray) -> CurvePieces | None:
        return reeds_shepp_pieces(a, b, self.turning_radius)

    @property
    def nearest_metric(self) -> NearestMetric:
        return NearestMetric("reeds_shepp", self.turning_radius, exact=True)
