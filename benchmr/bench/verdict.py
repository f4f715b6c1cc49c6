"""``benchmr-bench verdict``: is a free verdict a guarantee? The ``collision_free`` re-check and the planners'
motion check against an exact swept-area test, on random paths near obstacles.

    benchmr-bench verdict --count 2100      # grid and polygon worlds, point and car, every steer function

For each (world, robot, steer function) the command draws paths of two or three waypoints that pass close to an
obstacle (a corner of an occupied cell, a vertex or edge point of a polygon), joined by the steer function, and
keeps those whose swept area comes within ``NEAR`` (m) of an obstacle. The exact test (independent of benchmr's
kernels, shapely only) samples each curve :data:`REFERENCE_FRACTION` × the dense re-check's step apart and takes
the union of the convex hulls of the footprint at consecutive poses: a path collides if that union leaves the
bounds or, on a grid, overlaps an occupied cell's interior (contact of zero area is free, the grid rule), in a
polygon world, touches an obstacle. Counted per path:

* ``verdict`` free and the exact test collides: the number the guarantee says is 0;
* the motion check (every edge, at ``step = 0.5 × resolution``, the coarse setting where sampling missed
  clips) free and the exact test collides (0), and free while the verdict rejects the path (0: planners then
  return only paths the verdict accepts);
* the old rule, the same dense poses without a margin, free and colliding: what the margin fixes (> 0 shows
  that the exact test can tell).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely

from benchmr.bench.common import compose_run
from benchmr.collision.base import motion_check_margin
from benchmr.components import build
from benchmr.core.motion import MotionChecker
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.metrics import formulas
from benchmr.run import compose_scenario
from benchmr.scenario import Scenario
from benchmr.steering.base import SteerFunction

#: the steer functions of conf/steer/ whose curves join waypoints (the forward-propagation models have none)
STEERS = ("linear", "dubins", "reeds_shepp", "cc_dubins", "cc_reeds_shepp", "hc_reeds_shepp", "posq")
#: (env config, overrides): a sparse random grid (1 m cells, so that the car fits between obstacles) and the
#: random polygon world
WORLDS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("random_outdoor", ("env.width=40", "env.height=40", "env.obstacle_ratio=0.02")),
    ("random_polygons", ("env.bounds=[0.0,0.0,60.0,60.0]",)),
)
ROBOTS = ("point", "car")
#: a kept path's swept area comes this close (m) to an obstacle (or collides)
NEAR = 0.3
#: spacing of the exact test's poses, as a fraction of the dense re-check's step: the hull of two poses h apart
#: misses the true swept area by at most about h²κ/8 (κ: the curvature of a point's path), under 1e-4 m here
REFERENCE_FRACTION = 0.25


@dataclass
class Tally:
    """Counts of one (world, robot, steer) case; the ``*_but_collides`` ones must be 0."""

    paths: int = 0
    colliding: int = 0
    verdict_free: int = 0
    verdict_free_but_collides: int = 0
    rejected_but_free: int = 0
    motion_free: int = 0
    motion_free_but_collides: int = 0
    motion_free_but_verdict_rejects: int = 0
    old_rule_free_but_collides: int = 0
    drawn: int = 0

    def __add__(self, other: Tally) -> Tally:
        return Tally(*(getattr(self, f) + getattr(other, f) for f in self.__dataclass_fields__))


@dataclass
class Case:
    """One world, robot and steer function, built as ``benchmr`` builds a run's."""

    scenario: Scenario
    steer: SteerFunction
    label: str
    generator: np.random.Generator
    _obstacles: list[shapely.Geometry] = field(default_factory=list)

    def __post_init__(self) -> None:
        environment = self.scenario.environment
        if isinstance(environment, GridEnvironment):
            rows, columns = np.nonzero(environment.occupied)
            size = environment.cell_size
            self._obstacles = list(shapely.box(columns * size, rows * size, (columns + 1) * size, (rows + 1) * size))
        elif isinstance(environment, PolygonEnvironment):
            self._obstacles = [shapely.Polygon(p) for p in environment.obstacles]
        else:
            raise ValueError(f"verdict: no exact test for a {type(environment).__name__}")
        self.tree = shapely.STRtree(self._obstacles)
        b = environment.bounds
        self.box = shapely.box(b.x_min, b.y_min, b.x_max, b.y_max)
        self.grid = isinstance(environment, GridEnvironment)

    # -- the exact test ------------------------------------------------------------------------------------
    def corners(self, waypoints: np.ndarray, fraction: float) -> np.ndarray:
        """``(P, K, 2)`` footprint vertices (m) at the curve's poses, ``fraction`` × the re-check's step apart."""
        robot = self.scenario.robot
        step = fraction * self.scenario.environment.dense_check_step
        poses = self.steer.densify(waypoints, step, robot.circumscribed_radius)[:, :3]
        shape = np.zeros((1, 2)) if robot.footprint is None else np.asarray(robot.footprint, dtype=float)
        c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
        xs = poses[:, 0:1] + c * shape[None, :, 0] - s * shape[None, :, 1]
        ys = poses[:, 1:2] + s * shape[None, :, 0] + c * shape[None, :, 1]
        return np.stack([xs, ys], axis=-1)

    def hulls(self, waypoints: np.ndarray) -> np.ndarray:
        """The convex hulls of the footprint at consecutive poses of the curve, densely sampled: the exact
        test's swept area (up to :data:`REFERENCE_FRACTION`'s error)."""
        corners = self.corners(waypoints, REFERENCE_FRACTION)
        pairs = np.concatenate([corners[:-1], corners[1:]], axis=1) if len(corners) > 1 else corners
        return shapely.convex_hull(shapely.multipoints(pairs))

    def shapes(self, waypoints: np.ndarray) -> np.ndarray:
        """The footprint (or the point) at the curve's poses, at the re-check's step: a quick look."""
        corners = self.corners(waypoints, 1.0)
        if self.scenario.robot.footprint is None:
            return shapely.points(corners[:, 0, :])
        return shapely.polygons(corners)

    def distance(self, hulls: np.ndarray) -> float:
        """Least distance (m) from the swept area to an obstacle."""
        _, far = self.tree.query_nearest(hulls, return_distance=True, all_matches=False)
        return float(np.min(far)) if len(far) else math.inf

    def nearest(self, hulls: np.ndarray) -> tuple[float, np.ndarray]:
        """Least distance (m) from the swept area to an obstacle, and the shortest vector (m) from it to one."""
        (hull_index, obstacle_index), far = self.tree.query_nearest(hulls, return_distance=True, all_matches=False)
        k = int(np.argmin(far))
        line = shapely.shortest_line(hulls[hull_index[k]], self._obstacles[obstacle_index[k]])
        a, b = np.asarray(line.coords)
        return float(far[k]), b - a

    def collides(self, hulls: np.ndarray) -> bool:
        """The exact test: the swept area leaves the bounds or meets an obstacle (grid: overlaps an interior)."""
        if not np.all(shapely.covered_by(hulls, self.box)):
            return True
        hull_index, obstacle_index = self.tree.query(hulls, predicate="intersects")
        if not len(hull_index):
            return False
        if not self.grid:
            return True
        obstacles = np.asarray(self._obstacles, dtype=object)[obstacle_index]
        return bool(np.any(shapely.relate_pattern(hulls[hull_index], obstacles, "T********")))

    # -- random paths near obstacles ----------------------------------------------------------------------
    def draw(self) -> np.ndarray | None:
        """Waypoints of a path grazing an obstacle, or ``None`` if no free path was drawn or an end is not free."""
        for _ in range(10):
            path = self._path()
            shapes = self.shapes(path)  # a quick look, to place the path
            if len(shapes) and not self.collides(shapes):
                return self._graze(path, shapes)
        return None

    def _path(self) -> np.ndarray:
        """Two or three waypoints passing beside a random obstacle point, the end ahead of the start (curves
        without loops: a loop of a curvature-bounded curve seldom misses every obstacle)."""
        g = self.generator
        obstacle = self._obstacles[int(g.integers(len(self._obstacles)))]
        ring = np.asarray(obstacle.exterior.coords)[:-1]
        k = int(g.integers(len(ring)))
        target = ring[k] + g.uniform(0.0, 1.0) * (ring[(k + 1) % len(ring)] - ring[k]) * (0.0 if self.grid else 1.0)
        robot = self.scenario.robot
        reach = g.uniform(1.0, 3.0) + 0.5 * robot.turning_radius
        heading = g.uniform(-math.pi, math.pi)
        ahead = np.array([math.cos(heading), math.sin(heading)])
        side = (robot.circumscribed_radius + g.uniform(0.2, 1.5)) * g.choice([-1.0, 1.0])
        middle = target + side * np.array([-ahead[1], ahead[0]])
        a = np.array([*(middle - reach * ahead), heading + g.normal(0.0, 0.15)])
        b = np.array([*(middle + reach * ahead), heading + g.normal(0.0, 0.15)])
        waypoints = [a, b]
        if g.random() < 0.3:
            waypoints.insert(1, np.array([*middle, heading + g.normal(0.0, 0.1)]))
        path = np.array(waypoints)
        path[:, 2] = (path[:, 2] + math.pi) % (2.0 * math.pi) - math.pi
        return path

    def _graze(self, path: np.ndarray, hulls: np.ndarray) -> np.ndarray | None:
        """``path`` shifted (curves are invariant under translation) so that it grazes its nearest obstacle, at a
        clearance (or a depth, when negative) of the order of the re-check's or the motion check's margin."""
        g = self.generator
        distance, towards = self.nearest(hulls)
        environment = self.scenario.environment
        scale = (environment.dense_check_step if g.random() < 0.5
                 else motion_check_margin(0.5 * environment.resolution, environment.dense_check_step))
        clearance = scale * g.uniform(-1.0, 2.0)
        if distance > 0.0:
            path[:, :2] += towards * (distance - clearance) / distance
        checker = self.scenario.collision_checker
        if not (checker.is_free(*path[0]) and checker.is_free(*path[-1])):
            return None
        return path

    def tally(self, count: int) -> Tally:
        """Draw paths until ``count`` near-obstacle paths are kept (or 40 × ``count`` drawn); count them."""
        scenario = self.scenario
        environment = scenario.environment
        radius = scenario.robot.circumscribed_radius
        checker = scenario.collision_checker
        motion = MotionChecker(self.steer, checker, 0.5 * environment.resolution, radius,
                               environment.dense_check_step)
        result = Tally()
        while result.paths < count and result.drawn < 40 * count:
            result.drawn += 1
            waypoints = self.draw()
            if waypoints is None:
                continue
            dense = self.steer.densify(waypoints, environment.dense_check_step, radius)
            if len(dense) < 2 or not np.all(np.isfinite(dense)):
                continue
            hulls = self.hulls(waypoints)
            collides = self.collides(hulls)
            if not collides and self.distance(hulls) > NEAR:
                continue
            result.paths += 1
            result.colliding += collides
            verdict = bool(formulas.evaluate(dense[:, :3], scenario, dense_states=dense[:, :3])["collision_free"])
            result.verdict_free += verdict
            result.verdict_free_but_collides += verdict and collides
            result.rejected_but_free += not verdict and not collides
            moves = all(motion.is_free(a, b) for a, b in itertools.pairwise(waypoints))
            result.motion_free += moves
            result.motion_free_but_collides += moves and collides
            result.motion_free_but_verdict_rejects += moves and not verdict
            result.old_rule_free_but_collides += bool(np.all(checker.are_free(dense[:, :3]))) and collides
        return result


def cases(overrides: Sequence[str] = (), seed: int = 0) -> list[Case]:
    """Every (world, robot, steer) case, each with its own random stream; ``overrides`` are added to each."""
    built = []
    for index, ((env, extra), robot, steer) in enumerate(
            (w, r, s) for w in WORLDS for r in ROBOTS for s in STEERS):
        cfg, choices = compose_run([f"env={env}", f"robot={robot}", f"steer={steer}", f"seed={seed}", *extra,
                                    *overrides])
        scenario = compose_scenario(cfg, choices)
        built.append(Case(scenario, build(cfg.steer, "steer", choices["steer"]), f"{env}/{robot}/{steer}",
                          np.random.default_rng([seed, index])))
    return built


def bench_verdict(overrides: Sequence[str] = (), count: int = 2100, seed: int = 0) -> None:
    """Print the tally of ``count`` near-obstacle paths spread over every case."""
    tally_cases(overrides, count, seed)


def tally_cases(overrides: Sequence[str] = (), count: int = 2100, seed: int = 0) -> Tally:
    """Print the tally of ``count`` near-obstacle paths spread over every case, and return the total."""
    built = cases(overrides, seed)
    per_case = max(1, math.ceil(count / len(built)))
    total = Tally()
    print(f"verdict against the exact swept-area test: {per_case} paths near obstacles in each of {len(built)} "
          f"cases (swept area within {NEAR} m of an obstacle; exact test at {REFERENCE_FRACTION:g} x the re-check "
          "step); motion check at 0.5 x resolution")
    print(f"  {'case':42s} paths collide verdict-free FREE&COLLIDE motion-free MOTION&COLLIDE MOTION&REJECTED "
          "old-rule&collide")
    for case in built:
        row = case.tally(per_case)
        total = total + row
        print(f"  {case.label:42s} {row.paths:5d} {row.colliding:7d} {row.verdict_free:12d} "
              f"{row.verdict_free_but_collides:12d} {row.motion_free:11d} {row.motion_free_but_collides:14d} "
              f"{row.motion_free_but_verdict_rejects:15d} {row.old_rule_free_but_collides:16d}")
    print(f"total: {total.paths} paths, {total.colliding} collide (exact), {total.verdict_free} called free; "
          f"called free but colliding: {total.verdict_free_but_collides} (goal 0); rejected but free: "
          f"{total.rejected_but_free}; motion check free: {total.motion_free}, of which colliding "
          f"{total.motion_free_but_collides} (goal 0) and rejected by the verdict "
          f"{total.motion_free_but_verdict_rejects} (goal 0); old rule (no margin) free but colliding: "
          f"{total.old_rule_free_but_collides}")
    return total

