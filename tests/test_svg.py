"""SVG reading: shipped worlds and footprints, transforms and path commands against hand-computed coordinates,
and one clear error for each kind of malformed file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.data_files import DATA_DIR
from benchmr.svg import load_svg_footprint, load_svg_polygons, parse_path_data, parse_transform

FIXTURES = Path(__file__).parent / "data" / "svg"
SHIPPED = DATA_DIR / "polygon_mazes"


def _signed_area(points: np.ndarray) -> float:
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def assert_same_ring(actual: np.ndarray, expected: list[tuple[float, float]]) -> None:
    """``actual`` is ``expected`` (in either orientation) starting anywhere, and counter-clockwise."""
    wanted = np.array(expected, dtype=float)
    if _signed_area(wanted) < 0:
        wanted = wanted[::-1]
    assert actual.shape == wanted.shape, (actual, wanted)
    assert _signed_area(actual) > 0
    assert any(np.allclose(np.roll(actual, -k, axis=0), wanted, atol=1e-12) for k in range(len(actual))), actual


# --- shipped files -----------------------------------------------------------------------------------------

# Path counts of inventory §4 and the drawings' sizes (m); benchmr reads one polygon per <path>.
SHIPPED_WORLDS = {
    "parking1.svg": (13, 18.66, 14.41),
    "parking2.svg": (16, 19.33, 14.32),
    "parking3.svg": (18, 36.62, 26.69),
    "warehouse.svg": (88, 85.77, 80.47),
    "warehouse2.svg": (80, 124.48, 81.30),
}


@pytest.mark.parametrize("name", sorted(SHIPPED_WORLDS))
def test_shipped_worlds_load_every_path_as_a_simple_polygon(name: str) -> None:
    count, width, height = SHIPPED_WORLDS[name]
    polygons = load_svg_polygons(SHIPPED / name)
    assert len(polygons) == count
    vertices = np.vstack(polygons)
    extent = vertices.max(axis=0) - vertices.min(axis=0)
    # the shapes start at the page's corner (x >= 0, y <= 0 once flipped) and span about all of it
    assert vertices[:, 0].min() >= 0 and vertices[:, 1].max() <= 0
    np.testing.assert_allclose(extent, (width, height), atol=0.2)
    for polygon in polygons:
        assert polygon.ndim == 2 and polygon.shape[1] == 2 and len(polygon) >= 4
        assert _signed_area(polygon) > 0
        # Inkscape's rounding leaves the closing vertex a hair from the first; merged, no sliver remains
        assert shapely.Polygon(polygon).is_valid


def test_some_shipped_obstacles_are_not_convex() -> None:
    """The obstacles are kept exact: Bench-MR replaced these by their convex hulls."""
    polygons = load_svg_polygons(SHIPPED / "parking3.svg")
    hull_gain = [shapely.Polygon(p).convex_hull.area - shapely.Polygon(p).area for p in polygons]
    assert max(hull_gain) > 1.0  # m², the curved kerb below the bottom row


@pytest.mark.parametrize(("name", "size"), [("car.svg", (4.2534, 2.4339)), ("warehouse_robot.svg", (3.7785, 3.6069))])
def test_footprints(name: str, size: tuple[float, float]) -> None:
    footprint = load_svg_footprint(SHIPPED / name)
    extent = footprint.max(axis=0) - footprint.min(axis=0)
    np.testing.assert_allclose(extent, size, atol=1e-3)
    assert len(footprint) == 20 and shapely.Polygon(footprint).is_valid


@pytest.mark.parametrize(
    ("config", "size", "turning_radius"), [("car", (4.25, 2.43), 4.0), ("warehouse_robot", (3.78, 3.61), 2.0)]
)
def test_robot_configs_build_the_footprints(config: str, size: tuple[float, float], turning_radius: float) -> None:
    robot = build(OmegaConf.load(CONF_DIR / "robot" / f"{config}.yaml"), "robot", config)
    extent = robot.footprint.max(axis=0) - robot.footprint.min(axis=0)
    np.testing.assert_allclose(extent, size, atol=0.01)
    np.testing.assert_allclose(robot.footprint.mean(axis=0), 0.0, atol=1e-9)
    assert robot.name == config and robot.turning_radius == turning_radius and robot.wheelbase == 1.1


# --- transforms and path commands ------------------------------------------------------------------------


def test_transforms_applied_in_svg_order_through_nested_groups() -> None:
    polygons = load_svg_polygons(FIXTURES / "transforms.svg")
    expected = [
        [(10, -20), (12, -20), (12, -21), (10, -21)],  # translate(10,20) on a rect (rx ignored)
        [(12, -22), (14, -22), (14, -24)],  # translate(10,20) then scale(2), nested groups
        [(11, -21), (12, -21), (11, -22)],  # the group's translate and the element's own
        [(0, -1), (0, -2), (-1, -2)],  # rotate(90): (x, y) -> (-y, x)
        [(5, -6), (5, -7), (4, -7)],  # rotate(90, 5, 5)
        [(6, -8), (8, -10), (5, -6)],  # matrix(1 2 3 4 5 6): x' = x + 3y + 5, y' = 2x + 4y + 6
        [(0, 0), (1, 0), (2, -1)],  # skewX(45): x' = x + y
        [(0, 0), (1, -1), (1, -2)],  # skewY(45): y' = y + x
        [(12, -2), (14, -2), (14, -4)],  # translate(10,0) scale(2): scale first
        [(22, -2), (24, -2), (24, -4)],  # scale(2) translate(10,0): translate first
    ]
    assert len(polygons) == len(expected)  # <defs> and <text> are not obstacles
    for polygon, ring in zip(polygons, expected, strict=True):
        assert_same_ring(polygon, ring)


def test_parse_transform_matrices() -> None:
    np.testing.assert_allclose(parse_transform("translate(3)"), [[1, 0, 3], [0, 1, 0], [0, 0, 1]])
    np.testing.assert_allclose(parse_transform("scale(2, 3)"), np.diag([2.0, 3.0, 1.0]))
    np.testing.assert_allclose(parse_transform(" rotate(180) ")[:2, :2], [[-1, 0], [0, -1]], atol=1e-15)
    composed = parse_transform("translate(1,2), rotate(90) scale(2)")
    np.testing.assert_allclose(composed @ [1.0, 0.0, 1.0], [1.0, 4.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(parse_transform("matrix(1e0,0,0,1,-2.5e1,.5)") @ [0, 0, 1], [-25.0, 0.5, 1.0])
    with pytest.raises(ValueError, match="rotate\\(\\) takes 1 or 3 numbers"):
        parse_transform("rotate(1, 2)")
    with pytest.raises(ValueError, match="unknown transform 'shear'"):
        parse_transform("shear(1)")


def test_path_commands_relative_absolute_implicit_and_compact() -> None:
    polygons = load_svg_polygons(FIXTURES / "path_commands.svg")
    square = [(1, -1), (3, -1), (3, -3), (1, -3)]
    expected = [
        square,  # m with implicit relative line-tos
        square,  # M H V
        square,  # m h v, not closed, with a zero-length last segment
        square,  # M with implicit absolute line-tos
        [(10, 0), (20, 0), (15, 5)],  # exponents
        [(0, 1), (2, 1), (0.5, -0.5)],  # signs and dots as separators
        [(0, 0), (2, 0), (2, -2), (0, -2)],  # two subpaths: the second m is relative to the first's start
        [(5, 0), (6, 0), (6, -1), (5, -1)],
        [(0, 0), (4, 0), (4, -4)],  # a line-to after z starts a new subpath at the closed one's start
        [(0, 0), (0, -4), (-4, -4)],
    ]
    assert len(polygons) == len(expected)
    for polygon, ring in zip(polygons, expected, strict=True):
        assert_same_ring(polygon, ring)


def test_parse_path_data_keeps_svg_coordinates() -> None:
    (subpath,) = parse_path_data("m 1 2 l 1 0 v 1")
    np.testing.assert_allclose(subpath, [[1, 2], [2, 2], [2, 3]])
    with pytest.raises(ValueError, match="must start with a move"):
        parse_path_data("1 2 L 3 4")
    with pytest.raises(ValueError, match="needs 2 number"):
        parse_path_data("M 1 2 L 3")


# --- malformed files ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("fixture", "message"),
    [
        ("no_obstacles.svg", "no obstacle found"),
        ("not_xml.svg", "not a readable XML file"),
        ("not_svg.svg", "expected <svg>"),
        ("curve.svg", "<path id='rounded_corner'>: curve command 'C' is not supported"),
        ("circle.svg", "<circle id='pillar'>: <circle> is not supported"),
        ("degenerate.svg", "<path id='just_a_line'>: a shape needs at least 3 distinct vertices"),
        ("bad_transform.svg", "<g id='layer'>: unknown transform 'shear'"),
    ],
)
def test_malformed_files_give_one_clear_error_naming_the_file(fixture: str, message: str) -> None:
    path = FIXTURES / fixture
    with pytest.raises(ValueError) as caught:
        load_svg_polygons(path)
    text = str(caught.value)
    assert str(path) in text
    assert message in text


def test_missing_file(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.svg"
    with pytest.raises(FileNotFoundError, match=r"nowhere\.svg"):
        load_svg_polygons(missing)
