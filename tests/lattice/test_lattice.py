"""The lattice: swept cells, the raster, states and poses; heuristics are admissible (against Dijkstra)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmr.environments.grid import GridEnvironment
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.lattice import heuristics
from benchmr.lattice.lattice import Lattice, swept_cells
from benchmr.lattice.primitives import load_primitives
from benchmr.robots import Robot, point_robot
from benchmr.scenario import GoalTolerance, Pose, Scenario
from benchmr.search.lattice import dijkstra_lattice
from benchmr.search.raster import anchored_raster
from lattice.scenarios import small_scenario

UNICYCLE = load_primitives("unicycle_0.25.mprim")


def test_a_point_sweeps_the_cells_of_its_straight_line() -> None:
    long_straight = UNICYCLE.primitives[1]  # 8 cells along +x
    cells = swept_cells(long_straight, point_robot(), 0.25)
    assert sorted(map(tuple, cells)) == [(i, 0) for i in range(9)]


def test_a_footprint_sweeps_every_cell_it_covers() -> None:
    box = Robot("box", footprint=np.array([[-0.3, -0.2], [0.3, -0.2], [0.3, 0.2], [-0.3, 0.2]]))
    cells = {tuple(c) for c in swept_cells(UNICYCLE.primitives[1], box, 0.25)}
    # the box covers x in [-0.3, 2.3], y in [-0.2, 0.2]: columns -1..9, rows -1..1 (cells are ±0.125 m)
    assert {(i, j) for i in range(-1, 10) for j in (-1, 0, 1)} <= cells
    assert all(-2 <= i <= 10 and -1 <= j <= 1 for i, j in cells)


def test_a_raster_aligned_with_a_grid_is_its_occupancy() -> None:
    occupied = np.random.default_rng(1).random((9, 7)) < 0.3
    grid = GridEnvironment(occupied, cell_size=0.5)
    raster = anchored_raster(grid, 0.25, 0.25, 0.5)
    assert np.array_equal(raster.blocked, occupied)


def test_a_finer_raster_is_conservative_and_counts_the_map_edge() -> None:
    occupied = np.zeros((4, 4), dtype=bool)
    occupied[2, 1] = True  # the cell [1, 2] x [2, 3]
    raster = anchored_raster(GridEnvironment(occupied), 0.5, 0.5, 0.25)
    xs = raster.origin_x + 0.25 * np.arange(raster.shape[1])
    ys = raster.origin_y + 0.25 * np.arange(raster.shape[0])
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            meets = (1 - 0.125 < x < 2 + 0.125) and (2 - 0.125 < y < 3 + 0.125)
            outside = x - 0.125 < 0 or y - 0.125 < 0 or x + 0.125 > 4 or y + 0.125 > 4
            assert raster.blocked[j, i] == (meets or outside), (x, y)


def test_polygon_worlds_are_rasterised() -> None:
    world = PolygonEnvironment([[[2, 2], [4, 2], [4, 4], [2, 4]]], bounds=[0, 0, 6, 6])
    raster = anchored_raster(world, 0.5, 0.5, 0.5)
    assert raster.blocked[raster.index(3.0, 3.0)[::-1]]
    assert not raster.blocked[raster.index(1.0, 1.0)[::-1]]
    assert raster.blocked[raster.index(2.0, 3.0)[::-1]]  # the cell [1.75, 2.25] meets the square


def test_states_poses_and_goal_states() -> None:
    scenario = small_scenario(0)
    lattice = Lattice(UNICYCLE, scenario)
    start = lattice.nearest_state(1.5, 1.5, 0.0)
    assert start is not None
    ix, iy, h = lattice.decode(start)
    assert lattice.position(ix, iy) == pytest.approx((1.5, 1.5)) and h == 0
    goals = lattice.goal_states(None, None, None)
    assert len(goals) == 1
    gx, gy, gh = lattice.decode(goals[0])
    assert lattice.position(gx, gy) == pytest.approx((10.5, 10.5)) and gh == 4
    poses, directions = lattice.poses([start, lattice.state(ix + 8, iy, 0)], [1])
    assert poses[0] == pytest.approx([1.5, 1.5, 0.0]) and poses[-1] == pytest.approx([3.5, 1.5, 0.0])
    assert len(poses) == 10 and np.all(directions == 1.0)
    box = lattice.goal_states(0.3, 0.3, math.pi)
    assert len(box) == 9 * 16


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("name", ["euclidean", "dijkstra"])
def test_heuristics_never_exceed_the_optimal_cost_to_go(seed: int, name: str) -> None:
    """h(cell) ≤ the optimal lattice cost from any state of the cell to the goal, by Dijkstra from samples."""
    scenario = small_scenario(seed, size=8)
    lattice = Lattice(UNICYCLE, scenario)
    goals = lattice.goal_states(None, None, None)
    h = heuristics.heuristic(lattice, heuristics.goal_cells(lattice, goals), name).ravel()
    a = lattice.arrays
    rng = np.random.default_rng(seed)
    free_cells = np.flatnonzero(a.free.ravel())
    checked = 0
    for cell in rng.choice(free_cells, size=12, replace=False):
        for heading in (0, 5, 12):
            state = int(cell) * lattice.heading_count + heading
            g = dijkstra_lattice(a.free, state, a.dx, a.dy, a.end_heading, a.cost, a.swept_start, a.swept,
                                 a.by_start, a.by_start_ids)
            best = g[goals].min()
            assert h[cell] <= best + 1e-9
            checked += math.isfinite(best)
    assert checked > 0


def test_the_dijkstra_heuristic_sees_walls() -> None:
    occupied = np.zeros((8, 8), dtype=bool)
    occupied[:6, 4] = True  # a wall with a gap at the top
    grid = GridEnvironment(occupied)
    scenario = Scenario(grid, point_robot(), Pose(1.5, 1.5, 0.0), Pose(6.5, 1.5, 0.0), GoalTolerance())
    lattice = Lattice(UNICYCLE, scenario)
    cells = heuristics.goal_cells(lattice, lattice.goal_states(None, None, None))
    start_cell = lattice.nearest_state(1.5, 1.5, 0.0) // lattice.heading_count
    assert heuristics.relaxed_dijkstra(lattice, cells).ravel()[start_cell] > \
        1.5 * heuristics.euclidean(lattice, cells).ravel()[start_cell]
