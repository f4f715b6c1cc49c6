"""Robots: a footprint (a polygon in the body frame, or a point) and kinematic limits.

The body frame has its origin at the pose's (x, y) and its x axis along the heading. Units: metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from benchmr.data_files import resolve_data_file


@dataclass(frozen=True)
class Robot:
    """A wheeled robot.

    Attributes:
        name: the public name (the YAML file's name).
        footprint: ``(K, 2)`` polygon vertices in the body frame (m), counter-clockwise; ``None`` for a point.
        turning_radius: minimum turning radius (m) given to curvature-bounded steer functions.
        wheelbase: distance (m) between the axles, for forward-propagation models.
    """

    name: str
    footprint: np.ndarray | None = field(default=None, compare=False)
    turning_radius: float = 4.0
    wheelbase: float = 1.1

    @property
    def is_point(self) -> bool:
        return self.footprint is None

    @cached_property
    def circumscribed_radius(self) -> float:
        """Largest distance (m) from the body origin to the footprint; 0 for a point."""
        if self.footprint is None:
            return 0.0
        return float(np.max(np.hypot(self.footprint[:, 0], self.footprint[:, 1])))

    def footprint_at(self, x: float, y: float, yaw: float) -> np.ndarray:
        """The footprint's vertices (m) in the world frame at pose (x, y, yaw); ``(1, 2)`` for a point."""
        if self.footprint is None:
            return np.array([[x, y]], dtype=float)
        c, s = math.cos(yaw), math.sin(yaw)
        rotation = np.array([[c, -s], [s, c]])
        return self.footprint @ rotation.T + np.array([x, y])


def point_robot(name: str = "point", turning_radius: float = 4.0, wheelbase: float = 1.1) -> Robot:
    """A point robot (collision-checked at its position only)."""
    return Robot(name=name, footprint=None, turning_radius=turning_radius, wheelbase=wheelbase)


#: sides of the polygon that stands for a round footprint (``robot_radius``): it circumscribes the circle
CIRCLE_SIDES = 16
#: the file endings of a footprint YAML (else a footprint file is an SVG)
YAML_ENDINGS = (".yaml", ".yml")


def circle_footprint(radius: float, sides: int = CIRCLE_SIDES) -> np.ndarray:
    """A regular polygon (m) that circumscribes the circle of ``radius`` about the body origin (conservative)."""
    corner = radius / math.cos(math.pi / sides)
    angles = 2.0 * math.pi * (np.arange(sides) + 0.5) / sides
    return np.column_stack([corner * np.cos(angles), corner * np.sin(angles)])


def _radius(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (math.isfinite(value) and value > 0):
        raise ValueError(f"{where}: expected a radius > 0 (m), got {value!r}")
    return float(value)


def _vertex_list(value: object, where: str) -> np.ndarray:
    """``[[x, y], ...]`` (m) as a ``(K, 2)`` array; ROS also writes it as a string ``"[[x, y], ...]"``."""
    import yaml

    if isinstance(value, str):
        try:
            value = yaml.safe_load(value)
        except yaml.YAMLError:
            value = None
    ok = isinstance(value, list) and len(value) >= 3 and all(
        isinstance(v, list) and len(v) == 2
        and all(isinstance(c, int | float) and not isinstance(c, bool) and math.isfinite(c) for c in v)
        for v in value)
    if not ok:
        raise ValueError(f"{where}: expected a polygon [[x, y], ...] of at least 3 vertices (m, body frame)")
    return np.asarray(value, dtype=float)


def _find_key(document: object, keys: tuple[str, ...], depth: int = 0) -> tuple[str, object] | None:
    """The first of ``keys`` in a (nested: nav2's ``ros__parameters``) YAML mapping, breadth first."""
    if not isinstance(document, dict) or depth > 8:
        return None
    for key in keys:
        if key in document:
            return key, document[key]
    for value in document.values():
        found = _find_key(value, keys, depth + 1)
        if found is not None:
            return found
    return None


def read_footprint_yaml(path: Path) -> np.ndarray:
    """The footprint (m, body frame) of a YAML file in ROS's costmap convention: ``footprint: [[x, y], ...]`` (a
    list or its string form) or ``robot_radius: r`` (a round robot: :func:`circle_footprint`), at the top or
    nested (nav2's ``local_costmap: {ros__parameters: {footprint: ...}}``); ``footprint`` wins over the radius."""
    import yaml

    try:
        document = yaml.safe_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError):
        raise ValueError(f"{path}: not a YAML file (expected 'footprint: [[x, y], ...]' or 'robot_radius: r')") \
            from None
    found = _find_key(document, ("footprint",)) or _find_key(document, ("robot_radius",))
    if found is None:
        raise ValueError(f"{path}: footprint: no 'footprint' or 'robot_radius' key (expected 'footprint: "
                         "[[x, y], ...]' in metres, body frame, or 'robot_radius: r')")
    key, value = found
    if key == "robot_radius":
        return circle_footprint(_radius(value, f"{path}: robot_radius"))
    return _vertex_list(value, f"{path}: footprint")


def polygon_robot(
    name: str,
    footprint: str | float | list[list[float]],
    turning_radius: float = 4.0,
    wheelbase: float = 1.1,
    scale: float = 1.0,
) -> Robot:
    """A robot whose footprint is a polygon.

    Args:
        footprint: an SVG file (a shipped name such as ``"car.svg"`` or a path) whose first shape is the
            footprint, a YAML file in ROS's convention (:func:`read_footprint_yaml`), a radius (m: a round robot,
            :func:`circle_footprint`), or an explicit list of ``[x, y]`` vertices (m) in the body frame.
        scale: factor applied to the footprint (Bench-MR's ``env.polygon.scaling``).

    As in Bench-MR, an SVG footprint is centred on the mean of its vertices.
    """
    if isinstance(footprint, str) and footprint.lower().endswith(YAML_ENDINGS):
        vertices = read_footprint_yaml(resolve_data_file(footprint, "polygon_mazes", "footprint"))
    elif isinstance(footprint, int | float) and not isinstance(footprint, bool):
        vertices = circle_footprint(_radius(footprint, f"robot {name!r}: footprint"))
    elif isinstance(footprint, str):
        from benchmr.svg import load_svg_polygons

        polygons = load_svg_polygons(resolve_data_file(footprint, "polygon_mazes", "footprint"))
        if not polygons:
            raise ValueError(f"{footprint}: the SVG holds no polygon to use as a robot footprint")
        vertices = np.asarray(polygons[0], dtype=float)
        vertices = vertices - vertices.mean(axis=0)
    else:
        vertices = np.asarray(footprint, dtype=float)
        if vertices.ndim != 2 or vertices.shape[1] != 2:
            raise ValueError(f"robot {name!r}: footprint must be a list of [x, y] vertices")
    if len(vertices) < 3:
        raise ValueError(f"robot {name!r}: a footprint polygon needs at least 3 vertices, got {len(vertices)}")
    vertices = _counter_clockwise(_drop_repeated(vertices * scale))
    return Robot(name=name, footprint=vertices, turning_radius=turning_radius, wheelbase=wheelbase)


def _drop_repeated(vertices: np.ndarray, tolerance: float = 1e-9) -> np.ndarray:
    """Remove consecutive duplicate vertices and a closing vertex equal to the first."""
    kept = [vertices[0]]
    for vertex in vertices[1:]:
        if np.linalg.norm(vertex - kept[-1]) > tolerance:
            kept.append(vertex)
    if len(kept) > 1 and np.linalg.norm(kept[-1] - kept[0]) <= tolerance:
        kept.pop()
    return np.array(kept)


def _counter_clockwise(vertices: np.ndarray) -> np.ndarray:
    x, y = vertices[:, 0], vertices[:, 1]
    signed_area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    return vertices if signed_area >= 0 else vertices[::-1].copy()


def robot_path(path: str | Path) -> Path:
    """Resolve a robot footprint file given by shipped name or path."""
    return resolve_data_file(str(path), "polygon_mazes", "footprint")
