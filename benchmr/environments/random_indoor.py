"""Bench-MR's corridor ("indoor") grid: a tree of axis-parallel corridors carved out of solid rock."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from benchmr.environments.grid import GridEnvironment, validate_grid_size, validate_seed
from benchmr.geometry import Pose, wrap_angles

if TYPE_CHECKING:
    from benchmr.robots import Robot


class RandomIndoorGrid(GridEnvironment):
    """Corridors grown like an RRT restricted to axis-parallel edges (Bench-MR's ``createRandomCorridor``).

    Args (cells unless stated):
        width, height: grid size.
        cell_size: edge of a cell (m).
        corridor_radius: half-width of a corridor; every corridor is ``2·corridor_radius + 1`` cells wide.
        branches: number of tree extensions (corridors carved).
        seed: seed of the numpy Generator that draws the tree.
        border: whether the outermost ring of cells is occupied.
        start, goal: optional ``[x, y, yaw]`` overrides (m, m, rad) of the chosen poses.

    Algorithm (cells; r = corridor_radius, b = 1 with a border else 0): every cell starts occupied; the tree
    holds the root node at cell ``(W // 2, H // 2)`` with heading 0. Each branch draws a cell ``(x, y)``
    uniformly from ``[b + r, W - b - r - 1] × [b + r, H - b - r - 1]``, finds the nearest node ``c`` (the first
    one on ties) and, if ``|x - c.x| < |y - c.y|``, carves the cells ``[c.x - r, c.x + r] × [min(c.y, y) - r,
    max(c.y, y) + r]`` (inclusive) and adds node ``(c.x, y)`` heading ±π/2 away from ``c``; otherwise it carves
    ``[min(c.x, x) - r, max(c.x, x) + r] × [c.y - r, c.y + r]`` and adds ``(x, c.y)`` heading 0 or -π.

    Corridor width, exactly: each carved rectangle (:attr:`corridors`) spans at least ``2r + 1`` cells along
    both axes and lies inside the border, so every free cell lies in a free square of ``(2r + 1) × (2r + 1)``
    cells. (Bench-MR carved ``[c - floor(r), c + ceil(r))``, i.e. ``2r`` cells around a cell corner, and drew
    up to ``W - b - r - 2``; here corridors are centred on the node's cell.)

    Start and goal are the pair of nodes farthest apart whose poses are free for the robot (the earlier node
    is the start), at cell centres, with headings as in Bench-MR: ``θ_start = wrap(yaw_start - π)`` (pointing
    into the map) and ``θ_goal = yaw_goal``. If no such pair exists for the robot, the farthest pair of nodes is
    returned regardless, so that the run reports an invalid scenario. C's ``rand()`` is not reproduced: grids
    are not bit-identical with Bench-MR's.
    """

    def __init__(
        self,
        *,
        width: int = 50,
        height: int = 50,
        cell_size: float = 1.0,
        corridor_radius: int = 5,
        branches: int = 50,
        seed: int = 1,
        border: bool = True,
        start: Sequence[float] | None = None,
        goal: Sequence[float] | None = None,
        name: str = "random_indoor",
    ) -> None:
        width, height = validate_grid_size(width, height, border, name)
        seed = validate_seed(seed, name)
        radius = _whole_number(corridor_radius, "corridor_radius", name, minimum=0)
        branches = _whole_number(branches, "branches", name, minimum=1)
        margin = 1 if border else 0
        for key, size in (("width", width), ("height", height)):
            if size - 2 * margin - 2 * radius < 1:
                raise ValueError(
                    f"env {name!r}: {key} = {size} cells cannot hold a corridor of radius {radius} "
                    f"(needs {key} >= {2 * margin + 2 * radius + 1})"
                )
        rng = np.random.default_rng(seed)
        occupied = np.ones((height, width), dtype=bool)
        nodes: list[tuple[int, int, float]] = [(width // 2, height // 2, 0.0)]
        corridors: list[tuple[int, int, int, int]] = []
        node_x = np.empty(branches + 1)  # the nodes' cells, filled as they are added
        node_y = np.empty(branches + 1)
        node_x[0], node_y[0] = nodes[0][:2]
        for count in range(1, branches + 1):
            x = int(rng.integers(margin + radius, width - margin - radius))
            y = int(rng.integers(margin + radius, height - margin - radius))
            nearest = int(np.hypot(node_x[:count] - x, node_y[:count] - y).argmin())
            cx, cy, _yaw = nodes[nearest]
            if abs(x - cx) < abs(y - cy):
                corridor = (cx - radius, min(cy, y) - radius, cx + radius, max(cy, y) + radius)
                nodes.append((cx, y, -math.pi / 2 if cy > y else math.pi / 2))
            else:
                corridor = (min(cx, x) - radius, cy - radius, max(cx, x) + radius, cy + radius)
                nodes.append((x, cy, -math.pi if cx > x else 0.0))
            node_x[count], node_y[count] = nodes[-1][:2]
            i_min, j_min, i_max, j_max = corridor
            occupied[j_min : j_max + 1, i_min : i_max + 1] = False
            corridors.append(corridor)
        if border:
            occupied[0, :] = occupied[-1, :] = occupied[:, 0] = occupied[:, -1] = True
        parameters = {
            "width": width,
            "height": height,
            "cell_size": cell_size,
            "corridor_radius": radius,
            "branches": branches,
            "seed": seed,
            "border": bool(border),
            "start": None,
            "goal": None,
        }
        super().__init__(occupied, cell_size, start=start, goal=goal, name=name, parameters=parameters)
        self.parameters["cell_size"] = self.cell_size
        self.parameters["start"] = None if self._start is None else list(self._start)
        self.parameters["goal"] = None if self._goal is None else list(self._goal)
        #: the tree's nodes as ``(N, 3)`` rows ``(x m, y m, yaw rad)`` at cell centres, the root first
        self.nodes = np.array(
            [((i + 0.5) * self.cell_size, (j + 0.5) * self.cell_size, yaw) for i, j, yaw in nodes], dtype=float
        )
        self.nodes.setflags(write=False)
        #: the carved rectangles as inclusive cell ranges ``(i_min, j_min, i_max, j_max)``
        self.corridors = tuple(corridors)
        self.corridor_radius = radius

    def start_goal(self, robot: Robot) -> tuple[Pose, Pose]:
        """The farthest pair of tree nodes free for ``robot`` (start heading flipped inwards)."""
        if self._start is not None and self._goal is not None:
            return self._start, self._goal
        starts = self.nodes.copy()
        starts[:, 2] = wrap_angles(starts[:, 2] - math.pi)
        goals = self.nodes.copy()
        goals[:, 2] = wrap_angles(goals[:, 2])
        checker = self.collision_checker(robot)
        start_free = checker.are_free(starts)
        goal_free = checker.are_free(goals)
        distances = np.hypot(
            self.nodes[:, None, 0] - self.nodes[None, :, 0], self.nodes[:, None, 1] - self.nodes[None, :, 1]
        )
        for_robot = np.where(start_free[:, None] & goal_free[None, :], distances, -1.0)
        table = for_robot if for_robot.max() > 0.0 else distances
        first, second = np.unravel_index(int(np.argmax(table)), table.shape)
        start = Pose(*(float(v) for v in starts[first])) if self._start is None else self._start
        goal = Pose(*(float(v) for v in goals[second])) if self._goal is None else self._goal
        return start, goal


def _whole_number(value: int, key: str, name: str, minimum: int) -> int:
    """Check an integer parameter (an integral float is accepted); raise ``ValueError`` naming the key."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ValueError(f"env {name!r}: {key} must be an integer >= {minimum}, got {value!r}")
    if not float(value).is_integer() or value < minimum:
        raise ValueError(f"env {name!r}: {key} must be an integer >= {minimum}, got {value!r}")
    return int(value)
