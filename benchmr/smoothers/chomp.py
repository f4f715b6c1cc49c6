"""CHOMP (Ratliff, Zucker, Bagnell & Srinivasa, ICRA 2009; Zucker, Ratliff et al., IJRR 2013) on the environment's
distance field, with the robot's body covered by circles, and Bench-MR's parameters (its chomp-multigrid
settings: 100 nodes, alpha 0.05, epsilon 4, gamma 0.8, error tolerance 1e-6, 1,500 iterations, objective
"minimize velocity").

The planner's path, sampled along its steer function, is resampled to ``nodes`` + 2 positions p_i evenly spaced by
arc length; the two ends stay fixed. Each inner pose's heading follows the path (:func:`with_headings`: the
bisector of the segments into and out of p_i, forward or backward as continuity from the start heading says, so a
car backing out of a slot keeps its nose in and a cusp keeps the body's heading), so a trajectory ξ is its
positions alone.

The body. As in the IJRR paper, the robot is a set of spheres: :func:`body_circles` covers the footprint by
``circles`` circles along its long axis, each the circumscribed circle of the footprint's part in one slice, so
their union provably contains the footprint (a point robot is one circle of radius 0). Circle k of pose i has its
centre x_ik = p_i + R(θ_i) o_k and radius r_k.

The cost, exactly as computed (its gradient is the analytic gradient of this sum, through the headings):

    F(ξ) = ½ Σ_i ‖p_{i+1} − p_i‖²  +  gamma · Σ_{inner i} Σ_k c(d(x_ik) − r_k) · ‖x_{i+1,k} − x_{i−1,k}‖ / 2,

with CHOMP's c(d) = −d + ε/2 for d < 0, (d − ε)²/(2ε) for 0 ≤ d ≤ ε and 0 beyond: each circle costs by the
distance field at its centre minus its radius, weighted by its own workspace speed (the paper's
∫∫ c(x(ξ, u)) ‖ẋ‖ du dt over body points u). d is the clearance (m) on a lattice (:class:`ClearanceLattice`),
interpolated bicubically, and ∇d its exact derivative (a bilinear field's kinks at the lattice lines stopped the
descent early). Each iteration takes the covariant gradient step ξ ← ξ − alpha · A⁻¹ ∇F, A the finite-difference
velocity metric (tridiagonal 2, −1). A step that does not lower F is halved (at most 20 times; then CHOMP stops),
so F decreases over the iterations; CHOMP also stops once F changes by less than ``error_tolerance``. Cost and
gradient are one compiled kernel.

The result is the positions with their headings, returned as poses (a trajectory). CHOMP does not know the
turning radius, and its circles see the distance field only at their centres, so its optimum may still collide:
every ``check_every`` iterations the iterate is checked (poses joined by straight segments at the dense re-check
step, rotation-aware), and when the optimum collides the last iterate found free is returned (the cost falls, so
it is the cheapest free one checked; MoveIt's CHOMP likewise returns its best collision-free iterate). The message
says which, and the run re-checks the smoothed path like every other.
"""

from __future__ import annotations

import itertools
import math
import time
import weakref
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import shapely
from numba import njit

from benchmr.core.motion import Counters
from benchmr.core.path import Trajectory
from benchmr.environments.base import Environment
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import as_path, wrap_angles
from benchmr.planners.base import Problem
from benchmr.smoothers.base import Smoother, SmoothResult

#: halvings of a step that raised the cost before CHOMP stops
MAX_HALVINGS = 20
#: the most samples of a world's clearance that :class:`ClearanceLattice` takes
MAX_SAMPLES = 1_000_000


@dataclass(frozen=True)
class BodyCircles:
    """Circles in the body frame whose union contains the robot's footprint.

    Attributes:
        centres: ``(K, 2)`` centres o_k (m), body frame (x along the heading).
        radii: ``(K,)`` radii r_k (m).
    """

    centres: np.ndarray
    radii: np.ndarray


def body_circles(footprint: np.ndarray | None, count: int) -> BodyCircles:
    """``count`` circles (fewer where a slice holds no part of the footprint) covering ``footprint`` (``(M, 2)``
    body-frame polygon, m; ``None``: a point).

    The footprint's bounding box is cut into ``count`` equal slices across its longer side; each slice's circle is
    the circumscribed circle of the bounding box of the footprint's part in that slice (centre: the box's centre,
    radius: half its diagonal). Every point of the footprint lies in some slice's part, hence in its box, hence in
    its circle. A point robot is one circle of radius 0 at the origin.
    """
    if footprint is None:
        return BodyCircles(np.zeros((1, 2)), np.zeros(1))
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"body_circles: count must be an integer >= 1, got {count!r}")
    polygon = shapely.Polygon(np.asarray(footprint, dtype=float))
    x_min, y_min, x_max, y_max = polygon.bounds
    along_x = (x_max - x_min) >= (y_max - y_min)
    low, high = (x_min, x_max) if along_x else (y_min, y_max)
    cuts = np.linspace(low, high, count + 1)
    centres, radii = [], []
    for a, b in itertools.pairwise(cuts):
        box = (a, y_min, b, y_max) if along_x else (x_min, a, x_max, b)
        part = shapely.clip_by_rect(polygon, *box)
        if part.is_empty:
            continue
        px_min, py_min, px_max, py_max = part.bounds
        centres.append(((px_min + px_max) / 2, (py_min + py_max) / 2))
        radii.append(math.hypot(px_max - px_min, py_max - py_min) / 2)
    return BodyCircles(np.array(centres, dtype=float), np.array(radii, dtype=float))


@dataclass(frozen=True)
class ClearanceLattice:
    """An environment's clearance on a regular lattice, interpolated bicubically (m): the field CHOMP optimizes on.

    On a grid the samples are the grid's distance field at the cell centres (those that
    :meth:`GridEnvironment.clearance` interpolates bilinearly); elsewhere the exact clearance sampled every
    ``step`` over the bounds (an exact query per point, thousands per iteration, costs far more than this lookup).
    Points beyond the lattice take its border values; no obstacle at all reads as 1e9 m.

    Attributes:
        values: ``(rows, columns)`` clearance (m) at ``origin + step · (column, row)``.
        origin: ``(x, y)`` (m) of sample (0, 0).
        step: spacing (m) of the samples.
    """

    values: np.ndarray
    origin: tuple[float, float]
    step: float

    @classmethod
    def of(cls, environment: Environment, step: float) -> ClearanceLattice:
        """The lattice of ``environment``: its grid, or its clearance sampled every ``step`` m (at most
        :data:`MAX_SAMPLES` samples); kept while the environment lives (a run process reuses its scenario)."""
        known = _LATTICES.setdefault(environment, {})
        if step not in known:
            known[step] = cls._sampled(environment, step)
        return known[step]

    @classmethod
    def _sampled(cls, environment: Environment, step: float) -> ClearanceLattice:
        if isinstance(environment, GridEnvironment):
            size = environment.cell_size
            return cls(_finite(environment.distance_field), (size / 2, size / 2), size)
        b = environment.bounds
        step = max(step, math.sqrt(b.width * b.height / MAX_SAMPLES))
        columns = math.ceil(b.width / step) + 1
        rows = math.ceil(b.height / step) + 1
        xs, ys = np.meshgrid(b.x_min + step * np.arange(columns), b.y_min + step * np.arange(rows))
        values = environment.clearance(np.column_stack([xs.ravel(), ys.ravel()]))
        return cls(_finite(np.asarray(values, dtype=float).reshape(rows, columns)), (b.x_min, b.y_min), step)

    def __call__(self, xy: np.ndarray) -> np.ndarray:
        """The interpolated clearance (m) at ``(M, 2)`` points."""
        points = np.ascontiguousarray(np.asarray(xy, dtype=float).reshape(-1, 2))
        return _lookups(self.values, self.origin[0], self.origin[1], self.step, points)


#: each environment's lattices by step (m), dropped with the environment
_LATTICES: weakref.WeakKeyDictionary[Environment, dict[float, ClearanceLattice]] = weakref.WeakKeyDictionary()


def _finite(values: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(np.where(np.isfinite(values), values, 1e9), dtype=np.float64)


class ChompSmoother(Smoother):
    """CHOMP with Bench-MR's parameters and the robot's body as circles.

    Args:
        nodes: free (inner) nodes of the optimized trajectory; the ends are fixed.
        alpha: step size of the covariant gradient step.
        epsilon: distance (m) below which obstacles cost.
        gamma: weight of the obstacle term against the smoothness term.
        error_tolerance: stop once the total cost changes by less than this.
        max_iterations: the most iterations.
        circles: circles covering a polygon footprint (see :func:`body_circles`); a point robot has one.
        check_every: iterations between collision checks of the iterate; when the result collides, the last
            iterate found free is returned instead (if any).
    """

    name = "chomp"
    #: its poses are a trajectory (dense positions with headings), not waypoints for the steer function to join
    returns_trajectory = True

    def __init__(self, nodes: int = 100, alpha: float = 0.05, epsilon: float = 4.0, gamma: float = 0.8,
                 error_tolerance: float = 1e-6, max_iterations: int = 1500, circles: int = 4,
                 check_every: int = 10) -> None:
        for key, count in (("nodes", nodes), ("max_iterations", max_iterations), ("circles", circles),
                           ("check_every", check_every)):
            if isinstance(count, bool) or not isinstance(count, int) or count < 1:
                raise ValueError(f"smoother chomp: {key} must be an integer >= 1, got {count!r}")
        for key, value in (("alpha", alpha), ("epsilon", epsilon), ("gamma", gamma),
                           ("error_tolerance", error_tolerance)):
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
                raise ValueError(f"smoother chomp: {key} must be a finite number >= 0, got {value!r}")
        if not epsilon > 0:
            raise ValueError(f"smoother chomp: epsilon must be > 0 m, got {epsilon!r}")
        self.nodes = int(nodes)
        self.alpha = float(alpha)
        self.epsilon = float(epsilon)
        self.gamma = float(gamma)
        self.error_tolerance = float(error_tolerance)
        self.max_iterations = int(max_iterations)
        self.circles = int(circles)
        self.check_every = int(check_every)
        #: the total cost before the first iteration and after each one (of the last ``smooth`` call)
        self.costs: list[float] = []

    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        """Optimize the path's positions; poses with headings along the optimized path."""
        path = as_path(waypoints)
        if len(path) < 2:
            return SmoothResult(path.copy(), 0.0, "chomp: fewer than two waypoints, nothing to smooth")
        environment = problem.scenario.environment
        robot = problem.scenario.robot
        started = time.perf_counter()
        dense = problem.steer.densify(path, environment.dense_check_step, 0.0)
        xi = resample_by_arc_length(dense[:, :2], self.nodes + 2)
        body = body_circles(robot.footprint, self.circles)
        field = ClearanceLattice.of(environment, float(environment.resolution) * 0.5)
        start_yaw, goal_yaw = float(path[0, 2]), float(path[-1, 2])
        checker = problem.scenario.collision_checker
        effort = Counters(steer_measured=False)

        def is_free(positions: np.ndarray) -> bool:
            nonlocal effort
            began = time.perf_counter()
            poses = with_headings(positions, start_yaw, goal_yaw)
            checked = Trajectory(poses).densify(problem.steer, environment.dense_check_step,
                                                robot.circumscribed_radius)
            free = bool(checker.are_free(checked).all())
            effort += Counters(len(checked), time.perf_counter() - began, steer_measured=False)
            return free

        optimizer = ChompCost(self, field, body, start_yaw, goal_yaw)
        xi, iterations, reason = optimizer.run(xi, is_free, self.check_every)
        self.costs = optimizer.costs
        report = (f"chomp: {iterations} iterations ({reason}), cost {self.costs[0]:.6g} -> {self.costs[-1]:.6g}, "
                  f"body as {len(body.radii)} circle(s)")
        if is_free(xi):
            outcome = "collision free"
        elif optimizer.last_free is not None:
            kept, xi = optimizer.last_free
            outcome = (f"the optimum collides: returned iteration {kept} (cost {self.costs[kept]:.6g}), the last "
                       f"iterate found collision free (checked every {self.check_every} iterations)")
        else:
            outcome = "COLLIDES (no checked iterate was collision free)"
        poses = with_headings(xi, start_yaw, goal_yaw)
        elapsed = time.perf_counter() - started
        message = (f"{report}; {len(poses)} poses with headings along the path; {outcome} when joined by straight "
                   f"segments")
        return SmoothResult(poses, elapsed, message, effort)


class ChompCost:
    """CHOMP's cost F(ξ) of the module docstring, its exact gradient (compiled) and the optimization loop.

    Args:
        parameters: the smoother (epsilon, gamma, alpha, iterations, tolerance).
        field: the clearance lattice the obstacle cost reads.
        body: the circles covering the robot.
        start_yaw, goal_yaw: the fixed headings (rad) of the first and last pose.
    """

    def __init__(self, parameters: ChompSmoother, field: ClearanceLattice, body: BodyCircles, start_yaw: float,
                 goal_yaw: float) -> None:
        self.p = parameters
        self.field = field
        self.body = body
        self.start_yaw = start_yaw
        self.goal_yaw = goal_yaw
        self.costs: list[float] = []
        #: the last iterate found collision free by :meth:`run`, as (iteration, positions), or None
        self.last_free: tuple[int, np.ndarray] | None = None

    def _evaluate(self, xi: np.ndarray, gradient: np.ndarray) -> float:
        return float(_cost(np.ascontiguousarray(xi, dtype=np.float64), self.start_yaw, self.goal_yaw,
                           np.ascontiguousarray(self.body.centres, dtype=np.float64),
                           np.ascontiguousarray(self.body.radii, dtype=np.float64), self.field.values,
                           self.field.origin[0], self.field.origin[1], self.field.step, self.p.epsilon,
                           self.p.gamma, gradient))

    def total(self, xi: np.ndarray) -> float:
        """F(ξ) for ``(N, 2)`` positions."""
        return self._evaluate(xi, np.empty((0, 2)))

    def gradient(self, xi: np.ndarray) -> np.ndarray:
        """∂F/∂p_i of the inner positions, ``(N − 2, 2)``."""
        out = np.zeros((len(xi), 2))
        self._evaluate(xi, out)
        return out[1:-1]

    def run(self, xi: np.ndarray, is_free: Callable[[np.ndarray], bool] | None = None,
            check_every: int = 0) -> tuple[np.ndarray, int, str]:
        """Optimize ``(N, 2)`` positions (ends fixed): the result, the iterations taken and why it stopped.

        With ``is_free`` and ``check_every`` > 0, the iterates 0, ``check_every``, 2 · ``check_every``, ... are
        tested, and :attr:`last_free` holds the last free one as ``(iteration, positions)``: the cost falls
        over the iterations, so it is the cheapest free iterate tested (MoveIt's CHOMP likewise returns its best
        collision-free iterate).
        """
        inverse = metric_inverse(len(xi) - 2)
        cost = self.total(xi)
        self.costs = [cost]
        self.last_free = None
        for iteration in range(1, self.p.max_iterations + 1):
            if is_free is not None and check_every > 0 and (iteration - 1) % check_every == 0 and is_free(xi):
                self.last_free = (iteration - 1, xi)
            step = self.p.alpha * (inverse @ self.gradient(xi))
            for _ in range(MAX_HALVINGS):
                trial = xi.copy()
                trial[1:-1] -= step
                trial_cost = self.total(trial)
                if trial_cost < cost:
                    break
                step = step / 2
            else:
                return xi, iteration - 1, "no step lowers the cost"
            change = cost - trial_cost
            xi, cost = trial, trial_cost
            self.costs.append(cost)
            if change < self.p.error_tolerance:
                return xi, iteration, f"cost changed by less than {self.p.error_tolerance:g}"
        return xi, self.p.max_iterations, "max_iterations reached"


@njit(cache=True)
def _lookup(values: np.ndarray, ox: float, oy: float, step: float, x: float,
            y: float) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """The Catmull-Rom bicubic interpolant (m) at (x, y) and its partial derivatives (0 beyond the border).

    It passes through the samples and is continuously differentiable, so the gradient has no jumps at the
    lattice lines (where a bilinear field's kinks stop a descent); indices beyond the border are clamped.
    """
    rows, columns = values.shape
    u = (x - ox) / step
    v = (y - oy) / step
    inside_u = 0.0 <= u <= columns - 1.0
    inside_v = 0.0 <= v <= rows - 1.0
    u = min(max(u, 0.0), columns - 1.0)
    v = min(max(v, 0.0), rows - 1.0)
    i0 = min(int(u), max(columns - 2, 0))
    j0 = min(int(v), max(rows - 2, 0))
    wu, du = _catmull_rom(u - i0)
    wv, dv = _catmull_rom(v - j0)
    value = 0.0
    dx = 0.0
    dy = 0.0
    for b in range(4):
        j = min(max(j0 + b - 1, 0), rows - 1)
        for a in range(4):
            f = values[j, min(max(i0 + a - 1, 0), columns - 1)]
            value += wu[a] * wv[b] * f
            dx += du[a] * wv[b] * f
            dy += wu[a] * dv[b] * f
    return value, dx / step if inside_u else 0.0, dy / step if inside_v else 0.0


@njit(cache=True)
def _catmull_rom(t: float) -> tuple[tuple[float, float, float, float],
                                    tuple[float, float, float, float]]:  # pragma: no cover - compiled
    """The weights of samples −1, 0, 1, 2 at t ∈ [0, 1] between samples 0 and 1, and their derivatives by t."""
    t2, t3 = t * t, t * t * t
    weights = ((-t3 + 2 * t2 - t) / 2, (3 * t3 - 5 * t2 + 2) / 2, (-3 * t3 + 4 * t2 + t) / 2, (t3 - t2) / 2)
    slopes = ((-3 * t2 + 4 * t - 1) / 2, (9 * t2 - 10 * t) / 2, (-9 * t2 + 8 * t + 1) / 2, (3 * t2 - 2 * t) / 2)
    return weights, slopes


@njit(cache=True)
def _lookups(values: np.ndarray, ox: float, oy: float, step: float,
             points: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    out = np.empty(points.shape[0])
    for i in range(points.shape[0]):
        out[i] = _lookup(values, ox, oy, step, points[i, 0], points[i, 1])[0]
    return out


@njit(cache=True)
def _units(xi: np.ndarray, i: int) -> tuple[float, float, float, float, float, float]:  # pragma: no cover
    """The unit vectors u, w of the segments into and out of inner pose i and the segments' lengths (m)."""
    ax, ay = xi[i, 0] - xi[i - 1, 0], xi[i, 1] - xi[i - 1, 1]
    bx, by = xi[i + 1, 0] - xi[i, 0], xi[i + 1, 1] - xi[i, 1]
    la, lb = max(math.hypot(ax, ay), 1e-12), max(math.hypot(bx, by), 1e-12)
    return ax / la, ay / la, bx / lb, by / lb, la, lb


@njit(cache=True)
def _axis(xi: np.ndarray, i: int) -> tuple[float, float]:  # pragma: no cover - compiled
    """q = u² + w² (complex squares of :func:`_units`' unit vectors): ½ arg q is the path's axis at inner pose i,
    the bisector of the two segments' lines, blind to either segment's sense (so smooth through a cusp)."""
    ux, uy, wx, wy, _, _ = _units(xi, i)
    return ux * ux - uy * uy + wx * wx - wy * wy, 2 * (ux * uy + wx * wy)


@njit(cache=True)
def _headings(xi: np.ndarray, start_yaw: float, goal_yaw: float) -> np.ndarray:  # pragma: no cover - compiled
    """Each pose's heading (rad): along the path's axis (:func:`_axis`), forward or backward, whichever is closer
    to the previous pose's heading (from the start heading on); the ends keep ``start_yaw`` and ``goal_yaw``.
    Between evenly spaced points on a smooth path the axis is the central difference's direction."""
    n = xi.shape[0]
    yaw = np.empty(n)
    yaw[0] = start_yaw
    for i in range(1, n - 1):
        qx, qy = _axis(xi, i)
        if qx * qx + qy * qy < 1e-24:  # the segments are perpendicular: no axis, keep the heading
            yaw[i] = yaw[i - 1]
            continue
        heading = 0.5 * math.atan2(qy, qx)
        turn = (heading - yaw[i - 1] + math.pi) % (2.0 * math.pi) - math.pi
        yaw[i] = heading + math.pi if abs(turn) > math.pi / 2 else heading
    yaw[n - 1] = goal_yaw
    return yaw


@njit(cache=True)
def _heading_chain(xi: np.ndarray, i: int, by_yaw: float,
                   gradient: np.ndarray) -> None:  # pragma: no cover - compiled
    """Add ∂F/∂yaw_i · ∂yaw_i/∂p_j into ``gradient`` for j = i − 1, i, i + 1 (yaw_i = ½ arg q + const, q of
    :func:`_axis`; d arg q / dq = (−q_y, q_x) / ‖q‖², d(v/‖v‖)/dv = (I − u uᵀ) / ‖v‖)."""
    qx, qy = _axis(xi, i)
    norm = qx * qx + qy * qy
    if norm < 1e-24:
        return
    gqx, gqy = -0.5 * by_yaw * qy / norm, 0.5 * by_yaw * qx / norm
    ux, uy, wx, wy, la, lb = _units(xi, i)
    # q = (ux² − uy² + ..., 2 ux uy + ...): ∂F/∂u = (2 ux gqx + 2 uy gqy, −2 uy gqx + 2 ux gqy), likewise for w
    gux, guy = 2 * (ux * gqx + uy * gqy), 2 * (ux * gqy - uy * gqx)
    gwx, gwy = 2 * (wx * gqx + wy * gqy), 2 * (wx * gqy - wy * gqx)
    along_u, along_w = ux * gux + uy * guy, wx * gwx + wy * gwy
    gax, gay = (gux - along_u * ux) / la, (guy - along_u * uy) / la
    gbx, gby = (gwx - along_w * wx) / lb, (gwy - along_w * wy) / lb
    gradient[i - 1, 0] -= gax
    gradient[i - 1, 1] -= gay
    gradient[i, 0] += gax - gbx
    gradient[i, 1] += gay - gby
    gradient[i + 1, 0] += gbx
    gradient[i + 1, 1] += gby


@njit(cache=True)
def _cost(xi: np.ndarray, start_yaw: float, goal_yaw: float, centres: np.ndarray, radii: np.ndarray,
          values: np.ndarray, ox: float, oy: float, step: float, eps: float, gamma: float,
          gradient: np.ndarray) -> float:  # pragma: no cover - compiled
    """F(ξ) of ``(N, 2)`` positions; with an ``(N, 2)`` ``gradient`` (zeros) also adds ∂F/∂p_i into it."""
    n = xi.shape[0]
    k_count = centres.shape[0]
    want = gradient.shape[0] == n
    total = 0.0
    for i in range(n - 1):
        total += 0.5 * ((xi[i + 1, 0] - xi[i, 0]) ** 2 + (xi[i + 1, 1] - xi[i, 1]) ** 2)
    yaw = _headings(xi, start_yaw, goal_yaw)
    x = np.empty((n, k_count, 2))
    turned = np.empty((n, k_count, 2))
    for i in range(n):
        c, s = math.cos(yaw[i]), math.sin(yaw[i])
        for k in range(k_count):
            a, b = centres[k, 0], centres[k, 1]
            x[i, k, 0] = xi[i, 0] + c * a - s * b
            x[i, k, 1] = xi[i, 1] + s * a + c * b
            turned[i, k, 0] = -s * a - c * b
            turned[i, k, 1] = c * a - s * b
    by_centre = np.zeros((n, k_count, 2))
    obstacle = 0.0
    for i in range(1, n - 1):
        for k in range(k_count):
            vx = (x[i + 1, k, 0] - x[i - 1, k, 0]) / 2
            vy = (x[i + 1, k, 1] - x[i - 1, k, 1]) / 2
            speed = math.hypot(vx, vy)
            value, dx, dy = _lookup(values, ox, oy, step, x[i, k, 0], x[i, k, 1])
            d = value - radii[k]
            if d < 0.0:
                cost, slope = -d + eps / 2, -1.0
            elif d <= eps:
                cost, slope = (d - eps) ** 2 / (2 * eps), (d - eps) / eps
            else:
                continue
            obstacle += cost * speed
            if want:
                by_centre[i, k, 0] += slope * speed * dx
                by_centre[i, k, 1] += slope * speed * dy
                if speed > 0.0:
                    px, py = cost / 2 * vx / speed, cost / 2 * vy / speed
                    by_centre[i + 1, k, 0] += px
                    by_centre[i + 1, k, 1] += py
                    by_centre[i - 1, k, 0] -= px
                    by_centre[i - 1, k, 1] -= py
    total += gamma * obstacle
    if not want:
        return total
    for i in range(n):
        by_yaw = 0.0
        for k in range(k_count):
            gradient[i, 0] += gamma * by_centre[i, k, 0]
            gradient[i, 1] += gamma * by_centre[i, k, 1]
            by_yaw += gamma * (by_centre[i, k, 0] * turned[i, k, 0] + by_centre[i, k, 1] * turned[i, k, 1])
        if 0 < i < n - 1:
            _heading_chain(xi, i, by_yaw, gradient)
    for i in range(1, n - 1):
        gradient[i, 0] += 2 * xi[i, 0] - xi[i - 1, 0] - xi[i + 1, 0]
        gradient[i, 1] += 2 * xi[i, 1] - xi[i - 1, 1] - xi[i + 1, 1]
    return total


def metric_inverse(count: int) -> np.ndarray:
    """A⁻¹ of the ``count`` × ``count`` finite-difference metric A (2 on the diagonal, −1 beside it), in closed
    form: (A⁻¹)_ij = min(i, j) · (count + 1 − max(i, j)) / (count + 1) for 1-based i, j."""
    index = np.arange(1, count + 1)
    low, high = np.minimum.outer(index, index), np.maximum.outer(index, index)
    return low * (count + 1 - high) / (count + 1)


def resample_by_arc_length(xy: np.ndarray, count: int) -> np.ndarray:
    """``count`` points evenly spaced by arc length along the polyline ``xy`` (ends included)."""
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    if arc[-1] == 0:
        return np.repeat(xy[:1], count, axis=0)
    targets = np.linspace(0.0, arc[-1], count)
    return np.column_stack([np.interp(targets, arc, xy[:, 0]), np.interp(targets, arc, xy[:, 1])])


def with_headings(xy: np.ndarray, start_yaw: float, goal_yaw: float) -> np.ndarray:
    """Poses at ``(N, 2)`` positions heading along the path (the mean direction of the segments into and out of
    each inner pose, one of them turned round at a cusp), forward or backward, whichever keeps the heading closer
    to the previous pose's: a car that backs out of a slot keeps its nose in, and at a cusp the body keeps its
    heading. The ends keep the given headings (rad)."""
    points = np.ascontiguousarray(np.asarray(xy, dtype=float).reshape(-1, 2))
    return np.column_stack([points, wrap_angles(_headings(points, float(start_yaw), float(goal_yaw)))])
