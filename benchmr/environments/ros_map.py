"""ROS ``map_server`` maps (env ``ros_map``): a ``map.yaml`` and the image it names, as the robot's own map.

The YAML holds (http://wiki.ros.org/map_server#YAML_format, nav2's map_server the same):

* ``image``: the picture (PGM ``P5`` 8 or 16 bit, ``P2`` plain text, or PNG/any image Pillow reads), relative to
  the YAML's folder; it must lie inside a folder benchmr reads data from (see "Security model" in README.md);
* ``resolution``: metres per pixel (one pixel is one cell);
* ``origin``: ``[x, y, yaw]``, the ROS map-frame pose (m, m, rad) of the image's lower-left pixel corner; only
  ``yaw = 0`` is accepted (map_server and most of ROS ignore it, benchmr refuses it rather than guess);
* ``occupied_thresh``, ``free_thresh``: occupancy probabilities; ``negate`` (0/1, default 0);
* ``mode``: ``trinary`` (default), ``scale`` or ``raw``.

Occupancy as map_server computes it: with the pixel value ``v`` of maximum ``m`` (255 for 8 bit, 65535 for 16 bit,
the PGM's maxval; colour: the mean of the channels), ``p = (m - v) / m`` (``v / m`` with ``negate``). A cell is
**occupied** if ``p > occupied_thresh``, **free** if ``p < free_thresh`` and **unknown** between them; in ``raw``
mode ``v`` itself is the occupancy in percent (0..100; other values unknown). benchmr plans only through known
free space: **unknown cells count as occupied**. The counts of each kind are in the record's environment
parameters.

Coordinates: benchmr's grid puts the image's lower-left corner at (0, 0) (y up: the image's bottom row is grid
row 0). Poses are given in the ROS map frame (``env.start``, ``env.goal``, ``env.poses``) and shifted by
``-origin`` into the grid's frame: a ROS point (x, y) lies at (x - origin_x, y - origin_y) in benchmr's frame.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from PIL import Image, UnidentifiedImageError

from benchmr.data_files import DataPathError, checked_data_file, resolve_data_file
from benchmr.environments.grid import GridEnvironment
from benchmr.environments.svg_world import parse_poses
from benchmr.geometry import Pose

#: the shipped folder a bare ``env.path`` name is looked up in (none ship; a path is the usual form)
DATA_FOLDER = "ros_maps"
MODES = ("trinary", "scale", "raw")
#: the cell kinds of a ROS map
FREE, OCCUPIED, UNKNOWN = 0, 1, 2


class RosMapError(ValueError):
    """A ``map.yaml`` or its image that cannot be read: the message names the file and the key."""


def read_pgm(path: Path) -> tuple[np.ndarray, int]:
    """The pixels (``(H, W)`` int array, top row first) and the maximum value of a ``P5`` or ``P2`` PGM file."""
    data = path.read_bytes()
    magic = data[:2]
    if magic not in (b"P5", b"P2"):
        raise RosMapError(f"{path}: not a PGM file (expected the magic number P5 or P2)")
    tokens: list[bytes] = []
    position = 2
    while len(tokens) < 3:
        while position < len(data) and data[position:position + 1].isspace():
            position += 1
        if position < len(data) and data[position:position + 1] == b"#":
            while position < len(data) and data[position:position + 1] not in (b"\n", b"\r"):
                position += 1
            continue
        start = position
        while position < len(data) and not data[position:position + 1].isspace():
            position += 1
        if start == position:
            raise RosMapError(f"{path}: truncated PGM header (expected width, height and maxval)")
        tokens.append(data[start:position])
    try:
        width, height, maximum = (int(t) for t in tokens)
    except ValueError:
        raise RosMapError(f"{path}: PGM header: expected integers for width, height and maxval") from None
    if width < 1 or height < 1 or not 1 <= maximum <= 65535:
        raise RosMapError(f"{path}: PGM header: expected width, height >= 1 and 1 <= maxval <= 65535")
    count = width * height
    if magic == b"P5":
        body = data[position + 1:]
        dtype = np.dtype(">u2") if maximum > 255 else np.dtype(np.uint8)
        if len(body) < count * dtype.itemsize:
            raise RosMapError(f"{path}: truncated PGM pixel data (expected {width} x {height} pixels)")
        pixels = np.frombuffer(body, dtype=dtype, count=count).astype(np.int64)
    else:
        try:
            values = [int(t) for t in data[position:].split()[:count]]
        except ValueError:
            raise RosMapError(f"{path}: plain PGM pixel data: expected integers") from None
        if len(values) < count:
            raise RosMapError(f"{path}: truncated PGM pixel data (expected {width} x {height} pixels)")
        pixels = np.asarray(values, dtype=np.int64)
    if pixels.max(initial=0) > maximum:
        raise RosMapError(f"{path}: PGM pixel values exceed its maxval {maximum}")
    return pixels.reshape(height, width), maximum


def read_pixels(path: Path) -> tuple[np.ndarray, int]:
    """The grey values (``(H, W)``, top row first; colour: mean of the channels, as map_server) and their maximum."""
    with path.open("rb") as file:
        magic = file.read(2)
    if magic in (b"P5", b"P2"):
        return read_pgm(path)
    try:
        with Image.open(path) as image:
            image.load()
            if image.mode.startswith("I;16") or image.mode == "I":
                return np.asarray(image, dtype=np.int64), 65535
            converted = image.convert("RGB") if image.mode == "P" else image
            array = np.asarray(converted, dtype=np.int64)
    except (UnidentifiedImageError, OSError, SyntaxError):
        raise RosMapError(f"{path}: not a readable image (expected PGM or PNG)") from None
    if array.ndim == 3:
        channels = array[:, :, :3] if array.shape[2] >= 3 else array[:, :, :1]
        array = np.rint(channels.mean(axis=2)).astype(np.int64)
    return array, 255


def classify(pixels: np.ndarray, maximum: int, occupied_thresh: float, free_thresh: float, negate: bool,
             mode: str) -> np.ndarray:
    """map_server's cell kinds (:data:`FREE`, :data:`OCCUPIED`, :data:`UNKNOWN`) of the pixels, same shape."""
    kinds = np.full(pixels.shape, UNKNOWN, dtype=np.int8)
    if mode == "raw":
        percent = pixels.astype(float)
        known = (percent >= 0) & (percent <= 100)
        kinds[known & (percent / 100.0 > occupied_thresh)] = OCCUPIED
        kinds[known & (percent / 100.0 < free_thresh)] = FREE
        return kinds
    p = pixels / maximum if negate else (maximum - pixels) / maximum
    kinds[p > occupied_thresh] = OCCUPIED
    kinds[p < free_thresh] = FREE
    return kinds


def _number(document: dict[str, Any], key: str, where: Path, default: float | None = None) -> float:
    value = document.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise RosMapError(f"{where}: {key}: expected a finite number, got {value!r}")
    return float(value)


def read_map_yaml(path: Path) -> dict[str, Any]:
    """The checked keys of a ``map.yaml`` (image as a resolved path inside the data roots)."""
    try:
        document = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f" at line {mark.line + 1}" if mark is not None else ""
        raise RosMapError(f"{path}: not a YAML file{line} (expected map_server's map.yaml keys)") from None
    except UnicodeDecodeError:
        raise RosMapError(f"{path}: not a text file (expected map_server's map.yaml)") from None
    if not isinstance(document, dict):
        raise RosMapError(f"{path}: expected a mapping of map_server keys (image, resolution, origin, ...)")
    image = document.get("image")
    if not isinstance(image, str) or not image:
        raise RosMapError(f"{path}: image: expected the image file's name, got {image!r}")
    resolution = _number(document, "resolution", path)
    if resolution <= 0:
        raise RosMapError(f"{path}: resolution: expected metres per pixel > 0, got {resolution}")
    origin = document.get("origin", [0.0, 0.0, 0.0])
    if (not isinstance(origin, list) or len(origin) not in (2, 3)
            or not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in origin)):
        raise RosMapError(f"{path}: origin: expected [x, y, yaw] (m, m, rad), got {origin!r}")
    if len(origin) == 3 and origin[2] != 0:
        raise RosMapError(f"{path}: origin: a rotated map (yaw {origin[2]}) is not supported; expected yaw 0")
    occupied_thresh = _number(document, "occupied_thresh", path, 0.65)
    free_thresh = _number(document, "free_thresh", path, 0.196)
    if not 0.0 <= free_thresh <= occupied_thresh <= 1.0:
        raise RosMapError(f"{path}: free_thresh, occupied_thresh: expected 0 <= free_thresh <= occupied_thresh <= 1,"
                          f" got {free_thresh}, {occupied_thresh}")
    negate = document.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise RosMapError(f"{path}: negate: expected 0 or 1, got {negate!r}")
    mode = document.get("mode", "trinary")
    if mode not in MODES:
        raise RosMapError(f"{path}: mode: expected one of {', '.join(MODES)}, got {mode!r}")
    image_path = Path(image).expanduser()
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    try:
        image_path = checked_data_file(image_path, "image", image)
    except DataPathError as error:
        raise RosMapError(f"{path}: image: {error}") from None
    if not image_path.is_file():
        raise RosMapError(f"{path}: image: {image!r}: no such file (looked for it beside the YAML)")
    return {"image": image_path, "resolution": resolution, "origin": (float(origin[0]), float(origin[1])),
            "occupied_thresh": occupied_thresh, "free_thresh": free_thresh, "negate": bool(negate), "mode": mode}


class RosMap(GridEnvironment):
    """A ROS ``map_server`` map as an occupancy grid (env ``ros_map``); unknown cells are occupied.

    Args:
        path: the ``map.yaml`` (a path inside the data roots).
        start, goal: ``[x, y, yaw]`` in the ROS map frame (m, m, rad), replacing the chosen pair's.
        poses: start/goal pairs ``[{start: [x, y, yaw], goal: [x, y, yaw]}, ...]`` in the ROS map frame.
        scenario: which pair of ``poses`` to use, counted from 0 (negative: from the end).
    """

    def __init__(self, path: str, start: Sequence[float] | None = None, goal: Sequence[float] | None = None,
                 poses: Sequence[Any] | None = None, scenario: int = 0) -> None:
        yaml_path = resolve_data_file(path, DATA_FOLDER, "path")
        info = read_map_yaml(yaml_path)
        pixels, maximum = read_pixels(info["image"])
        kinds = classify(pixels, maximum, info["occupied_thresh"], info["free_thresh"], info["negate"],
                         info["mode"])[::-1]
        self.kinds: np.ndarray = np.ascontiguousarray(kinds)
        self.origin: tuple[float, float] = info["origin"]
        where = f"env ros_map ({yaml_path.name})"
        pairs = parse_poses(poses if poses is not None else [], where)
        chosen: tuple[Pose | None, Pose | None] = (None, None)
        if pairs or scenario != 0:
            if isinstance(scenario, bool) or not isinstance(scenario, int | np.integer) \
                    or not -len(pairs) <= scenario < len(pairs):
                raise ValueError(f"{where}: scenario {scenario!r} is out of range (valid: "
                                 f"{-len(pairs)}..{len(pairs) - 1}, an index into 'poses')")
            chosen = pairs[int(scenario)]
        start_pose = start if start is not None else chosen[0]
        goal_pose = goal if goal is not None else chosen[1]
        counts = {name: int((kinds == kind).sum()) for name, kind in (("free", FREE), ("occupied", OCCUPIED),
                                                                      ("unknown", UNKNOWN))}
        parameters = {"path": str(path), "image": info["image"].name, "resolution": info["resolution"],
                      "origin": list(self.origin), "occupied_thresh": info["occupied_thresh"],
                      "free_thresh": info["free_thresh"], "negate": info["negate"], "mode": info["mode"],
                      "cells": counts, "scenario": int(scenario), "scenario_count": len(pairs)}
        super().__init__(kinds != FREE, cell_size=info["resolution"], start=self._shifted(start_pose),
                         goal=self._shifted(goal_pose), name=yaml_path.stem, parameters=parameters)

    def _shifted(self, pose: Sequence[float] | None) -> list[float] | None:
        """A ROS map-frame pose in benchmr's grid frame (``None`` stays ``None``)."""
        if pose is None:
            return None
        x, y, yaw = (float(v) for v in pose)
        return [x - self.origin[0], y - self.origin[1], yaw]

    def to_map_frame(self, x: float, y: float) -> tuple[float, float]:
        """A grid-frame point (m) in the ROS map frame."""
        return x + self.origin[0], y + self.origin[1]

    @property
    def frame_note(self) -> str:  # type: ignore[override]
        return (f"benchmr's frame has the map's lower-left corner at (0, 0): ROS map-frame (x, y) is "
                f"(x - {self.origin[0]:g}, y - {self.origin[1]:g}) here")
