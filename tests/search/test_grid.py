"""The exact 8-connected grid A*: analytic cases, path invariants and a brute-force Dijkstra cross-check."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from benchmr.search.grid import grid_astar

SQRT2 = math.sqrt(2.0)


def _dijkstra_length(
    occupied: np.ndarray, start: tuple[int, int], goal: tuple[int, int], corner_cutting: bool
) -> float:
    """Shortest length by scipy's Dijkstra over the explicit 8-connected graph (the brute-force reference)."""
    height, width = occupied.shape
    sources, targets, weights = [], [], []
    for r in range(height):
        for c in range(width):
            if occupied[r, c]:
                continue
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    nr, nc = r + dr, c + dc
                    if (dr, dc) == (0, 0) or not (0 <= nr < height and 0 <= nc < width) or occupied[nr, nc]:
                        continue
                    diagonal = dr != 0 and dc != 0
                    if diagonal and not corner_cutting and (occupied[r, nc] or occupied[nr, c]):
                        continue
                    sources.append(r * width + c)
                    targets.append(nr * width + nc)
                    weights.append(SQRT2 if diagonal else 1.0)
    graph = coo_matrix((weights, (sources, targets)), shape=(height * width,) * 2).tocsr()
    return float(dijkstra(graph, indices=start[0] * width + start[1])[goal[0] * width + goal[1]])


def _check_path(occupied: np.ndarray, cells: np.ndarray, length: float, corner_cutting: bool) -> None:
    """Every step is one of the 8 moves between free cells (no corner cut) and the steps add up to ``length``."""
    total = 0.0
    assert not occupied[cells[:, 0], cells[:, 1]].any()
    for (r0, c0), (r1, c1) in itertools.pairwise(cells):
        dr, dc = int(r1 - r0), int(c1 - c0)
        assert max(abs(dr), abs(dc)) == 1
        if dr and dc:
            total += SQRT2
            if not corner_cutting:
                assert not occupied[r0, c1] and not occupied[r1, c0]
        else:
            total += 1.0
    assert total == pytest.approx(length, abs=1e-9)


def test_empty_grid_diagonal_and_straight() -> None:
    free = np.zeros((5, 8), dtype=bool)
    length, cells = grid_astar(free, (0, 0), (4, 4))
    assert length == pytest.approx(4 * SQRT2)
    assert len(cells) == 5
    length, cells = grid_astar(free, (0, 0), (4, 7))
    assert length == pytest.approx(4 * SQRT2 + 3)
    assert grid_astar(free, (2, 3), (2, 3))[0] == 0.0


def test_no_corner_cutting_past_a_single_blocked_cell() -> None:
    occupied = np.zeros((2, 2), dtype=bool)
    occupied[0, 1] = True
    assert grid_astar(occupied, (0, 0), (1, 1))[0] == pytest.approx(2.0)
    assert grid_astar(occupied, (0, 0), (1, 1), corner_cutting=True)[0] == pytest.approx(SQRT2)


def test_diagonal_gap_is_closed_without_corner_cutting() -> None:
    occupied = np.array([[False, True], [True, False]])
    length, cells = grid_astar(occupied, (0, 0), (1, 1))
    assert length == math.inf and cells.shape == (0, 2)
    assert grid_astar(occupied, (0, 0), (1, 1), corner_cutting=True)[0] == pytest.approx(SQRT2)


def test_wall_with_a_door() -> None:
    occupied = np.zeros((7, 7), dtype=bool)
    occupied[:, 3] = True
    occupied[6, 3] = False  # a door in the top row
    length, cells = grid_astar(occupied, (0, 0), (0, 6))
    # (0,0) -> (6,2): 2 diagonals + 4 straight; through the door (6,2) -> (6,4): 2 straight, since entering or
    # leaving it diagonally would cut the wall's corner; (6,4) -> (0,6): 2 diagonals + 4 straight
    assert length == pytest.approx(10 + 4 * SQRT2)
    _check_path(occupied, cells, length, corner_cutting=False)
    assert (6, 3) in {tuple(c) for c in cells}


@pytest.mark.parametrize("corner_cutting", [False, True])
@pytest.mark.parametrize("seed", range(12))
def test_random_grids_match_brute_force_dijkstra(seed: int, corner_cutting: bool) -> None:
    rng = np.random.default_rng(seed)
    height, width = rng.integers(4, 18, size=2)
    occupied = rng.random((height, width)) < 0.3
    free = np.argwhere(~occupied)
    if len(free) < 2:
        pytest.skip("no two free cells")
    for _ in range(5):
        start, goal = (tuple(int(v) for v in free[i]) for i in rng.choice(len(free), size=2, replace=False))
        length, cells = grid_astar(occupied, start, goal, corner_cutting=corner_cutting)
        reference = _dijkstra_length(occupied, start, goal, corner_cutting)
        if math.isinf(reference):
            assert math.isinf(length) and len(cells) == 0
            continue
        assert length == pytest.approx(reference, abs=1e-9)
        assert tuple(cells[0]) == start and tuple(cells[-1]) == goal
        _check_path(occupied, cells, length, corner_cutting)


def test_bad_cells_are_rejected() -> None:
    occupied = np.zeros((3, 4), dtype=bool)
    occupied[1, 1] = True
    with pytest.raises(ValueError, match=r"start_cell \(1, 1\) is an occupied cell"):
        grid_astar(occupied, (1, 1), (0, 0))
    with pytest.raises(ValueError, match=r"goal_cell \(3, 0\) is outside the 3 x 4 grid"):
        grid_astar(occupied, (0, 0), (3, 0))
    with pytest.raises(ValueError, match="non-empty 2-D array"):
        grid_astar(np.zeros(5, dtype=bool), (0, 0), (0, 1))


def test_grid_distances_agree_with_astar_from_every_cell() -> None:
    from benchmr.search.grid import grid_distances

    rng = np.random.default_rng(5)
    occupied = rng.random((12, 15)) < 0.25
    occupied[0, 0] = False
    field = grid_distances(occupied, (0, 0))
    assert field[0, 0] == 0.0 and np.all(np.isinf(field[occupied]))
    for row, col in zip(*np.nonzero(~occupied), strict=True):
        length, _ = grid_astar(occupied, (0, 0), (int(row), int(col)))
        assert field[row, col] == pytest.approx(length) if np.isfinite(length) else np.isinf(field[row, col])
