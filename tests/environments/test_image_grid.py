"""Image grids: luminance of 8/16-bit grey and colour PNGs, threshold, resize, y-up rows, the shipped maps."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf
from PIL import Image

from benchmr.components import build
from benchmr.data_files import DATA_DIR
from benchmr.environments.image_grid import (
    ImageGrid,
    image_occupancy,
    load_luminance,
    target_size,
)
from benchmr.robots import Robot, point_robot

FIXTURES = Path(__file__).resolve().parents[1] / "data" / "images"
CONF_ENV = Path(__file__).resolve().parents[2] / "conf" / "env"


def _paeth(left: int, up: int, up_left: int) -> int:
    estimate = left + up - up_left
    d_left, d_up, d_up_left = abs(estimate - left), abs(estimate - up), abs(estimate - up_left)
    if d_left <= d_up and d_left <= d_up_left:
        return left
    return up if d_up <= d_up_left else up_left


def _write_png_16(path: Path, pixels: np.ndarray) -> None:
    """Write an ``(H, W, C)`` uint16 array as a 16-bit PNG, cycling row filters 0..4 to exercise the decoder."""
    height, width, channels = pixels.shape
    colour_type = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    rows = pixels.astype(">u2").reshape(height, -1).view(np.uint8).reshape(height, -1).astype(int)
    stride = 2 * channels
    data = bytearray()
    for r in range(height):
        kind = r % 5
        data.append(kind)
        for i in range(rows.shape[1]):
            left = rows[r, i - stride] if i >= stride else 0
            up = rows[r - 1, i] if r > 0 else 0
            up_left = rows[r - 1, i - stride] if r > 0 and i >= stride else 0
            predictor = [0, left, up, (left + up) // 2, _paeth(left, up, up_left)][kind]
            data.append((rows[r, i] - predictor) % 256)

    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    header = struct.pack(">IIBBBBB", width, height, 16, colour_type, 0, 0, 0)
    path.write_bytes(
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(bytes(data))) + chunk(b"IEND", b"")
    )


# -- luminance -------------------------------------------------------------------------------------------


def test_grey_8_bit(tmp_path: Path) -> None:
    values = np.array([[0, 51, 255], [128, 204, 1]], dtype=np.uint8)
    Image.fromarray(values, mode="L").save(tmp_path / "grey.png")
    assert np.allclose(load_luminance(tmp_path / "grey.png"), values / 255.0)


def test_colour_8_bit_uses_bt601_weights_and_ignores_alpha(tmp_path: Path) -> None:
    rgba = np.zeros((1, 4, 4), dtype=np.uint8)
    rgba[0, 0] = [255, 0, 0, 255]
    rgba[0, 1] = [0, 255, 0, 0]
    rgba[0, 2] = [0, 0, 255, 128]
    rgba[0, 3] = [255, 255, 255, 255]
    Image.fromarray(rgba, mode="RGBA").save(tmp_path / "rgba.png")
    Image.fromarray(rgba[:, :, :3], mode="RGB").save(tmp_path / "rgb.png")
    expected = [0.299, 0.587, 0.114, 1.0]
    assert np.allclose(load_luminance(tmp_path / "rgba.png")[0], expected)
    assert np.allclose(load_luminance(tmp_path / "rgb.png")[0], expected)


def test_palette_image(tmp_path: Path) -> None:
    rgb = np.array([[[255, 255, 255], [0, 0, 0]]], dtype=np.uint8)
    Image.fromarray(rgb, mode="RGB").convert("P").save(tmp_path / "palette.png")
    assert np.allclose(load_luminance(tmp_path / "palette.png"), [[1.0, 0.0]])


def test_grey_16_bit_keeps_its_full_depth(tmp_path: Path) -> None:
    values = np.array([[0, 256, 65535], [32768, 65279, 1]], dtype=np.uint16)
    Image.fromarray(values).save(tmp_path / "grey16.png")
    assert Image.open(tmp_path / "grey16.png").mode.startswith("I")
    assert np.allclose(load_luminance(tmp_path / "grey16.png"), values / 65535.0)


@pytest.mark.parametrize("channels", [3, 4, 2])
def test_colour_16_bit_is_decoded_at_full_depth(tmp_path: Path, channels: int) -> None:
    rng = np.random.default_rng(channels)
    pixels = rng.integers(0, 65536, size=(7, 5, channels), dtype=np.uint16)
    _write_png_16(tmp_path / "colour16.png", pixels)
    luminance = load_luminance(tmp_path / "colour16.png")
    grey = pixels[:, :, 0] if channels == 2 else pixels[:, :, :3] @ np.array([0.299, 0.587, 0.114])
    assert np.allclose(luminance, grey / 65535.0)
    # Pillow decodes the same file to 8 bits per channel (the high bytes): cross-checks our row filters
    high_bytes = np.asarray(Image.open(tmp_path / "colour16.png"))
    expected_high = (pixels >> 8).astype(np.uint8)
    if channels == 2:  # Pillow gives 16-bit grey + alpha as RGBA
        high_bytes = high_bytes[:, :, [0, 3]]
    assert np.array_equal(high_bytes, expected_high)


def test_shipped_freiburg_is_16_bit_and_agrees_with_pillows_8_bits() -> None:
    path = DATA_DIR / "image_mazes" / "freiburg.png"
    luminance = load_luminance(path)
    assert luminance.shape == (368, 911)
    eight_bit = np.asarray(Image.open(path), dtype=float) @ np.array([0.299, 0.587, 0.114]) / 255.0
    assert np.max(np.abs(luminance - eight_bit)) < 1.0 / 255.0 + 1e-9
    assert not np.allclose(luminance * 65535 % 257, 0)  # real 16-bit data, not 8 bits scaled up


# -- threshold, flip, resize -----------------------------------------------------------------------------


def test_threshold_is_inclusive_and_rows_are_flipped(tmp_path: Path) -> None:
    values = np.array([[0, 128, 255], [127, 129, 255]], dtype=np.uint8)
    Image.fromarray(values, mode="L").save(tmp_path / "t.png")
    occupied = image_occupancy(tmp_path / "t.png", occupancy_threshold=128 / 255)
    # the image's bottom row [127, 129, 255] is grid row 0 (y = 0)
    assert occupied.tolist() == [[True, False, False], [True, True, False]]
    assert not image_occupancy(tmp_path / "t.png", occupancy_threshold=0.0)[0, 1]
    assert image_occupancy(tmp_path / "t.png", occupancy_threshold=1.0).all()


def test_environment_orientation_and_cell_size(data_dir: Path, point: Robot) -> None:
    tmp_path = data_dir
    values = np.full((4, 6), 255, dtype=np.uint8)
    values[0, 5] = 0  # top-right pixel dark
    Image.fromarray(values, mode="L").save(tmp_path / "corner.png")
    grid = ImageGrid(str(tmp_path / "corner.png"), cell_size=0.5, start=[0.25, 0.25, 0.0], goal=[2.0, 1.0, 0.0])
    assert grid.occupied[3, 5] and grid.occupied.sum() == 1
    assert (grid.bounds.x_max, grid.bounds.y_max) == (3.0, 2.0)
    checker = grid.collision_checker(point)
    assert not checker.is_free(2.75, 1.75, 0.0)  # top-right cell in the world frame
    assert checker.is_free(0.25, 0.25, 0.0)
    assert grid.name == "corner"


def test_target_size_keeps_the_aspect_ratio_with_one_dimension() -> None:
    assert target_size(911, 368, None, None) == (911, 368)
    assert target_size(911, 368, 455, 184) == (455, 184)
    assert target_size(911, 368, 455, None) == (455, 184)
    assert target_size(911, 368, None, 184) == (456, 184)  # 455.5 rounds up
    assert target_size(10, 10, 3, 7) == (3, 7)


def test_resize_both_and_one_dimension(tmp_path: Path) -> None:
    values = np.full((40, 80), 255, dtype=np.uint8)
    values[:, :40] = 0  # left half dark
    Image.fromarray(values, mode="L").save(tmp_path / "half.png")
    occupied = image_occupancy(tmp_path / "half.png", 0.5, width=8, height=4)
    assert occupied.shape == (4, 8)
    assert occupied[:, :4].all() and not occupied[:, 4:].any()
    assert image_occupancy(tmp_path / "half.png", 0.5, width=20).shape == (10, 20)
    assert image_occupancy(tmp_path / "half.png", 0.5, height=20).shape == (20, 40)


# -- bad input -------------------------------------------------------------------------------------------


@pytest.mark.parametrize("threshold", [-0.1, 1.5, float("nan")])
def test_threshold_outside_unit_interval(threshold: float) -> None:
    with pytest.raises(ValueError, match=r"env\.occupancy_threshold must be a luminance in \[0, 1\]"):
        ImageGrid("intel-lab.png", occupancy_threshold=threshold)


@pytest.mark.parametrize(("key", "value"), [("width", 0), ("height", -3), ("width", 2.5), ("height", "tall")])
def test_non_positive_size(key: str, value: float) -> None:
    with pytest.raises(ValueError, match=rf"env\.{key} must be a positive number of cells"):
        ImageGrid("intel-lab.png", **{key: value})


def test_missing_and_unreadable_images_are_named() -> None:
    with pytest.raises(FileNotFoundError, match=r"nowhere\.png: no such file"):
        ImageGrid("nowhere.png")
    with pytest.raises(ValueError, match=r"not_an_image\.png: not a readable image"):
        ImageGrid(str(FIXTURES / "not_an_image.png"))
    with pytest.raises(ValueError, match=r"truncated\.png: not a readable image"):
        ImageGrid(str(FIXTURES / "truncated.png"))


def test_bad_pose() -> None:
    with pytest.raises(ValueError, match=r"env\.start"):
        ImageGrid("intel-lab.png", start=[1.0, "a", 0.0], goal=[2.0, 2.0, 0.0])


# -- the shipped configs ---------------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "shape"), [("intel_lab", (150, 150)), ("freiburg", (184, 455))])
def test_shipped_configs_build_with_free_poses_for_a_point(name: str, shape: tuple[int, int]) -> None:
    grid = build(OmegaConf.load(CONF_ENV / f"{name}.yaml"), "env", name)
    assert isinstance(grid, ImageGrid)
    assert grid.occupied.shape == shape
    assert 0.3 < grid.occupied.mean() < 0.8
    start, goal = grid.start_goal(point_robot())
    free = grid.collision_checker(point_robot()).are_free(np.array([start, goal]))
    assert free.all()
