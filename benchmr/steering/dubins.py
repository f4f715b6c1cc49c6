"""Dubins curves: the shortest forward-only paths of bounded curvature between two poses (Dubins 1957).

A Dubins word is three segments, each a left turn (L), a straight line (S) or a right turn (R): LSL, RSR, RSL,
LSR, RLR, LRL. The kernels reproduce OMPL's ``DubinsStateSpace(r, False)`` (OMPL 2.0): the same word for every
pose pair, including its choices between equally long words, so distances and poses agree with OMPL to rounding.
OMPL 2.0 picks the word in two ways, and so do these kernels:

* "long" pose pairs (far apart for their headings) by the Dubins set classification of Shkel & Lumelsky (2001,
  with the corrections of Lim et al. 2023): the two headings' quadrants and a few switching functions name the word;
  OMPL evaluates those switching functions in single precision (``sqrtf``/``atan2f``), and so do we;
* all others by trying the six words in the order above and keeping the first of least length.

Single precision makes OMPL's word, in slivers of about 1e-7 rad next to a switching surface, a little longer than
the shortest, and next to where a turn wraps from 2 pi to 0 a whole loop (2 pi r) longer; equality with OMPL keeps
that too. Poses less than 1e-6 r apart with headings within 1e-6 rad are joined by OMPL's straight segment of length
d (it ignores the heading change).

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

TWO_PI = 2.0 * math.pi
HALF_PI = 0.5 * math.pi
#: OMPL's tolerance for "the same pose" and for angles just below 2 pi (in turning radii / rad)
DUBINS_EPS = 1e-6
#: OMPL's tolerance below zero for a word's existence test and for angles (rad)
DUBINS_ZERO = -1e-7
#: the length OMPL gives a word that does not exist (C's DBL_MAX, in turning radii)
NO_PATH = np.finfo(np.float64).max

LSL, RSR, RSL, LSR, RLR, LRL = 0, 1, 2, 3, 4, 5
#: in the classification: the shorter of LSR and RSL
EITHER = -1
#: word names by index
WORDS = ("LSL", "RSR", "RSL", "LSR", "RLR", "LRL")
#: the curvature sign of each word's three segments (+1 left, 0 straight, -1 right)
TURNS = np.array([[1, 0, 1], [-1, 0, -1], [-1, 0, 1], [1, 0, -1], [-1, 1, -1], [1, -1, 1]], dtype=np.int64)


@njit(cache=True)
def _mod2pi(x: float) -> float:
    """``x`` (rad) in [0, 2 pi), with OMPL's snapping of values just below 0 or 2 pi to 0."""
    if DUBINS_ZERO < x < 0.0:
        return 0.0
    wrapped = x - TWO_PI * math.floor(x / TWO_PI)
    if TWO_PI - wrapped < 0.5 * DUBINS_EPS:
        return 0.0
    return wrapped


@njit(cache=True)
def _ompl_yaw(yaw: float) -> float:
    """``yaw`` (rad) in OMPL's SO(2) range [-pi, pi), as benchmr hands poses to OMPL."""
    if -math.pi <= yaw < math.pi:
        return yaw
    wrapped = yaw - TWO_PI * math.floor((yaw + math.pi) / TWO_PI)
    return wrapped if -math.pi <= wrapped < math.pi else -math.pi


@njit(cache=True)
def _wrap(yaw: float) -> float:
    """``yaw`` (rad) wrapped to [-pi, pi) as OMPL's ``SO2StateSpace::enforceBounds`` does it."""
    wrapped = yaw if abs(yaw) < TWO_PI else np.fmod(yaw, TWO_PI)
    if wrapped < -math.pi:
        wrapped += TWO_PI
    elif wrapped >= math.pi:
        wrapped -= TWO_PI
    return wrapped


# --- the six words in double precision: (word, t, p, q), or (LSL, 0, NO_PATH, 0) when the word does not exist ---


@njit(cache=True)
def _lsl(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    tmp = 2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sa - sb))
    if tmp < DUBINS_ZERO:
        return LSL, 0.0, NO_PATH, 0.0
    theta = math.atan2(cb - ca, d + sa - sb)
    return LSL, _mod2pi(-alpha + theta), math.sqrt(max(tmp, 0.0)), _mod2pi(beta - theta)


@njit(cache=True)
def _rsr(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    tmp = 2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sb - sa))
    if tmp < DUBINS_ZERO:
        return LSL, 0.0, NO_PATH, 0.0
    theta = math.atan2(ca - cb, d - sa + sb)
    return RSR, _mod2pi(alpha - theta), math.sqrt(max(tmp, 0.0)), _mod2pi(-beta + theta)


@njit(cache=True)
def _rsl(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    tmp = d * d - 2.0 + 2.0 * (ca * cb + sa * sb - d * (sa + sb))
    if tmp < DUBINS_ZERO:
        return LSL, 0.0, NO_PATH, 0.0
    p = math.sqrt(max(tmp, 0.0))
    theta = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
    return RSL, _mod2pi(alpha - theta), p, _mod2pi(beta - theta)


@njit(cache=True)
def _lsr(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    tmp = -2.0 + d * d + 2.0 * (ca * cb + sa * sb + d * (sa + sb))
    if tmp < DUBINS_ZERO:
        return LSL, 0.0, NO_PATH, 0.0
    p = math.sqrt(max(tmp, 0.0))
    theta = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
    return LSR, _mod2pi(-alpha + theta), p, _mod2pi(-beta + theta)


@njit(cache=True)
def _rlr(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    tmp = 0.125 * (6.0 - d * d + 2.0 * (ca * cb + sa * sb + d * (sa - sb)))
    if not abs(tmp) < 1.0:
        return LSL, 0.0, NO_PATH, 0.0
    p = TWO_PI - math.acos(tmp)
    theta = math.atan2(ca - cb, d - sa + sb)
    t = _mod2pi(alpha - theta + 0.5 * p)
    return RLR, t, p, _mod2pi(alpha - beta - t + p)


@njit(cache=True)
def _lrl(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    tmp = 0.125 * (6.0 - d * d + 2.0 * (ca * cb + sa * sb - d * (sa - sb)))
    if not abs(tmp) < 1.0:
        return LSL, 0.0, NO_PATH, 0.0
    p = TWO_PI - math.acos(tmp)
    theta = math.atan2(-ca + cb, d + sa - sb)
    t = _mod2pi(-alpha + theta + 0.5 * p)
    return LRL, t, p, _mod2pi(beta - alpha - t + p)


@njit(cache=True)
def _word(kind: int, d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    """Word ``kind`` (LSL ... LRL) for the normalised problem ``(d, alpha, beta)``."""
    if kind == LSL:
        return _lsl(d, alpha, beta, ca, sa, cb, sb)
    if kind == RSR:
        return _rsr(d, alpha, beta, ca, sa, cb, sb)
    if kind == RSL:
        return _rsl(d, alpha, beta, ca, sa, cb, sb)
    if kind == LSR:
        return _lsr(d, alpha, beta, ca, sa, cb, sb)
    if kind == RLR:
        return _rlr(d, alpha, beta, ca, sa, cb, sb)
    return _lrl(d, alpha, beta, ca, sa, cb, sb)


@njit(cache=True)
def _shorter_of(first: tuple, second: tuple) -> tuple:
    """``second`` if strictly shorter than ``first``, else ``first``."""
    if second[1] + second[2] + second[3] < first[1] + first[2] + first[3]:
        return second
    return first


# --- the switching functions of the classification, in single precision as OMPL computes them ---


@njit(cache=True)
def _sqrtf(x: float) -> float:
    """C's ``sqrtf(std::max(x, 0.0))``: the root of ``x`` rounded to float32."""
    return float(math.sqrt(np.float32(max(x, 0.0))))


@njit(cache=True)
def _atan2f(y: float, x: float) -> float:
    """C's ``atan2f`` of the float32-rounded arguments."""
    return math.atan2(np.float32(y), np.float32(x))


@njit(cache=True)
def _lsr_f(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    """Single-precision (t, p, q) of LSR."""
    p = _sqrtf(-2.0 + d * d + 2.0 * (ca * cb + sa * sb + d * (sa + sb)))
    theta = float(_atan2f(-ca - cb, d + sa + sb) - _atan2f(-2.0, p))
    return _mod2pi(-alpha + theta), p, _mod2pi(-beta + theta)


@njit(cache=True)
def _rsl_f(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    """Single-precision (t, p, q) of RSL."""
    p = _sqrtf(d * d - 2.0 + 2.0 * (ca * cb + sa * sb - d * (sa + sb)))
    theta = float(_atan2f(ca + cb, d - sa - sb) - _atan2f(2.0, p))
    return _mod2pi(alpha - theta), p, _mod2pi(beta - theta)


@njit(cache=True)
def _rsr_f(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    """Single-precision (t, p, q) of RSR."""
    theta = float(_atan2f(ca - cb, d - sa + sb))
    p = _sqrtf(2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sb - sa)))
    return _mod2pi(alpha - theta), p, _mod2pi(-beta + theta)


@njit(cache=True)
def _lsl_f(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    """Single-precision (t, p, q) of LSL."""
    theta = float(_atan2f(cb - ca, d + sa - sb))
    p = _sqrtf(2.0 + d * d - 2.0 * (ca * cb + sa * sb - d * (sa - sb)))
    return _mod2pi(-alpha + theta), p, _mod2pi(beta - theta)


@njit(cache=True)
def _quadrant(angle: float) -> int:
    """0..3 for ``angle`` (rad) in [0, pi/2], (pi/2, pi], (pi, 3 pi/2], (3 pi/2, 2 pi]; -1 outside."""
    if 0.0 <= angle <= HALF_PI:
        return 0
    if HALF_PI < angle <= math.pi:
        return 1
    if math.pi < angle <= 3.0 * HALF_PI:
        return 2
    if 3.0 * HALF_PI < angle <= TWO_PI:
        return 3
    return -1


@njit(cache=True)
def _classified(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    """The word the Dubins set classification names for a long pose pair (OMPL's ``dubinsClassification``).

    Classes A(row)(column) by the quadrants of alpha and beta; the switching functions compare single-precision
    segment lengths (t, p, q) of the CSC words. ``EITHER`` keeps the shorter of LSR and RSL (LSR on a tie).
    """
    row, column = _quadrant(alpha), _quadrant(beta)
    if row < 0 or column < 0:
        return LSL, 0.0, NO_PATH, 0.0
    args = (d, alpha, beta, ca, sa, cb, sb)
    kind = EITHER
    if row == 0:
        if column == 0:
            kind = RSL
        elif column == 1:
            if _rsr_f(*args)[0] - math.pi < 0.0:
                rsr, rsl = _rsr_f(*args), _rsl_f(*args)
                kind = RSR if rsr[1] - rsl[1] - 2.0 * (rsl[2] - math.pi) < 0.0 else RSL
        elif column == 2:
            kind = RSR if _rsr_f(*args)[0] - math.pi < 0.0 else LSR
        else:
            rsr = _rsr_f(*args)
            kind = LSR if rsr[0] - math.pi > 0.0 else (RSL if rsr[2] - math.pi > 0.0 else RSR)
    elif row == 1:
        if column == 0:
            if _lsl_f(*args)[2] - math.pi < 0.0:
                lsl, rsl = _lsl_f(*args), _rsl_f(*args)
                kind = LSL if lsl[1] - rsl[1] - 2.0 * (rsl[0] - math.pi) < 0.0 else RSL
        elif column == 1:
            rsl = _rsl_f(*args)
            if alpha > beta:
                kind = LSL if _lsl_f(*args)[1] - rsl[1] - 2.0 * (rsl[0] - math.pi) < 0.0 else RSL
            else:
                kind = RSR if _rsr_f(*args)[1] - rsl[1] - 2.0 * (rsl[2] - math.pi) < 0.0 else RSL
        elif column == 2:
            kind = RSR
        else:
            kind = RSR if _rsr_f(*args)[2] - math.pi < 0.0 else RSL
    elif row == 2:
        if column == 0:
            kind = LSL if _lsl_f(*args)[2] - math.pi < 0.0 else LSR
        elif column == 1:
            kind = LSL
        elif column == 2:
            lsr = _lsr_f(*args)
            if alpha < beta:
                kind = RSR if _rsr_f(*args)[1] - lsr[1] - 2.0 * (lsr[0] - math.pi) < 0.0 else LSR
            else:
                kind = LSL if _lsl_f(*args)[1] - lsr[1] - 2.0 * (lsr[2] - math.pi) < 0.0 else LSR
        else:
            rsr = _rsr_f(*args)
            if rsr[2] - math.pi < 0.0:
                lsr = _lsr_f(*args)
                kind = RSR if rsr[1] - lsr[1] - 2.0 * (lsr[0] - math.pi) < 0.0 else LSR
    else:
        if column == 0:
            lsl = _lsl_f(*args)
            kind = RSL if lsl[0] - math.pi > 0.0 else (LSR if lsl[2] - math.pi > 0.0 else LSL)
        elif column == 1:
            kind = LSL if _lsl_f(*args)[0] - math.pi < 0.0 else RSL
        elif column == 2:
            lsl = _lsl_f(*args)
            if lsl[0] - math.pi < 0.0:
                lsr = _lsr_f(*args)
                kind = LSL if lsl[1] - lsr[1] - 2.0 * (lsr[2] - math.pi) < 0.0 else LSR
        else:
            kind = LSR
    if kind == EITHER:
        return _shorter_of(_lsr(*args), _rsl(*args))
    return _word(kind, *args)


@njit(cache=True)
def _exhaustive(d: float, alpha: float, beta: float, ca: float, sa: float, cb: float, sb: float) -> tuple:
    """The first shortest of the six words, tried in the order LSL RSR RSL LSR RLR LRL."""
    best = _lsl(d, alpha, beta, ca, sa, cb, sb)
    for kind in range(1, 6):
        best = _shorter_of(best, _word(kind, d, alpha, beta, ca, sa, cb, sb))
    return best


@njit(cache=True)
def dubins_word(a: np.ndarray, b: np.ndarray, radius: float) -> tuple:
    """OMPL's Dubins word a→b: ``(word, t, p, q)``, the segment lengths in turning radii (``WORDS[word]``)."""
    ax, ay, ath = a[0], a[1], _ompl_yaw(a[2])
    dx, dy = b[0] - ax, b[1] - ay
    d = math.sqrt(dx * dx + dy * dy) / radius
    theta = math.atan2(dy, dx)
    alpha = _mod2pi(_mod2pi(ath - theta))
    beta = _mod2pi(_mod2pi(_ompl_yaw(b[2]) - theta))
    if d < DUBINS_EPS and abs(alpha - beta) < DUBINS_EPS:
        return LSL, 0.0, d, 0.0
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    sum_cos = ca + cb
    if abs(sa) + abs(sb) + math.sqrt(4.0 - sum_cos * sum_cos) - d < 0.0:
        return _classified(d, alpha, beta, ca, sa, cb, sb)
    return _exhaustive(d, alpha, beta, ca, sa, cb, sb)


@njit(cache=True)
def _pose_on(a: np.ndarray, word: int, lengths: tuple, fraction: float, radius: float) -> tuple:
    """The pose ``(x m, y m, yaw rad)`` at ``fraction`` of the word's length from ``a``, as OMPL computes it."""
    seg = fraction * (lengths[0] + lengths[1] + lengths[2])
    x, y, yaw = 0.0, 0.0, _ompl_yaw(a[2])
    for i in range(3):
        if not seg > 0.0:
            break
        v = min(seg, lengths[i])
        phi = yaw
        seg -= v
        turn = TURNS[word, i]
        if turn > 0:
            x, y, yaw = x + math.sin(phi + v) - math.sin(phi), y - math.cos(phi + v) + math.cos(phi), phi + v
        elif turn < 0:
            x, y, yaw = x - math.sin(phi - v) + math.sin(phi), y + math.cos(phi - v) - math.cos(phi), phi - v
        else:
            x, y = x + v * math.cos(phi), y + v * math.sin(phi)
    return x * radius + a[0], y * radius + a[1], _wrap(yaw)


@njit(cache=True)
def dubins_distance(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> float:
    """Length (m) of the shortest forward Dubins path a→b of turning radius ``params[0]`` (m)."""
    word = dubins_word(a, b, params[0])
    return params[0] * (word[1] + word[2] + word[3])


@njit(cache=True)
def dubins_interpolate(a: np.ndarray, b: np.ndarray, fractions: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Poses at ``fractions`` of the Dubins path a→b's length; the ends exactly ``a`` and ``b``."""
    radius = params[0]
    word, t, p, q = dubins_word(a, b, radius)
    out = np.empty((fractions.shape[0], 3))
    for i in range(fractions.shape[0]):
        f = fractions[i]
        if f <= 0.0:
            out[i, 0], out[i, 1], out[i, 2] = a[0], a[1], a[2]
        elif f >= 1.0:
            out[i, 0], out[i, 1], out[i, 2] = b[0], b[1], b[2]
        else:
            out[i, 0], out[i, 1], out[i, 2] = _pose_on(a, word, (t, p, q), f, radius)
    return out


@njit(cache=True)
def dubins_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float,
                  params: np.ndarray) -> np.ndarray:
    """The Dubins path a→b at equal arc-length steps of at most ``max_step`` (m) of ‖Δp‖ + rotation_radius·|Δθ|.

    A step of arc length s moves the position at most s and turns the heading at most s / r, so
    ``ceil(L (1 + rotation_radius / r) / max_step)`` steps suffice. Rows ``(x, y, yaw, +1)``.
    """
    radius = params[0]
    word, t, p, q = dubins_word(a, b, radius)
    length = radius * (t + p + q)
    count = 1
    if length > 0.0 and t + p + q < NO_PATH:
        count = max(1, math.ceil(length * (1.0 + rotation_radius / radius) / max_step))
    out = np.empty((count + 1, 4))
    out[0, 0], out[0, 1], out[0, 2] = a[0], a[1], a[2]
    for i in range(1, count):
        out[i, 0], out[i, 1], out[i, 2] = _pose_on(a, word, (t, p, q), i / count, radius)
    out[count, 0], out[count, 1], out[count, 2] = b[0], b[1], b[2]
    out[:, 3] = 1.0
    return out


class DubinsSteer(CompiledSteer):
    """Forward-only Dubins curves of minimum turning radius ``turning_radius`` (m), equal to OMPL's
    ``DubinsStateSpace(turning_radius, False)``; ``distance(a, b)`` is the shortest forward path a→b (m)."""

    name = "dubins"
    reverses = False
    symmetric = False

    def __init__(self, turning_radius: float) -> None:
        radius = positive_length(turning_radius, "turning_radius", self.name)
        self.turning_radius = radius
        self._kernel = SteerKernel(dubins_distance, dubins_interpolate, dubins_sample, np.array([radius]))

    def kernel(self) -> SteerKernel:
        return self._kernel

    def pieces(self, a: np.ndarray, b: np.ndarray) -> CurvePieces | None:
        """OMPL's word a→b (the one the kernels sample) as three arcs and straights, lengths in metres."""
        radius = self.turning_radius
        word, *lengths = dubins_word(as_pose(a), as_pose(b), radius)
        if not sum(lengths) < NO_PATH:
            return None
        name = WORDS[word]
        pieces = [CurvaturePiece(letter, radius * length, float(TURNS[word, i]) / radius)  # type: ignore[arg-type]
                  for i, (letter, length) in enumerate(zip(name, lengths, strict=True))]
        return CurvePieces(name, pieces, {"turning_radius": radius})

    @property
    def nearest_metric(self) -> NearestMetric:
        return NearestMetric("dubins", self.turning_radius, exact=True)
