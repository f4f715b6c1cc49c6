"""Bench-MR's random ("outdoor") grid: uniformly scattered single-cell obstacles inside a border."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from benchmr.environments.grid import GridEnvironment, validate_grid_size, validate_seed
from benchmr.geometry import Pose

if TYPE_CHECKING:
    from benchmr.robots import Robot

#: how many random cells are tried for each of start and goal before giving up
MAX_START_GOAL_DRAWS = 1000


class RandomOutdoorGrid(GridEnvironment):
    """Random obstacle cells at a fixed ratio (Bench-MR's ``GridMaze::createRandom``).

    Args (cells unless stated):
        width, height: grid size.
        cell_size: edge of a cell (m).
        obstacle_ratio: fraction of the interior cells (inside the border) that are blocked, in [0, 1].
        border: whether the outermost ring of cells is occupied, as in Bench-MR.
        seed: seed of the numpy Generator that places obstacles and draws start and goal.
        start, goal: optional ``[x, y, yaw]`` overrides (m, m, rad) of the drawn poses.
        start_yaw, goal_yaw: headings (rad) of the drawn start and goal.

    Exactly ``round(obstacle_ratio · interior cells)`` distinct interior cells are blocked: cells are drawn
    uniformly without replacement, which is the same as drawing with replacement until that many distinct
    cells are blocked. Bench-MR made ``W·H·ratio`` draws *with* replacement over the whole map (border
    included), so it undershot the ratio.

    Start and goal are drawn as in Bench-MR: the start at a cell of the lower-left ``W/8 × H/8`` box, the goal
    in the upper-right one, redrawn until the pose (at the cell centre) is free **for the given robot**, at
    most :data:`MAX_START_GOAL_DRAWS` times; if none is free the last draw is returned, so that the run reports
    an invalid scenario. The draws use their own stream of the seed, so they do not depend on the grid draws.
    C's ``rand()`` is not reproduced: grids are not bit-identical with Bench-MR's.
    """

    def __init__(
        self,
        *,
        width: int = 50,
        height: int = 50,
        cell_size: float = 1.0,
        obstacle_ratio: float = 0.1,
        border: bool = True,
        seed: int = 1,
        start: Sequence[float] | None = None,
        goal: Sequence[float] | None = None,
        start_yaw: float = 0.0,
        goal_yaw: float = 0.0,
        name: str = "random_outdoor",
    ) -> None:
        width, height = validate_grid_size(width, height, border, name)
        seed = validate_seed(seed, name)
        obstacle_ratio = float(obstacle_ratio)
        if not (0.0 <= obstacle_ratio <= 1.0):
            raise ValueError(f"env {name!r}: obstacle_ratio must be in [0, 1], got {obstacle_ratio}")
        for key, value in (("start_yaw", start_yaw), ("goal_yaw", goal_yaw)):
            if not math.isfinite(float(value)):
                raise ValueError(f"env {name!r}: {key} must be a finite angle (rad), got {value!r}")
        grid_sequence, pose_sequence = np.random.SeedSequence(seed).spawn(2)
        occupied = np.zeros((height, width), dtype=bool)
        margin = 1 if border else 0
        if border:
            occupied[0, :] = occupied[-1, :] = occupied[:, 0] = occupied[:, -1] = True
        interior_width, interior_height = width - 2 * margin, height - 2 * margin
        interior_cells = interior_width * interior_height
        blocked = round(obstacle_ratio * interior_cells)
        chosen = np.random.default_rng(grid_sequence).choice(interior_cells, size=blocked, replace=False)
        occupied[margin + chosen // interior_width, margin + chosen % interior_width] = True
        parameters = {
            "width": width,
            "height": height,
            "cell_size": cell_size,
            "obstacle_ratio": obstacle_ratio,
            "border": bool(border),
            "seed": seed,
            "start": None,
            "goal": None,
            "start_yaw": float(start_yaw),
            "goal_yaw": float(goal_yaw),
        }
        super().__init__(occupied, cell_size, start=start, goal=goal, name=name, parameters=parameters)
        self.parameters["cell_size"] = self.cell_size
        self.parameters["start"] = None if self._start is None else list(self._start)
        self.parameters["goal"] = None if self._goal is None else list(self._goal)
        self.start_yaw = float(start_yaw)
        self.goal_yaw = float(goal_yaw)
        self._pose_sequence = pose_sequence

    def start_goal(self, robot: Robot) -> tuple[Pose, Pose]:
        """Start in the lower-left eighth box, goal in the upper-right one, free for ``robot`` if possible."""
        checker = self.collision_checker(robot)
        rng = np.random.default_rng(self._pose_sequence)
        width, height = self.width_cells, self.height_cells
        boxes = {
            "start": (0, max(1, math.ceil(width / 8)), 0, max(1, math.ceil(height / 8)), self.start_yaw),
            "goal": (math.floor(7 * width / 8), width, math.floor(7 * height / 8), height, self.goal_yaw),
        }
        poses: dict[str, Pose] = {}
        for role, (i_low, i_high, j_low, j_high, yaw) in boxes.items():
            draws = np.column_stack(
                [
                    rng.integers(i_low, i_high, size=MAX_START_GOAL_DRAWS),
                    rng.integers(j_low, j_high, size=MAX_START_GOAL_DRAWS),
                ]
            )
            candidates = np.column_stack([(draws + 0.5) * self.cell_size, np.full(MAX_START_GOAL_DRAWS, yaw)])
            free = np.flatnonzero(checker.are_free(candidates))
            chosen = candidates[free[0]] if len(free) else candidates[-1]
            poses[role] = Pose(*(float(v) for v in chosen))
        start = self._start if self._start is not None else poses["start"]
        goal = self._goal if self._goal is not None else poses["goal"]
        return start, goal
