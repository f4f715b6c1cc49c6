"""Motion primitives of an (x, y, heading) lattice: SBPL's ``.mprim`` text format, and generated sets.

An ``.mprim`` file gives a resolution (m per cell), a number of heading indices (optionally their angles, for
non-uniform sets) and, per primitive, the start heading index, the end pose in cells and a heading index
(``endpose_c: dx dy theta``), an integer cost multiplier and the intermediate poses ``(x m, y m, yaw rad)``
relative to the start cell's centre (the first pose is the start, the last the end). SBPL's optional
``min_turning_radius_m`` and per-primitive ``turning_radius`` lines are read and kept.

Costs are SBPL's (``EnvironmentNAVXYTHETALAT::PrecomputeActionswithCompleteMotionPrimitive``): the largest of
the driving time (length of the intermediate poses' polyline over the nominal speed) and the turning time (the
heading change at ``(π/4) / time_to_turn_45_degs`` rad/s), in milliseconds rounded up, times the multiplier.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from benchmr.data_files import DATA_DIR, checked_data_file

#: the folder of shipped ``.mprim`` files
MPRIM_DIR = DATA_DIR / "sbpl_mprim"

#: SBPL's cost unit: costs are integer milliseconds (``NAVXYTHETALAT_COSTMULT_MTOMM``)
COST_PER_SECOND = 1000


class MprimError(ValueError):
    """A malformed ``.mprim`` file (the message names the file, the line and what was expected)."""


@dataclass(frozen=True, eq=False)
class MotionPrimitive:
    """One primitive, from a lattice state with heading index ``start_heading``.

    Attributes:
        start_heading: heading index at the start.
        dx, dy: displacement of the end cell (cells).
        end_heading: heading index at the end (in ``[0, headings)``).
        cost_multiplier: SBPL's ``additionalactioncostmult``.
        poses: ``(K, 3)`` intermediate poses (m, m, rad) relative to the start cell's centre, start and end
            included.
    """

    start_heading: int
    dx: int
    dy: int
    end_heading: int
    cost_multiplier: int
    poses: np.ndarray

    @property
    def length(self) -> float:
        """Length (m) of the intermediate poses' polyline."""
        return float(np.sum(np.hypot(np.diff(self.poses[:, 0]), np.diff(self.poses[:, 1]))))

    @property
    def directions(self) -> np.ndarray:
        """+1 where the primitive drives forward (or turns in place), −1 where it reverses; one per pose."""
        steps = np.diff(self.poses[:, :2], axis=0)
        along = steps[:, 0] * np.cos(self.poses[:-1, 2]) + steps[:, 1] * np.sin(self.poses[:-1, 2])
        forward = np.where(along < -1e-12, -1.0, 1.0)
        return np.concatenate([forward[:1] if len(forward) else [1.0], forward])


@dataclass(frozen=True, eq=False)
class PrimitiveSet:
    """The primitives of one lattice: resolution (m), heading angles (rad) and primitives."""

    resolution: float
    headings: np.ndarray
    primitives: tuple[MotionPrimitive, ...]
    source: str = "generated"
    min_turning_radius: float | None = None

    @property
    def heading_count(self) -> int:
        return len(self.headings)

    def heading_index(self, yaw: float) -> int:
        """The index of the heading nearest to ``yaw`` (rad)."""
        differences = np.abs(_wrap(np.asarray(self.headings) - yaw))
        return int(np.argmin(differences))

    def costs(self, nominal_speed: float, time_to_turn_45_degs: float) -> np.ndarray:
        """SBPL's integer cost (ms) of every primitive at ``nominal_speed`` (m/s) and the in-place turn rate."""
        turn_rate = (math.pi / 4.0) / time_to_turn_45_degs
        costs = np.empty(len(self.primitives), dtype=np.int64)
        for k, primitive in enumerate(self.primitives):
            linear_time = primitive.length / nominal_speed
            turn = abs(float(_wrap(self.headings[primitive.end_heading] - self.headings[primitive.start_heading])))
            seconds = max(linear_time, turn / turn_rate)
            costs[k] = math.ceil(round(COST_PER_SECOND * seconds, 6)) * primitive.cost_multiplier
        return costs


def _wrap(angle: np.ndarray | float) -> np.ndarray:
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi


def shipped_mprim(name: str) -> Path:
    """The path of a shipped ``.mprim`` file by its file name (``unicycle_0.25.mprim``) or stem."""
    filename = name if name.endswith(".mprim") else f"{name}.mprim"
    path = MPRIM_DIR / filename
    if not path.is_file():
        names = ", ".join(sorted(p.name for p in MPRIM_DIR.glob("*.mprim")))
        raise MprimError(f"motion primitives {name!r}: no such shipped file; shipped: {names}")
    return path


def load_primitives(name_or_path: str | Path) -> PrimitiveSet:
    """Read a shipped ``.mprim`` file by name (file name or stem), or a file by path inside the folders benchmr
    reads data from (:func:`benchmr.data_files.checked_data_file`: the key ``primitives`` in messages)."""
    given = Path(name_or_path)
    if given.name == str(name_or_path) and not given.is_file():
        return read_mprim(shipped_mprim(str(name_or_path)))
    path = checked_data_file(given, "primitives", str(name_or_path))
    if not path.is_file():
        path = shipped_mprim(str(name_or_path))
    return read_mprim(path)


class _Lines:
    """The file's non-empty lines with their numbers, read one ``key: value`` at a time."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.lines = [(n + 1, line.strip()) for n, line in enumerate(path.read_text().splitlines()) if line.strip()]
        self.position = 0

    def fail(self, what: str) -> MprimError:
        if self.position < len(self.lines):
            number, _ = self.lines[self.position]  # the line itself is not quoted: no byte of the file in messages
            return MprimError(f"{self.path}: line {number}: expected {what}")
        return MprimError(f"{self.path}: truncated: expected {what} after the last line")

    def peek(self) -> str:
        return self.lines[self.position][1] if self.position < len(self.lines) else ""

    def value(self, key: str, what: str) -> list[str]:
        """The fields after ``key:`` on the next line."""
        line = self.peek()
        if not line.startswith(key + ":") and not line.startswith(key + " "):
            raise self.fail(f"'{key}: {what}'")
        fields = line[len(key) + 1:].replace(":", " ").split()
        self.position += 1
        return fields

    def numbers(self, key: str, what: str, count: int, kind: type) -> list:
        fields = self.value(key, what)
        try:
            values = [kind(v) for v in fields]
        except ValueError:
            self.position -= 1
            raise self.fail(f"'{key}: {what}'") from None
        if len(values) != count:
            self.position -= 1
            raise self.fail(f"'{key}: {what}' ({count} value{'s' if count > 1 else ''})")
        return values

    def pose(self) -> list[float]:
        fields = self.peek().split()
        try:
            values = [float(v) for v in fields]
        except ValueError:
            values = []
        if len(values) != 3:
            raise self.fail("an intermediate pose 'x y theta'")
        self.position += 1
        return values


def read_mprim(path: str | Path) -> PrimitiveSet:
    """Parse an SBPL ``.mprim`` file; raises :class:`MprimError` with the file, line and what was expected."""
    path = Path(path)
    try:
        lines = _Lines(path)
    except (OSError, UnicodeDecodeError) as error:
        raise MprimError(f"{path}: cannot read motion primitives: {error}") from None
    (resolution,) = lines.numbers("resolution_m", "<metres per cell>", 1, float)
    if not (math.isfinite(resolution) and resolution > 0):
        lines.position -= 1
        raise lines.fail("a resolution > 0")
    min_radius = None
    if lines.peek().startswith("min_turning_radius_m"):
        (min_radius,) = lines.numbers("min_turning_radius_m", "<metres>", 1, float)
    (count,) = lines.numbers("numberofangles", "<number of headings>", 1, int)
    if count < 1:
        lines.position -= 1
        raise lines.fail("a number of headings >= 1")
    headings = 2.0 * math.pi * np.arange(count) / count
    if lines.peek().startswith("angle"):
        for k in range(count):
            index, angle = lines.numbers("angle", "<index> <radians>", 2, float)
            if int(index) != k:
                lines.position -= 1
                raise lines.fail(f"'angle:{k} <radians>'")
            headings[k] = angle
    (total,) = lines.numbers("totalnumberofprimitives", "<number of primitives>", 1, int)
    primitives = []
    for k in range(total):
        lines.numbers("primID", f"<id> (primitive {k + 1} of {total})", 1, int)
        (start,) = lines.numbers("startangle_c", "<heading index>", 1, int)
        dx, dy, end = lines.numbers("endpose_c", "<dx> <dy> <heading index>", 3, int)
        (multiplier,) = lines.numbers("additionalactioncostmult", "<integer>", 1, int)
        if lines.peek().startswith("turning_radius"):
            lines.numbers("turning_radius", "<metres>", 1, float)
        (pose_count,) = lines.numbers("intermediateposes", "<number of poses>", 1, int)
        if pose_count < 1:
            lines.position -= 1
            raise lines.fail("at least one intermediate pose")
        poses = np.array([lines.pose() for _ in range(pose_count)], dtype=float)
        if not 0 <= start < count:
            raise MprimError(f"{path}: primitive {k}: start heading {start} is outside [0, {count})")
        primitives.append(MotionPrimitive(start, dx, dy, end % count, multiplier, poses))
    if lines.position != len(lines.lines):
        raise lines.fail("the end of the file")
    return PrimitiveSet(resolution, headings, tuple(primitives), str(path), min_radius)


def write_mprim(primitives: PrimitiveSet, path: str | Path) -> None:
    """Write a primitive set in SBPL's ``.mprim`` format (uniform headings; angles are not written)."""
    out = [f"resolution_m: {primitives.resolution:.6f}", f"numberofangles: {primitives.heading_count}",
           f"totalnumberofprimitives: {len(primitives.primitives)}"]
    for k, primitive in enumerate(primitives.primitives):
        out += [f"primID: {k}", f"startangle_c: {primitive.start_heading}",
                f"endpose_c: {primitive.dx} {primitive.dy} {primitive.end_heading}",
                f"additionalactioncostmult: {primitive.cost_multiplier}",
                f"intermediateposes: {len(primitive.poses)}"]
        out += [f"{x:.4f} {y:.4f} {yaw:.4f}" for x, y, yaw in primitive.poses]
    Path(path).write_text("\n".join(out) + "\n")


#: SBPL's genmprim_unicycle.m cost multipliers
FORWARD_MULTIPLIER, BACKWARD_MULTIPLIER, TURN_MULTIPLIER, IN_PLACE_MULTIPLIER = 1, 5, 2, 5


def _straight_step(heading: float, longest: int = 3) -> tuple[int, int]:
    """The shortest integer cell step closest in direction to ``heading`` (at most ``longest`` cells a side)."""
    best: tuple[float, float, int, int] | None = None
    for dx in range(-longest, longest + 1):
        for dy in range(-longest, longest + 1):
            if dx == 0 and dy == 0:
                continue
            error = abs(float(_wrap(math.atan2(dy, dx) - heading)))
            candidate = (round(error, 9), math.hypot(dx, dy), dx, dy)
            if best is None or candidate < best:
                best = candidate
    assert best is not None
    return best[2], best[3]


def _arc_to(start: float, end: float, targets: np.ndarray, radius: float) -> tuple[int, np.ndarray] | None:
    """The shortest arc (radius ≥ ``radius``) plus straight (either order) from heading ``start`` at the origin
    to heading ``end`` at one of the ``(M, 2)`` ``targets`` (m): (index of that target, (K, 3) poses sampled at
    most 0.01 m apart), or ``None`` when none is reachable."""
    turn = float(_wrap(end - start))
    arc = np.array([math.sin(end) - math.sin(start), math.cos(start) - math.cos(end)])
    best: tuple[float, int, float, float, bool] | None = None
    for arc_first in (True, False):
        line = np.array([math.cos(end), math.sin(end)]) if arc_first else np.array([math.cos(start), math.sin(start)])
        det = arc[0] * line[1] - arc[1] * line[0]
        if abs(det) < 1e-12:
            continue
        rho = (targets[:, 0] * line[1] - targets[:, 1] * line[0]) / det  # Cramer's rule for ρ·arc + l·line = D
        straight = (arc[0] * targets[:, 1] - arc[1] * targets[:, 0]) / det
        ok = (straight >= -1e-9) & (rho * turn > 0) & (np.abs(rho) >= radius - 1e-9)
        if not ok.any():
            continue
        lengths = np.where(ok, np.abs(rho * turn) + np.maximum(straight, 0.0), np.inf)
        k = int(np.argmin(lengths))
        if best is None or lengths[k] < best[0]:
            best = (float(lengths[k]), k, float(rho[k]), max(float(straight[k]), 0.0), arc_first)
    if best is None:
        return None
    length, k, rho, straight, arc_first = best
    return k, _arc_poses(start, turn, rho, straight, arc_first, length)


def _arc_poses(start: float, turn: float, rho: float, straight: float, arc_first: bool, length: float) -> np.ndarray:
    distance = np.linspace(0.0, length, max(10, math.ceil(length / 0.01) + 1))
    arc_length = abs(rho * turn)
    if arc_first:
        along_arc, along_line = np.minimum(distance, arc_length), np.maximum(distance - arc_length, 0.0)
        heading = start + turn * along_arc / arc_length
        x = rho * (np.sin(heading) - math.sin(start)) + along_line * np.cos(heading)
        y = rho * (math.cos(start) - np.cos(heading)) + along_line * np.sin(heading)
    else:
        along_line, along_arc = np.minimum(distance, straight), np.maximum(distance - straight, 0.0)
        heading = start + turn * along_arc / arc_length
        x = along_line * math.cos(start) + rho * (np.sin(heading) - math.sin(start))
        y = along_line * math.sin(start) + rho * (math.cos(start) - np.cos(heading))
    return np.stack([x, y, heading], axis=1)


def _line_poses(dx: float, dy: float, heading: float, count: int = 10) -> np.ndarray:
    t = np.linspace(0.0, 1.0, count)[:, None]
    return np.hstack([t * dx, t * dy, np.full((count, 1), heading)])


def generate_primitives(turning_radius: float, resolution: float, headings: int = 16, forward: bool = True,
                        backward: bool = True, turn_in_place: bool = True, long_straight_m: float | None = None
                        ) -> PrimitiveSet:
    """A unicycle-like primitive set for a turning radius (m), a resolution (m per cell) and a number of
    uniform headings, in SBPL's layout: per heading a short and a long straight (forward), one arc to each
    neighbouring heading (radius ≥ ``turning_radius``: the shortest arc-plus-straight reaching a lattice point
    exactly at the new heading), a short straight backward and a turn in place to each neighbouring heading.
    Multipliers as SBPL's ``genmprim_unicycle.m`` (1 forward, 2 turning, 5 backward and in place).

    Args:
        long_straight_m: length of the long straight (m); default max(turning radius, 8 cells).
    """
    if not (turning_radius > 0 and resolution > 0 and headings >= 4):
        raise ValueError(f"primitives: turning_radius and resolution must be > 0 and headings >= 4, got "
                         f"{turning_radius}, {resolution}, {headings}")
    if not (forward or backward or turn_in_place):
        raise ValueError("primitives: at least one of forward, backward and turn_in_place must be on")
    angles = 2.0 * math.pi * np.arange(headings) / headings
    long_length = long_straight_m if long_straight_m is not None else max(turning_radius, 8 * resolution)
    primitives: list[MotionPrimitive] = []
    for k, theta in enumerate(angles):
        step = _straight_step(theta)
        step_length = math.hypot(*step) * resolution
        if forward:
            primitives.append(MotionPrimitive(k, step[0], step[1], k, FORWARD_MULTIPLIER,
                                              _line_poses(step[0] * resolution, step[1] * resolution, theta)))
            times = max(2, math.ceil(long_length / step_length))
            primitives.append(MotionPrimitive(k, times * step[0], times * step[1], k, FORWARD_MULTIPLIER,
                                              _line_poses(times * step[0] * resolution, times * step[1] * resolution,
                                                          theta)))
            reach = math.ceil((turning_radius * 2.0 * math.pi / headings + 4 * resolution) / resolution) + 2
            span = np.arange(-reach, reach + 1)
            cells = np.stack(np.meshgrid(span, span), axis=-1).reshape(-1, 2)
            cells = cells[np.any(cells != 0, axis=1)]
            for side in (1, -1):
                end = (k + side) % headings
                found = _arc_to(theta, theta + side * 2 * math.pi / headings, cells * resolution, turning_radius)
                if found is None:
                    raise ValueError(f"primitives: no arc of radius >= {turning_radius} m reaches a lattice point "
                                     f"from heading {k} to {end} within {reach} cells")
                dx, dy = (int(v) for v in cells[found[0]])
                primitives.append(MotionPrimitive(k, dx, dy, end, TURN_MULTIPLIER, found[1]))
        if backward:
            primitives.append(MotionPrimitive(k, -step[0], -step[1], k, BACKWARD_MULTIPLIER,
                                              _line_poses(-step[0] * resolution, -step[1] * resolution, theta)))
        if turn_in_place:
            for side in (1, -1):
                end = (k + side) % headings
                poses = np.zeros((10, 3))
                poses[:, 2] = theta + np.linspace(0.0, side * 2 * math.pi / headings, 10)
                primitives.append(MotionPrimitive(k, 0, 0, end, IN_PLACE_MULTIPLIER, poses))
    return PrimitiveSet(float(resolution), angles, tuple(primitives), f"generated (turning radius {turning_radius} m)",
                        float(turning_radius))
