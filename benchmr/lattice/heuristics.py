"""Heuristics of lattice searches, per raster cell, in the lattice's cost unit (ms of SBPL's cost).

* :func:`euclidean`: the straight-line distance to the nearest goal cell over the nominal speed. Admissible and
  consistent: a primitive costs at least its polyline's length over the speed, which is at least its chord.
* :func:`relaxed_dijkstra`: the exact cost-to-go in the lattice with headings dropped (every primitive usable
  from every heading) and only the centre path's cells checked: a relaxation of the lattice (its edges are a
  superset, at no higher cost, when the robot's origin lies in its footprint), hence admissible and consistent,
  and informed by the obstacles. ``max`` with the Euclidean one.
* :func:`octile_dijkstra`: the 8-connected grid distance over free cells at the nominal speed, which overrates
  curved and off-axis motions: informative but inadmissible (MHA*'s second heuristic).
"""

from __future__ import annotations

import numpy as np
import shapely

from benchmr.lattice.lattice import Lattice
from benchmr.search.lattice import cell_dijkstra

HEURISTICS = ("euclidean", "dijkstra")


def goal_cells(lattice: Lattice, states: np.ndarray) -> np.ndarray:
    """The flat cell indices (``iy·nx + ix``) of ``states``."""
    return np.unique(np.asarray(states, dtype=np.int64) // lattice.heading_count)


def _per_metre(lattice: Lattice) -> float:
    return 1000.0 / lattice.nominal_speed


def euclidean(lattice: Lattice, cells: np.ndarray) -> np.ndarray:
    """Distance (m) to the nearest of ``cells`` over the nominal speed, in ms; ``(ny, nx)``."""
    ys, xs = np.divmod(np.asarray(cells, dtype=np.int64), lattice.nx)
    columns = np.arange(lattice.nx, dtype=float)
    rows = np.arange(lattice.ny, dtype=float)
    best = np.full((lattice.ny, lattice.nx), np.inf)
    for x, y in zip(xs, ys, strict=True):
        np.minimum(best, np.hypot(columns[None, :] - x, rows[:, None] - y), out=best)
    return np.ascontiguousarray(best * lattice.resolution * _per_metre(lattice))


def origin_in_footprint(lattice: Lattice) -> bool:
    footprint = lattice.scenario.robot.footprint
    return footprint is None or bool(shapely.Polygon(footprint).covers(shapely.Point(0.0, 0.0)))


def relaxed_dijkstra(lattice: Lattice, cells: np.ndarray, reverse: bool = False, origin: int = -1,
                     factor: float = np.inf) -> np.ndarray:
    """The heading-free relaxation's cost-to-go (ms) to ``cells``, at least the Euclidean heuristic;
    ``(ny, nx)``. ``reverse``: the cost from ``cells`` instead (for a backward search's heuristic). With an
    ``origin`` cell (the search's start), cells beyond ``factor`` × its cost are capped there (still admissible
    and consistent; the Dijkstra then covers only the part of the map the search can use)."""
    straight = euclidean(lattice, cells)
    if not origin_in_footprint(lattice):
        return straight
    a = lattice.arrays
    dx, dy, swept = a.dx, a.dy, lattice.centre_swept
    if reverse:  # the reversed move from a primitive's end, its cells relative to that end
        moves = np.repeat(np.stack([a.dx, a.dy], axis=1), np.diff(lattice.centre_swept_start), axis=0)
        dx, dy, swept = -a.dx, -a.dy, np.ascontiguousarray(swept - moves)
    relaxed = cell_dijkstra(a.free, np.asarray(cells, dtype=np.int64), np.ascontiguousarray(dx),
                            np.ascontiguousarray(dy), a.cost, lattice.centre_swept_start, swept, origin, factor)
    return np.ascontiguousarray(np.maximum(relaxed, straight))


_MOVES = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=np.int64)


def octile_dijkstra(lattice: Lattice, cells: np.ndarray) -> np.ndarray:
    """8-connected grid distance (no corner cutting) to ``cells`` over the nominal speed, in ms."""
    swept_start = [0]
    swept: list[list[int]] = []
    for mx, my in _MOVES:
        swept += [[0, 0], [int(mx), int(my)]] + ([[int(mx), 0], [0, int(my)]] if mx and my else [])
        swept_start.append(len(swept))
    cost = np.hypot(_MOVES[:, 0], _MOVES[:, 1]) * lattice.resolution * _per_metre(lattice)
    distance = cell_dijkstra(lattice.arrays.free, np.asarray(cells, dtype=np.int64), _MOVES[:, 0].copy(),
                             _MOVES[:, 1].copy(), cost, np.array(swept_start, dtype=np.int64),
                             np.array(swept, dtype=np.int64))
    return np.ascontiguousarray(distance)


#: how far beyond the start's cost the Dijkstra heuristic is computed exactly (see :func:`relaxed_dijkstra`)
CAP_FACTOR = 2.0


def heuristic(lattice: Lattice, cells: np.ndarray, name: str, reverse: bool = False,
              origin: int = -1) -> np.ndarray:
    """The admissible heuristic called ``name`` (one of :data:`HEURISTICS`) to ``cells`` (``reverse``: from);
    ``origin``: the search's start cell, beyond :data:`CAP_FACTOR` × whose cost the Dijkstra one is capped."""
    if name == "euclidean":
        return euclidean(lattice, cells)
    if name == "dijkstra":
        return relaxed_dijkstra(lattice, cells, reverse, origin, CAP_FACTOR)
    raise ValueError(f"lattice heuristic must be one of {', '.join(HEURISTICS)}, got {name!r}")


__all__ = ["HEURISTICS", "euclidean", "goal_cells", "heuristic", "octile_dijkstra", "relaxed_dijkstra"]
