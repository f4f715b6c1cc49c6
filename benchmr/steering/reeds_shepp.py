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

The search skips a candidate unsolved when a lower bound on its length shows it cannot beat the best so far, or its
existence test surely fails (:func:`search_words`): a whole formula's four symmetries at once by their circle
distances and headings, then each candidate by the heading its free arcs must turn plus its straight (square roots
only), then by its arcs from polynomial arctangents within ``ATAN_ERROR`` rad. A skipped candidate would have been
rejected, so the result is the whole search's to the bit; on random pairs about 3 of the 44 are solved, and the
search takes about half the time of the whole one.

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
INV_TWO_PI = 1.0 / TWO_PI
#: OMPL's tolerance below zero for a segment length's sign (10 machine epsilons, in turning radii)
ZERO = 10.0 * np.finfo(np.float64).eps
#: the length OMPL starts its search from (C's DBL_MAX, in turning radii)
NO_PATH = np.finfo(np.float64).max
#: relative margin (far above rounding, far below any gap between words) by which a lower bound on a candidate's
#: length must reach the length to beat before the candidate is skipped unsolved
PRUNE_SLACK = 1e-9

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
def _beaten(bound: float, floor: float) -> bool:
    """Whether a candidate whose length is at least ``floor`` (turning radii, in exact arithmetic) surely fails to
    beat ``bound``: ``floor`` is at least ``bound`` by more than the rounding of either (``PRUNE_SLACK``)."""
    return floor - bound >= PRUNE_SLACK * (1.0 + abs(bound))


@njit(cache=True)
def _turn_left(angle: float) -> float:
    """The least arc (rad) ≥ 0 congruent to ``angle`` (in (-4 pi, 4 pi)) modulo 2 pi, 0 when within
    ``PRUNE_SLACK`` of 2 pi: two arcs ≥ 0 whose sum is congruent to ``angle`` add up to at least this."""
    v = angle - TWO_PI * math.floor(angle * INV_TWO_PI)
    return 0.0 if v > TWO_PI - PRUNE_SLACK else v


@njit(cache=True)
def _turn_either(angle: float) -> float:
    """The distance (rad) of ``angle`` to the nearest multiple of 2 pi: arcs whose signed sum is congruent to
    ``angle`` modulo 2 pi add up to at least this."""
    return abs(angle - TWO_PI * math.floor(angle * INV_TWO_PI + 0.5))


#: the largest error (rad) of :func:`_atan2_near` allowed for, ~9 times the polynomial's (1.15e-5 on [0, 1])
ATAN_ERROR = 1e-4
#: Abramowitz & Stegun 4.4.49: atan(z) ~ z (a1 + a3 z^2 + ... + a9 z^8) on [0, 1]
_ATAN = (0.9998660, -0.3302995, 0.1801410, -0.0851330, 0.0208351)


@njit(cache=True)
def _atan2_near(y: float, x: float) -> float:
    """atan2(y, x) (rad) to within ``ATAN_ERROR`` by a polynomial, no trigonometric call; NaN at the origin.
    Near ±pi it may name the other representative (a zero ``y`` of either sign): see :func:`_angle_range`."""
    ax, ay = abs(x), abs(y)
    big = max(ax, ay)
    if big == 0.0:
        return math.nan
    z = min(ax, ay) / big
    z2 = z * z
    r = z * (_ATAN[0] + z2 * (_ATAN[1] + z2 * (_ATAN[2] + z2 * (_ATAN[3] + z2 * _ATAN[4]))))
    if ay > ax:
        r = HALF_PI - r
    if x < 0.0:
        r = math.pi - r
    return -r if y < 0.0 else r


@njit(cache=True)
def _angle_range(angle: float, error: float) -> tuple:
    """Where ``_mod2pi`` of an angle within ``error`` (rad) of ``angle`` lies: ``(low, high)``; all of [-pi, pi]
    when that interval reaches ±pi, where the wrap could jump (and for NaN)."""
    w = angle - TWO_PI * math.floor(angle * INV_TWO_PI + 0.5)
    if abs(w) + error < math.pi - PRUNE_SLACK:
        return w - error, w + error
    return -math.pi, math.pi


@njit(cache=True)
def _hopeless(bound: float, fixed: float, t: tuple, v: tuple, v_sign: float) -> bool:
    """Whether a candidate of arcs ``t`` ≥ 0 and ``v`` of sign ``v_sign`` (0: either sign, untested), each known
    within a range ``(low, high)`` (rad), and of other segments ``fixed`` long (turning radii), either surely fails
    its existence test (``t >= -ZERO``, ``v_sign * v >= -ZERO``) or is surely not shorter than ``bound``."""
    if t[1] < -ZERO - PRUNE_SLACK:
        return True
    if v_sign == 0.0:  # |v| is at least the distance of its range to 0
        least_v = v[0] if v[0] > 0.0 else (-v[1] if v[1] < 0.0 else 0.0)
    else:
        v_low, v_high = (v[0], v[1]) if v_sign > 0.0 else (-v[1], -v[0])
        if v_high < -ZERO - PRUNE_SLACK:
            return True
        least_v = max(v_low, 0.0)
    return _beaten(bound, fixed + max(t[0], 0.0) + least_v)


# Each formula takes ``bound``, the length (turning radii, fixed quarter turns left out) its candidate must be
# shorter than to be kept, and returns "no candidate" as soon as a lower bound on the candidate's length reaches it
# or its existence test surely fails, before any trigonometric call: first the heading its free arcs must turn
# (``_turn_left``, ``_turn_either``) plus its straight or middle arcs, then its arcs t and v from polynomial
# arctangents within ``ATAN_ERROR`` (``_hopeless``). With ``bound`` = inf every formula computes exactly what OMPL
# computes; the values of a candidate that is kept are the same either way.


@njit(cache=True)
def _tau_near(sin_u: float, cos_u: float, sin_d: float, cos_d: float, cos_v: float, xi: float, eta: float) -> float:
    """:func:`_tau_omega`'s first arc before its wrap, to within ``ATAN_ERROR`` (rad), from the sines and cosines
    of its arcs given algebraically; NaN where that is ill-conditioned (an arctangent of a near-zero vector, or the
    branch test near 0)."""
    big_a = sin_u - sin_d
    big_b = cos_u - cos_d - 1.0
    y, x = eta * big_a - xi * big_b, xi * big_a + eta * big_b
    t2 = 2.0 * (cos_d - cos_v - cos_u) + 3.0
    if max(abs(x), abs(y)) < 1e-6 or abs(t2) < 1e-9:
        return math.nan
    return _atan2_near(y, x) + (math.pi if t2 < 0.0 else 0.0)


@njit(cache=True)
def _lp_sp_lp(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula 8.1 (L+S+L+): (exists, t, u, v)."""
    xi, eta = x - sphi, y - 1.0 + cphi
    u = math.sqrt(xi * xi + eta * eta)
    if _beaten(bound, u + _turn_left(phi)):  # t + v = phi (mod 2 pi), t, v >= 0
        return False, 0.0, 0.0, 0.0
    if bound < math.inf:
        near = _atan2_near(eta, xi)
        if _hopeless(bound, u, _angle_range(near, ATAN_ERROR), _angle_range(phi - near, ATAN_ERROR), 1.0):
            return False, 0.0, 0.0, 0.0
    t = math.atan2(eta, xi)
    if t >= -ZERO:
        v = _mod2pi(phi - t)
        if v >= -ZERO:
            return True, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_sp_rp(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula 8.2 (L+S+R+)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    u1 = math.sqrt(xi * xi + eta * eta)
    u1 = u1 * u1
    if u1 >= 4.0:
        u = math.sqrt(u1 - 4.0)
        if _beaten(bound, u + _turn_either(phi)):  # t - v = phi (mod 2 pi)
            return False, 0.0, 0.0, 0.0
        if bound < math.inf:
            near = _atan2_near(eta, xi) + _atan2_near(2.0, u)
            error = 2.0 * ATAN_ERROR
            if _hopeless(bound, u, _angle_range(near, error), _angle_range(near - phi, error), 1.0):
                return False, 0.0, 0.0, 0.0
        t1 = math.atan2(eta, xi)
        t = _mod2pi(t1 + math.atan2(2.0, u))
        v = _mod2pi(t - phi)
        return t >= -ZERO and v >= -ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_l(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formulas 8.3/8.4 (L+R-L), with OMPL's correction of the paper's typo."""
    xi, eta = x - sphi, y - 1.0 + cphi
    u1 = math.sqrt(xi * xi + eta * eta)
    if u1 <= 4.0:
        # |u| = 2 asin(u1 / 4) >= u1 / 2; t + |u| + v = phi (mod 2 pi)
        if _beaten(bound, max(0.5 * u1, _turn_either(phi))):
            return False, 0.0, 0.0, 0.0
        if bound < math.inf:  # asin(q) = atan2(q, sqrt(1 - q^2)), so u too from the polynomial, within 2 errors
            q = 0.25 * u1
            u_near = -2.0 * _atan2_near(q, math.sqrt(max(0.0, 1.0 - q * q)))
            near = _atan2_near(eta, xi) + 0.5 * u_near + math.pi
            t_range = _angle_range(near, 2.0 * ATAN_ERROR)
            v_range = _angle_range(phi - near + u_near, 4.0 * ATAN_ERROR)
            if _hopeless(bound, max(-u_near - 2.0 * ATAN_ERROR, 0.0), t_range, v_range, 0.0):
                return False, 0.0, 0.0, 0.0
        u = -2.0 * math.asin(0.25 * u1)
        theta = math.atan2(eta, xi)
        t = _mod2pi(theta + 0.5 * u + math.pi)
        v = _mod2pi(phi - t + u)
        return t >= -ZERO and u <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rup_lum_rm(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula 8.7 (L+R+L-R-)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho = 0.25 * (2.0 + math.sqrt(xi * xi + eta * eta))
    if rho <= 1.0:
        u = math.acos(rho)
        if _beaten(bound, 2.0 * u + _turn_either(phi + 2.0 * u)):  # the middle arcs; t - v = phi + 2u (mod 2 pi)
            return False, 0.0, 0.0, 0.0
        if bound < math.inf:  # cos u = rho; the arc between is 2u < pi
            s_u = math.sqrt(max(0.0, 1.0 - rho * rho))
            near = _tau_near(s_u, rho, 2.0 * s_u * rho, 2.0 * rho * rho - 1.0, rho, xi, eta)
            if _hopeless(bound, 2.0 * u, _angle_range(near, ATAN_ERROR),
                         _angle_range(near - 2.0 * u - phi, ATAN_ERROR), -1.0):
                return False, 0.0, 0.0, 0.0
        t, v = _tau_omega(u, -u, xi, eta, phi)
        return t >= -ZERO and v <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rum_lum_rp(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula 8.8 (L+R-L-R+)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    if 0.0 <= rho <= 1.0:
        u = -math.acos(rho)
        if u >= -0.5 * math.pi:
            if _beaten(bound, -2.0 * u + _turn_either(phi)):  # the middle arcs; t - v = phi (mod 2 pi)
                return False, 0.0, 0.0, 0.0
            if bound < math.inf:  # cos u = rho; the arc between is 0
                near = _tau_near(-math.sqrt(max(0.0, 1.0 - rho * rho)), rho, 0.0, 1.0, rho, xi, eta)
                if _hopeless(bound, -2.0 * u, _angle_range(near, ATAN_ERROR), _angle_range(near - phi, ATAN_ERROR),
                             1.0):
                    return False, 0.0, 0.0, 0.0
            t, v = _tau_omega(u, u, xi, eta, phi)
            return t >= -ZERO and v >= -ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_sm_lm(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula 8.9 (L+R-(pi/2)S-L-)."""
    xi, eta = x - sphi, y - 1.0 + cphi
    rho = math.sqrt(xi * xi + eta * eta)
    if rho >= 2.0:
        r = math.sqrt(rho * rho - 4.0)
        u = 2.0 - r
        if _beaten(bound, -u + _turn_either(phi - HALF_PI)):  # t + v = phi - pi/2 (mod 2 pi)
            return False, 0.0, 0.0, 0.0
        if bound < math.inf:
            near = _atan2_near(eta, xi) + _atan2_near(r, -2.0)
            error = 2.0 * ATAN_ERROR
            if u > ZERO or _hopeless(bound, -u, _angle_range(near, error),
                                     _angle_range(phi - HALF_PI - near, error), -1.0):
                return False, 0.0, 0.0, 0.0
        theta = math.atan2(eta, xi)
        t = _mod2pi(theta + math.atan2(r, -2.0))
        v = _mod2pi(phi - 0.5 * math.pi - t)
        return t >= -ZERO and u <= ZERO and v <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_sm_rm(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula 8.10 (L+R-(pi/2)S-R-)."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho = math.sqrt(eta * eta + xi * xi)
    if rho >= 2.0:
        u = 2.0 - rho
        if _beaten(bound, -u + _turn_left(phi - HALF_PI)):  # t - v = phi - pi/2 (mod 2 pi), t >= 0 >= v
            return False, 0.0, 0.0, 0.0
        if bound < math.inf:
            near = _atan2_near(xi, -eta)
            if u > ZERO or _hopeless(bound, -u, _angle_range(near, ATAN_ERROR),
                                     _angle_range(near + HALF_PI - phi, ATAN_ERROR), -1.0):
                return False, 0.0, 0.0, 0.0
        theta = math.atan2(xi, -eta)
        t = theta
        v = _mod2pi(t + 0.5 * math.pi - phi)
        return t >= -ZERO and u <= ZERO and v <= ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _lp_rm_s_lm_rp(x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula 8.11 (L+R-(pi/2)S-L-(pi/2)R+), with OMPL's correction of the paper's typo."""
    xi, eta = x + sphi, y - 1.0 - cphi
    rho = math.sqrt(xi * xi + eta * eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= ZERO:
            if _beaten(bound, -u + _turn_either(phi)):  # t - v = phi (mod 2 pi)
                return False, 0.0, 0.0, 0.0
            if bound < math.inf:
                near = _atan2_near((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta)
                if _hopeless(bound, -u, _angle_range(near, ATAN_ERROR), _angle_range(near - phi, ATAN_ERROR), 1.0):
                    return False, 0.0, 0.0, 0.0
            t = _mod2pi(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = _mod2pi(t - phi)
            return t >= -ZERO and v >= -ZERO, t, u, v
    return False, 0.0, 0.0, 0.0


@njit(cache=True)
def _formula(kind: int, x: float, y: float, phi: float, sphi: float, cphi: float, bound: float) -> tuple:
    """Formula ``kind`` (see ``GROUPS``) at the normalised goal ``(x, y, phi)``, ``sphi``/``cphi`` the sine and
    cosine of ``phi``: (exists, t, u, v); "no candidate" when it cannot be shorter than ``bound``."""
    if kind == 0:
        return _lp_sp_lp(x, y, phi, sphi, cphi, bound)
    if kind == 1:
        return _lp_sp_rp(x, y, phi, sphi, cphi, bound)
    if kind == 2:
        return _lp_rm_l(x, y, phi, sphi, cphi, bound)
    if kind == 3:
        return _lp_rup_lum_rm(x, y, phi, sphi, cphi, bound)
    if kind == 4:
        return _lp_rum_lum_rp(x, y, phi, sphi, cphi, bound)
    if kind == 5:
        return _lp_rm_sm_lm(x, y, phi, sphi, cphi, bound)
    if kind == 6:
        return _lp_rm_sm_rm(x, y, phi, sphi, cphi, bound)
    return _lp_rm_s_lm_rp(x, y, phi, sphi, cphi, bound)


@njit(cache=True)
def _group_floor(kind: int, x: float, y: float, phi: float, sphi: float, cphi: float) -> float:
    """A lower bound (turning radii) on the length of every candidate of formula ``kind`` >= 2 under the four
    symmetries at the goal ``(x, y, phi)``, inf when none can exist: the formulas' own first bounds, whose circle
    distances take two values among the four symmetries and whose headings are ±phi (see the formulas)."""
    if kind == 2 or kind == 5:
        a = (x - sphi) ** 2 + (y - 1.0 + cphi) ** 2
        b = (x + sphi) ** 2 + (-y - 1.0 + cphi) ** 2
    else:
        a = (x + sphi) ** 2 + (y - 1.0 - cphi) ** 2
        b = (x - sphi) ** 2 + (-y - 1.0 - cphi) ** 2
    low, high = min(a, b), max(a, b)
    below, above = 1.0 - PRUNE_SLACK, 1.0 + PRUNE_SLACK  # the formulas test roots: keep a margin for rounding
    if kind == 2:  # L+R-L: |u| >= rho / 2 for rho <= 4
        return math.inf if low > 16.0 * above else max(0.5 * math.sqrt(low), _turn_either(phi))
    if kind == 3:
        return math.inf if low > 4.0 * above else 0.0
    if kind == 4:
        exists = 4.0 * below <= a <= 20.0 * above or 4.0 * below <= b <= 20.0 * above
        return 0.0 if exists else math.inf
    if kind == 5:
        if high < 8.0 * below:
            return math.inf
        turn = min(_turn_either(phi - HALF_PI), _turn_either(-phi - HALF_PI))
        return max(math.sqrt(max(low - 4.0, 0.0)) - 2.0, 0.0) + turn
    if kind == 6:
        if high < 4.0 * below:
            return math.inf
        return max(math.sqrt(low) - 2.0, 0.0) + min(_turn_left(phi - HALF_PI), _turn_left(-phi - HALF_PI))
    if high < 20.0 * below:
        return math.inf
    return max(math.sqrt(max(low - 4.0, 0.0)) - 4.0, 0.0) + _turn_either(phi)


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
def search_words(x: float, y: float, phi: float, prune: bool) -> tuple:
    """OMPL's shortest Reeds-Shepp word to the goal ``(x, y, phi)`` (turning radii, rad) from the origin.

    With ``prune``, a candidate is not solved once a lower bound on its length shows that it cannot be kept (see
    the formulas); the word and every value returned are those of the whole search (``prune`` False), which
    solves every candidate as OMPL does.

    Returns ``(word type, l0, l1, l2, l3, l4, total)``: segment lengths in turning radii, negative in reverse.
    """
    cphi, sphi = math.cos(phi), math.sin(phi)
    xb = x * cphi + y * sphi
    yb = x * sphi - y * cphi
    # every candidate drives at least the straight-line distance, its fixed quarter turns included
    reach = math.sqrt(x * x + y * y) if prune else -math.inf
    best_type, l0, l1, l2, l3, l4, total = 0, NO_PATH, 0.0, 0.0, 0.0, 0.0, NO_PATH
    lmin = total
    for g in range(GROUPS.shape[0]):
        formula, word_type, layout = GROUPS[g, 0], GROUPS[g, 2], GROUPS[g, 5]
        if GROUPS[g, 3]:
            lmin = total - GROUPS[g, 4] * HALF_PI
        if _beaten(lmin, reach - GROUPS[g, 4] * HALF_PI):
            continue
        bound = lmin if prune else math.inf
        gx, gy = (xb, yb) if GROUPS[g, 1] else (x, y)
        if prune and formula >= 2 and _beaten(lmin, _group_floor(formula, gx, gy, phi, sphi, cphi)):
            continue
        for symmetry in range(4):
            timeflip = symmetry == 1 or symmetry == 3
            reflect = symmetry >= 2
            flipped = timeflip != reflect  # then the goal heading is -phi: sin(-phi) = -sin(phi) exactly
            ok, t, u, v = _formula(formula, -gx if timeflip else gx, -gy if reflect else gy,
                                   -phi if flipped else phi, -sphi if flipped else sphi, cphi, bound)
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
                if prune:
                    bound = lmin
    return best_type, l0, l1, l2, l3, l4, total


@njit(cache=True)
def reeds_shepp_search(x: float, y: float, phi: float) -> tuple:
    """OMPL's shortest Reeds-Shepp word to the goal ``(x, y, phi)`` (turning radii, rad), by the pruned search
    (:func:`search_words`): ``(word type, l0, l1, l2, l3, l4, total)``."""
    return search_words(x, y, phi, True)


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
