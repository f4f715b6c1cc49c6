"""The (x, y, heading) lattice of a primitive set in one scenario, with each primitive's swept cells precomputed.

States are lattice points ``origin + (ix, iy)·resolution`` (the grid is anchored on the start position, so the
start is a lattice point) times the primitive set's heading indices; the state index is
``(iy·nx + ix)·headings + heading``. A primitive is applicable from a state when every cell of its swept set
(cell offsets from the start cell, precomputed once per robot) is unblocked in the environment's conservative
raster (:mod:`benchmr.search.raster`); expansion then costs table lookups and no geometry.

The swept set of a primitive holds every raster cell whose interior meets the region that the robot covers
along the primitive's intermediate poses joined by straight segments (the path the run re-checks): exactly the
polyline for a point robot; for a footprint, the footprints at poses no more than ``δ = resolution / 10`` apart
(every footprint point moves at most δ between them), grown by δ/2, which covers the motion between them.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from benchmr.lattice.primitives import MotionPrimitive, PrimitiveSet
from benchmr.robots import Robot
from benchmr.scenario import Scenario
from benchmr.search.raster import Raster, anchored_raster


@dataclass(frozen=True, eq=False)
class LatticeArrays:
    """The lattice as the compiled searches read it (all contiguous numpy arrays)."""

    free: np.ndarray  # (ny, nx) uint8, 1 where the raster cell is unblocked
    dx: np.ndarray  # (P,) int64 end-cell displacement
    dy: np.ndarray
    start_heading: np.ndarray  # (P,)
    end_heading: np.ndarray  # (P,)
    cost: np.ndarray  # (P,) float64, SBPL cost (ms)
    swept_start: np.ndarray  # (P + 1,) offsets into swept
    swept: np.ndarray  # (S, 2) int64 cell offsets (dx, dy)
    by_start: np.ndarray  # (H + 1,) CSR pointers: primitives starting with heading h
    by_start_ids: np.ndarray
    by_end: np.ndarray  # (H + 1,) CSR pointers: primitives ending with heading h
    by_end_ids: np.ndarray


def _csr(keys: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    order = np.argsort(keys, kind="stable").astype(np.int64)
    pointers = np.zeros(count + 1, dtype=np.int64)
    np.add.at(pointers, keys + 1, 1)
    return np.cumsum(pointers), order


def dense_poses(poses: np.ndarray, step: float, radius: float) -> np.ndarray:
    """``poses`` joined by straight segments (heading along the shortest arc), sampled so that no point within
    ``radius`` of the body origin moves more than ``step`` between samples."""
    out = [poses[:1]]
    for a, b in itertools.pairwise(poses):
        turn = (b[2] - a[2] + math.pi) % (2 * math.pi) - math.pi
        travel = math.hypot(b[0] - a[0], b[1] - a[1]) + radius * abs(turn)
        count = max(1, math.ceil(travel / step))
        t = np.arange(1, count + 1)[:, None] / count
        segment = np.hstack([a[:2] + t * (b[:2] - a[:2]), a[2] + t * turn])
        out.append(segment)
    return np.vstack(out)


@njit(cache=True)
def _mark_polygons(xs: np.ndarray, ys: np.ndarray, grow: float, first_x: int, first_y: int,
                   mark: np.ndarray) -> None:
    """Mark the cells (boxes ``[i ± ½]`` in cell units, grown by ``grow`` in the max norm) that meet any of the
    polygons ``(xs[k], ys[k])`` of a motion: those within ``grow`` of an edge, and those whose centre lies
    inside the first polygon. A cell inside a later polygon but not inside the first was crossed by the moving
    boundary, which the edge bands cover when no boundary point moves more than 2·``grow`` between polygons."""
    rows, columns = mark.shape
    for k in range(xs.shape[0]):
        n = xs.shape[1]
        for e in range(n):
            x0, y0 = xs[k, e], ys[k, e]
            x1, y1 = xs[k, (e + 1) % n], ys[k, (e + 1) % n]
            if x1 < x0:
                x0, y0, x1, y1 = x1, y1, x0, y0
            for column in range(math.ceil(x0 - grow - 0.5), math.floor(x1 + grow + 0.5) + 1):
                lo = max(x0, column - 0.5 - grow)
                hi = min(x1, column + 0.5 + grow)
                if lo > hi:
                    continue
                if x1 - x0 > 1e-12:
                    ya = y0 + (y1 - y0) * (lo - x0) / (x1 - x0)
                    yb = y0 + (y1 - y0) * (hi - x0) / (x1 - x0)
                else:
                    ya, yb = y0, y1
                y_lo, y_hi = min(ya, yb) - grow, max(ya, yb) + grow
                for row in range(math.ceil(y_lo - 0.5), math.floor(y_hi + 0.5) + 1):
                    mark[row - first_y, column - first_x] = True
        if k > 0:
            continue
        for row in range(rows):
            cy = float(row + first_y)
            for column in range(columns):
                if mark[row, column]:
                    continue
                cx = float(column + first_x)
                inside = False
                for e in range(n):
                    xa, ya = xs[k, e], ys[k, e]
                    xb, yb = xs[k, (e + 1) % n], ys[k, (e + 1) % n]
                    if (ya > cy) != (yb > cy) and cx < xa + (cy - ya) * (xb - xa) / (yb - ya):
                        inside = not inside
                if inside:
                    mark[row, column] = True


def swept_cells(primitive: MotionPrimitive, robot: Robot, resolution: float) -> np.ndarray:
    """The ``(S, 2)`` cell offsets (relative to the start cell) that the robot sweeps along ``primitive``."""
    poses = primitive.poses
    if robot.footprint is None:
        xs = poses[None, :, 0] / resolution
        ys = poses[None, :, 1] / resolution
        if len(poses) > 1:  # the polyline as a degenerate polygon: its edges there and back
            xs = np.concatenate([xs, xs[:, ::-1]], axis=1)
            ys = np.concatenate([ys, ys[:, ::-1]], axis=1)
        grow = 1e-7
    else:
        step = resolution / 10.0
        samples = dense_poses(poses, step, robot.circumscribed_radius)
        c, s = np.cos(samples[:, 2]), np.sin(samples[:, 2])
        fx, fy = robot.footprint[:, 0], robot.footprint[:, 1]
        xs = (samples[:, :1] + c[:, None] * fx[None, :] - s[:, None] * fy[None, :]) / resolution
        ys = (samples[:, 1:2] + s[:, None] * fx[None, :] + c[:, None] * fy[None, :]) / resolution
        grow = 0.05 + 1e-7  # δ/2 in cells: boxes grown by it in the max norm cover the motion between samples
    first_x = math.floor(xs.min() - grow) - 1
    first_y = math.floor(ys.min() - grow) - 1
    mark = np.zeros((math.ceil(ys.max() + grow) + 2 - first_y, math.ceil(xs.max() + grow) + 2 - first_x),
                    dtype=np.bool_)
    _mark_polygons(np.ascontiguousarray(xs), np.ascontiguousarray(ys), grow, first_x, first_y, mark)
    rows, columns = np.nonzero(mark)
    cells = np.stack([columns + first_x, rows + first_y], axis=1).astype(np.int64)
    end = np.array([[primitive.dx, primitive.dy]], dtype=np.int64)
    return np.unique(np.vstack([cells, end, np.zeros((1, 2), dtype=np.int64)]), axis=0)


class Lattice:
    """A primitive set laid over one scenario for one robot.

    Args:
        primitives: the primitive set (resolution, headings, primitives).
        scenario: environment, robot, start and goal.
        nominal_speed: forward speed (m/s) of SBPL's cost (Bench-MR: 0.2).
        time_to_turn_45_degs: time (s) to turn 45° in place (Bench-MR: 0.6).
    """

    def __init__(self, primitives: PrimitiveSet, scenario: Scenario, nominal_speed: float = 0.2,
                 time_to_turn_45_degs: float = 0.6) -> None:
        self.primitives = primitives
        self.scenario = scenario
        self.resolution = primitives.resolution
        self.headings = np.asarray(primitives.headings, dtype=float)
        self.nominal_speed = float(nominal_speed)
        start = scenario.start
        self.raster: Raster = anchored_raster(scenario.environment, start.x, start.y, self.resolution)
        self.ny, self.nx = self.raster.shape
        self.heading_count = primitives.heading_count
        if self.nx * self.ny * self.heading_count >= 2**31:
            raise ValueError(f"lattice of {primitives.source}: {self.nx} x {self.ny} cells x {self.heading_count} "
                             "headings is more than 2^31 states; use primitives of a coarser resolution")
        prims = primitives.primitives
        swept = [swept_cells(p, scenario.robot, self.resolution) for p in prims]
        starts = np.array([p.start_heading for p in prims], dtype=np.int64)
        ends = np.array([p.end_heading for p in prims], dtype=np.int64)
        by_start, by_start_ids = _csr(starts, self.heading_count)
        by_end, by_end_ids = _csr(ends, self.heading_count)
        self.arrays = LatticeArrays(
            free=np.ascontiguousarray(~self.raster.blocked, dtype=np.uint8),
            dx=np.array([p.dx for p in prims], dtype=np.int64),
            dy=np.array([p.dy for p in prims], dtype=np.int64),
            start_heading=starts, end_heading=ends,
            cost=primitives.costs(nominal_speed, time_to_turn_45_degs).astype(np.float64),
            swept_start=np.concatenate([[0], np.cumsum([len(s) for s in swept])]).astype(np.int64),
            swept=np.ascontiguousarray(np.vstack(swept), dtype=np.int64),
            by_start=by_start, by_start_ids=by_start_ids, by_end=by_end, by_end_ids=by_end_ids)
        # the centre path's cells of each primitive (a point robot's swept set), for the relaxed heuristic
        point_swept = [swept_cells(p, _POINT, self.resolution) for p in prims]
        self.centre_swept_start = np.concatenate([[0], np.cumsum([len(s) for s in point_swept])]).astype(np.int64)
        self.centre_swept = np.ascontiguousarray(np.vstack(point_swept), dtype=np.int64)

    @property
    def state_count(self) -> int:
        return self.nx * self.ny * self.heading_count

    def state(self, ix: int, iy: int, heading: int) -> int:
        return (iy * self.nx + ix) * self.heading_count + heading

    def decode(self, state: int) -> tuple[int, int, int]:
        """``(ix, iy, heading)`` of a state index."""
        cell, heading = divmod(int(state), self.heading_count)
        iy, ix = divmod(cell, self.nx)
        return ix, iy, heading

    def position(self, ix: int, iy: int) -> tuple[float, float]:
        return self.raster.centre(ix, iy)

    def nearest_state(self, x: float, y: float, yaw: float) -> int | None:
        """The lattice state nearest to a pose, or ``None`` outside the lattice."""
        ix, iy = self.raster.index(x, y)
        if not (0 <= ix < self.nx and 0 <= iy < self.ny):
            return None
        return self.state(ix, iy, self.primitives.heading_index(yaw))

    def goal_states(self, tolerance_x: float | None, tolerance_y: float | None,
                    tolerance_heading: float | None) -> np.ndarray:
        """Free lattice states within the goal tolerance: a box ``|Δx| ≤ tx, |Δy| ≤ ty`` when both are given,
        else the scenario's radius; heading within ``tolerance_heading`` (default: the scenario's). When none
        is within it, the nearest lattice state alone."""
        goal, tol = self.scenario.goal, self.scenario.goal_tolerance
        heading_tol = tol.heading if tolerance_heading is None else float(tolerance_heading)
        reach = max(tolerance_x or 0.0, tolerance_y or 0.0, tol.position) + self.resolution
        columns = np.arange(max(0, math.floor((goal.x - reach - self.raster.origin_x) / self.resolution)),
                            min(self.nx, math.ceil((goal.x + reach - self.raster.origin_x) / self.resolution) + 1))
        rows = np.arange(max(0, math.floor((goal.y - reach - self.raster.origin_y) / self.resolution)),
                         min(self.ny, math.ceil((goal.y + reach - self.raster.origin_y) / self.resolution) + 1))
        states = []
        heading_ok = np.abs((self.headings - goal.yaw + math.pi) % (2 * math.pi) - math.pi) <= heading_tol + 1e-9
        for iy in (int(v) for v in rows):
            for ix in (int(v) for v in columns):
                x, y = self.position(ix, iy)
                if tolerance_x is not None and tolerance_y is not None:
                    inside = abs(x - goal.x) <= tolerance_x + 1e-9 and abs(y - goal.y) <= tolerance_y + 1e-9
                else:
                    inside = math.hypot(x - goal.x, y - goal.y) <= tol.position + 1e-9
                if inside and self.arrays.free[iy, ix]:
                    states += [self.state(ix, iy, int(h)) for h in np.flatnonzero(heading_ok)]
        if not states:
            nearest = self.nearest_state(goal.x, goal.y, goal.yaw)
            states = [] if nearest is None else [nearest]
        return np.array(states, dtype=np.int64)

    def poses(self, states: list[int], primitive_ids: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """The dense ``(N, 3)`` poses and driving directions of a chain: ``states[0]`` then, for each
        primitive ``primitive_ids[k]`` applied at ``states[k]``, its intermediate poses (start pose dropped)."""
        ix, iy, h = self.decode(states[0])
        x, y = self.position(ix, iy)
        poses = [np.array([[x, y, self.headings[h]]])]
        directions = [np.ones(1)]
        for state, pid in zip(states[:-1], primitive_ids, strict=True):
            ix, iy, _ = self.decode(state)
            x, y = self.position(ix, iy)
            primitive = self.primitives.primitives[pid]
            moved = primitive.poses[1:] + np.array([x, y, 0.0])
            poses.append(moved)
            directions.append(primitive.directions[1:])
        return np.vstack(poses), np.concatenate(directions)


_POINT = Robot(name="point")
