"""Clothoids and continuous-curvature (CC) turns: the geometry the CC and HC steer functions share
(Fraichard & Scheuer 2004, "From Reeds and Shepp's to continuous-curvature paths"; Banzhaf et al. 2017, hybrid
curvature).

A clothoid of sharpness σ (1/m²) from curvature 0 has heading σs²/2 after arc length s, and its position is a
pair of Fresnel integrals, ``x = ∫₀ˢ cos(σt²/2) dt``, ``y = ∫₀ˢ sin(σt²/2) dt`` (computed here by Gauss-Legendre
quadrature on sub-intervals of at most one radian of phase, accurate to about 1e-15 m per metre).

A **CC turn** of deflection δ (rad) between two poses of curvature 0 is a clothoid from 0 to κ, a circular arc of
radius 1/κ and a clothoid back to 0 (δ ≥ δ_min = κ²/σ), or, for δ < δ_min, two symmetric clothoids of a smaller
sharpness chosen so that the turn still ends on the same circle (an elementary path). Either way the turn starts
and ends on the circle of radius R_Ω about the centre Ω of its arc: seen from the start pose (x forward, y left)
Ω lies at (x_Ω, y_Ω), seen from the end pose at (−x_Ω, y_Ω). An **HC turn** ends (or starts) on its arc at full
curvature κ, as a turn does at a cusp of a hybrid-curvature path: there Ω lies at (0, 1/κ) from the pose.

With these relations a path is a word of turns and straight segments whose circle centres follow from each other
by fixed offsets turned with the heading at each junction; :func:`solve_word` solves the words of Reeds and
Shepp's families: CSC, C|C(π/2)SC, CSC(π/2)|C and C|C(π/2)SC(π/2)|C (one straight: a quadratic) and CCC (three
circles in a triangle) in closed form, C|CC|C and CC|CC (two equal middle deflections) by a bracketed root.
Units: metres and radians; curvature 1/m, sharpness 1/m².

The Reeds-Shepp tables hold every word family the ``steering_functions`` library searches (also a cusp beside
the straight: C|SC, CS|C, C|S|C); in HC paths a turn between curvature-0 ends (or a start/goal at ±κ) may drive
its arc back between two cusps at full curvature (c|A|c, :func:`reverses_on_arc`), as the library's irregular
turns do. ``benchmr/steering/reference_clothoid.py`` searches the same families exhaustively (tests only).

Known limits, measured: two turns joined by a straight need their centres at least 2·x_Ω apart, so forward-only
(CC-Dubins) U-turns whose lateral offset lies in (2·y_Ω, 2·y_Ω + 2·x_Ω) have only looping words (κ = σ = 0.2,
offset 10.5 m: 48.2 m against Dubins' 16.2 m; CC-Reeds-Shepp takes a cusp instead: 18.2 m); the exhaustive search
confirms that every CC-Dubins curve there loops (tests/steering/test_cc_reference.py), so the loop stays: a
shorter curve would need turns outside the CC family (e.g. curvature dipping below κ between two turns).
Single-turn words (T, TS, ST, TT, T|T), which solve only a set of pose pairs of measure zero, are not in the
tables.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.steering.base import CompiledSteer, CurvaturePiece, CurvePieces, NearestMetric, SteerKernel, as_pose

TWO_PI = 2.0 * math.pi
#: deflections this close to 2π (rad) are rounding errors of a zero deflection
ANGLE_EPS = 1e-10

# 10-point Gauss-Legendre nodes and weights on [-1, 1]
_GL_X = np.array([-0.9739065285171717, -0.8650633666889845, -0.6794095682990244, -0.4333953941292472,
                  -0.1488743389816312, 0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                  0.8650633666889845, 0.9739065285171717])
_GL_W = np.array([0.0666713443086881, 0.1494513491505806, 0.2190863625159820, 0.2692667193099963,
                  0.2955242247147529, 0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                  0.1494513491505806, 0.0666713443086881])

# Word encoding: WORDS[w, e] = (kind, side, direction, start curvature kind, end curvature kind, fixed deflection)
# kind 0 none, 1 turn, 2 straight; side +1 left / -1 right; direction +1 forward / -1 reverse; curvature kind
# 0 (curvature 0 at that end: a clothoid), 1 (full curvature: on the arc, at a cusp) or 2 (full curvature at the
# start or goal of the path, HC's end curvature ±κ); fixed deflection in rad, or -1 when free.
E_KIND, E_SIDE, E_DIR, E_KS, E_KE, E_FIXED = 0, 1, 2, 3, 4, 5
NONE, TURN, STRAIGHT = 0, 1, 2
MAX_ELEMENTS = 5
#: ``fixed`` of the two middle turns of a CCCC word: free, but equal to each other
SHARED = -2.0
#: what :func:`solve_word` returns when the word has no solution for either root
NO_ROOT = -1.0
#: grid (intervals over [0, π]) on which the CCCC words' middle deflection is bracketed
CCCC_GRID = 96

# params layout shared by the CC and HC kernels; P_HYBRID 1 lets a CC turn reverse on its arc (HC only)
P_KAPPA, P_SIGMA, P_XO, P_YO, P_RADIUS, P_DMIN, P_CLOTHOID, P_HYBRID = 0, 1, 2, 3, 4, 5, 6, 7
PARAM_COUNT = 8


@njit(cache=True)
def clothoid_xy(sigma: float, s: float) -> tuple:
    """Position ``(x, y)`` (m) after arc length ``s`` (m) on a clothoid of sharpness ``sigma`` (1/m²) that starts at
    the origin heading along x with curvature 0 (heading after it: sigma·s²/2)."""
    if s <= 0.0:
        return 0.0, 0.0
    if sigma == 0.0:
        return s, 0.0
    parts = 1 + int(abs(sigma) * s * s)
    h = s / parts
    x, y = 0.0, 0.0
    for p in range(parts):
        mid = (p + 0.5) * h
        for i in range(10):
            t = mid + 0.5 * h * _GL_X[i]
            phase = 0.5 * sigma * t * t
            x += _GL_W[i] * math.cos(phase)
            y += _GL_W[i] * math.sin(phase)
    return 0.5 * h * x, 0.5 * h * y


def cc_params(kappa: float, sigma: float, words: np.ndarray, hybrid: bool = False) -> np.ndarray:
    """The kernel parameters for maximum curvature ``kappa`` (1/m) and maximum sharpness ``sigma`` (1/m²), with
    the word table appended (so that one set of compiled kernels serves every family); ``hybrid``: a CC turn of
    deflection above δ_min + π may reverse on its arc (c|A|c, see :func:`reverses_on_arc`)."""
    length = kappa / sigma
    xc, yc = clothoid_xy(sigma, length)
    theta = 0.5 * kappa * length
    radius = 1.0 / kappa
    x_o, y_o = xc - radius * math.sin(theta), yc + radius * math.cos(theta)
    head = np.array([kappa, sigma, x_o, y_o, radius, kappa * kappa / sigma, length, 1.0 if hybrid else 0.0])
    return np.concatenate([head, np.ascontiguousarray(words, dtype=np.float64).reshape(-1)])


@njit(cache=True)
def _words(params: np.ndarray) -> np.ndarray:
    return params[PARAM_COUNT:].reshape((-1, MAX_ELEMENTS, 6))


@njit(cache=True)
def cc_distance(a: np.ndarray, b: np.ndarray, params: np.ndarray) -> float:
    """Length (m) of the shortest word a→b (the words are in ``params``, see :func:`cc_params`)."""
    return word_distance(a, b, _words(params), params)


@njit(cache=True)
def cc_interpolate(a: np.ndarray, b: np.ndarray, fractions: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Poses at ``fractions`` of the shortest word's length; the ends exactly ``a`` and ``b``."""
    return word_interpolate(a, b, fractions, _words(params), params)


@njit(cache=True)
def cc_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float,
              params: np.ndarray) -> np.ndarray:
    """The shortest word a→b at equal arc-length steps, rows ``(x, y, yaw, direction)`` (see ``word_states``)."""
    return word_sample(a, b, max_step, rotation_radius, _words(params), params)


@njit(cache=True)
def _mod2pi(angle: float) -> float:
    """``angle`` (rad) in [0, 2π), with values within ANGLE_EPS of 2π taken as 0."""
    v = np.fmod(angle, TWO_PI)
    if v < 0.0:
        v += TWO_PI
    if v > TWO_PI - ANGLE_EPS:
        v = 0.0
    return v


@njit(cache=True)
def _start_vec(ks: float, side: float, direction: float, params: np.ndarray) -> tuple:
    """Where the turn's circle centre lies seen from its start pose (x forward, y left), m."""
    if ks == 0.0:
        return direction * params[P_XO], side * params[P_YO]
    return 0.0, side * params[P_RADIUS]


@njit(cache=True)
def _end_vec(ke: float, side: float, direction: float, params: np.ndarray) -> tuple:
    """Where the turn's circle centre lies seen from its end pose, m."""
    if ke == 0.0:
        return -direction * params[P_XO], side * params[P_YO]
    return 0.0, side * params[P_RADIUS]


@njit(cache=True)
def _rot(angle: float, x: float, y: float) -> tuple:
    c, s = math.cos(angle), math.sin(angle)
    return c * x - s * y, s * x + c * y


@njit(cache=True)
def elementary_sharpness(delta: float, params: np.ndarray) -> float:
    """The sharpness (1/m²) of the symmetric two-clothoid turn of deflection ``delta`` < δ_min (rad) that ends on
    the CC circle, 0 for a zero deflection (then the turn is a straight segment of length 2·x_Ω)."""
    if delta <= 0.0:
        return 0.0
    chord_half = params[P_XO] * math.cos(0.5 * delta) + params[P_YO] * math.sin(0.5 * delta)
    c, s = clothoid_xy(math.pi, math.sqrt(delta / math.pi))  # normalised Fresnel integrals C, S
    unit = c * math.cos(0.5 * delta) + s * math.sin(0.5 * delta)
    scale = chord_half / unit  # sqrt(pi / sigma')
    return math.pi / (scale * scale)


@njit(cache=True)
def _arc_back(delta: float, ks: float, ke: float, params: np.ndarray) -> float:
    """The deflection (rad) of the arc driven back in the turn's c|A|c form (see :func:`reverses_on_arc`)."""
    clothoids = (1.0 if ks == 0.0 else 0.0) + (1.0 if ke == 0.0 else 0.0)
    turned = 0.5 * clothoids * params[P_DMIN]
    return turned - delta if delta < turned else TWO_PI - delta + turned


@njit(cache=True)
def reverses_on_arc(delta: float, ks: float, ke: float, params: np.ndarray) -> bool:
    """Whether a turn of deflection ``delta`` (rad) is shorter as c|A|c: its clothoid(s) driven forward, the arc
    between them driven back (a cusp at full curvature on each side of it), on the same circle with the same ends.
    Only in HC paths (curvature continuous between cusps), for turns whose ends are each a clothoid (curvature 0)
    or the path's start/goal at full curvature (kind 2): a turn with two clothoids when δ > δ_min + π, one with
    one clothoid when δ is below that clothoid's deflection δ_min/2 (then the forward turn does not exist) or
    above δ_min/2 + π."""
    if params[P_HYBRID] == 0.0 or ks == 1.0 or ke == 1.0 or (ks == 2.0 and ke == 2.0):
        return False
    if ks == 0.0 and ke == 0.0:
        return delta > params[P_DMIN] + math.pi
    half = 0.5 * params[P_DMIN]
    return delta < half or delta > half + math.pi


@njit(cache=True)
def turn_length(delta: float, ks: float, ke: float, params: np.ndarray) -> float:
    """Length (m) of a turn of deflection ``delta`` (rad) with curvature kinds ``ks``/``ke`` at its ends (0: zero
    curvature, 1: full); ``inf`` when an HC turn is too short for its clothoid."""
    kappa, sigma = params[P_KAPPA], params[P_SIGMA]
    clothoids = (1.0 if ks == 0.0 else 0.0) + (1.0 if ke == 0.0 else 0.0)
    if reverses_on_arc(delta, ks, ke, params):
        return clothoids * params[P_CLOTHOID] + _arc_back(delta, ks, ke, params) / kappa
    if clothoids == 2.0 and delta < params[P_DMIN]:
        if delta <= 0.0:
            return 2.0 * params[P_XO]
        return 2.0 * math.sqrt(delta / elementary_sharpness(delta, params))
    arc = delta - clothoids * 0.5 * kappa * kappa / sigma
    if arc < -1e-12:
        return math.inf
    return clothoids * params[P_CLOTHOID] + max(arc, 0.0) / kappa


@njit(cache=True)
def _centre(x: float, y: float, heading: float, vec: tuple) -> tuple:
    dx, dy = _rot(heading, vec[0], vec[1])
    return x + dx, y + dy


@njit(cache=True)
def solve_word(a: np.ndarray, b: np.ndarray, word: np.ndarray, params: np.ndarray, root: int,
               values: np.ndarray, best: float = math.inf) -> float:
    """Solve one word from pose ``a`` to pose ``b``: its length (m), ``inf`` when it has no solution (``NO_ROOT``
    when neither root has one); fills
    ``values[e]`` (f8[5]) with the deflection (rad) of turn e or the length (m) of straight e.

    ``root`` (0 or 1) picks one of the two solutions (the two roots of the straight's quadratic, or the two
    mirror triangles of three turns).
    """
    values[:] = 0.0
    n = 0
    while n < MAX_ELEMENTS and word[n, E_KIND] != NONE:
        n += 1
    first, last = word[0], word[n - 1]
    o1 = _centre(a[0], a[1], a[2], _start_vec(first[E_KS], first[E_SIDE], first[E_DIR], params))
    e_last = _end_vec(last[E_KE], last[E_SIDE], last[E_DIR], params)
    o2 = _centre(b[0], b[1], b[2], e_last)
    dx, dy = o2[0] - o1[0], o2[1] - o1[1]
    dist = math.hypot(dx, dy)
    has_straight = False
    for e in range(n):
        if word[e, E_KIND] == STRAIGHT:
            has_straight = True
    if has_straight:
        # offsets between consecutive centres, in the frame of the heading at the end of the first turn
        px, py, qx, qy, phi = 0.0, 0.0, 0.0, 0.0, 0.0
        prev = _end_vec(first[E_KE], first[E_SIDE], first[E_DIR], params)
        for e in range(1, n):
            el = word[e]
            if el[E_KIND] == STRAIGHT:
                qx, qy = _rot(phi, el[E_DIR], 0.0)
                continue
            start = _start_vec(el[E_KS], el[E_SIDE], el[E_DIR], params)
            lx, ly = _rot(phi, start[0] - prev[0], start[1] - prev[1])
            px += lx
            py += ly
            if e < n - 1:
                phi += el[E_SIDE] * el[E_DIR] * el[E_FIXED]
                prev = _end_vec(el[E_KE], el[E_SIDE], el[E_DIR], params)
        pq = px * qx + py * qy
        disc = pq * pq - (px * px + py * py) + dist * dist
        if disc < 0.0:
            return NO_ROOT
        ell = -pq + (math.sqrt(disc) if root == 0 else -math.sqrt(disc))
        if ell < 0.0:
            if ell > -1e-12:
                ell = 0.0
            else:
                return math.inf
        wx, wy = px + ell * qx, py + ell * qy
        if wx * wx + wy * wy < 1e-24:
            return math.inf
        psi1 = math.atan2(dy, dx) - math.atan2(wy, wx)
        psi_last = psi1 + phi
        for e in range(1, n - 1):
            values[e] = ell if word[e, E_KIND] == STRAIGHT else word[e, E_FIXED]
    elif word[1, E_FIXED] == SHARED:
        ok, psi1, psi_last, u = _solve_equal_middle(word, params, dx, dy, dist, root)
        if not ok:
            return NO_ROOT if root == 0 else math.inf
        values[1], values[2] = u, u
    else:
        if n != 3:
            return math.inf
        mid = word[1]
        e0 = _end_vec(first[E_KE], first[E_SIDE], first[E_DIR], params)
        s1 = _start_vec(mid[E_KS], mid[E_SIDE], mid[E_DIR], params)
        e1 = _end_vec(mid[E_KE], mid[E_SIDE], mid[E_DIR], params)
        s2 = _start_vec(last[E_KS], last[E_SIDE], last[E_DIR], params)
        ux, uy = s1[0] - e0[0], s1[1] - e0[1]
        vx, vy = s2[0] - e1[0], s2[1] - e1[1]
        lu, lv = math.hypot(ux, uy), math.hypot(vx, vy)
        if lu < 1e-12 or lv < 1e-12 or dist < 1e-12:
            return math.inf
        cos_a = (lu * lu + dist * dist - lv * lv) / (2.0 * lu * dist)
        if cos_a > 1.0 or cos_a < -1.0:
            return NO_ROOT
        angle = math.atan2(dy, dx) + (math.acos(cos_a) if root == 0 else -math.acos(cos_a))
        mx, my = o1[0] + lu * math.cos(angle), o1[1] + lu * math.sin(angle)
        psi1 = angle - math.atan2(uy, ux)
        psi_last = math.atan2(o2[1] - my, o2[0] - mx) - math.atan2(vy, vx)
        values[1] = _mod2pi(mid[E_SIDE] * mid[E_DIR] * (psi_last - psi1))
    values[0] = _mod2pi(first[E_SIDE] * first[E_DIR] * (psi1 - a[2]))
    values[n - 1] = _mod2pi(last[E_SIDE] * last[E_DIR] * (b[2] - psi_last))
    # the cheap parts first: a word that cannot beat ``best`` stops before its elementary turns' Fresnel integrals
    total = 0.0
    deferred = 0
    for e in range(n):
        el = word[e]
        if el[E_KIND] == STRAIGHT:
            total += values[e]
        elif el[E_KS] == 0.0 and el[E_KE] == 0.0 and 0.0 < values[e] < params[P_DMIN]:
            total += _chord(values[e], params)  # an elementary turn is at least as long as its chord
            deferred += 1
        else:
            total += turn_length(values[e], el[E_KS], el[E_KE], params)
        if total >= best:
            return math.inf
    if deferred:
        for e in range(n):
            el = word[e]
            if el[E_KIND] == TURN and el[E_KS] == 0.0 and el[E_KE] == 0.0 and 0.0 < values[e] < params[P_DMIN]:
                total += turn_length(values[e], 0.0, 0.0, params) - _chord(values[e], params)
    return total


@njit(cache=True)
def _chord(delta: float, params: np.ndarray) -> float:
    """The straight distance (m) between the ends of a CC turn of deflection ``delta`` (rad)."""
    return 2.0 * (params[P_XO] * math.cos(0.5 * delta) + params[P_YO] * math.sin(0.5 * delta))


@njit(cache=True)
def _middle_offset(word: np.ndarray, params: np.ndarray, u: float) -> tuple:
    """The offset (m) from the first to the last centre of a four-turn word whose middle turns both deflect by
    ``u`` (rad), in the frame of the heading at the end of the first turn; and that frame's turn to the last."""
    wx, wy, phi = 0.0, 0.0, 0.0
    prev = _end_vec(word[0, E_KE], word[0, E_SIDE], word[0, E_DIR], params)
    for e in range(1, 4):
        el = word[e]
        start = _start_vec(el[E_KS], el[E_SIDE], el[E_DIR], params)
        lx, ly = _rot(phi, start[0] - prev[0], start[1] - prev[1])
        wx += lx
        wy += ly
        if e < 3:
            phi += el[E_SIDE] * el[E_DIR] * u
            prev = _end_vec(el[E_KE], el[E_SIDE], el[E_DIR], params)
    return wx, wy, phi


# |offset(u)|² of a CCCC word is a trigonometric polynomial of degree 2 in u: five samples over a period give its
# coefficients (a discrete Fourier transform), the grid's cosines and sines are constants
_DFT_ANGLES = TWO_PI * np.arange(5) / 5.0
_DFT = np.vstack((np.cos(_DFT_ANGLES), np.sin(_DFT_ANGLES), np.cos(2 * _DFT_ANGLES), np.sin(2 * _DFT_ANGLES)))
_GRID_ANGLES = math.pi * np.arange(CCCC_GRID + 1) / CCCC_GRID
_GRID = np.vstack((np.cos(_GRID_ANGLES), np.sin(_GRID_ANGLES), np.cos(2 * _GRID_ANGLES), np.sin(2 * _GRID_ANGLES)))


@njit(cache=True)
def _trig2(c: np.ndarray, u: float) -> float:
    cu, su = math.cos(u), math.sin(u)
    return c[0] + c[1] * cu + c[2] * su + c[3] * (2.0 * cu * cu - 1.0) + c[4] * (2.0 * su * cu)


@njit(cache=True)
def _solve_equal_middle(word: np.ndarray, params: np.ndarray, dx: float, dy: float, dist: float,
                        root: int) -> tuple:
    """Reeds and Shepp's CCCC words (C|CC|C, CC|CC): the two middle turns deflect by the same ``u`` in [0, π].
    ``|offset(u)|² = dist²`` (a trigonometric polynomial of degree 2 in u, the offset's links turning by ±u and
    ±2u against each other) is bracketed on a grid and solved by regula falsi; ``root`` picks the bracket.
    Returns ``(ok, heading after the first turn, heading at the start of the last, u)``."""
    reach = 0.0  # |offset(u)| never exceeds the sum of the three links' lengths
    prev = _end_vec(word[0, E_KE], word[0, E_SIDE], word[0, E_DIR], params)
    for e in range(1, 4):
        start = _start_vec(word[e, E_KS], word[e, E_SIDE], word[e, E_DIR], params)
        reach += math.hypot(start[0] - prev[0], start[1] - prev[1])
        prev = _end_vec(word[e, E_KE], word[e, E_SIDE], word[e, E_DIR], params)
    if dist > reach:
        return False, 0.0, 0.0, 0.0
    coef = np.zeros(5)
    for k in range(5):
        wx, wy, _ = _middle_offset(word, params, _DFT_ANGLES[k])
        f = wx * wx + wy * wy - dist * dist
        coef[0] += 0.2 * f
        for j in range(4):
            coef[j + 1] += 0.4 * f * _DFT[j, k]
    found = -1
    previous_u, previous_f = 0.0, 0.0
    lo, hi, f_lo, f_hi = 0.0, 0.0, 0.0, 0.0
    for i in range(CCCC_GRID + 1):
        u = _GRID_ANGLES[i]
        f = coef[0] + coef[1] * _GRID[0, i] + coef[2] * _GRID[1, i] + coef[3] * _GRID[2, i] + coef[4] * _GRID[3, i]
        if i > 0 and (f == 0.0 or (f > 0.0) != (previous_f > 0.0)):
            found += 1
            if found == root:
                lo, hi, f_lo, f_hi = previous_u, u, previous_f, f
                break
        previous_u, previous_f = u, f
    if found != root:
        return False, 0.0, 0.0, 0.0
    u = hi
    side = 0
    scale = max(1.0, dist * dist)
    for _ in range(60):
        if f_hi == f_lo:
            break
        u = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        f = _trig2(coef, u)
        if abs(f) < 1e-13 * scale or hi - lo < 1e-15:
            break
        if (f > 0.0) == (f_hi > 0.0):
            hi, f_hi = u, f
            if side == -1:
                f_lo *= 0.5
            side = -1
        else:
            lo, f_lo = u, f
            if side == 1:
                f_hi *= 0.5
            side = 1
    wx, wy, phi = _middle_offset(word, params, u)
    if wx * wx + wy * wy < 1e-24:
        return False, 0.0, 0.0, 0.0
    psi1 = math.atan2(dy, dx) - math.atan2(wy, wx)
    return True, psi1, psi1 + phi, u


@njit(cache=True)
def _same_pose(a: np.ndarray, b: np.ndarray) -> bool:
    return a[0] == b[0] and a[1] == b[1] and _mod2pi(b[2] - a[2]) == 0.0


@njit(cache=True)
def best_word(a: np.ndarray, b: np.ndarray, words: np.ndarray, params: np.ndarray) -> tuple:
    """The shortest solution over ``words``: ``(word index, root, length m, values)``; index -1 for identical
    poses (length 0) and -2 when no word has a solution (length inf)."""
    best, best_root, best_length = -2, 0, math.inf
    best_values = np.zeros(MAX_ELEMENTS)
    if _same_pose(a, b):
        return -1, 0, 0.0, best_values
    values = np.zeros(MAX_ELEMENTS)
    for w in range(words.shape[0]):
        for root in range(2):
            length = solve_word(a, b, words[w], params, root, values, best_length)
            if length == NO_ROOT:
                break
            if length < best_length:
                best, best_root, best_length = w, root, length
                best_values[:] = values
    return best, best_root, best_length, best_values


@njit(cache=True)
def word_distance(a: np.ndarray, b: np.ndarray, words: np.ndarray, params: np.ndarray) -> float:
    """Length (m) of the shortest word a→b."""
    return best_word(a, b, words, params)[2]


# A solved path, one row per element: kind, side, direction, ks, ke, value (deflection or length), length (m),
# start x, y, yaw, end x, y, yaw, centre x, y, sharpness of an elementary turn (0 otherwise)
R_KIND, R_SIDE, R_DIR, R_KS, R_KE, R_VALUE, R_LEN = 0, 1, 2, 3, 4, 5, 6
R_SX, R_SY, R_SYAW, R_EX, R_EY, R_EYAW, R_OX, R_OY, R_ELEM = 7, 8, 9, 10, 11, 12, 13, 14, 15
ROW = 16


@njit(cache=True)
def solved_path(a: np.ndarray, b: np.ndarray, words: np.ndarray, params: np.ndarray) -> np.ndarray:
    """The elements of the shortest word a→b with their end poses and circle centres (see ``R_*``); no rows for
    identical poses or when no word has a solution."""
    index, _root, _length, values = best_word(a, b, words, params)
    if index < 0:
        return np.zeros((0, ROW))
    word = words[index]
    n = 0
    while n < MAX_ELEMENTS and word[n, E_KIND] != NONE:
        n += 1
    rows = np.zeros((n, ROW))
    x, y, yaw = a[0], a[1], a[2]
    split = False
    for e in range(n):
        el = word[e]
        row = rows[e]
        if el[E_KIND] == TURN and reverses_on_arc(values[e], el[E_KS], el[E_KE], params):
            split = True
        row[R_KIND], row[R_SIDE], row[R_DIR], row[R_KS], row[R_KE] = el[0], el[1], el[2], el[3], el[4]
        row[R_VALUE] = values[e]
        row[R_SX], row[R_SY], row[R_SYAW] = x, y, yaw
        if el[E_KIND] == STRAIGHT:
            row[R_LEN] = values[e]
            x += el[E_DIR] * values[e] * math.cos(yaw)
            y += el[E_DIR] * values[e] * math.sin(yaw)
        else:
            side, direction = el[E_SIDE], el[E_DIR]
            row[R_LEN] = turn_length(values[e], el[E_KS], el[E_KE], params)
            ox, oy = _centre(x, y, yaw, _start_vec(el[E_KS], side, direction, params))
            row[R_OX], row[R_OY] = ox, oy
            if el[E_KS] == 0.0 and el[E_KE] == 0.0 and values[e] < params[P_DMIN]:
                row[R_ELEM] = elementary_sharpness(values[e], params)
            yaw = yaw + side * direction * values[e]
            if e == n - 1:
                x, y, yaw = b[0], b[1], b[2]
            else:
                ev = _end_vec(el[E_KE], side, direction, params)
                dx, dy = _rot(yaw, ev[0], ev[1])
                x, y = ox - dx, oy - dy
        row[R_EX], row[R_EY], row[R_EYAW] = x, y, yaw
    if split:
        return _split_reversals(rows, params)
    return rows


@njit(cache=True)
def _split_reversals(rows: np.ndarray, params: np.ndarray) -> np.ndarray:
    """``rows`` with each c|A|c turn (:func:`reverses_on_arc`) as its three rows: clothoid up to the first cusp,
    the arc driven back, clothoid down from the second cusp (all on the turn's circle)."""
    count = 0
    for e in range(rows.shape[0]):
        r = rows[e]
        if r[R_KIND] == TURN and reverses_on_arc(r[R_VALUE], r[R_KS], r[R_KE], params):
            count += 1 + (r[R_KS] == 0.0) + (r[R_KE] == 0.0)
        else:
            count += 1
    out = np.zeros((count, ROW))
    i = 0
    half, kappa, sigma = 0.5 * params[P_DMIN], params[P_KAPPA], params[P_SIGMA]
    for e in range(rows.shape[0]):
        r = rows[e]
        if not (r[R_KIND] == TURN and reverses_on_arc(r[R_VALUE], r[R_KS], r[R_KE], params)):
            out[i] = r
            i += 1
            continue
        side, direction = r[R_SIDE], r[R_DIR]
        back = _arc_back(r[R_VALUE], r[R_KS], r[R_KE], params)
        x1, y1, yaw1 = r[R_SX], r[R_SY], r[R_SYAW]
        if r[R_KS] == 0.0:  # clothoid up, forward
            out[i] = r
            up = out[i]
            x1, y1, yaw1, _ = _clothoid_pose(x1, y1, yaw1, side, direction, sigma, params[P_CLOTHOID])
            up[R_KE], up[R_VALUE], up[R_LEN], up[R_ELEM] = 1.0, half, params[P_CLOTHOID], 0.0
            up[R_EX], up[R_EY], up[R_EYAW] = x1, y1, yaw1
            i += 1
        yaw2 = yaw1 - side * direction * back
        dx, dy = _rot(yaw2, 0.0, side * params[P_RADIUS])
        x2, y2 = r[R_OX] - dx, r[R_OY] - dy
        out[i] = r
        arc = out[i]
        arc[R_KS], arc[R_KE], arc[R_DIR], arc[R_VALUE], arc[R_LEN] = 1.0, 1.0, -direction, back, back / kappa
        arc[R_SX], arc[R_SY], arc[R_SYAW], arc[R_ELEM] = x1, y1, yaw1, 0.0
        if r[R_KE] == 0.0:  # clothoid down, forward
            arc[R_EX], arc[R_EY], arc[R_EYAW] = x2, y2, yaw2
            i += 1
            out[i] = r
            down = out[i]
            down[R_KS], down[R_VALUE], down[R_LEN], down[R_ELEM] = 1.0, half, params[P_CLOTHOID], 0.0
            down[R_SX], down[R_SY], down[R_SYAW] = x2, y2, yaw2
        i += 1
    return out


@njit(cache=True)
def _clothoid_pose(x: float, y: float, yaw: float, side: float, direction: float, sigma: float,
                   s: float) -> tuple:
    """The pose after ``s`` m on a clothoid of sharpness ``sigma`` from curvature 0 at pose (x, y, yaw), turning
    to ``side`` while driving in ``direction``; also the curvature magnitude there."""
    cx, cy = clothoid_xy(sigma, s)
    dx, dy = _rot(yaw, direction * cx, side * cy)
    return x + dx, y + dy, yaw + side * direction * 0.5 * sigma * s * s, sigma * s


@njit(cache=True)
def element_state(row: np.ndarray, t: float, params: np.ndarray) -> tuple:
    """``(x, y, yaw, signed curvature 1/m)`` at arc length ``t`` (m) into a solved element."""
    side, direction = row[R_SIDE], row[R_DIR]
    if row[R_KIND] == STRAIGHT:
        return (row[R_SX] + direction * t * math.cos(row[R_SYAW]),
                row[R_SY] + direction * t * math.sin(row[R_SYAW]), row[R_SYAW], 0.0)
    length = row[R_LEN]
    kappa, sigma = params[P_KAPPA], params[P_SIGMA]
    if row[R_KS] == 0.0 and row[R_KE] == 0.0 and row[R_VALUE] < params[P_DMIN]:
        sharp = row[R_ELEM]
        half = 0.5 * length
        if sharp == 0.0:  # zero deflection: straight
            return (row[R_SX] + direction * t * math.cos(row[R_SYAW]),
                    row[R_SY] + direction * t * math.sin(row[R_SYAW]), row[R_SYAW], 0.0)
        if t <= half:
            x, y, yaw, k = _clothoid_pose(row[R_SX], row[R_SY], row[R_SYAW], side, direction, sharp, t)
        else:
            x, y, yaw, k = _clothoid_pose(row[R_EX], row[R_EY], row[R_EYAW], side, -direction, sharp, length - t)
        return x, y, yaw, side * k
    up = params[P_CLOTHOID] if row[R_KS] == 0.0 else 0.0
    down = params[P_CLOTHOID] if row[R_KE] == 0.0 else 0.0
    if t < up:
        x, y, yaw, k = _clothoid_pose(row[R_SX], row[R_SY], row[R_SYAW], side, direction, sigma, t)
        return x, y, yaw, side * k
    if t > length - down:
        x, y, yaw, k = _clothoid_pose(row[R_EX], row[R_EY], row[R_EYAW], side, -direction, sigma, length - t)
        return x, y, yaw, side * k
    arc_start = row[R_SYAW] + (side * direction * 0.5 * kappa * kappa / sigma if row[R_KS] == 0.0 else 0.0)
    heading = arc_start + side * direction * kappa * (t - up)
    dx, dy = _rot(heading, 0.0, side * params[P_RADIUS])
    return row[R_OX] - dx, row[R_OY] - dy, heading, side * kappa


@njit(cache=True)
def _wrap(angle: float) -> float:
    return (angle + math.pi) % TWO_PI - math.pi


@njit(cache=True)
def path_states(a: np.ndarray, b: np.ndarray, rows: np.ndarray, arc: np.ndarray, params: np.ndarray) -> np.ndarray:
    """States ``(x, y, yaw, curvature, direction)`` at arc lengths ``arc`` (m, ascending) along the solved path;
    arc length ≤ 0 is exactly ``a``, ≥ the total exactly ``b``."""
    out = np.empty((arc.shape[0], 5))
    total = 0.0
    for e in range(rows.shape[0]):
        total += rows[e, R_LEN]
    first_dir = 1.0
    for e in range(rows.shape[0]):
        if rows[e, R_LEN] > 0.0:
            first_dir = rows[e, R_DIR]
            break
    e, start = 0, 0.0
    for i in range(arc.shape[0]):
        t = arc[i]
        if t <= 0.0 or rows.shape[0] == 0:
            k = 0.0
            if rows.shape[0] > 0:
                k = element_state(rows[0], 0.0, params)[3]
            out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = a[0], a[1], a[2], k, first_dir
            continue
        if t >= total:
            k = element_state(rows[rows.shape[0] - 1], rows[rows.shape[0] - 1, R_LEN], params)[3]
            out[i, 0], out[i, 1], out[i, 2], out[i, 3] = b[0], b[1], b[2], k
            out[i, 4] = rows[rows.shape[0] - 1, R_DIR]
            for j in range(rows.shape[0] - 1, -1, -1):
                if rows[j, R_LEN] > 0.0:
                    out[i, 4] = rows[j, R_DIR]
                    break
            continue
        while e < rows.shape[0] - 1 and t > start + rows[e, R_LEN]:
            start += rows[e, R_LEN]
            e += 1
        x, y, yaw, k = element_state(rows[e], t - start, params)
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = x, y, _wrap(yaw), k, rows[e, R_DIR]
    return out


@njit(cache=True)
def path_length(rows: np.ndarray) -> float:
    total = 0.0
    for e in range(rows.shape[0]):
        total += rows[e, R_LEN]
    return total


@njit(cache=True)
def word_states(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float, words: np.ndarray,
                params: np.ndarray) -> np.ndarray:
    """The shortest word a→b at equal arc-length steps, consecutive poses at most ``max_step`` (m) of ‖Δp‖ +
    rotation_radius·|Δθ| apart (|Δθ| ≤ κ·Δs on these curves); rows ``(x, y, yaw, curvature, direction)``."""
    rows = solved_path(a, b, words, params)
    total = path_length(rows)
    count = 1
    if total > 0.0 and math.isfinite(total):
        count = max(1, math.ceil(total * (1.0 + rotation_radius * params[P_KAPPA]) / max_step))
    arc = np.empty(count + 1)
    for i in range(count + 1):
        arc[i] = total * i / count
    arc[count] = total
    return path_states(a, b, rows, arc, params)


@njit(cache=True)
def word_sample(a: np.ndarray, b: np.ndarray, max_step: float, rotation_radius: float, words: np.ndarray,
                params: np.ndarray) -> np.ndarray:
    """:func:`word_states` as the kernel's rows ``(x, y, yaw, direction)``."""
    states = word_states(a, b, max_step, rotation_radius, words, params)
    out = np.empty((states.shape[0], 4))
    for i in range(states.shape[0]):
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = states[i, 0], states[i, 1], states[i, 2], states[i, 4]
    return out


@njit(cache=True)
def word_interpolate(a: np.ndarray, b: np.ndarray, fractions: np.ndarray, words: np.ndarray,
                     params: np.ndarray) -> np.ndarray:
    """Poses at ``fractions`` of the shortest word's length (any order); fraction 0 is ``a``, 1 is ``b``."""
    rows = solved_path(a, b, words, params)
    total = path_length(rows)
    out = np.empty((fractions.shape[0], 3))
    one = np.empty(1)
    for i in range(fractions.shape[0]):
        f = fractions[i]
        if f <= 0.0:
            out[i, 0], out[i, 1], out[i, 2] = a[0], a[1], a[2]
        elif f >= 1.0 or not math.isfinite(total):
            out[i, 0], out[i, 1], out[i, 2] = b[0], b[1], b[2]
        else:
            one[0] = f * total
            state = path_states(a, b, rows, one, params)
            out[i, 0], out[i, 1], out[i, 2] = state[0, 0], state[0, 1], state[0, 2]
    return out


def make_words(elements: list[list[tuple[int, int, int, int, int, float]]]) -> np.ndarray:
    """Pack words (lists of up to five ``(kind, side, direction, ks, ke, fixed)`` tuples) into ``WORDS`` form."""
    table = np.zeros((len(elements), MAX_ELEMENTS, 6))
    for w, word in enumerate(elements):
        for e, element in enumerate(word):
            table[w, e] = element
    return table


def _turn(side: int, direction: int, fixed: float = -1.0, ks: int = 0, ke: int = 0) -> tuple:
    return (TURN, side, direction, ks, ke, fixed)


def reeds_shepp_words(hybrid: bool, start_curvature: int = 0, goal_curvature: int = 0) -> np.ndarray:
    """Reeds and Shepp's word families with CC turns (``hybrid``: HC turns at cusps, at full curvature), as the
    ``steering_functions`` library searches them (Fraichard & Scheuer 2004; Banzhaf et al. 2017).

    CSC in both directions (8 words), CCC with every direction pattern (16: cusps anywhere), C|CC|C and CC|CC
    with equal middle deflections (8, solved numerically in that one unknown), C|C(π/2)SC and its reverse
    CS C(π/2)|C (16), C|C(π/2)SC(π/2)|C (8: inner and outer tangents), and the cusp beside a straight: C|SC,
    CS|C and C|S|C (24).

    ``start_curvature``/``goal_curvature`` (0, +1 or −1, HC only): the curvature at start/goal, 0 or ±κ. At ±κ
    the first/last turn turns to that side (+1 left) and starts/ends on its arc (no clothoid there): the
    library's HC0pm, HCpm0 and HCpmpm variants.
    """
    if (start_curvature or goal_curvature) and not hybrid:
        raise ValueError("start and goal curvature ±κ are for hybrid-curvature words only")
    half = 0.5 * math.pi
    words: list[list[tuple]] = []

    def ends(d_prev: int, d_next: int) -> int:
        return 1 if hybrid and d_prev != d_next else 0

    def turn(side: int, d: int, fixed: float, d_before: int | None, d_after: int | None) -> tuple:
        ks = (2 if start_curvature else 0) if d_before is None else ends(d_before, d)
        ke = (2 if goal_curvature else 0) if d_after is None else ends(d, d_after)
        return (TURN, side, d, ks, ke, fixed)

    def straight(d: int) -> tuple:
        return (STRAIGHT, 0, d, 0, 0, -1.0)

    for d in (1, -1):
        for s1 in (1, -1):
            for s2 in (1, -1):
                words.append([turn(s1, d, -1, None, d), straight(d), turn(s2, d, -1, d, None)])
    for s in (1, -1):
        for d1 in (1, -1):
            for d2 in (1, -1):
                for d3 in (1, -1):
                    words.append([turn(s, d1, -1, None, d2), turn(-s, d2, -1, d1, d3), turn(s, d3, -1, d2, None)])
    for d in (1, -1):
        for s in (1, -1):
            for s3 in (1, -1):
                # C|C(pi/2) S C and its reverse C S C(pi/2)|C
                words.append([turn(s, d, -1, None, -d), turn(-s, -d, half, d, -d), straight(-d),
                              turn(s3, -d, -1, -d, None)])
                words.append([turn(s3, d, -1, None, d), straight(d), turn(-s, d, half, d, -d),
                              turn(s, -d, -1, d, None)])
    for d in (1, -1):
        for s in (1, -1):
            # C|CC|C and CC|CC with equal middle arcs
            words.append([turn(s, d, -1, None, -d), turn(-s, -d, SHARED, d, -d), turn(s, -d, SHARED, -d, d),
                          turn(-s, d, -1, -d, None)])
            words.append([turn(s, d, -1, None, d), turn(-s, d, SHARED, d, -d), turn(s, -d, SHARED, d, -d),
                          turn(-s, -d, -1, -d, None)])
    for d in (1, -1):
        for s in (1, -1):
            for s4 in (s, -s):  # the straight an inner or an outer tangent of the middle turns
                words.append([turn(s, d, -1, None, -d), turn(-s, -d, half, d, -d), straight(-d),
                              turn(s4, -d, half, -d, d), turn(-s4, d, -1, -d, None)])
    for d in (1, -1):
        for s1 in (1, -1):
            for s2 in (1, -1):
                # a cusp beside the straight: C|SC, CS|C, C|S|C
                words.append([turn(s1, d, -1, None, -d), straight(-d), turn(s2, -d, -1, -d, None)])
                words.append([turn(s1, d, -1, None, d), straight(d), turn(s2, -d, -1, d, None)])
                words.append([turn(s1, d, -1, None, -d), straight(-d), turn(s2, d, -1, -d, None)])
    if start_curvature:
        words = [w for w in words if w[0][E_SIDE] == start_curvature]
    if goal_curvature:
        words = [w for w in words if w[-1][E_SIDE] == goal_curvature]
    return make_words(words)


def dubins_words() -> np.ndarray:
    """Dubins' six words with CC turns, forward only: LSL, LSR, RSL, RSR, LRL, RLR."""
    words: list[list[tuple]] = []
    for s1 in (1, -1):
        for s2 in (1, -1):
            words.append([_turn(s1, 1), (STRAIGHT, 0, 1, 0, 0, -1.0), _turn(s2, 1)])
    for s in (1, -1):
        words.append([_turn(s, 1), _turn(-s, 1), _turn(s, 1)])
    return make_words(words)


class ContinuousCurvatureSteer(CompiledSteer):
    """A steer function whose curves are words of CC (or HC) turns and straight segments.

    Args:
        turning_radius: the robot's minimum turning radius (m); the maximum curvature is its inverse unless
            ``kappa`` is given.
        kappa: maximum curvature (1/m); ``None``: 1 / ``turning_radius``.
        sigma: maximum sharpness, the rate of change of curvature per metre (1/m²).
    """

    #: the word table of the family (see ``make_words``)
    words: np.ndarray
    #: hybrid curvature (HC): a turn may reverse on its arc, c|A|c (see :func:`reverses_on_arc`)
    hybrid: bool = False

    def __init__(self, turning_radius: float | None = None, kappa: float | None = None, sigma: float = 0.2) -> None:
        if kappa is None:
            if turning_radius is None or not (isinstance(turning_radius, int | float) and turning_radius > 0
                                              and math.isfinite(turning_radius)):
                raise ValueError(f"steer {self.name}: turning_radius must be a finite number > 0 (m) when kappa is "
                                 f"null, got {turning_radius!r}")
            kappa = 1.0 / float(turning_radius)
        if isinstance(kappa, bool) or not isinstance(kappa, int | float) or not (math.isfinite(kappa) and kappa > 0):
            raise ValueError(f"steer {self.name}: kappa must be a finite number > 0 (1/m), got {kappa!r}")
        if isinstance(sigma, bool) or not isinstance(sigma, int | float) or not (math.isfinite(sigma) and sigma > 0):
            raise ValueError(f"steer {self.name}: sigma must be a finite number > 0 (1/m^2), got {sigma!r}")
        self.kappa = float(kappa)
        self.sigma = float(sigma)
        self._kernel = SteerKernel(cc_distance, cc_interpolate, cc_sample, cc_params(self.kappa, self.sigma,
                                                                                     self.words, self.hybrid))

    def kernel(self) -> SteerKernel:
        return self._kernel

    def pieces(self, a: np.ndarray, b: np.ndarray) -> CurvePieces | None:
        """The shortest word a→b (the one the kernels sample, :func:`solved_path`) as clothoids, arcs and
        straights; word letters per turn or straight with its direction (e.g. ``L+S+R+``)."""
        start, end = as_pose(a), as_pose(b)
        params = self._kernel.params
        rows = solved_path(start, end, _words(params), params)
        parameters = {"kappa": self.kappa, "sigma": self.sigma}
        if len(rows) == 0:
            return None if math.isinf(word_distance(start, end, _words(params), params)) else \
                CurvePieces(None, [], parameters)
        pieces: list[CurvaturePiece] = []
        word = ""
        for row in rows:
            side, direction, length = float(row[R_SIDE]), float(row[R_DIR]), float(row[R_LEN])
            letter = "S" if row[R_KIND] == STRAIGHT else ("L" if side > 0 else "R")
            word += letter + ("+" if direction > 0 else "-")
            pieces.extend(_element_pieces(row, side, direction, length, self.kappa, self.sigma, params))
        return CurvePieces(word, pieces, parameters)

    @property
    def nearest_metric(self) -> NearestMetric:
        """Reeds-Shepp (or Dubins) of radius 1/κ: a lower bound of the CC length, not equal to it."""
        return NearestMetric("reeds_shepp" if self.reverses else "dubins", 1.0 / self.kappa, exact=False)

    def states(self, a: np.ndarray, b: np.ndarray, max_step: float = 0.1) -> np.ndarray:
        """The curve a→b as rows ``(x m, y m, yaw rad, curvature 1/m, direction ±1)``, at most ``max_step`` m
        apart along the curve."""
        a = np.ascontiguousarray(a, dtype=float)
        b = np.ascontiguousarray(b, dtype=float)
        return np.asarray(word_states(a, b, float(max_step), 0.0, _words(self._kernel.params), self._kernel.params))


def _element_pieces(row: np.ndarray, side: float, direction: float, length: float, kappa: float, sigma: float,
                    params: np.ndarray) -> list[CurvaturePiece]:
    """One solved element (a row of :func:`solved_path`) as the pieces :func:`element_state` drives."""
    if row[R_KIND] == STRAIGHT:
        return [CurvaturePiece("S", direction * length, 0.0)]
    if row[R_KS] == 0.0 and row[R_KE] == 0.0 and row[R_VALUE] < params[P_DMIN]:  # elementary turn
        sharp = float(row[R_ELEM])
        if sharp == 0.0:
            return [CurvaturePiece("S", direction * length, 0.0)]
        half = 0.5 * length
        return [CurvaturePiece("clothoid", direction * half, 0.0, side * sharp),
                CurvaturePiece("clothoid", direction * half, side * sharp * half, -side * sharp)]
    up = float(params[P_CLOTHOID]) if row[R_KS] == 0.0 else 0.0
    down = float(params[P_CLOTHOID]) if row[R_KE] == 0.0 else 0.0
    arc = length - up - down
    pieces = []
    if up > 0.0:
        pieces.append(CurvaturePiece("clothoid", direction * up, 0.0, side * sigma))
    if arc > 0.0:
        pieces.append(CurvaturePiece("L" if side > 0 else "R", direction * arc, side * kappa))
    if down > 0.0:
        pieces.append(CurvaturePiece("clothoid", direction * down, side * kappa, -side * sigma))
    return pieces
