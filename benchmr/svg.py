"""Reading obstacle polygons (and robot footprints) from SVG files.

Coordinates: the SVG's user units are taken as metres, after every ``transform`` (of the element and of each
enclosing ``<g>``) has been applied. The root element's ``width``/``height``/``viewBox`` are ignored: the shipped
Inkscape files have a viewBox equal to their size in mm, so one user unit is one "mm" of the drawing, which
Bench-MR (and benchmr) read as one metre. SVG's y axis points down; as in Bench-MR the world's y is its negation,
``y_world = -y_svg``, so that y points up. Every polygon is returned counter-clockwise in the world frame,
without a repeated closing vertex.

Supported shapes: ``<path>`` (straight segments only: M/m, L/l, H/h, V/v, Z/z, with implicit line-tos after a
move and numbers separated by commas or spaces, exponents allowed), ``<polygon>``, ``<polyline>`` (closed, as its
fill would be) and ``<rect>`` (``rx``/``ry`` are ignored: a rounded rectangle becomes its sharp-cornered
rectangle, which contains it). Curves (C/S/Q/T/A) and the shapes ``<circle>``, ``<ellipse>``, ``<line>`` and
``<use>`` are rejected with a ``ValueError`` naming the file and the element's id rather than approximated.
Each subpath of a ``<path>`` becomes its own polygon (holes are not supported). Elements inside ``<defs>``,
``<clipPath>``, ``<mask>``, ``<marker>``, ``<pattern>``, ``<symbol>`` and ``<metadata>`` are not drawn and are
skipped, as are text and images.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

SVG_NAMESPACE = "http://www.w3.org/2000/svg"

_NOT_RENDERED = {"defs", "clipPath", "mask", "marker", "pattern", "symbol", "metadata", "title", "desc", "style"}
_UNSUPPORTED_SHAPES = {"circle", "ellipse", "line", "use"}
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_PATH_TOKEN = re.compile(r"([A-Za-z])|([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|([\s,]+)|(.)", re.DOTALL)
_TRANSFORM = re.compile(r"\s*([A-Za-z]+)\s*\(([^)]*)\)\s*,?")
_CURVES = set("CcSsQqTtAa")
#: relative distance (a fraction of a shape's diagonal) under which consecutive vertices are merged
MERGE_TOLERANCE = 1e-5
_LINE_COMMANDS = set("MmLlHhVvZz")


class SvgError(ValueError):
    """An SVG file that benchmr cannot read as obstacle polygons."""


def load_svg_polygons(path: str | Path) -> list[np.ndarray]:
    """All obstacle polygons of an SVG file, in document order, as ``(K, 2)`` float arrays (m, y up).

    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` (naming the file) for a file that is not
    XML, is not an SVG, holds an unsupported element or curve, or holds no polygon at all.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such SVG file")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        raise SvgError(f"{path}: not a readable XML file ({error})") from error
    if _local_name(root.tag) != "svg":
        raise SvgError(f"{path}: the root element is not an <svg>: expected <svg>")
    polygons: list[np.ndarray] = []
    _collect(root, np.eye(3), path, polygons)
    if not polygons:
        raise SvgError(f"{path}: no obstacle found (expected <path>, <polygon>, <polyline> or <rect> elements)")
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


def parse_path_data(d: str, where: str = "path") -> list[np.ndarray]:
    """The subpaths of an SVG path's ``d`` attribute as ``(K, 2)`` arrays in SVG user coordinates (y down).

    Only straight segments are read (M, L, H, V, Z in absolute and relative form); a curve command raises
    ``ValueError`` naming ``where``. Subpaths are returned as drawn, closed or not.
    """
    tokens = _tokenize_path(d, where)
    subpaths: list[list[tuple[float, float]]] = []
    current: list[tuple[float, float]] | None = None
    x = y = 0.0
    start_x = start_y = 0.0
    index = 0
    command = ""
    while index < len(tokens):
        token = tokens[index]
        if isinstance(token, str):
            command = token
            index += 1
            if command in "Zz":
                if current is not None:
                    x, y = start_x, start_y
                current = None
                continue
        elif not command:
            raise SvgError(f"{where}: path data must start with a move command (M or m), got a number")
        elif command in "Zz":
            raise SvgError(f"{where}: numbers after a close command (Z/z) in the path data")
        arity = 1 if command in "HhVv" else 2
        operands = tokens[index : index + arity]
        if len(operands) < arity or not all(isinstance(v, float) for v in operands):
            raise SvgError(f"{where}: command {command!r} needs {arity} number(s) in the path data")
        values = [float(v) for v in operands]
        index += arity
        relative = command.islower()
        if command in "Mm":
            dx, dy = values
            # a relative move opening the path is relative to (0, 0), i.e. absolute, as SVG specifies
            x, y = (x + dx, y + dy) if relative else (dx, dy)
            current = [(x, y)]
            subpaths.append(current)
            start_x, start_y = x, y
            command = "l" if relative else "L"
            continue
        if command in "Ll":
            dx, dy = values
            x, y = (x + dx, y + dy) if relative else (dx, dy)
        elif command in "Hh":
            x = x + values[0] if relative else values[0]
        else:
            y = y + values[0] if relative else values[0]
        if current is None:
            current = [(start_x, start_y)]
            subpaths.append(current)
        current.append((x, y))
    return [np.array(points, dtype=float) for points in subpaths]


def _tokenize_path(d: str, where: str) -> list[str | float]:
    tokens: list[str | float] = []
    for match in _PATH_TOKEN.finditer(d):
        letter, number, _, other = match.groups()
        if letter is not None:
            if letter in _CURVES:
                raise SvgError(
                    f"{where}: curve command {letter!r} is not supported (benchmr reads straight segments only; "
                    "convert curves to line segments, e.g. Inkscape's Extensions > Modify Path > Flatten Beziers)"
                )
            if letter not in _LINE_COMMANDS:
                raise SvgError(f"{where}: unknown path command {letter!r}")
            tokens.append(letter)
        elif number is not None:
            tokens.append(float(number))
        elif other is not None:
            raise SvgError(f"{where}: unexpected character in the path data (expected M, L, H, V, Z and numbers)")
    return tokens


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


def _collect(element: ET.Element, parent: np.ndarray, path: Path, polygons: list[np.ndarray]) -> None:
    for child in element:
        if not _is_svg_element(child.tag):
            continue
        name = _local_name(child.tag)
        if name in _NOT_RENDERED:
            continue
        where = f"{path}: {_describe(child)}"
        transform = child.get("transform")
        matrix = parent @ parse_transform(transform, where) if transform else parent
        if name in ("g", "a", "svg", "switch"):
            _collect(child, matrix, path, polygons)
            continue
        if name in _UNSUPPORTED_SHAPES:
            raise SvgError(f"{where}: <{name}> is not supported (use <path>, <polygon>, <polyline> or <rect>)")
        for outline in _shape_outlines(child, name, where):
            polygons.append(_to_world(outline, matrix, where))


def _shape_outlines(element: ET.Element, name: str, where: str) -> list[np.ndarray]:
    if name == "path":
        d = element.get("d")
        if d is None or not d.strip():
            raise SvgError(f"{where}: a <path> without path data (attribute 'd')")
        return parse_path_data(d, where)
    if name in ("polygon", "polyline"):
        values = [float(v) for v in _NUMBER.findall(element.get("points", ""))]
        if len(values) % 2:
            raise SvgError(f"{where}: attribute 'points' holds an odd count of numbers ({len(values)})")
        return [np.array(values, dtype=float).reshape(-1, 2)]
    if name == "rect":
        x, y = _length(element, "x", where, 0.0), _length(element, "y", where, 0.0)
        width, height = _length(element, "width", where, None), _length(element, "height", where, None)
        if width <= 0 or height <= 0:
            raise SvgError(f"{where}: a <rect> needs width > 0 and height > 0, got {width} × {height}")
        return [np.array([[x, y], [x + width, y], [x + width, y + height], [x, y + height]], dtype=float)]
    return []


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


def _to_world(outline: np.ndarray, matrix: np.ndarray, where: str) -> np.ndarray:
    """Apply the element's transform, flip y (y_world = -y_svg), drop repeats, orient counter-clockwise.

    A vertex closer than ``MERGE_TOLERANCE`` × the shape's diagonal to the previous one, or a closing vertex
    that close to the first, is dropped: Inkscape's relative coordinates are rounded, so a path drawn back to
    its start ends a hair (up to 1e-4 m in warehouse.svg) beside it, which would leave a sliver of
    self-intersection.
    """
    homogeneous = np.column_stack([outline, np.ones(len(outline))])
    points = (homogeneous @ matrix.T)[:, :2]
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
