"""SVG reading: shipped worlds and footprints, transforms and path commands against hand-computed coordinates,
and one clear error for each kind of malformed file."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from omegaconf import OmegaConf

from benchmr.components import CONF_DIR, build
from benchmr.data_files import DATA_DIR
from benchmr.svg import FLATTEN_TOLERANCE, load_svg_footprint, load_svg_polygons, parse_path_data, parse_transform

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
        ("line.svg", "<line id='guide'>: a <line> has no area"),
        ("use_missing.svg", "<use id='ghost'>: a <use> of an element that the file does not hold"),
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


# --- curves, arcs, circles, ellipses, <use>: a drawing as Inkscape saves it ----------------------------------

INKSCAPE = FIXTURES / "inkscape_world.svg"  # mm, one layer translated by (2, 3), a hidden layer, a text


def boundary_distance(polygon: np.ndarray, dense: np.ndarray) -> float:
    """Hausdorff distance (m) between a polygon's boundary and a densely sampled reference curve."""
    return float(shapely.hausdorff_distance(shapely.LinearRing(polygon), shapely.LinearRing(dense), densify=0.01))


def cubic(p0: tuple[float, float], p1: tuple[float, float], p2: tuple[float, float], p3: tuple[float, float],
          count: int = 2000) -> np.ndarray:
    t = np.linspace(0.0, 1.0, count)[:, None]
    a, b, c, d = (np.array(p) for p in (p0, p1, p2, p3))
    return (1 - t) ** 3 * a + 3 * (1 - t) ** 2 * t * b + 3 * (1 - t) * t**2 * c + t**3 * d


def ellipse(cx: float, cy: float, rx: float, ry: float, angle_deg: float = 0.0, count: int = 4000) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
    x, y = rx * np.cos(t), ry * np.sin(t)
    c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
    return np.column_stack([cx + c * x - s * y, cy + s * x + c * y])


def world(points: np.ndarray) -> np.ndarray:
    return points * [1.0, -1.0]


def test_an_inkscape_drawing_loads_every_shape_within_the_tolerance() -> None:
    wall, pillar, post, bush, crate = load_svg_polygons(INKSCAPE)  # not the hidden layer's rect, not the text
    # the wall: a relative cubic ``c`` from (12, 3) via (14, 3), (15, 4) to (15, 6) after the layer's translate
    curve = cubic((12, 3), (14, 3), (15, 4), (15, 6))
    dense_wall = world(np.vstack([[[2, 3]], curve, [[15, 10], [2, 10]]]))
    assert boundary_distance(wall, dense_wall) <= FLATTEN_TOLERANCE + 1e-9
    # the pillar: Inkscape's circle as a path of four ``A`` arcs (implicit repeats), centre (22, 8), r 2
    radii = np.hypot(*(pillar - [22.0, -8.0]).T)
    np.testing.assert_allclose(radii, 2.0, atol=1e-9)  # vertices on the circle
    assert boundary_distance(pillar, world(ellipse(22, 8, 2, 2))) <= FLATTEN_TOLERANCE + 1e-9
    # the post: a <circle>, centre (32, 18), r 1.5; inscribed, so its area is a little under pi r^2
    assert boundary_distance(post, world(ellipse(32, 18, 1.5, 1.5))) <= FLATTEN_TOLERANCE + 1e-9
    assert np.pi * (1.5 - FLATTEN_TOLERANCE) ** 2 < shapely.Polygon(post).area < np.pi * 1.5**2
    # the bush: an <ellipse> rotated by 30 degrees about its centre (12, 23)
    assert boundary_distance(bush, world(ellipse(12, 23, 3, 1, 30.0))) <= FLATTEN_TOLERANCE + 1e-9
    # the crate: a <use> of a <defs> rect at x=25, y=20, inside the layer
    assert_same_ring(crate, [(27, -23), (29, -23), (29, -25), (27, -25)])
    for polygon in (wall, pillar, post, bush, crate):
        assert shapely.Polygon(polygon).is_valid and _signed_area(polygon) > 0


def test_a_finer_tolerance_gives_more_vertices_and_a_closer_outline() -> None:
    coarse = load_svg_polygons(INKSCAPE, tolerance=0.1)[2]
    fine = load_svg_polygons(INKSCAPE, tolerance=0.001)[2]
    reference = world(ellipse(32, 18, 1.5, 1.5))
    assert len(fine) > 2 * len(coarse)
    assert boundary_distance(coarse, reference) <= 0.1 + 1e-9
    assert boundary_distance(fine, reference) <= 0.001 + 1e-9
    # the tolerance holds after a scaling transform too (flattened in the element's units, scaled by 10)
    with pytest.raises(ValueError, match="tolerance must be a positive number"):
        load_svg_polygons(INKSCAPE, tolerance=0.0)


def test_the_tolerance_is_in_the_drawing_after_its_transforms(tmp_path: Path) -> None:
    scaled = tmp_path / "scaled.svg"
    scaled.write_text('<svg xmlns="http://www.w3.org/2000/svg"><g transform="scale(10)">'
                      '<circle id="c" cx="0" cy="0" r="1"/></g></svg>')
    (circle,) = load_svg_polygons(scaled)
    assert boundary_distance(circle, world(ellipse(0, 0, 10, 10))) <= FLATTEN_TOLERANCE + 1e-9


def test_curves_and_arcs_in_path_data() -> None:
    (quarter,) = parse_path_data("M 1 0 A 1 1 0 0 1 0 1 L 0 0 z", tolerance=1e-3)
    np.testing.assert_allclose(np.hypot(*quarter[:-1].T), 1.0, atol=1e-9)  # the arc's points, then the centre
    assert len(quarter) > 10
    (s_bend,) = parse_path_data("M 0 0 C 1 1 2 -1 3 0 S 5 1 6 0 Q 7 -1 8 0 T 10 0 V 2 H 0 z")
    assert s_bend[0].tolist() == [0.0, 0.0] and [10.0, 2.0] in s_bend.tolist()


def test_the_former_curve_and_circle_fixtures_now_load() -> None:
    straight, rounded = load_svg_polygons(FIXTURES / "curve.svg")
    assert len(straight) == 3 and len(rounded) > 5
    (pillar,) = load_svg_polygons(FIXTURES / "circle.svg")
    np.testing.assert_allclose(np.hypot(*(pillar - [5.0, -5.0]).T), 1.0, atol=1e-9)


def _benchmr(folder: Path, *overrides: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", "from benchmr.app import main; main()", *overrides],
                          capture_output=True, text=True, cwd=folder, timeout=300, check=False)


WORLD = ["env=parking1", "env.source=inkscape_world.svg", "env.poses=[]", "robot=point", "planner=native_rrt",
         "steer=linear", "time_limit=30", "hydra.run.dir=run"]  # native RRT stops at its first solution


def test_an_inkscape_world_plans(tmp_path: Path) -> None:
    shutil.copy(INKSCAPE, tmp_path)
    result = _benchmr(tmp_path, *WORLD, "env.start=[5,-15,0]", "env.goal=[33,-8,0]")
    assert result.returncode == 0, result.stdout + result.stderr
    record = json.loads((tmp_path / "run" / "record.json").read_text())
    assert record["status"] == "solved", record["message"]


def test_a_start_outside_the_map_says_its_bounds_and_the_flipped_y(tmp_path: Path) -> None:
    shutil.copy(INKSCAPE, tmp_path)
    # (5, 15): the SVG's coordinates, y not negated
    result = _benchmr(tmp_path, *WORLD, "env.start=[5,15,0]", "env.goal=[33,-8,0]")
    record = json.loads((tmp_path / "run" / "record.json").read_text())
    assert record["status"] == "invalid_scenario"
    message = record["message"]
    assert "start pose (5.000, 15.000, 0.000) is outside the map" in message, message
    assert "x 1.000..34.500 m, y -26.000..-2.000 m" in message  # the obstacles' box, widened by margin=1
    assert "y is flipped" in message and "bounding box of the SVG's obstacles" in message
    assert "(x, -y) in the world" in message, result.stderr
