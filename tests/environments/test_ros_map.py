"""ROS map_server maps (env ros_map): PGM P5 8/16 bit and P2, PNG, negate, thresholds, unknown cells, origin and
resolution, checked on analytic cells; bad input is one line naming the file and the key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from benchmr.data_files import DataPathError
from benchmr.environments.ros_map import RosMap, RosMapError

#: a 3 x 4 image (top row first): black (occupied), white (free), a grey between the thresholds (unknown)
PIXELS = np.array([[0, 254, 254, 254],
                   [254, 205, 254, 254],
                   [254, 254, 254, 0]], dtype=np.uint8)


def write_map(folder: Path, image: str = "map.pgm", extra: str = "", origin: str = "[-1.0, 2.0, 0.0]") -> Path:
    path = folder / "map.yaml"
    path.write_text(f"image: {image}\nresolution: 0.5\norigin: {origin}\noccupied_thresh: 0.65\n"
                    f"free_thresh: 0.196\n{extra}")
    return path


def write_p5(path: Path, pixels: np.ndarray, maximum: int = 255) -> None:
    body = pixels.astype(">u2").tobytes() if maximum > 255 else pixels.astype(np.uint8).tobytes()
    path.write_bytes(f"P5\n# a comment\n{pixels.shape[1]} {pixels.shape[0]}\n{maximum}\n".encode() + body)


@pytest.fixture
def folder(data_dir: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(data_dir)
    return data_dir


def test_trinary_cells_origin_and_resolution(folder: Path) -> None:
    write_p5(folder / "map.pgm", PIXELS)
    env = RosMap(str(write_map(folder)), start=[-0.75, 2.25, 0.0], goal=[0.75, 3.25, 0.0])
    # the image's bottom row is grid row 0; black occupied, white free, grey 205 (p = 0.196..0.65) unknown
    expected = np.array([[False, False, False, True],
                         [False, True, False, False],
                         [True, False, False, False]])
    assert (env.occupied == expected).all()
    assert env.cell_size == 0.5 and env.bounds.width == 2.0 and env.bounds.height == 1.5
    assert env.describe()["parameters"]["cells"] == {"free": 9, "occupied": 2, "unknown": 1}
    start, goal = env.start_goal(None)  # type: ignore[arg-type]
    # ROS (-0.75, 2.25) is 0.25 m right of and above the origin (-1, 2): cell (row 0, column 0)'s centre
    assert (start.x, start.y) == (0.25, 0.25) and (goal.x, goal.y) == (1.75, 1.25)
    assert env.to_map_frame(0.25, 0.25) == (-0.75, 2.25)


def test_negate_and_thresholds(folder: Path) -> None:
    from benchmr.environments.ros_map import FREE, OCCUPIED, UNKNOWN

    write_p5(folder / "map.pgm", PIXELS)
    grey = (1, 1)  # the 205 pixel (image row 1, column 1) is grid row 1: p = (255 - 205) / 255 = 0.19608
    negated = RosMap(str(write_map(folder, extra="negate: 1\n")))
    # negate: p = v / 255: white (254) is occupied, black free, 205 (p 0.80) occupied
    assert negated.occupied.sum() == 10 and not negated.occupied[0, 3] and not negated.occupied[2, 0]
    default = RosMap(str(write_map(folder)))
    assert default.kinds[grey] == UNKNOWN and default.occupied[grey] and default.occupied.sum() == 3

    def with_thresholds(occupied: float, free: float) -> RosMap:
        text = write_map(folder).read_text()
        text = text.replace("occupied_thresh: 0.65", f"occupied_thresh: {occupied}")
        (folder / "map.yaml").write_text(text.replace("free_thresh: 0.196", f"free_thresh: {free}"))
        return RosMap(str(folder / "map.yaml"))

    assert with_thresholds(0.19, 0.1).kinds[grey] == OCCUPIED  # p 0.196 > 0.19
    freed = with_thresholds(0.65, 0.2)  # p 0.196 < 0.2
    assert freed.kinds[grey] == FREE and freed.occupied.sum() == 2
    with pytest.raises(RosMapError, match="free_thresh, occupied_thresh: expected 0 <= free_thresh"):
        with_thresholds(0.1, 0.5)


@pytest.mark.parametrize("kind", ["p5_16", "p2", "png"])
def test_other_encodings_read_the_same_cells(folder: Path, kind: str) -> None:
    if kind == "p5_16":
        write_p5(folder / "map.pgm", PIXELS.astype(np.int64) * 257, maximum=65535)
        name = "map.pgm"
    elif kind == "p2":
        values = " ".join(map(str, PIXELS.ravel()))
        (folder / "map.pgm").write_text(f"P2\n4 3\n255\n{values}\n")
        name = "map.pgm"
    else:
        Image.fromarray(PIXELS).save(folder / "map.png")
        name = "map.png"
    write_p5(folder / "reference.pgm", PIXELS)
    reference = RosMap(str(write_map(folder, "reference.pgm")))
    other = RosMap(str(write_map(folder, name)))
    assert (other.occupied == reference.occupied).all()


@pytest.mark.parametrize(("extra", "origin", "expected"), [
    ("mode: fancy\n", "[0, 0, 0]", "mode: expected one of trinary, scale, raw"),
    ("", "[0, 0, 0.5]", "origin: a rotated map"),
    ("", "[0, zero]", "origin: expected [x, y, yaw]"),
    ("negate: 2\n", "[0, 0, 0]", "negate: expected 0 or 1"),
])
def test_bad_yaml_is_one_line_naming_the_key(folder: Path, extra: str, origin: str, expected: str) -> None:
    write_p5(folder / "map.pgm", PIXELS)
    path = write_map(folder, extra=extra, origin=origin)
    with pytest.raises(RosMapError) as caught:
        RosMap(str(path))
    message = str(caught.value)
    assert message.startswith(str(path)) and expected in message and "\n" not in message


def test_image_outside_the_data_roots_is_refused(folder: Path, tmp_path_factory: pytest.TempPathFactory) -> None:
    outside = tmp_path_factory.mktemp("outside")
    write_p5(outside / "secret.pgm", PIXELS)
    path = write_map(folder, image=str(outside / "secret.pgm"))
    with pytest.raises(RosMapError, match=r"image: .*outside the folders benchmr reads data from"):
        RosMap(str(path))
    with pytest.raises(DataPathError):
        RosMap(str(write_map(outside)))


def test_truncated_pgm(folder: Path) -> None:
    (folder / "map.pgm").write_bytes(b"P5\n4 3\n255\n\x00\x00")
    with pytest.raises(RosMapError, match="truncated PGM pixel data"):
        RosMap(str(write_map(folder)))


def test_shipped_example_composes(compose_run) -> None:  # type: ignore[no-untyped-def]
    from benchmr.run import compose_scenario

    cfg, choices = compose_run("env=ros_map", "robot=point")
    scenario = compose_scenario(cfg, choices)
    assert scenario.invalid_reason() is None
