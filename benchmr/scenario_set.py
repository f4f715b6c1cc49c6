"""Scenarios as data: stable ids, difficulty measures, a fixed choose / held-out split, and generated pairs.

**Planning grid.** Every measure is computed on one grid per environment: a grid environment's own cells; any
other environment (polygon worlds) rasterised over its bounds at its resolution (at most
:data:`MAX_RASTER_CELLS` cells on the long side). A cell's **clearance** is the distance (m) from its centre to
the nearest obstacle's edge: the distance field (centre to the nearest occupied cell's centre) minus half a
cell, of the grid's own cells, or of the raster whose cells are occupied where their centre lies in an obstacle.
The robot's centre may use a cell whose clearance is at least the footprint's inscribed radius (0 for a point),
less half a cell (a disc that fits).

**Difficulty of a start/goal pair** (:class:`Difficulty`), from the grid A* route (8-connected, no corner cutting)
between the start's and the goal's cells, pulled taut (a vertex is dropped while the straight segment that
skips it stays on usable cells):

* ``ratio``: the taut route's length over the straight-line distance between the two cells' centres (1: a
  straight shot; larger: detours);
* ``clearance``: the narrowest clearance (m) of any cell along the A* route (start and goal included): the
  tightest passage the robot has to go through;
* ``turns``: the number of the taut route's interior vertices where it turns by more than
  :data:`TURN_ANGLE` (rad);
* ``route_length`` (m) and ``straight_line`` (m) themselves. Without a route the measures are ``None``.

**Scenario id**: the first 16 hex digits of SHA-256 over the map's content (the occupancy cells and cell size of
a grid, the obstacle vertices of a polygon world, else the environment's summary), the start and goal (rounded
to 1e-6) and the robot (footprint vertices, turning radius): the same map, poses and robot give the same id in
any run and on any machine; a changed cell changes it. The **split** is fixed by the id: a pair is ``held_out``
when the id's value modulo 100 is below :data:`HELD_OUT_PERCENT`, else ``choose``.
"""

from __future__ import annotations

import hashlib
import heapq
import json
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numba import njit

from benchmr.collision.base import motion_check_margin
from benchmr.geometry import Pose

if TYPE_CHECKING:
    from benchmr.environments.base import Environment
    from benchmr.robots import Robot
    from benchmr.scenario import Scenario

#: share (%) of the ids that are held out: used only to confirm a choice
HELD_OUT_PERCENT = 30
#: a taut route's direction change (rad) above which a vertex counts as a turn (10 degrees)
TURN_ANGLE = math.radians(10.0)
#: the largest side (cells) of the raster of a non-grid environment
MAX_RASTER_CELLS = 256
SPLITS = ("choose", "held_out")


@dataclass(frozen=True)
class Difficulty:
    """How hard a start/goal pair is (see the module's docstring); ``None`` where no grid route exists."""

    ratio: float | None
    clearance: float | None  # m
    turns: int | None
    route_length: float | None  # m
    straight_line: float  # m

    def as_record(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class PlanningGrid:
    """Usable cells for a robot's centre and their clearances; cell (row j, column i) has its centre at
    ``(x0 + (i + 0.5)·cell, y0 + (j + 0.5)·cell)`` m."""

    usable: np.ndarray  # (H, W) bool
    clearance: np.ndarray  # (H, W) m
    cell: float  # m
    x0: float
    y0: float

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """(row, column) of the cell holding point (x, y) m, clamped into the grid."""
        rows, columns = self.usable.shape
        i = min(max(int((x - self.x0) // self.cell), 0), columns - 1)
        j = min(max(int((y - self.y0) // self.cell), 0), rows - 1)
        return j, i

    def centre(self, row: int, column: int) -> tuple[float, float]:
        return self.x0 + (column + 0.5) * self.cell, self.y0 + (row + 0.5) * self.cell


def inscribed_radius(robot: Robot) -> float:
    """The largest disc (m) about the body origin inside the footprint (0 for a point or an origin outside it)."""
    if robot.footprint is None:
        return 0.0
    vertices = robot.footprint
    best = math.inf
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        edge = b - a
        length = float(np.hypot(*edge))
        if length == 0:
            continue
        # counter-clockwise polygon: the origin is inside when it lies left of every edge
        signed = float(edge[0] * (0 - a[1]) - edge[1] * (0 - a[0])) / length
        if signed < 0:
            return 0.0
        best = min(best, signed)
    return 0.0 if best == math.inf else best


def planning_grid(environment: Environment, robot: Robot) -> PlanningGrid:
    """The grid the difficulty measures and the generated pairs use (see the module's docstring)."""
    from benchmr.environments.grid import GridEnvironment

    if isinstance(environment, GridEnvironment):
        cell = environment.cell_size
        clearance = np.maximum(environment.distance_field - 0.5 * cell, 0.0)
        clearance[environment.occupied] = 0.0
        x0 = y0 = 0.0
    else:
        box = environment.bounds
        cell = max(environment.resolution, max(box.width, box.height) / MAX_RASTER_CELLS)
        columns, rows = max(1, int(box.width // cell)), max(1, int(box.height // cell))
        x0, y0 = box.x_min, box.y_min
        xs = x0 + (np.arange(columns) + 0.5) * cell
        ys = y0 + (np.arange(rows) + 0.5) * cell
        grid_x, grid_y = np.meshgrid(xs, ys)
        from benchmr.environments.distance import distance_field

        union = getattr(environment, "obstacle_union", None)
        if union is not None:  # polygon worlds: one vectorised point-in-polygon test
            import shapely

            occupied = shapely.contains_xy(union, grid_x.ravel(), grid_y.ravel())
        else:
            from benchmr.robots import point_robot

            centres = np.column_stack([grid_x.ravel(), grid_y.ravel(), np.zeros(grid_x.size)])
            occupied = ~np.asarray(environment.collision_checker(point_robot()).are_free(centres), dtype=bool)
        occupied = np.asarray(occupied, dtype=bool).reshape(rows, columns)
        clearance = np.maximum(distance_field(occupied) * cell - 0.5 * cell, 0.0)
        clearance[occupied] = 0.0
        clearance = np.where(np.isfinite(clearance), clearance, 1e9)
    radius = inscribed_radius(robot)
    usable = (clearance > 0) & (clearance >= radius - 0.5 * cell)
    return PlanningGrid(np.ascontiguousarray(usable), np.ascontiguousarray(clearance, dtype=float), cell, x0, y0)


@njit(cache=True)
def _astar(usable: np.ndarray, start: int, goal: int) -> np.ndarray:  # pragma: no cover - compiled
    """Cell indices (row * W + column) of an octile-shortest 8-connected route, no corner cutting; empty if none."""
    rows, columns = usable.shape
    size = rows * columns
    cost = np.full(size, np.inf)
    parent = np.full(size, -1, dtype=np.int64)
    closed = np.zeros(size, dtype=np.bool_)
    gj, gi = goal // columns, goal % columns
    cost[start] = 0.0
    heap = [(0.0, start)]
    root2 = math.sqrt(2.0)
    while len(heap) > 0:
        _, node = heapq.heappop(heap)
        if closed[node]:
            continue
        closed[node] = True
        if node == goal:
            break
        j, i = node // columns, node % columns
        for dj in range(-1, 2):
            for di in range(-1, 2):
                if dj == 0 and di == 0:
                    continue
                nj, ni = j + dj, i + di
                if nj < 0 or ni < 0 or nj >= rows or ni >= columns or not usable[nj, ni]:
                    continue
                if dj != 0 and di != 0 and not (usable[j, ni] and usable[nj, i]):
                    continue
                other = nj * columns + ni
                step = root2 if (dj != 0 and di != 0) else 1.0
                new = cost[node] + step
                if new < cost[other]:
                    cost[other] = new
                    parent[other] = node
                    dx, dy = abs(ni - gi), abs(nj - gj)
                    heuristic = max(dx, dy) + (root2 - 1.0) * min(dx, dy)
                    heapq.heappush(heap, (new + heuristic, other))
    if not closed[goal]:
        return np.empty(0, dtype=np.int64)
    route = [goal]
    while route[-1] != start:
        route.append(parent[route[-1]])
    out = np.empty(len(route), dtype=np.int64)
    for k in range(len(route)):
        out[k] = route[len(route) - 1 - k]
    return out


@njit(cache=True)
def _visible(usable: np.ndarray, j0: int, i0: int, j1: int, i1: int) -> bool:  # pragma: no cover - compiled
    """Whether the segment between two cell centres stays on usable cells (sampled every 0.25 cell)."""
    steps = int(4.0 * max(abs(j1 - j0), abs(i1 - i0))) + 1
    for k in range(steps + 1):
        t = k / steps
        y = j0 + 0.5 + t * (j1 - j0)
        x = i0 + 0.5 + t * (i1 - i0)
        if not usable[int(y), int(x)]:
            return False
    return True


def grid_route(grid: PlanningGrid, start: tuple[float, float], goal: tuple[float, float]) -> np.ndarray | None:
    """The A* route's cells as ``(N, 2)`` (row, column), or ``None`` without one (start or goal unusable too)."""
    (sj, si), (gj, gi) = grid.cell_of(*start), grid.cell_of(*goal)
    if not (grid.usable[sj, si] and grid.usable[gj, gi]):
        return None
    columns = grid.usable.shape[1]
    route = _astar(grid.usable, sj * columns + si, gj * columns + gi)
    if len(route) == 0:
        return None
    return np.column_stack([route // columns, route % columns])


def taut(grid: PlanningGrid, route: np.ndarray) -> np.ndarray:
    """The route's cells pulled taut: each kept cell is followed by the farthest later one in straight sight."""
    kept = [0]
    while kept[-1] < len(route) - 1:
        here = kept[-1]
        nxt = here + 1
        for later in range(len(route) - 1, here + 1, -1):
            if _visible(grid.usable, int(route[here, 0]), int(route[here, 1]), int(route[later, 0]),
                        int(route[later, 1])):
                nxt = later
                break
        kept.append(nxt)
    return route[kept]


def difficulty_on(grid: PlanningGrid, start: Sequence[float], goal: Sequence[float]) -> tuple[Difficulty, np.ndarray]:
    """The :class:`Difficulty` of a pair on ``grid`` and the taut route's points (m, ``(K, 2)``; empty without)."""
    a, b = grid.cell_of(start[0], start[1]), grid.cell_of(goal[0], goal[1])
    straight = math.dist(grid.centre(*a), grid.centre(*b))
    route = grid_route(grid, (start[0], start[1]), (goal[0], goal[1]))
    if route is None:
        return Difficulty(None, None, None, None, straight), np.empty((0, 2))
    corners = taut(grid, route)
    points = np.array([grid.centre(int(j), int(i)) for j, i in corners])
    segments = np.diff(points, axis=0)
    length = float(np.hypot(segments[:, 0], segments[:, 1]).sum())
    headings = np.arctan2(segments[:, 1], segments[:, 0])
    changes = np.abs((np.diff(headings) + math.pi) % (2 * math.pi) - math.pi)
    clearance = float(grid.clearance[route[:, 0], route[:, 1]].min())
    ratio = length / straight if straight > 0 else 1.0
    return Difficulty(ratio, clearance, int((changes > TURN_ANGLE).sum()), length, straight), points


def map_digest(environment: Environment) -> str:
    """SHA-256 (hex) of the map's content: grid cells and cell size, polygon vertices, else its summary."""
    digest = hashlib.sha256()
    image = environment.occupancy_image()
    obstacles = getattr(environment, "obstacles", None)
    if image is not None:
        cells, box = image
        digest.update(f"grid {cells.shape} {getattr(environment, 'resolution', 0.0)!r}".encode())
        digest.update(np.packbits(np.ascontiguousarray(cells, dtype=bool)).tobytes())
        digest.update(json.dumps([box.x_min, box.y_min, box.x_max, box.y_max]).encode())
    elif obstacles is not None:
        digest.update(b"polygons")
        for polygon in obstacles:
            digest.update(np.round(np.asarray(polygon, dtype=float), 6).tobytes())
    else:
        digest.update(json.dumps(environment.describe(), sort_keys=True, default=str).encode())
    return digest.hexdigest()


def scenario_id(map_hash: str, robot: Robot, start: Sequence[float], goal: Sequence[float]) -> str:
    """The stable id (16 hex digits) of a start/goal pair on a map for a robot (see the module's docstring)."""
    footprint = None if robot.footprint is None else np.round(robot.footprint, 6).tolist()
    key = {"map": map_hash, "start": [round(float(v), 6) for v in start], "goal": [round(float(v), 6) for v in goal],
           "robot": {"footprint": footprint, "turning_radius": round(float(robot.turning_radius), 6)}}
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]


def split_of(identifier: str) -> str:
    """``held_out`` or ``choose``, fixed by the id."""
    return "held_out" if int(identifier, 16) % 100 < HELD_OUT_PERCENT else "choose"


#: planning grids by (map digest, inscribed radius), the last few: a sweep's worker rebuilds the environment of
#: each job, often of the same map
_grids: dict[tuple[str, float], PlanningGrid] = {}
_GRIDS_KEPT = 4
#: the last scenario's block (the runs of one job share their scenario)
_last_block: tuple[Any, dict[str, Any]] | None = None


def cached_grid(environment: Environment, robot: Robot) -> tuple[str, PlanningGrid]:
    """The map's digest and its :func:`planning_grid` for the robot, reused for the same map and robot size."""
    digest = map_digest(environment)
    key = (digest, round(inscribed_radius(robot), 9))
    if key not in _grids:
        if len(_grids) >= _GRIDS_KEPT:
            _grids.pop(next(iter(_grids)))
        _grids[key] = planning_grid(environment, robot)
    return digest, _grids[key]


def scenario_block(scenario: Scenario) -> dict[str, Any]:
    """The record's ``scenario.id``, ``scenario.split`` and ``scenario.difficulty`` of a composed scenario."""
    global _last_block
    if _last_block is not None and _last_block[0] is scenario:
        return _last_block[1]
    digest, grid = cached_grid(scenario.environment, scenario.robot)
    identifier = scenario_id(digest, scenario.robot, scenario.start, scenario.goal)
    difficulty, _ = difficulty_on(grid, scenario.start, scenario.goal)
    block = {"id": identifier, "split": split_of(identifier), "difficulty": difficulty.as_record()}
    _last_block = (scenario, block)
    return block


@dataclass(frozen=True)
class GeneratedPair:
    """A generated start/goal pair with its id, split and difficulty; poses in the environment's frame."""

    start: Pose
    goal: Pose
    id: str
    split: str
    difficulty: Difficulty


def _heading(points: np.ndarray, at_end: bool) -> float:
    a, b = (points[-2], points[-1]) if at_end else (points[0], points[1])
    return float(math.atan2(b[1] - a[1], b[0] - a[0]))


def generate_pairs(environment: Environment, robot: Robot, count: int, held_out: int, seed: int = 0,
                   attempts: int = 4000) -> list[GeneratedPair]:
    """``count`` pairs for choosing and ``held_out`` more for confirming, valid for the robot's footprint with the
    planners' collision margin and spread in difficulty (evenly spaced ranks of the ratio among the candidates).

    Poses lie on usable cells of the largest connected region; each heading follows the route (the start's
    along its first taut segment, the goal's along its last), else the first of 8 headings that is free. Pairs
    closer than a quarter of the map's diagonal (and than two footprint radii) are left out.
    """
    digest, grid = cached_grid(environment, robot)
    checker = environment.collision_checker(robot)
    margin = motion_check_margin(environment.motion_check_step, environment.dense_check_step)
    rng = np.random.default_rng(seed)
    cells = np.argwhere(grid.usable)
    if len(cells) < 2:
        return []
    box = environment.bounds
    minimum = max(0.25 * math.hypot(box.width, box.height), 2.0 * robot.circumscribed_radius)
    wanted = {"choose": count, "held_out": held_out}
    candidates: dict[str, list[GeneratedPair]] = {"choose": [], "held_out": []}
    target = {split: 4 * n for split, n in wanted.items()}
    for _ in range(attempts):
        if all(len(candidates[s]) >= target[s] for s in SPLITS):
            break
        first, second = cells[rng.integers(len(cells), size=2)]
        start_xy, goal_xy = grid.centre(*map(int, first)), grid.centre(*map(int, second))
        if math.dist(start_xy, goal_xy) < minimum:
            continue
        difficulty, points = difficulty_on(grid, start_xy, goal_xy)
        if difficulty.ratio is None or len(points) < 2:
            continue
        start = _free_pose(checker, start_xy, _heading(points, False), margin)
        goal = _free_pose(checker, goal_xy, _heading(points, True), margin)
        if start is None or goal is None:
            continue
        identifier = scenario_id(digest, robot, start, goal)
        split = split_of(identifier)
        if len(candidates[split]) < target[split]:
            candidates[split].append(GeneratedPair(start, goal, identifier, split, difficulty))
    chosen: list[GeneratedPair] = []
    for split in SPLITS:
        pool = sorted(candidates[split], key=lambda p: (p.difficulty.ratio or 0.0, p.id))
        n = min(wanted[split], len(pool))
        if n:
            chosen += [pool[round(k * (len(pool) - 1) / max(n - 1, 1))] for k in range(n)]
    return chosen


def _free_pose(checker: Any, xy: tuple[float, float], heading: float, margin: float) -> Pose | None:
    for turn in (0.0, *(k * math.pi / 4 for k in (1, -1, 2, -2, 3, -3, 4))):
        yaw = float((heading + turn + math.pi) % (2 * math.pi) - math.pi)
        if bool(checker.are_free(np.array([[xy[0], xy[1], yaw]]), margin)[0]):
            return Pose(round(xy[0], 6), round(xy[1], 6), round(yaw, 6))
    return None
