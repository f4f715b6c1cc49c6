"""CHOMP (Ratliff, Zucker, Bagnell & Srinivasa, ICRA 2009) on the environment's distance field, with Bench-MR's
parameters (its chomp-multigrid settings: 100 nodes, alpha 0.05, epsilon 4, gamma 0.8, error tolerance 1e-6,
1,500 iterations, objective "minimize velocity").

The planner's path, sampled along its steer function, is resampled to ``nodes`` + 2 positions evenly spaced by
arc length; the two ends stay fixed. Each iteration takes the covariant gradient step

    ξ ← ξ − alpha · A⁻¹ (∇f_smooth + gamma · ∇f_obs),

with A the finite-difference velocity metric (tridiagonal 2, −1) and f_smooth = ½ Σ ‖x_{i+1} − x_i‖². The obstacle
cost is CHOMP's: f_obs = Σ_i c(d(x_i))·‖x'_i‖ with c(d) = −d + ε/2 for d < 0, (d − ε)²/(2ε) for 0 ≤ d ≤ ε and 0
beyond, whose functional gradient is ‖x'‖ [(I − x̂'x̂'ᵀ) ∇c − c κ] (κ the path's curvature vector). A step that
does not lower the total cost f_smooth + gamma · f_obs is halved (at most 20 times; then CHOMP stops), so the cost
decreases over the iterations; CHOMP also stops once the cost changes by less than ``error_tolerance``.

The result is a sequence of positions; benchmr gives each the heading of the path there (central differences)
and returns them as poses. CHOMP knows nothing of the robot's footprint or turning radius: the message reports
whether the positions, joined by straight segments at the dense re-check step, are collision free.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from benchmr.geometry import as_path, wrap_angles
from benchmr.planners.base import Problem
from benchmr.smoothers.base import Smoother, SmoothResult

#: halvings of a step that raised the cost before CHOMP stops
MAX_HALVINGS = 20


class ChompSmoother(Smoother):
    """CHOMP with Bench-MR's parameters.

    Args:
        nodes: free (inner) nodes of the optimized trajectory; the ends are fixed.
        alpha: step size of the covariant gradient step.
        epsilon: distance (m) below which obstacles cost.
        gamma: weight of the obstacle term against the smoothness term.
        error_tolerance: stop once the total cost changes by less than this.
        max_iterations: the most iterations.
    """

    name = "chomp"
    #: its poses are a trajectory (dense positions with headings), not waypoints for the steer function to join
    returns_trajectory = True

    def __init__(self, nodes: int = 100, alpha: float = 0.05, epsilon: float = 4.0, gamma: float = 0.8,
                 error_tolerance: float = 1e-6, max_iterations: int = 1500) -> None:
        for key, count in (("nodes", nodes), ("max_iterations", max_iterations)):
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
        #: the total cost before the first iteration and after each one (of the last ``smooth`` call)
        self.costs: list[float] = []

    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        """Optimize the path's positions; poses with headings along the optimized path."""
        path = as_path(waypoints)
        if len(path) < 2:
            return SmoothResult(path.copy(), 0.0, "chomp: fewer than two waypoints, nothing to smooth")
        environment = problem.scenario.environment
        started = time.perf_counter()
        dense = problem.steer.densify(path, environment.dense_check_step, 0.0)
        xi = resample_by_arc_length(dense[:, :2], self.nodes + 2)
        optimizer = _Chomp(self, environment.clearance, max(float(environment.resolution) * 0.5, 1e-3))
        xi, iterations, reason = optimizer.run(xi)
        self.costs = optimizer.costs
        poses = with_headings(xi, path[0, 2], path[-1, 2])
        elapsed = time.perf_counter() - started
        straight = _straight(poses, environment.dense_check_step)
        free = bool(problem.scenario.collision_checker.are_free(straight).all())
        message = (f"chomp: {iterations} iterations ({reason}), cost {self.costs[0]:.6g} -> {self.costs[-1]:.6g}, "
                   f"{len(poses)} poses with headings along the path; "
                   f"{'collision free' if free else 'COLLIDES'} when joined by straight segments")
        return SmoothResult(poses, elapsed, message)


class _Chomp:
    def __init__(self, parameters: ChompSmoother, clearance: Callable[[np.ndarray], np.ndarray], h: float) -> None:
        self.p = parameters
        self.clearance = clearance
        self.h = h
        self.costs: list[float] = []

    def distance(self, xy: np.ndarray) -> np.ndarray:
        values = np.asarray(self.clearance(np.ascontiguousarray(xy)), dtype=float)
        return np.where(np.isfinite(values), values, 1e9)

    def obstacle_cost(self, d: np.ndarray) -> np.ndarray:
        eps = self.p.epsilon
        return np.where(d < 0, -d + eps / 2, np.where(d <= eps, (d - eps) ** 2 / (2 * eps), 0.0))

    def total(self, xi: np.ndarray) -> float:
        velocity = np.diff(xi, axis=0)
        smooth = 0.5 * float(np.sum(velocity**2))
        speed = np.linalg.norm(np.gradient(xi, axis=0)[1:-1], axis=1)
        obstacle = float(np.sum(self.obstacle_cost(self.distance(xi[1:-1])) * speed))
        return smooth + self.p.gamma * obstacle

    def gradient(self, xi: np.ndarray) -> np.ndarray:
        inner = xi[1:-1]
        smooth = 2 * inner - xi[:-2] - xi[2:]
        first = (xi[2:] - xi[:-2]) / 2
        second = xi[2:] - 2 * inner + xi[:-2]
        speed = np.maximum(np.linalg.norm(first, axis=1), 1e-12)
        tangent = first / speed[:, None]
        h = self.h
        offsets = np.array([[h, 0.0], [-h, 0.0], [0.0, h], [0.0, -h]])
        around = self.obstacle_cost(self.distance((inner[:, None, :] + offsets[None]).reshape(-1, 2))).reshape(-1, 4)
        grad_c = np.column_stack([around[:, 0] - around[:, 1], around[:, 2] - around[:, 3]]) / (2 * h)
        cost = self.obstacle_cost(self.distance(inner))
        project = grad_c - np.sum(grad_c * tangent, axis=1)[:, None] * tangent
        curvature = (second - np.sum(second * tangent, axis=1)[:, None] * tangent) / speed[:, None] ** 2
        obstacle = speed[:, None] * (project - cost[:, None] * curvature)
        return smooth + self.p.gamma * obstacle

    def run(self, xi: np.ndarray) -> tuple[np.ndarray, int, str]:
        count = len(xi) - 2
        metric = 2 * np.eye(count) - np.eye(count, k=1) - np.eye(count, k=-1)
        inverse = np.linalg.inv(metric)
        cost = self.total(xi)
        self.costs = [cost]
        for iteration in range(1, self.p.max_iterations + 1):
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


def resample_by_arc_length(xy: np.ndarray, count: int) -> np.ndarray:
    """``count`` points evenly spaced by arc length along the polyline ``xy`` (ends included)."""
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    if arc[-1] == 0:
        return np.repeat(xy[:1], count, axis=0)
    targets = np.linspace(0.0, arc[-1], count)
    return np.column_stack([np.interp(targets, arc, xy[:, 0]), np.interp(targets, arc, xy[:, 1])])


def with_headings(xy: np.ndarray, start_yaw: float, goal_yaw: float) -> np.ndarray:
    """Poses at ``xy`` heading along the path (central differences); the ends keep the given headings."""
    direction = np.gradient(xy, axis=0)
    yaw = np.arctan2(direction[:, 1], direction[:, 0])
    yaw[0], yaw[-1] = start_yaw, goal_yaw
    return np.column_stack([xy, wrap_angles(yaw)])


def _straight(poses: np.ndarray, step: float) -> np.ndarray:
    from benchmr.metrics.formulas import densify_straight

    return densify_straight(poses, step)
