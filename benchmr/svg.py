"""Reading obstacle polygons (and robot footprints) from SVG files, as Inkscape (or any SVG 1.1 editor) saves them.

Coordinates: the SVG's user units are taken as metres, after every ``transform`` (of the element, of each
enclosing ``<g>`` and of a ``<use>``) has been applied. The root element's ``width``/``height``/``viewBox`` are
ignored: the shipped Inkscape files have a viewBox equal to their size in mm, so one user unit is one "mm" of the
drawing, which Bench-MR (and benchmr) read as one metre. SVG's y axis points down; as in Bench-MR the world's y is
its negation, ``y_world = -y_svg``, so that y points up. Every polygon is returned counter-clockwise in the world
frame, without a repeated closing vertex.

Supported shapes: ``<path>`` (all of SVG 1.1's path data, read by ``svgelements``: lines, cubic and quadratic
Béziers, elliptical arcs, absolute and relative, implicit repeats), ``<circle>``, ``<ellipse>``, ``<polygon>``,
``<polyline>`` (closed, as its fill would be), ``<rect>`` (``rx``/``ry`` are ignored: a rounded rectangle becomes
its sharp-cornered rectangle, which contains it) and ``<use>`` of any of these or of a group (``x``/``y`` and its
``transform`` applied). Curves and arcs are flattened to polygons whose vertices lie on the curve and whose edges
stray at most ``tolerance`` (default :data:`FLATTEN_TOLERANCE`, in metres of the drawing after its transforms)
from it. Each subpath of a ``<path>`` becomes its own polygon (holes are not supported); a ``<line>`` (no area) is
refused. Elements inside ``<defs>``, ``<clipPath>``, ``<mask>``, ``<marker>``, ``<pattern>``, ``<symbol>`` and
``<metadata>`` are drawn only through a ``<use>``; text, images, Inkscape's and Sodipodi's own elements and
elements hidden with ``display:none`` (a hidden layer) are skipped. Errors name the file and the element by its
tag and id, never the file's text.
"""

from __future__ import annotations

import itertools
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import svgelements

SVG_NAMESPACE = "http://www.w3.org/2000/svg"
XLINK_NAMESPACE = "http://www.w3.org/1999/xlink"

_NOT_RENDERED = {"defs", "clipPath", "mask", "marker", "pattern", "symbol", "metadata", "title", "desc", "style"}
_GROUPS = {"g", "a", "svg", "switch"}
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_PATH_TOKEN = re.compile(r"([A-Za-z])|([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|([\s,]+)|(.)", re.DOTALL)
_TRANSFORM = re.compile(r"\s*([A-Za-z]+)\s*\(([^)]*)\)\s*,?")
#: numbers each path command takes (an arc's flags may be written without separators: not counted)
_ARITY = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "Z": 0}
#: relative distance (a fraction of a shape's diagonal) under which consecutive vertices are merged
MERGE_TOLERANCE = 1e-5
#: m: the largest distance between a curve (or arc) and the polygon that replaces it, in the drawing's units
#: after its transforms (before an SvgWorld's ``scaling``)
FLATTEN_TOLERANCE = 0.01
#: how deep ``<use>`` may nest (a ``<use>`` of a group holding a ``<use>``...)
_MAX_USE_DEPTH = 16


class SvgError(ValueError):
    """An SVG file that benchmr cannot read as obstacle polygons."""


def load_svg_polygons(path: str | Path, tolerance: float = FLATTEN_TOLERANCE) -> list[np.ndarray]:
    """All obstacle polygons of an SVG file, in document order, as ``(K, 2)`` float arrays (m, y up).

    Curves are flattened so that no edge strays more than ``tolerance`` (m) from its curve. Raises
    ``FileNotFoundError`` for a missing file and ``ValueError`` (naming the file) for a file that is not XML, is
    not an SVG, holds an unreadable element, or holds no polygon at all.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such SVG file")
    if not tolerance > 0:
        raise ValueError(f"{path}: the flattening tolerance must be a positive number of metres, got {tolerance!r}")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        raise SvgError(f"{path}: not a readable XML file ({error})") from error
    if _local_name(root.tag) != "svg":
        raise SvgError(f"{path}: the root element is not an <svg>: expected <svg>")
    polygons: list[np.ndarray] = []
    identified = {element.get("id"): element for element in root.iter() if element.get("id")}
    _Reader(path, identified, float(tolerance), polygons).collect(root, np.eye(3), 0)
    if not polygons:
        raise SvgError(f"{path}: no obstacle found (expected <path>, <polygon>, <polyline>, <rect>, <circle> or "
                       "<ellipse> elements)")
    return polygons


def load_svg_footprint(path: str | Path) -> np.ndarray:
    """The first shape of an SVG file (a robot footprint), ``(K, 2)`` in metres with y up, not centred."""
    return load_svg_polygons(path)[0]


def parse_transform(text: str, where: str = "transform") -> np.ndarray:
    """The 3 × 3 affine matrix of an SVG ``transform`` attribute (angles in degrees, as SVG writes them).

    Several transforms in one attribute compose left to right as SVG specifies: ``"A B"`` maps a point p to
    ``A(B(p))``. ``where`` names the attribute's place in error messages.
    """
    matrix = np.eye(3)
    position = 0
    text = text.strip()
    while position < len(text):
        match = _TRANSFORM.match(text, position)
        if match is None:
            raise SvgError(f"{where}: cannot read the transform attribute from character {position}")
        name, arguments = match.group(1), [float(v) for v in _NUMBER.findall(match.group(2))]
        matrix = matrix @ _transform_matrix(name, arguments, where)
        position = match.end()
    return matrix


def parse_path_data(d: str, where: str = "path", tolerance: float = FLATTEN_TOLERANCE) -> list[np.ndarray]:
    """The subpaths of an SVG path's ``d`` attribute as ``(K, 2)`` arrays in SVG user coordinates (y down).

    Every SVG 1.1 command is read (by ``svgelements``); curves and arcs are flattened so that no edge strays more
    than ``tolerance`` (user units) from the curve. Subpaths are returned as drawn, closed or not (a closing
    segment back to the start is not repeated). Raises ``ValueError`` naming ``where`` for malformed data.
    """
    _check_path_data(d, where)
    try:
        parsed = svgelements.Path(d)
        segments = list(parsed.segments())
    except (ValueError, IndexError, TypeError) as error:
        raise SvgError(f"{where}: cannot read the path data (expected SVG path commands, each with its numbers)") \
            from error
    subpaths: list[list[tuple[float, float]]] = []
    current: list[tuple[float, float]] | None = None
    for segment in segments:
        if isinstance(segment, svgelements.Move):
            current = [_xy(segment.end)]
            subpaths.append(current)
            continue
        if isinstance(segment, svgelements.Close):
            current = None
            continue
        if current is None:  # drawing on after a close: a new subpath from the closed one's start
            current = [_xy(segment.start)]
            subpaths.append(current)
        if isinstance(segment, svgelements.Line):
            current.append(_xy(segment.end))
        else:
            current.extend(_flatten(segment, tolerance))
    return [np.array(points, dtype=float) for points in subpaths]


def _xy(point: svgelements.Point) -> tuple[float, float]:
    return float(point.x), float(point.y)


def _flatten(segment: svgelements.PathSegment, tolerance: float) -> list[tuple[float, float]]:
    """Points on a curve segment after its start, to its end, such that each chord strays at most ``tolerance``
    from the curve: an interval is split until the curve's points at its quarters lie within ``tolerance`` of the
    chord (exact for an arc's sagitta; a Bézier's three quarter points bound an S-bend too)."""
    def at(t: float) -> np.ndarray:
        return np.array(_xy(segment.point(t)))

    def distance_to_chord(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        chord = b - a
        length = float(np.hypot(*chord))
        if length == 0.0:
            return float(np.hypot(*(point - a)))
        u = min(1.0, max(0.0, float(np.dot(point - a, chord)) / length**2))
        return float(np.hypot(*(point - (a + u * chord))))

    points: list[tuple[float, float]] = []

    def refine(t0: float, a: np.ndarray, t1: float, b: np.ndarray, depth: int) -> None:
        quarters = [(t0 + (t1 - t0) * f) for f in (0.25, 0.5, 0.75)]
        if depth >= 20 or all(distance_to_chord(at(t), a, b) <= tolerance for t in quarters):
            points.append((float(b[0]), float(b[1])))
            return
        middle = quarters[1]
        m = at(middle)
        refine(t0, a, middle, m, depth + 1)
        refine(middle, m, t1, b, depth + 1)

    # at least four pieces: a closed arc (a full circle drawn as one segment) has its chord of length zero
    ends = [0.0, 0.25, 0.5, 0.75, 1.0]
    for t0, t1 in itertools.pairwise(ends):
        refine(t0, at(t0), t1, at(t1), 0)
    return points


def _check_path_data(d: str, where: str) -> None:
    """The checks svgelements does not make (it reads "1 2 L 3 4" as nothing): a leading move, known commands,
    and each command's count of numbers (but an arc's, whose flags may be written without separators)."""
    tokens: list[str | float] = []
    for match in _PATH_TOKEN.finditer(d):
        letter, number, _, other = match.groups()
        if letter is not None:
            if letter.upper() not in _ARITY and letter not in "Aa":
                raise SvgError(f"{where}: unknown path command {letter!r}")
            tokens.append(letter)
        elif number is not None:
            tokens.append(float(number))
        elif other is not None:
            raise SvgError(f"{where}: unexpected character in the path data (expected path commands and numbers)")
    if tokens and not isinstance(tokens[0], str):
        raise SvgError(f"{where}: path data must start with a move command (M or m), got a number")
    if tokens and str(tokens[0]) not in "Mm":
        raise SvgError(f"{where}: path data must start with a move command (M or m), got {tokens[0]!r}")
    index = 0
    while index < len(tokens):
        command = str(tokens[index])
        index += 1
        count = 0
        while index < len(tokens) and not isinstance(tokens[index], str):
            count += 1
            index += 1
        if command in "Aa":
            continue
        arity = _ARITY[command.upper()]
        if arity == 0 and count:
            raise SvgError(f"{where}: numbers after a close command (Z/z) in the path data")
        if arity and (count == 0 or count % arity):
            raise SvgError(f"{where}: command {command!r} needs {arity} number(s) in the path data (or a multiple)")


def _transform_matrix(name: str, a: list[float], where: str) -> np.ndarray:
    def need(counts: tuple[int, ...]) -> None:
        if len(a) not in counts:
            expected = " or ".join(str(c) for c in counts)
            raise SvgError(f"{where}: {name}() takes {expected} numbers, got {len(a)}")

    if name == "matrix":
        need((6,))
        return np.array([[a[0], a[2], a[4]], [a[1], a[3], a[5]], [0.0, 0.0, 1.0]])
    if name == "translate":
        need((1, 2))
        tx, ty = a[0], a[1] if len(a) == 2 else 0.0
        return np.array([[1.0, 0.0, tx], [0.0, 1.0, ty], [0.0, 0.0, 1.0]])
    if name == "scale":
        need((1, 2))
        sx, sy = a[0], a[1] if len(a) == 2 else a[0]
        return np.diag([sx, sy, 1.0])
    if name == "rotate":
        need((1, 3))
        c, s = math.cos(math.radians(a[0])), math.sin(math.radians(a[0]))
        rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        if len(a) == 1:
            return rotation
        to_centre = np.array([[1.0, 0.0, a[1]], [0.0, 1.0, a[2]], [0.0, 0.0, 1.0]])
        from_centre = np.array([[1.0, 0.0, -a[1]], [0.0, 1.0, -a[2]], [0.0, 0.0, 1.0]])
        return to_centre @ rotation @ from_centre
    if name == "skewX":
        need((1,))
        return np.array([[1.0, math.tan(math.radians(a[0])), 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    if name == "skewY":
        need((1,))
        return np.array([[1.0, 0.0, 0.0], [math.tan(math.radians(a[0])), 1.0, 0.0], [0.0, 0.0, 1.0]])
    raise SvgError(f"{where}: unknown transform {name!r} (expected matrix, translate, scale, rotate, skewX or skewY)")


def _local_name(tag: str) -> str:
    return tag.rsplit("}", 1)[-1] if tag.startswith("{") else tag


def _is_svg_element(tag: object) -> bool:
    return isinstance(tag, str) and (not tag.startswith("{") or tag.startswith("{" + SVG_NAMESPACE + "}"))


def _describe(element: ET.Element) -> str:
    name = _local_name(element.tag)
    identifier = element.get("id")
    return f"<{name} id={identifier!r}>" if identifier else f"<{name}> (no id)"


def _hidden(element: ET.Element) -> bool:
    """``display:none`` as an attribute or in ``style`` (how Inkscape hides a layer)."""
    style = (element.get("style") or "").replace(" ", "").lower()
    return element.get("display", "").strip() == "none" or "display:none" in style.split(";")


class _Reader:
    """Walks the element tree, composing transforms, and appends each shape's polygons."""

    def __init__(self, path: Path, identified: dict[str | None, ET.Element], tolerance: float,
                 polygons: list[np.ndarray]) -> None:
        self.path, self.identified, self.tolerance, self.polygons = path, identified, tolerance, polygons

    def collect(self, element: ET.Element, parent: np.ndarray, depth: int) -> None:
        for child in element:
            if not _is_svg_element(child.tag):
                continue  # Inkscape's and Sodipodi's own elements (sodipodi:namedview), comments
            name = _local_name(child.tag)
            if name in _NOT_RENDERED or _hidden(child):
                continue
            self.element(child, name, parent, depth)

    def element(self, child: ET.Element, name: str, parent: np.ndarray, depth: int) -> None:
        where = f"{self.path}: {_describe(child)}"
        transform = child.get("transform")
        matrix = parent @ parse_transform(transform, where) if transform else parent
        if name in _GROUPS or name == "symbol":
            self.collect(child, matrix, depth)
        elif name == "use":
            self.use(child, matrix, where, depth)
        else:
            for outline in _shape_outlines(child, name, where, matrix, self.tolerance):
                self.polygons.append(_to_world(outline, where))

    def use(self, element: ET.Element, matrix: np.ndarray, where: str, depth: int) -> None:
        reference = element.get("href") or element.get(f"{{{XLINK_NAMESPACE}}}href") or ""
        if not reference.startswith("#"):
            raise SvgError(f"{where}: a <use> must refer to an element of the same file by '#id'")
        target = self.identified.get(reference[1:])
        if target is None or not _is_svg_element(target.tag):
            raise SvgError(f"{where}: a <use> of an element that the file does not hold (no element of that id)")
        if depth >= _MAX_USE_DEPTH:
            raise SvgError(f"{where}: <use> nests more than {_MAX_USE_DEPTH} deep (does it refer to itself?)")
        offset = np.array([[1.0, 0.0, _length(element, "x", where, 0.0)],
                           [0.0, 1.0, _length(element, "y", where, 0.0)], [0.0, 0.0, 1.0]])
        self.element(target, _local_name(target.tag), matrix @ offset, depth + 1)


def _shape_outlines(element: ET.Element, name: str, where: str, matrix: np.ndarray,
                    tolerance: float) -> list[np.ndarray]:
    """The element's outlines in SVG user coordinates after ``matrix`` (y down); curves within ``tolerance``."""
    # flatten in the element's own units at the tolerance its transform scales to ``tolerance``
    stretch = float(np.linalg.norm(matrix[:2, :2], ord=2)) or 1.0
    local_tolerance = tolerance / stretch
    if name == "path":
        d = element.get("d")
        if d is None or not d.strip():
            raise SvgError(f"{where}: a <path> without path data (attribute 'd')")
        outlines = parse_path_data(d, where, local_tolerance)
    elif name in ("polygon", "polyline"):
        values = [float(v) for v in _NUMBER.findall(element.get("points", ""))]
        if len(values) % 2:
            raise SvgError(f"{where}: attribute 'points' holds an odd count of numbers ({len(values)})")
        outlines = [np.array(values, dtype=float).reshape(-1, 2)]
    elif name == "rect":
        x, y = _length(element, "x", where, 0.0), _length(element, "y", where, 0.0)
        width, height = _length(element, "width", where, None), _length(element, "height", where, None)
        if width <= 0 or height <= 0:
            raise SvgError(f"{where}: a <rect> needs width > 0 and height > 0, got {width} × {height}")
        outlines = [np.array([[x, y], [x + width, y], [x + width, y + height], [x, y + height]], dtype=float)]
    elif name in ("circle", "ellipse"):
        cx, cy = _length(element, "cx", where, 0.0), _length(element, "cy", where, 0.0)
        if name == "circle":
            rx = ry = _length(element, "r", where, None)
        else:
            rx, ry = _length(element, "rx", where, None), _length(element, "ry", where, None)
        if rx <= 0 or ry <= 0:
            raise SvgError(f"{where}: a <{name}> needs a radius > 0, got {rx} × {ry}")
        shape = svgelements.Path(svgelements.Ellipse(cx=cx, cy=cy, rx=rx, ry=ry))
        outlines = parse_path_data(shape.d(), where, local_tolerance)
    elif name == "line":
        raise SvgError(f"{where}: a <line> has no area and cannot be an obstacle (draw a <path> or a <rect>)")
    else:
        return []  # text, images, unknown elements: not obstacles
    transformed = []
    for outline in outlines:
        homogeneous = np.column_stack([outline, np.ones(len(outline))])
        transformed.append((homogeneous @ matrix.T)[:, :2])
    return transformed


def _length(element: ET.Element, key: str, where: str, default: float | None) -> float:
    text = element.get(key)
    if text is None:
        if default is None:
            raise SvgError(f"{where}: attribute {key!r} is missing")
        return default
    match = _NUMBER.fullmatch(text.strip().removesuffix("px"))
    if match is None:
        raise SvgError(f"{where}: attribute {key!r} is not a number in user units")
    return float(text.strip().removesuffix("px"))


def _to_world(points: np.ndarray, where: str) -> np.ndarray:
    """Flip y (y_world = -y_svg), drop repeats, orient counter-clockwise.

    A vertex closer than ``MERGE_TOLERANCE`` × the shape's diagonal to the previous one, or a closing vertex
    that close to the first, is dropped: Inkscape's relative coordinates are rounded, so a path drawn back to
    its start ends a hair (up to 1e-4 m in warehouse.svg) beside it, which would leave a sliver of
    self-intersection.
    """
    points = points.astype(float, copy=True)
    points[:, 1] = -points[:, 1]
    tolerance = MERGE_TOLERANCE * float(np.hypot(*(points.max(axis=0) - points.min(axis=0))))
    kept = [points[0]]
    for point in points[1:]:
        if np.hypot(*(point - kept[-1])) > tolerance:
            kept.append(point)
    while len(kept) > 1 and np.hypot(*(kept[-1] - kept[0])) <= tolerance:
        kept.pop()
    points = np.array(kept)
    if len(points) < 3:
        raise SvgError(f"{where}: a shape needs at least 3 distinct vertices to be an obstacle, got {len(points)}")
    x, y = points[:, 0], points[:, 1]
    signed_area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    if signed_area == 0.0:
        raise SvgError(f"{where}: a shape with zero area cannot be an obstacle")
    return points if signed_area > 0 else points[::-1].copy()
