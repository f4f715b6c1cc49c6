"""Polygon worlds drawn in SVG: Bench-MR's parking lots and warehouses, or any SVG of straight-edged shapes.

The obstacles are every shape of the SVG (see :mod:`benchmr.svg`: user units are metres, ``y_world = -y_svg``),
multiplied by ``scaling`` about the origin (Bench-MR's ``env.polygon.scaling``). Each world ships a list of
start/goal pairs (``poses``) drawn for it; ``scenario`` picks one, counted from 0.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from benchmr.data_files import resolve_data_file
from benchmr.environments.base import Bounds, parse_bounds
from benchmr.environments.polygon import PolygonEnvironment
from benchmr.geometry import Pose, parse_pose
from benchmr.svg import load_svg_polygons


def parse_poses(poses: Sequence[Any], where: str) -> list[tuple[Pose, Pose]]:
    """Read start/goal pairs: each ``{start: [x, y, yaw], goal: [x, y, yaw]}`` or ``[[x, y, yaw], [x, y, yaw]]``.

    Units: metres and radians. Raises ``ValueError`` naming ``where`` and the pair's index.
    """
    if isinstance(poses, str | bytes | Mapping) or not isinstance(poses, Sequence):
        raise ValueError(f"{where}: poses must be a list of start/goal pairs, got {type(poses).__name__}")
    pairs = []
    for index, entry in enumerate(poses):
        key = f"{where}: poses[{index}]"
        if isinstance(entry, Mapping):
            if set(entry) != {"start", "goal"}:
                raise ValueError(f"{key}: expected the keys 'start' and 'goal', got {sorted(entry)}")
            start, goal = entry["start"], entry["goal"]
        elif isinstance(entry, Sequence) and not isinstance(entry, str) and len(entry) == 2:
            start, goal = entry
        else:
            raise ValueError(f"{key}: expected {{start: [x, y, yaw], goal: [x, y, yaw]}}, got {entry!r}")
        start_pose, goal_pose = parse_pose(start, f"{key}.start"), parse_pose(goal, f"{key}.goal")
        assert start_pose is not None and goal_pose is not None
        pairs.append((start_pose, goal_pose))
    return pairs


class SvgWorld(PolygonEnvironment):
    """The obstacles of an SVG file, with the start/goal pairs drawn for it.

    Args:
        source: a shipped SVG name (``"parking1.svg"``, see ``benchmr/data/polygon_mazes``) or a path.
        scenario: which pair of ``poses`` to use, counted from 0 (negative: from the end).
        scaling: factor applied to the drawing (obstacles, and the positions of ``poses``), about the origin.
        start, goal: explicit poses ``[x, y, yaw]`` (m, m, rad, in the scaled world) that replace the
            scenario's start or goal.
        poses: the world's start/goal pairs, in the drawing's units (scaled with it): each
            ``{start: [x, y, yaw], goal: [x, y, yaw]}``.
        bounds: ``[x_min, y_min, x_max, y_max]`` (m, scaled world); ``None``: the bounding box of the
            obstacles, widened by ``margin`` on each side.
        margin: room (m) added around the obstacles' bounding box when ``bounds`` is ``None``.
        resolution, index_cell_size: as :class:`~benchmr.environments.polygon.PolygonEnvironment`.
        name: the public name; ``None``: the SVG file's stem.
    """

    def __init__(
        self,
        source: str,
        scenario: int = 0,
        scaling: float = 1.0,
        start: Sequence[float] | None = None,
        goal: Sequence[float] | None = None,
        poses: Sequence[Any] | None = None,
        bounds: Sequence[float] | None = None,
        margin: float = 0.0,
        resolution: float = 0.2,
        index_cell_size: float | None = None,
        name: str | None = None,
    ) -> None:
        path = resolve_data_file(source, "polygon_mazes", "source")
        name = name if name is not None else Path(str(source)).stem
        where = f"env {name!r}"
        if isinstance(scaling, bool) or not isinstance(scaling, int | float) or not scaling > 0:
            raise ValueError(f"{where}: scaling must be a positive number, got {scaling!r}")
        if isinstance(margin, bool) or not isinstance(margin, int | float) or not margin >= 0:
            raise ValueError(f"{where}: margin must be a non-negative number of metres, got {margin!r}")
        obstacles = [polygon * float(scaling) for polygon in load_svg_polygons(path)]
        pairs = [
            (_scaled(s, scaling), _scaled(g, scaling))
            for s, g in parse_poses(poses if poses is not None else [], where)
        ]
        chosen: tuple[Pose | None, Pose | None] = (None, None)
        if pairs or scenario != 0:
            if isinstance(scenario, bool) or not isinstance(scenario, int | np.integer):
                raise ValueError(f"{where}: scenario must be an integer, got {scenario!r}")
            if not -len(pairs) <= scenario < len(pairs):
                valid = f"{-len(pairs)}..{len(pairs) - 1}" if pairs else "none: 'poses' is empty"
                raise ValueError(
                    f"{where}: scenario {scenario} is out of range (valid: {valid}, "
                    f"the index of one of the {len(pairs)} pairs in 'poses')"
                )
            chosen = pairs[int(scenario)]
        box = parse_bounds(bounds, f"{where}: bounds")
        self.bounds_given = box is not None
        if box is None:
            vertices = np.vstack(obstacles)
            lo, hi = vertices.min(axis=0) - margin, vertices.max(axis=0) + margin
            box = Bounds(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
        super().__init__(
            obstacles,
            bounds=box,
            start=start if start is not None else chosen[0],
            goal=goal if goal is not None else chosen[1],
            resolution=resolution,
            index_cell_size=index_cell_size,
            name=name,
        )
        self.source = str(source)
        self.path = path
        self.scenario = int(scenario)
        self.scaling = float(scaling)
        self.margin = float(margin)
        self.poses = pairs

    @property
    def frame_note(self) -> str:  # type: ignore[override]
        """The bounds' origin and the flipped y axis, for "outside the map" messages."""
        origin = "the bounds given" if self.bounds_given else \
            f"the bounding box of the SVG's obstacles, widened by margin={self.margin:g} m"
        factor = "" if self.scaling == 1.0 else f"{self.scaling:g}·"
        return (f"{origin}; y is flipped: a point drawn at (x, y) in the SVG (y down) is at "
                f"({factor}x, -{factor}y) in the world (y up)")

    @property
    def parameters(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "scenario": self.scenario,
            "scenario_count": len(self.poses),
            "scaling": self.scaling,
            "margin": self.margin,
            **super().parameters,
        }


def _scaled(pose: Pose, scaling: float) -> Pose:
    return Pose(pose.x * scaling, pose.y * scaling, pose.yaw)
