"""An exhaustive, slow reference for the CC- and HC-Reeds-Shepp steer functions (used by tests and the bench only).

It shares no code with :mod:`benchmr.steering.clothoid`: every turn is built from its pieces (clothoids by
``scipy.special.fresnel``, arcs and straights in closed form) and driven from the start pose; every word of the
families the ``steering_functions`` library searches (Fraichard & Scheuer 2004; Banzhaf et al. 2017) is solved
by a search over its free parameters, not by the circle-centre construction:

* the heading equation (deflections add up to the goal's heading, mod 2π) fixes one free deflection;
* a word with a straight keeps one free deflection, searched on a fine grid over [0, 2π): the straight's length
  is the projection of the remaining offset on its direction, a root of the offset across it is refined by
  bisection (and every near-root grid minimum by a bounded minimisation);
* a word without a straight keeps two, searched on a grid over [0, 2π)² whose local minima of the position error
  start Newton's method.

Every solution of every word is a candidate; each turn takes its shortest valid form (regular, elementary for
deflections below δ_min, and in HC the c|A|c form that drives its arc back between two cusps at full curvature),
and the shortest candidate is the reference's curve. Units: metres, radians, 1/m, 1/m².
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.special import fresnel

TWO_PI = 2.0 * math.pi
#: |position error| (m) below which a solution is accepted
ACCEPT = 1e-9


@dataclass(frozen=True)
class Element:
    """A turn (``kind`` ``T``) or a straight (``S``) of a word; ``fixed`` a turn's deflection (rad), ``None`` when
    free, ``"u"`` when free but equal to the other ``"u"`` turn; ``ks``/``ke`` the curvature at its ends: 0,
    1 (full, beside a cusp) or 2 (full, at the path's start or goal)."""

    kind: str
    side: int
    direction: int
    fixed: float | str | None = None
    ks: int = 0
    ke: int = 0


class Reference:
    """The shortest CC (``hybrid`` False) or HC Reeds-Shepp curve over every word, by search (see module doc).

    Args:
        kappa: maximum curvature (1/m). sigma: maximum sharpness (1/m²).
        hybrid: HC (full curvature beside cusps, c|A|c turns) instead of CC.
        start_curvature, goal_curvature: 0, +1 (+κ) or −1 (−κ), HC only.
        grid: grid points per free deflection of the one-parameter search (two-parameter: ``grid // 10``).
        forward_only: only the words that never reverse (CSC and CCC: the CC-Dubins family).
    """

    def __init__(self, kappa: float, sigma: float, hybrid: bool, start_curvature: int = 0, goal_curvature: int = 0,
                 grid: int = 720, forward_only: bool = False) -> None:
        self.kappa, self.sigma, self.hybrid, self.forward_only = kappa, sigma, hybrid, forward_only
        self.start_curvature, self.goal_curvature = start_curvature, goal_curvature
        self.grid = grid
        self.clothoid = kappa / sigma  # m
        self.clothoid_turn = 0.5 * kappa * self.clothoid  # rad, deflection of one clothoid
        x, y, _ = self._clothoid(np.array([sigma]), np.array([self.clothoid]), 1, 1)
        # centre of the arc seen from the start of a left forward turn
        theta = self.clothoid_turn
        self.x_o = float(x[0] - math.sin(theta) / kappa)
        self.y_o = float(y[0] + math.cos(theta) / kappa)
        self.words = self._words()
        one = np.array([self.clothoid])
        sharp = np.array([sigma])
        # the full clothoids' poses, per (side, direction): up from curvature 0, and down to 0 (its inverse form)
        self._up = {(si, di): tuple(float(v[0]) for v in self._clothoid(sharp, one, si, di))
                    for si in (1, -1) for di in (1, -1)}
        self._down = {(si, di): tuple(float(v[0]) for v in self._inverse(self._clothoid(sharp, one, si, -di)))
                      for si in (1, -1) for di in (1, -1)}

    # ----- the words -------------------------------------------------------------------------------------------
    def _words(self) -> list[list[Element]]:
        half = 0.5 * math.pi
        raw: list[list[tuple]] = []
        for d in (1, -1):
            for s1 in (1, -1):
                for s2 in (1, -1):
                    raw.append([("T", s1, d), ("S", 0, d), ("T", s2, d)])  # TST
                    raw.append([("T", s1, d), ("S", 0, -d), ("T", s2, -d)])  # TcST
                    raw.append([("T", s1, d), ("S", 0, d), ("T", s2, -d)])  # TScT
                    raw.append([("T", s1, d), ("S", 0, -d), ("T", s2, d)])  # TcScT
                    raw.append([("T", s1, d), ("T", -s1, -d, half), ("S", 0, -d), ("T", s2, -d)])  # TcTST
                    raw.append([("T", s2, d), ("S", 0, d), ("T", -s1, d, half), ("T", s1, -d)])  # TSTcT
                    raw.append([("T", s1, d), ("T", -s1, -d, half), ("S", 0, -d), ("T", s2, -d, half),
                                ("T", -s2, d)])  # TcTSTcT, inner and outer tangents
        for s in (1, -1):
            for d1 in (1, -1):
                for d2 in (1, -1):
                    for d3 in (1, -1):
                        raw.append([("T", s, d1), ("T", -s, d2), ("T", s, d3)])  # TTT, TcTcT, TcTT, TTcT
            for d in (1, -1):
                raw.append([("T", s, d), ("T", -s, -d, "u"), ("T", s, -d, "u"), ("T", -s, d)])  # TcTTcT
                raw.append([("T", s, d), ("T", -s, d, "u"), ("T", s, -d, "u"), ("T", -s, -d)])  # TTcTT
        words = []
        for word in raw:
            if self.start_curvature and word[0][1] != self.start_curvature:
                continue
            if self.goal_curvature and word[-1][1] != self.goal_curvature:
                continue
            if self.forward_only and any(element[2] != 1 for element in word):
                continue
            words.append(self._with_ends(word))
        return words

    def _with_ends(self, word: list[tuple]) -> list[Element]:
        out = []
        for i, (kind, side, direction, *rest) in enumerate(word):
            fixed = rest[0] if rest else None
            if kind == "S":
                out.append(Element("S", 0, direction))
                continue
            ks = ke = 0
            if self.hybrid:
                if i == 0:
                    ks = 2 if self.start_curvature else 0
                elif word[i - 1][2] != direction:
                    ks = 1
                if i == len(word) - 1:
                    ke = 2 if self.goal_curvature else 0
                elif word[i + 1][2] != direction:
                    ke = 1
            out.append(Element("T", side, direction, fixed, ks, ke))
        return out

    # ----- pieces ----------------------------------------------------------------------------------------------
    def _clothoid(self, sharp: np.ndarray, length: np.ndarray, side: int, direction: int) -> tuple:
        """End pose (local frame) after ``length`` on a clothoid of sharpness ``sharp`` from curvature 0."""
        scale = np.sqrt(np.pi / sharp)
        s_int, c_int = fresnel(length / scale)
        return direction * scale * c_int, side * scale * s_int, side * direction * 0.5 * sharp * length * length

    def _arc(self, turned: np.ndarray, side: int, direction: int) -> tuple:
        """End pose (local frame) after an arc of curvature κ turning by ``turned`` (rad, negative: driven back)."""
        r = 1.0 / self.kappa
        return direction * np.sin(turned) * r, side * (1.0 - np.cos(turned)) * r, side * direction * turned

    @staticmethod
    def _then(pose: tuple, step: tuple) -> tuple:
        x, y, th = pose
        dx, dy, dth = step
        c, s = np.cos(th), np.sin(th)
        return x + c * dx - s * dy, y + s * dx + c * dy, th + dth

    @staticmethod
    def _inverse(step: tuple) -> tuple:
        dx, dy, dth = step
        c, s = np.cos(dth), np.sin(dth)
        return -(c * dx + s * dy), -(-s * dx + c * dy), -dth

    def turn_pose(self, delta: np.ndarray, el: Element) -> tuple:
        """The end pose of a turn of deflection ``delta`` (rad, array) in its start frame (every form of the turn
        ends there: regular, elementary, c|A|c)."""
        delta = np.asarray(delta, dtype=float)
        side, d = el.side, el.direction
        zeros = np.zeros_like(delta)
        start = (zeros, zeros, zeros)
        up, down = el.ks == 0, el.ke == 0
        clothoids = int(up) + int(down)
        if clothoids == 2 and not np.any(delta < 2 * self.clothoid_turn):
            pose = self._then(self._up[side, d], self._arc(delta - 2 * self.clothoid_turn, side, d))
            return self._then(pose, self._down[side, d])
        if clothoids == 2:
            elementary = delta < 2 * self.clothoid_turn
            sharp = np.where(elementary, self._elementary_sharpness(np.where(elementary, delta, 1.0)), self.sigma)
            length = np.where(elementary, np.sqrt(np.maximum(delta, 0.0) / sharp), self.clothoid)
            straight = elementary & (delta <= 0.0)
            sharp = np.where(straight, 1.0, sharp)
            first = self._clothoid(sharp, length, side, d)
            first = (np.where(straight, 2.0 * d * self.x_o, first[0]), np.where(straight, 0.0, first[1]),
                     np.where(straight, 0.0, first[2]))
            arc = self._arc(np.where(elementary, 0.0, delta - 2 * self.clothoid_turn), side, d)
            pose = self._then(self._then(start, first), arc)
            return self._then(pose, self._inverse(self._clothoid(sharp, length, side, -d)))
        if clothoids == 0:
            return self._arc(delta, side, d)
        if up:
            return self._then(self._up[side, d], self._arc(delta - self.clothoid_turn, side, d))
        return self._then(self._arc(delta - self.clothoid_turn, side, d), self._down[side, d])

    def _elementary_sharpness(self, delta: np.ndarray) -> np.ndarray:
        """Sharpness (1/m²) of the symmetric two-clothoid turn of deflection ``delta`` ending on the CC circle."""
        chord = 2.0 * (self.x_o * np.cos(0.5 * delta) + self.y_o * np.sin(0.5 * delta))
        s_int, c_int = fresnel(np.sqrt(np.maximum(delta, 1e-300) / np.pi))
        unit = 2.0 * (c_int * np.cos(0.5 * delta) + s_int * np.sin(0.5 * delta))  # chord at sharpness pi
        return np.pi * (unit / chord) ** 2

    def turn_length(self, delta: float, el: Element) -> float:
        """The shortest valid form's length (m) of a turn of deflection ``delta`` (rad); ``inf`` if none."""
        up, down = el.ks == 0, el.ke == 0
        clothoids = int(up) + int(down)
        turned = clothoids * self.clothoid_turn
        best = math.inf
        if clothoids == 2 and delta < turned:
            if delta <= 0.0:
                best = 2.0 * self.x_o
            else:
                sharp = float(self._elementary_sharpness(np.array([delta]))[0])
                if sharp <= self.sigma * (1 + 1e-9):
                    best = 2.0 * math.sqrt(delta / sharp)
        elif delta >= turned - 1e-12:
            best = clothoids * self.clothoid + max(delta - turned, 0.0) / self.kappa
        reversible = self.hybrid and clothoids >= 1 and el.ks != 1 and el.ke != 1
        if reversible:  # c|A|c: the arc driven back between two cusps at full curvature
            back = turned - delta if delta < turned else TWO_PI - delta + turned
            best = min(best, clothoids * self.clothoid + back / self.kappa)
        return best

    # ----- the search ------------------------------------------------------------------------------------------
    def _chain(self, elements: list[Element], values: list, pose: tuple) -> tuple:
        for el, v in zip(elements, values, strict=True):
            if el.kind == "S":
                pose = self._then(pose, (el.direction * v, np.zeros_like(v), np.zeros_like(v)))
            else:
                pose = self._then(pose, self.turn_pose(v, el))
        return pose

    @staticmethod
    def _weight(el: Element) -> int:
        return el.side * el.direction

    def _deflections(self, word: list[Element], free: np.ndarray, second: np.ndarray | None, heading: float) -> list:
        """Deflections of the turns (and placeholders for straights) given the first free one(s), the last from
        the heading equation."""
        values: list = []
        shared = second  # the second free deflection, or the shared one of a CCCC word's middle turns
        known = 0.0 * free
        for el in word[:-1]:
            if el.kind == "S":
                values.append(None)
                continue
            v: np.ndarray
            if not values:
                v = free
            elif el.fixed == "u" or el.fixed is None:
                assert shared is not None, "a second free deflection only in words without a straight"
                v = shared
            else:
                v = np.full_like(free, float(el.fixed))
            values.append(v)
            known = known + self._weight(el) * v
        last = word[-1]
        values.append(np.mod((heading - known) * self._weight(last), TWO_PI))
        return values

    def solutions(self, a: np.ndarray, b: np.ndarray) -> list[tuple[float, int, list[float]]]:
        """Every solution found: ``(length m, word index, element values)``, valid ones only (finite length)."""
        heading = float(b[2] - a[2])
        # goal in the start frame
        c, s = math.cos(a[2]), math.sin(a[2])
        gx, gy = c * (b[0] - a[0]) + s * (b[1] - a[1]), -s * (b[0] - a[0]) + c * (b[1] - a[1])
        found = []
        for w, word in enumerate(self.words):
            straight = [i for i, el in enumerate(word) if el.kind == "S"]
            if straight:
                candidates = self._solve_straight(word, straight[0], heading, gx, gy)
            else:
                candidates = self._solve_turns(word, heading, gx, gy)
            for values in candidates:
                length = 0.0
                for el, v in zip(word, values, strict=True):
                    length += v if el.kind == "S" else self.turn_length(float(v) % TWO_PI, el)
                if math.isfinite(length):
                    found.append((length, w, [float(v) for v in values]))
        return found

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        """The shortest valid curve's length (m) a→b; 0 for identical poses."""
        if a[0] == b[0] and a[1] == b[1] and (b[2] - a[2]) % TWO_PI == 0.0:
            return 0.0
        found = self.solutions(np.asarray(a, float), np.asarray(b, float))
        return min((f[0] for f in found), default=math.inf)

    def _straight_residual(self, word: list[Element], at: int, heading: float, gx: float, gy: float,
                           free: np.ndarray) -> tuple:
        values = self._deflections(word, free, None, heading)
        zeros = np.zeros_like(free)
        pose = self._chain(word[:at], values[:at], (zeros, zeros, zeros))
        after = self._chain(word[at + 1:], values[at + 1:], (zeros, zeros, zeros))
        direction = word[at].direction
        ux, uy = np.cos(pose[2]), np.sin(pose[2])
        rx = gx - pose[0] - (ux * after[0] - uy * after[1])
        ry = gy - pose[1] - (uy * after[0] + ux * after[1])
        along = direction * (ux * rx + uy * ry)
        across = ux * ry - uy * rx
        return across, along, values

    def _solve_straight(self, word: list[Element], at: int, heading: float, gx: float, gy: float) -> list[list]:
        grid = np.linspace(0.0, TWO_PI, self.grid + 1)
        across, _, _ = self._straight_residual(word, at, heading, gx, gy, grid)

        def f(x: float) -> float:
            return float(self._straight_residual(word, at, heading, gx, gy, np.array([x]))[0][0])

        roots: list[float] = []
        brackets = np.flatnonzero(np.sign(across[:-1]) * np.sign(across[1:]) <= 0)
        if brackets.size:
            roots.extend(self._bisect(word, at, heading, gx, gy, grid[brackets], grid[brackets + 1],
                                      across[brackets], across[brackets + 1]))
        magnitude = np.abs(across)
        for i in range(1, len(grid) - 1):  # near-tangent roots: local minima of |across| close to 0
            if magnitude[i] <= magnitude[i - 1] and magnitude[i] <= magnitude[i + 1] and magnitude[i] < 1e-2:
                res = minimize_scalar(lambda x: abs(f(x)), bounds=(grid[i - 1], grid[i + 1]), method="bounded",
                                      options={"xatol": 1e-14})
                roots.append(float(res.x))
        out = []
        for x in roots:
            across1, along1, values = self._straight_residual(word, at, heading, gx, gy, np.array([x]))
            if abs(across1[0]) > ACCEPT or along1[0] < -1e-9:
                continue
            vals = [None if v is None else float(v[0]) for v in values]
            vals[at] = max(float(along1[0]), 0.0)
            out.append(vals)
        return out

    def _bisect(self, word: list[Element], at: int, heading: float, gx: float, gy: float, lo: np.ndarray,
                hi: np.ndarray, f_lo: np.ndarray, f_hi: np.ndarray) -> list[float]:
        """Roots of the across-offset in each bracket [lo, hi] (sign change), all brackets at once (Illinois)."""
        x = lo.copy()
        for _ in range(60):
            denominator = np.where(f_hi == f_lo, 1.0, f_hi - f_lo)
            x = np.clip(np.where(f_hi == f_lo, 0.5 * (lo + hi), (lo * f_hi - hi * f_lo) / denominator), lo, hi)
            fx = self._straight_residual(word, at, heading, gx, gy, x)[0]
            same = np.sign(fx) == np.sign(f_hi)
            f_lo = np.where(same, 0.5 * f_lo, fx)
            lo = np.where(same, lo, x)
            f_hi = np.where(same, fx, 0.5 * f_hi)
            hi = np.where(same, x, hi)
            if np.all((np.abs(fx) < 1e-10) | (hi - lo < 1e-13)):
                break
        return [float(v) for v in x]

    def _turn_residual(self, word: list[Element], heading: float, gx: float, gy: float, first: np.ndarray,
                       second: np.ndarray) -> tuple:
        values = self._deflections(word, first, second, heading)
        zeros = np.zeros_like(first)
        pose = self._chain(word, values, (zeros, zeros, zeros))
        return pose[0] - gx, pose[1] - gy, values

    def _solve_turns(self, word: list[Element], heading: float, gx: float, gy: float) -> list[list]:
        n = max(self.grid // 10, 24)
        axis = np.linspace(0.0, TWO_PI, n, endpoint=False)
        first, second = np.meshgrid(axis, axis, indexing="ij")
        rx, ry, _ = self._turn_residual(word, heading, gx, gy, first, second)
        error = np.hypot(rx, ry)
        # local minima on the periodic grid
        minimum = np.ones_like(error, dtype=bool)
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                if di or dj:
                    minimum &= error <= np.roll(np.roll(error, di, 0), dj, 1)
        # a grid minimum next to a root is within the grid's half-diagonal of it: its error is at most that
        # times the lever arm (the whole word's reach), with margin
        reach = math.hypot(gx, gy) + 12.0 / self.kappa
        minimum &= error < 1.5 * TWO_PI / n * reach
        x, y = first[minimum], second[minimum]
        step = 1e-7
        done_x, done_y = [], []
        for iteration in range(40):
            if x.size == 0:
                break
            fx, fy, _ = self._turn_residual(word, heading, gx, gy, x, y)
            err = np.hypot(fx, fy)
            converged = err < 1e-12
            done_x.append(x[converged])
            done_y.append(y[converged])
            keep = ~converged & ((iteration < 15) | (err < 1e-4))  # Newton converges fast near a root
            x, y, fx, fy = x[keep], y[keep], fx[keep], fy[keep]
            ax, ay, _ = self._turn_residual(word, heading, gx, gy, x + step, y)
            bx, by, _ = self._turn_residual(word, heading, gx, gy, x, y + step)
            j11, j21, j12, j22 = (ax - fx) / step, (ay - fy) / step, (bx - fx) / step, (by - fy) / step
            det = j11 * j22 - j12 * j21
            det = np.where(np.abs(det) < 1e-14, 1e-14, det)
            dx, dy = (j22 * fx - j12 * fy) / det, (-j21 * fx + j11 * fy) / det
            scale = np.minimum(1.0, 0.5 / np.maximum(np.hypot(dx, dy), 1e-300))  # at most half a radian a step
            x, y = np.mod(x - scale * dx, TWO_PI), np.mod(y - scale * dy, TWO_PI)
        x, y = np.concatenate([*done_x, x]), np.concatenate([*done_y, y])
        fx, fy, values = self._turn_residual(word, heading, gx, gy, x, y)
        ok = np.hypot(fx, fy) < ACCEPT
        return [[float(v[k]) for v in values] for k in np.flatnonzero(ok)]
