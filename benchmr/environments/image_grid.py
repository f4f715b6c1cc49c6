"""Occupancy grids thresholded from images (env ``image_grid``), such as the SLAM maps intel-lab and freiburg.

An image (PNG: grey or colour, 8 or 16 bits per channel, with or without alpha, or a palette; other formats
Pillow reads in 8 bits) becomes a luminance in [0, 1] (ITU-R BT.601 weights 0.299 R + 0.587 G + 0.114 B;
alpha is ignored, as Bench-MR's single-channel load does). It may be resized to ``width`` x ``height`` cells
(give one of them to keep the aspect ratio), with Pillow's antialiased bilinear filter. As in Bench-MR a cell
is occupied iff its luminance is <= ``occupancy_threshold``, and the image's rows are flipped so that y points
up: the image's bottom row is grid row 0 at y = 0. Cell (row r, col c) covers
[c·cell_size, (c+1)·cell_size) x [r·cell_size, (r+1)·cell_size) metres.

Pillow reduces 16-bit colour PNGs to 8 bits per channel, so those are decoded here (zlib and PNG's row filters)
at their full depth; 16-bit grey PNGs come through Pillow's ``I;16`` modes.
"""

from __future__ import annotations

import math
import struct
import zlib
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit
from PIL import Image, UnidentifiedImageError

from benchmr.data_files import resolve_data_file
from benchmr.environments.grid import GridEnvironment

DATA_FOLDER = "image_mazes"
#: luminance weights of red, green and blue (ITU-R BT.601, as Pillow's and stb's grey conversions)
LUMA_WEIGHTS = np.array([0.299, 0.587, 0.114])
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: channels of each PNG colour type: grey, RGB, palette, grey + alpha, RGBA
_PNG_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}


def load_luminance(path: str | Path) -> np.ndarray:
    """The image's luminance in [0, 1] as an ``(H, W)`` float array, top image row first.

    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` naming the file for an unreadable one.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such image file")
    header = _png_header(path)
    if header is not None and header["bit_depth"] == 16 and header["colour_type"] in (2, 4, 6):
        return _luminance(_read_png_16(path, header), 65535.0)
    try:
        with Image.open(path) as image:
            image.load()
            return _pillow_luminance(image, path)
    except (UnidentifiedImageError, OSError, SyntaxError) as error:
        raise ValueError(f"{path}: not a readable image ({error})") from None


def _pillow_luminance(image: Image.Image, path: Path) -> np.ndarray:
    mode = image.mode
    if mode == "1":
        return np.asarray(image, dtype=float)
    if mode.startswith("I;16"):
        return np.asarray(image, dtype=np.uint16).astype(float) / 65535.0
    if mode == "I":
        values = np.asarray(image, dtype=np.int64)
        if values.min() < 0 or values.max() > 65535:
            raise ValueError(f"{path}: a 32-bit integer image with values outside 0..65535 has no known range")
        return values.astype(float) / 65535.0
    if mode == "F":
        raise ValueError(f"{path}: floating-point images have no known luminance range; use an 8 or 16 bit image")
    if mode not in ("L", "LA", "RGB", "RGBA"):
        image = image.convert("RGBA" if "transparency" in image.info or mode == "PA" else "RGB")
    return _luminance(np.asarray(image, dtype=float), 255.0)


def _luminance(pixels: np.ndarray, maximum: float) -> np.ndarray:
    """Luminance in [0, 1] of ``(H, W)`` grey or ``(H, W, C)`` grey+alpha / RGB / RGBA pixels."""
    if pixels.ndim == 2:
        grey = pixels
    elif pixels.shape[2] in (1, 2):
        grey = pixels[:, :, 0]
    else:
        grey = pixels[:, :, :3] @ LUMA_WEIGHTS
    return np.clip(grey / maximum, 0.0, 1.0)


def _png_header(path: Path) -> dict[str, int] | None:
    """The IHDR fields of a PNG file, ``None`` if the file is not a PNG."""
    with path.open("rb") as file:
        head = file.read(33)
    if len(head) < 33 or not head.startswith(_PNG_SIGNATURE) or head[12:16] != b"IHDR":
        return None
    width, height, bit_depth, colour_type, _, _, interlace = struct.unpack(">IIBBBBB", head[16:29])
    return {
        "width": width,
        "height": height,
        "bit_depth": bit_depth,
        "colour_type": colour_type,
        "interlace": interlace,
    }


def _read_png_16(path: Path, header: dict[str, int]) -> np.ndarray:
    """Decode a non-interlaced 16-bit PNG into an ``(H, W, C)`` uint16 array."""
    if header["interlace"] != 0:
        raise ValueError(f"{path}: interlaced 16-bit colour PNGs are not supported; save it non-interlaced")
    data = path.read_bytes()
    chunks = []
    position = len(_PNG_SIGNATURE)
    while position + 8 <= len(data):
        (length,) = struct.unpack(">I", data[position : position + 4])
        kind = data[position + 4 : position + 8]
        if kind == b"IDAT":
            chunks.append(data[position + 8 : position + 8 + length])
        elif kind == b"IEND":
            break
        position += 12 + length
    width, height = header["width"], header["height"]
    channels = _PNG_CHANNELS[header["colour_type"]]
    stride = 2 * channels
    try:
        raw = zlib.decompress(b"".join(chunks))
    except zlib.error as error:
        raise ValueError(f"{path}: corrupt PNG image data ({error})") from None
    if len(raw) < height * (1 + width * stride):
        raise ValueError(f"{path}: truncated PNG image data")
    scanlines = np.frombuffer(raw, dtype=np.uint8)[: height * (1 + width * stride)].reshape(height, -1)
    if scanlines[:, 0].max(initial=0) > 4:
        raise ValueError(f"{path}: corrupt PNG image data (unknown row filter {scanlines[:, 0].max()})")
    pixels = _unfilter(scanlines, stride)
    return pixels.view(">u2").reshape(height, width, channels).astype(np.uint16)


@njit(cache=True)
def _unfilter(scanlines: np.ndarray, stride: int) -> np.ndarray:
    """Undo PNG's per-row filters (None, Sub, Up, Average, Paeth); returns the ``(H, row bytes)`` image bytes."""
    height = scanlines.shape[0]
    row_bytes = scanlines.shape[1] - 1
    out = np.zeros((height, row_bytes), dtype=np.uint8)
    for r in range(height):
        kind = scanlines[r, 0]
        for i in range(row_bytes):
            value = np.int64(scanlines[r, i + 1])
            left = np.int64(out[r, i - stride]) if i >= stride else np.int64(0)
            up = np.int64(out[r - 1, i]) if r > 0 else np.int64(0)
            up_left = np.int64(out[r - 1, i - stride]) if (r > 0 and i >= stride) else np.int64(0)
            if kind == 1:
                value += left
            elif kind == 2:
                value += up
            elif kind == 3:
                value += (left + up) // 2
            elif kind == 4:
                estimate = left + up - up_left
                distance_left = abs(estimate - left)
                distance_up = abs(estimate - up)
                distance_up_left = abs(estimate - up_left)
                if distance_left <= distance_up and distance_left <= distance_up_left:
                    value += left
                elif distance_up <= distance_up_left:
                    value += up
                else:
                    value += up_left
            out[r, i] = value & 255
    return out


def target_size(image_width: int, image_height: int, width: int | None, height: int | None) -> tuple[int, int]:
    """The grid size (cells) for an image of the given size: both given, one given (aspect kept) or neither."""
    for key, value in (("width", width), ("height", height)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int | np.integer) or value <= 0):
            raise ValueError(f"env.{key} must be a positive number of cells, got {value!r}")
    if width is None and height is None:
        return image_width, image_height
    if width is None:
        assert height is not None
        return max(1, math.floor(image_width * height / image_height + 0.5)), int(height)
    if height is None:
        return int(width), max(1, math.floor(image_height * width / image_width + 0.5))
    return int(width), int(height)


def resize_luminance(luminance: np.ndarray, width: int, height: int) -> np.ndarray:
    """``luminance`` resampled to ``(height, width)`` with Pillow's antialiased bilinear filter."""
    if luminance.shape == (height, width):
        return luminance
    image = Image.fromarray(np.ascontiguousarray(luminance, dtype=np.float32), mode="F")
    resized = image.resize((width, height), Image.Resampling.BILINEAR)
    return np.clip(np.asarray(resized, dtype=float), 0.0, 1.0)


def occupancy_from_luminance(luminance: np.ndarray, occupancy_threshold: float) -> np.ndarray:
    """Occupied iff luminance <= threshold; the top image row becomes the last grid row (y up)."""
    return np.ascontiguousarray(luminance[::-1] <= occupancy_threshold)


def image_occupancy(
    path: str | Path, occupancy_threshold: float = 0.5, width: int | None = None, height: int | None = None
) -> np.ndarray:
    """The ``(H, W)`` occupancy grid (row 0 at y = 0, True = blocked) of an image file."""
    if isinstance(occupancy_threshold, bool) or not (
        isinstance(occupancy_threshold, int | float) and 0.0 <= occupancy_threshold <= 1.0
    ):
        raise ValueError(f"env.occupancy_threshold must be a luminance in [0, 1], got {occupancy_threshold!r}")
    luminance = load_luminance(path)
    cells_x, cells_y = target_size(luminance.shape[1], luminance.shape[0], width, height)
    return occupancy_from_luminance(resize_luminance(luminance, cells_x, cells_y), float(occupancy_threshold))


class ImageGrid(GridEnvironment):
    """An occupancy grid thresholded from an image (env ``image_grid``).

    Args:
        source: the image, by path or shipped name (``intel-lab.png``, ``freiburg.png``).
        occupancy_threshold: a cell is occupied iff its luminance in [0, 1] is <= this.
        width, height: grid size in cells; one alone keeps the image's aspect ratio; neither keeps its size.
        cell_size: edge length (m) of one cell.
        start, goal: ``[x, y, yaw]`` poses (m, m, rad); ``None`` lets the grid choose its defaults.
        poses: start/goal pairs ``[{start: [x, y, yaw], goal: [x, y, yaw]}, ...]`` (m, m, rad), e.g. the ones
            ``benchmr-choose`` generates; ``scenario`` picks one (from 0), ``start``/``goal`` replace its poses.
    """

    def __init__(
        self,
        source: str,
        occupancy_threshold: float = 0.5,
        width: int | None = None,
        height: int | None = None,
        cell_size: float = 1.0,
        start: list[float] | None = None,
        goal: list[float] | None = None,
        poses: list[Any] | None = None,
        scenario: int = 0,
    ) -> None:
        if poses:
            from benchmr.environments.svg_world import parse_poses

            pairs = parse_poses(poses, "env image_grid")
            if isinstance(scenario, bool) or not isinstance(scenario, int) or not -len(pairs) <= scenario < len(pairs):
                raise ValueError(f"env image_grid: scenario {scenario!r} is out of range (valid: "
                                 f"{-len(pairs)}..{len(pairs) - 1}, an index into 'poses')")
            start = list(pairs[scenario][0]) if start is None else start
            goal = list(pairs[scenario][1]) if goal is None else goal
        if not (math.isfinite(cell_size) and cell_size > 0):
            raise ValueError(f"env.cell_size must be a positive length (m), got {cell_size!r}")
        path = resolve_data_file(source, DATA_FOLDER, "source")
        occupied = image_occupancy(path, occupancy_threshold, width, height)
        parameters = {
            "source": str(source),
            "occupancy_threshold": float(occupancy_threshold),
            "width": occupied.shape[1],
            "height": occupied.shape[0],
            "cell_size": float(cell_size),
        }
        super().__init__(
            occupied,
            cell_size=cell_size,
            start=start,
            goal=goal,
            name=path.stem,
            parameters=parameters,
        )
