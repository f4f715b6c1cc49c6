"""Exact collision kernels of polygon worlds: a uniform-grid edge index with winding numbers, and the numba tests
of a point or a footprint polygon against simple (possibly non-convex) obstacles.

The rules (touching counts as a collision, the closed bounds box) are those of
:class:`benchmr.environments.polygon.PolygonEnvironment`; see its module for the conventions. The index is a
uniform grid of square cells over the bounds. Each cell lists the obstacle edges that meet it, and stores the
winding number (how many obstacles contain it) of one reference point inside it. A point's winding number is that
of its cell's reference point plus the signed crossings of the segment between the two with the cell's edges, so a
point test reads one cell, and a footprint test reads only the cells under the footprint's bounding box; a box of
cells without edges is decided from one winding number. The kernels are numba functions over a few packed arrays
(see :class:`PolygonIndex`); :meth:`PolygonCollisionChecker.kernel` hands them to compiled callers.

With a margin m > 0 (see :mod:`benchmr.collision.base`) a pose is free iff the footprint (or the point) lies at
least m inside the bounds box and more than m from every obstacle (exact: the least distance between the
footprint's and the obstacles' edges, when neither contains the other).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numba import njit

from benchmr.collision.base import CollisionChecker, CollisionKernel, checked_margin
from benchmr.collision.distance import point_segment_distance, segment_segment_distance
from benchmr.environments.base import Bounds
from benchmr.geometry import as_path

# Layout of the packed float64 header of an index (offsets):
_X0, _Y0, _CELL, _NX, _NY, _BX0, _BY0, _BX1, _BY1, _FX, _FY = range(11)
_HEADER = 11
# reference point of cell (i, j): (x0 + (i + FX)·cell, y0 + (j + FY)·cell); irrational-looking fractions so
# that it hardly ever lies on an obstacle edge drawn on a round grid
_REFERENCE_FRACTION = (0.41421356237, 0.57721566490)




# ---------------------------------------------------------------------------------------------------------
# numba kernels
# ---------------------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    """Twice the signed area of triangle abc: > 0 when c lies left of the line a→b."""
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True, inline="always")
def _on_segment(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> bool:
    """Whether c, known to be collinear with a and b, lies on the closed segment ab."""
    return min(ax, bx) <= cx <= max(ax, bx) and min(ay, by) <= cy <= max(ay, by)


@njit(cache=True)
def _segments_meet(ax: float, ay: float, bx: float, by: float, cx: float, cy: float, dx: float, dy: float) -> bool:
    """Whether the closed segments ab and cd share a point (touching included)."""
    d1 = _orient(cx, cy, dx, dy, ax, ay)
    d2 = _orient(cx, cy, dx, dy, bx, by)
    d3 = _orient(ax, ay, bx, by, cx, cy)
    d4 = _orient(ax, ay, bx, by, dx, dy)
    if ((d1 > 0 and d2 < 0) or (d1 < 0 and d2 > 0)) and ((d3 > 0 and d4 < 0) or (d3 < 0 and d4 > 0)):
        return True
    if d1 == 0 and _on_segment(cx, cy, dx, dy, ax, ay):
        return True
    if d2 == 0 and _on_segment(cx, cy, dx, dy, bx, by):
        return True
    if d3 == 0 and _on_segment(ax, ay, bx, by, cx, cy):
        return True
    return d4 == 0 and _on_segment(ax, ay, bx, by, dx, dy)


@njit(cache=True)
def _inside_polygon(px: float, py: float, xs: np.ndarray, ys: np.ndarray) -> bool:
    """Crossing-number test of a point against one polygon (boundary points: either answer)."""
    inside = False
    n = xs.shape[0]
    j = n - 1
    for i in range(n):
        if (ys[i] > py) != (ys[j] > py):
            x_cross = xs[i] + (py - ys[i]) * (xs[j] - xs[i]) / (ys[j] - ys[i])
            if px < x_cross:
                inside = not inside
        j = i
    return inside


@njit(cache=True)
def _cell_of(value: float, origin: float, cell: float, count: int) -> int:
    index = math.floor((value - origin) / cell)
    return min(max(index, 0), count - 1)


@njit(cache=True)
def _winding_at(
    px: float,
    py: float,
    header: np.ndarray,
    edges: np.ndarray,
    cell_start: np.ndarray,
    cell_edges: np.ndarray,
    winding: np.ndarray,
) -> int:
    """Number of obstacles containing (px, py), for a point inside the index's box."""
    x0, y0, cell = header[_X0], header[_Y0], header[_CELL]
    nx, ny = int(header[_NX]), int(header[_NY])
    i = _cell_of(px, x0, cell, nx)
    j = _cell_of(py, y0, cell, ny)
    c = j * nx + i
    w = winding[c]
    start, stop = cell_start[c], cell_start[c + 1]
    if start == stop:
        return w
    rx = x0 + (i + header[_FX]) * cell
    ry = y0 + (j + header[_FY]) * cell
    for k in range(start, stop):
        e = cell_edges[k]
        ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        # does the edge straddle the line r→p (a vertex on it counts as on the left side)?
        if (_orient(rx, ry, px, py, ax, ay) >= 0) == (_orient(rx, ry, px, py, bx, by) >= 0):
            continue
        side_r = _orient(ax, ay, bx, by, rx, ry)
        side_p = _orient(ax, ay, bx, by, px, py)
        if side_r <= 0 < side_p:
            w += 1  # crossed from the right of the edge (outside) to its left (inside)
        elif side_p <= 0 < side_r:
            w -= 1
    return w


@njit(cache=True)
def _point_free(
    px: float,
    py: float,
    header: np.ndarray,
    edges: np.ndarray,
    cell_start: np.ndarray,
    cell_edges: np.ndarray,
    winding: np.ndarray,
    margin: float,
) -> bool:
    m = margin
    if not (header[_BX0] + m <= px <= header[_BX1] - m and header[_BY0] + m <= py <= header[_BY1] - m):
        return False
    if _winding_at(px, py, header, edges, cell_start, cell_edges, winding) > 0:
        return False
    if m == 0.0:
        return True
    x0, y0, cell = header[_X0], header[_Y0], header[_CELL]
    nx, ny = int(header[_NX]), int(header[_NY])
    for j in range(_cell_of(py - m, y0, cell, ny), _cell_of(py + m, y0, cell, ny) + 1):
        for i in range(_cell_of(px - m, x0, cell, nx), _cell_of(px + m, x0, cell, nx) + 1):
            c = j * nx + i
            for k in range(cell_start[c], cell_start[c + 1]):
                e = cell_edges[k]
                if point_segment_distance(px, py, edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]) <= m:
                    return False
    return True


@njit(cache=True)
def _footprint_free(
    xs: np.ndarray,
    ys: np.ndarray,
    header: np.ndarray,
    edges: np.ndarray,
    cell_start: np.ndarray,
    cell_edges: np.ndarray,
    winding: np.ndarray,
    margin: float,
) -> bool:
    """Whether the polygon (xs, ys) (world frame, m) lies in the bounds and meets no obstacle; with ``margin``
    (m) > 0, whether it lies at least that far inside the bounds and more than that from every obstacle."""
    n = xs.shape[0]
    m = margin
    x_min, x_max, y_min, y_max = xs[0], xs[0], ys[0], ys[0]
    for k in range(n):
        x, y = xs[k], ys[k]
        if not (header[_BX0] + m <= x <= header[_BX1] - m and header[_BY0] + m <= y <= header[_BY1] - m):
            return False
        x_min, x_max = min(x_min, x), max(x_max, x)
        y_min, y_max = min(y_min, y), max(y_max, y)
    x0, y0, cell = header[_X0], header[_Y0], header[_CELL]
    nx, ny = int(header[_NX]), int(header[_NY])
    # the footprint's box grown by the margin: an edge within the margin has a point in it
    x_min, x_max, y_min, y_max = x_min - m, x_max + m, y_min - m, y_max + m
    i0, i1 = _cell_of(x_min, x0, cell, nx), _cell_of(x_max, x0, cell, nx)
    j0, j1 = _cell_of(y_min, y0, cell, ny), _cell_of(y_max, y0, cell, ny)
    any_edges = False
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            c = j * nx + i
            if cell_start[c] != cell_start[c + 1]:
                any_edges = True
                break
        if any_edges:
            break
    if not any_edges:
        # no obstacle edge in the box of cells under the footprint: the box is inside or outside as a whole
        return winding[j0 * nx + i0] <= 0
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            c = j * nx + i
            for k in range(cell_start[c], cell_start[c + 1]):
                e = cell_edges[k]
                ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
                if max(ax, bx) < x_min or min(ax, bx) > x_max or max(ay, by) < y_min or min(ay, by) > y_max:
                    continue
                p = n - 1
                for q in range(n):
                    if m == 0.0:
                        if _segments_meet(ax, ay, bx, by, xs[p], ys[p], xs[q], ys[q]):
                            return False
                    elif segment_segment_distance(ax, ay, bx, by, xs[p], ys[p], xs[q], ys[q]) <= m:
                        return False
                    p = q
                # an obstacle lying wholly inside the footprint has its vertices inside it
                if x_min <= ax <= x_max and y_min <= ay <= y_max and _inside_polygon(ax, ay, xs, ys):
                    return False
    # no boundary contact: the footprint is inside an obstacle iff one of its vertices is
    return _winding_at(xs[0], ys[0], header, edges, cell_start, cell_edges, winding) <= 0


@njit(cache=True)
def _poses_free(
    states: np.ndarray,
    footprint: np.ndarray,
    header: np.ndarray,
    edges: np.ndarray,
    cell_start: np.ndarray,
    cell_edges: np.ndarray,
    winding: np.ndarray,
    margin: float,
) -> np.ndarray:
    """Vectorised test of (N, 3) poses; an empty ``footprint`` (0 rows) means a point robot."""
    count = states.shape[0]
    n = footprint.shape[0]
    result = np.empty(count, dtype=np.bool_)
    xs = np.empty(n)
    ys = np.empty(n)
    for s in range(count):
        x, y, yaw = states[s, 0], states[s, 1], states[s, 2]
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(yaw)):
            result[s] = False
            continue
        if n == 0:
            result[s] = _point_free(x, y, header, edges, cell_start, cell_edges, winding, margin)
            continue
        c, sn = math.cos(yaw), math.sin(yaw)
        for k in range(n):
            xs[k] = x + c * footprint[k, 0] - sn * footprint[k, 1]
            ys[k] = y + sn * footprint[k, 0] + c * footprint[k, 1]
        result[s] = _footprint_free(xs, ys, header, edges, cell_start, cell_edges, winding, margin)
    return result


@njit(cache=True)
def _pose_free(
    x: float,
    y: float,
    yaw: float,
    footprint: np.ndarray,
    header: np.ndarray,
    edges: np.ndarray,
    cell_start: np.ndarray,
    cell_edges: np.ndarray,
    winding: np.ndarray,
    margin: float,
) -> bool:
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(yaw)):
        return False
    n = footprint.shape[0]
    if n == 0:
        return _point_free(x, y, header, edges, cell_start, cell_edges, winding, margin)
    c, sn = math.cos(yaw), math.sin(yaw)
    xs = np.empty(n)
    ys = np.empty(n)
    for k in range(n):
        xs[k] = x + c * footprint[k, 0] - sn * footprint[k, 1]
        ys[k] = y + sn * footprint[k, 0] + c * footprint[k, 1]
    return _footprint_free(xs, ys, header, edges, cell_start, cell_edges, winding, margin)


@njit(cache=True, inline="always")
def _clip(p: float, q: float, t0: float, t1: float) -> tuple[float, float]:
    """One Liang-Barsky step: narrow the parameter interval [t0, t1] by the half-plane p·t <= q."""
    if p == 0.0:
        return (t0, t1) if q >= 0.0 else (1.0, 0.0)
    t = q / p
    return (max(t0, t), t1) if p < 0.0 else (t0, min(t1, t))


@njit(cache=True)
def _segment_meets_box(
    ax: float, ay: float, bx: float, by: float, x_lo: float, y_lo: float, x_hi: float, y_hi: float
) -> bool:
    """Whether the closed segment ab meets the closed box (Liang-Barsky clipping)."""
    dx, dy = bx - ax, by - ay
    t0, t1 = _clip(-dx, ax - x_lo, 0.0, 1.0)
    t0, t1 = _clip(dx, x_hi - ax, t0, t1)
    t0, t1 = _clip(-dy, ay - y_lo, t0, t1)
    t0, t1 = _clip(dy, y_hi - ay, t0, t1)
    return t0 <= t1


@njit(cache=True)
def _edge_cells(e: int, edges: np.ndarray, header: np.ndarray, out: np.ndarray) -> int:
    """Write the cells met by edge ``e`` (cells padded by a hair, to stay conservative) into ``out``."""
    x0, y0, cell = header[_X0], header[_Y0], header[_CELL]
    nx, ny = int(header[_NX]), int(header[_NY])
    pad = 1e-9 * cell
    ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
    i_lo = max(math.floor((min(ax, bx) - pad - x0) / cell), 0)
    i_hi = min(math.floor((max(ax, bx) + pad - x0) / cell), nx - 1)
    j_lo = max(math.floor((min(ay, by) - pad - y0) / cell), 0)
    j_hi = min(math.floor((max(ay, by) + pad - y0) / cell), ny - 1)
    count = 0
    for j in range(j_lo, j_hi + 1):
        for i in range(i_lo, i_hi + 1):
            lo_x, lo_y = x0 + i * cell - pad, y0 + j * cell - pad
            hi_x, hi_y = lo_x + cell + 2.0 * pad, lo_y + cell + 2.0 * pad
            if _segment_meets_box(ax, ay, bx, by, lo_x, lo_y, hi_x, hi_y):
                out[count] = j * nx + i
                count += 1
    return count


@njit(cache=True)
def _bucket_edges(edges: np.ndarray, header: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CSR lists of the edges meeting each cell: ``cell_edges[cell_start[c]:cell_start[c + 1]]``."""
    cells = int(header[_NX]) * int(header[_NY])
    cell_start = np.zeros(cells + 1, dtype=np.int64)
    buffer = np.empty(cells, dtype=np.int64)
    for e in range(edges.shape[0]):
        for k in range(_edge_cells(e, edges, header, buffer)):
            cell_start[buffer[k] + 1] += 1
    for c in range(cells):
        cell_start[c + 1] += cell_start[c]
    cell_edges = np.empty(cell_start[cells], dtype=np.int64)
    fill = cell_start[:-1].copy()
    for e in range(edges.shape[0]):
        for k in range(_edge_cells(e, edges, header, buffer)):
            c = buffer[k]
            cell_edges[fill[c]] = e
            fill[c] += 1
    return cell_start, cell_edges


@njit(cache=True)
def _reference_winding(edges: np.ndarray, header: np.ndarray) -> np.ndarray:
    """Winding number (count of containing obstacles) at every cell's reference point, by horizontal rays."""
    x0, y0, cell = header[_X0], header[_Y0], header[_CELL]
    nx, ny = int(header[_NX]), int(header[_NY])
    fx, fy = header[_FX], header[_FY]
    difference = np.zeros((ny, nx + 1), dtype=np.int64)
    for e in range(edges.shape[0]):
        ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        if ay == by:
            continue
        sign = 1 if by > ay else -1
        j_lo = max(math.floor((min(ay, by) - y0) / cell - fy), 0)
        j_hi = min(math.ceil((max(ay, by) - y0) / cell - fy), ny - 1)
        for j in range(j_lo, j_hi + 1):
            y = y0 + (j + fy) * cell
            if (ay <= y) == (by <= y):
                continue
            x_cross = ax + (y - ay) * (bx - ax) / (by - ay)
            # reference points strictly left of the crossing see it on their rightward ray
            count = math.ceil((x_cross - x0) / cell - fx)
            count = min(max(count, 0), nx)
            difference[j, 0] += sign
            difference[j, count] -= sign
    winding = np.empty(nx * ny, dtype=np.int64)
    for j in range(ny):
        running = 0
        for i in range(nx):
            running += difference[j, i]
            winding[j * nx + i] = running
    return winding


# ---------------------------------------------------------------------------------------------------------
# index, checker, environment
# ---------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PolygonIndex:
    """The packed collision index of a set of obstacles over a bounds box.

    Attributes:
        header: float64 ``[x0, y0, cell, nx, ny, bx0, by0, bx1, by1, fx, fy]``: grid origin (m), cell size (m),
            cell counts, the bounds box (m) and the reference point's fractional position in a cell.
        edges: ``(E, 4)`` obstacle edges ``[ax, ay, bx, by]`` (m), each obstacle's interior on their left.
        cell_start, cell_edges: CSR lists of the edges meeting each cell (index ``j·nx + i``).
        winding: number of obstacles containing each cell's reference point.
    """

    header: np.ndarray
    edges: np.ndarray
    cell_start: np.ndarray
    cell_edges: np.ndarray
    winding: np.ndarray

    @classmethod
    def build(cls, obstacles: Sequence[np.ndarray], bounds: Bounds, cell_size: float) -> PolygonIndex:
        """Index counter-clockwise ``obstacles`` over ``bounds`` with square cells of ``cell_size`` m."""
        if not (cell_size > 0 and math.isfinite(cell_size)):
            raise ValueError(f"index_cell_size: expected a positive number of metres, got {cell_size!r}")
        nx = max(1, math.ceil(bounds.width / cell_size))
        ny = max(1, math.ceil(bounds.height / cell_size))
        header = np.array(
            [
                bounds.x_min,
                bounds.y_min,
                cell_size,
                nx,
                ny,
                bounds.x_min,
                bounds.y_min,
                bounds.x_max,
                bounds.y_max,
                *_REFERENCE_FRACTION,
            ],
            dtype=float,
        )
        if obstacles:
            edges = np.vstack([np.hstack([p, np.roll(p, -1, axis=0)]) for p in obstacles])
        else:
            edges = np.zeros((0, 4))
        edges = np.ascontiguousarray(edges, dtype=float)
        cell_start, cell_edges = _bucket_edges(edges, header)
        winding = _reference_winding(edges, header)
        return cls(header, edges, cell_start, cell_edges, winding)

    @property
    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        return self.header, self.edges, self.cell_start, self.cell_edges, self.winding

    def occupied_edges_per_cell(self) -> float:
        """Mean count of edges over the cells that hold any (a measure of how well the grid fits)."""
        counts = np.diff(self.cell_start)
        return float(counts[counts > 0].mean()) if np.any(counts > 0) else 0.0


class PolygonCollisionChecker(CollisionChecker):
    """Exact collision test of one robot (a point or a footprint polygon) in a polygon world."""

    def __init__(self, index: PolygonIndex, footprint: np.ndarray | None) -> None:
        super().__init__()
        self._arrays = index.arrays
        shape = np.zeros((0, 2)) if footprint is None else np.asarray(footprint, dtype=float)
        self._footprint = np.ascontiguousarray(shape)

    def _is_free(self, x: float, y: float, yaw: float) -> bool:
        return _pose_free(float(x), float(y), float(yaw), self._footprint, *self._arrays, 0.0)

    def are_free(self, states: np.ndarray, margin: float = 0.0) -> np.ndarray:
        poses = as_path(states)
        if len(poses) == 0:
            return np.zeros(0, dtype=bool)
        return _poses_free(poses, self._footprint, *self._arrays, checked_margin(margin))

    def kernel(self, margin: float = 0.0) -> CollisionKernel:
        return CollisionKernel(_pose_free, _poses_free, (self._footprint, *self._arrays, checked_margin(margin)))
