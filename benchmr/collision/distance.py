"""Numba distances between points, segments and axis-aligned boxes (any consistent unit), for the collision
kernels' margins (see :mod:`benchmr.collision.base`)."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def point_segment_distance(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    """Distance from the point p to the closed segment ab."""
    dx = bx - ax
    dy = by - ay
    length2 = dx * dx + dy * dy
    t = 0.0
    if length2 > 0.0:
        t = min(max(((px - ax) * dx + (py - ay) * dy) / length2, 0.0), 1.0)
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


@njit(cache=True)
def _cross(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True)
def segment_segment_distance(ax: float, ay: float, bx: float, by: float,
                             cx: float, cy: float, dx: float, dy: float) -> float:
    """Distance between the closed segments ab and cd (0 when they cross or touch)."""
    d1 = _cross(cx, cy, dx, dy, ax, ay)
    d2 = _cross(cx, cy, dx, dy, bx, by)
    d3 = _cross(ax, ay, bx, by, cx, cy)
    d4 = _cross(ax, ay, bx, by, dx, dy)
    if ((d1 > 0.0 and d2 < 0.0) or (d1 < 0.0 and d2 > 0.0)) and ((d3 > 0.0 and d4 < 0.0) or (d3 < 0.0 and d4 > 0.0)):
        return 0.0
    # disjoint (or touching) segments: the nearest pair has an endpoint of one of them
    return min(min(point_segment_distance(ax, ay, cx, cy, dx, dy), point_segment_distance(bx, by, cx, cy, dx, dy)),
               min(point_segment_distance(cx, cy, ax, ay, bx, by), point_segment_distance(dx, dy, ax, ay, bx, by)))


@njit(cache=True)
def point_box_distance(px: float, py: float, x0: float, y0: float, x1: float, y1: float) -> float:
    """Distance from the point p to the closed box [x0, x1] × [y0, y1] (0 inside)."""
    ex = max(x0 - px, 0.0, px - x1)
    ey = max(y0 - py, 0.0, py - y1)
    return math.hypot(ex, ey)


@njit(cache=True)
def segment_box_distance(ax: float, ay: float, bx: float, by: float,
                         x0: float, y0: float, x1: float, y1: float) -> float:
    """Distance from the closed segment ab to the closed box [x0, x1] × [y0, y1] (0 when they meet).

    Two disjoint convex sets are nearest at a vertex of one of them: an endpoint of the segment or a corner of the
    box; a segment meeting the box meets one of its edges or has an endpoint inside."""
    if point_box_distance(ax, ay, x0, y0, x1, y1) == 0.0 or point_box_distance(bx, by, x0, y0, x1, y1) == 0.0:
        return 0.0
    distance = min(segment_segment_distance(ax, ay, bx, by, x0, y0, x1, y0),
                   segment_segment_distance(ax, ay, bx, by, x1, y0, x1, y1))
    distance = min(distance, segment_segment_distance(ax, ay, bx, by, x1, y1, x0, y1))
    return min(distance, segment_segment_distance(ax, ay, bx, by, x0, y1, x0, y0))
