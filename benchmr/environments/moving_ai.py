"""Moving AI city grids (Sturtevant 2012): ``.map`` occupancy files and ``.scen`` start/goal scenarios.

Formats (https://movingai.com/benchmarks/formats.html):

* ``.map``: the header lines ``type octile``, ``height H``, ``width W``, ``map``, then H rows of W terrain
  characters. Passability for a ground robot, as the format defines the terrain: ``.`` and ``G`` (ground) and
  ``S`` (swamp, passable from regular terrain) are free; ``@`` and ``O`` (out of bounds), ``T`` (trees) and
  ``W`` (water, passable only from water, i.e. not for a ground robot) are blocked. (Bench-MR blocked every
  character but ``.``; the shipped street maps hold only ``.`` and ``@``, so both rules agree on them.)
* ``.scen``: a ``version 1`` line, then one problem a row: ``bucket map width height start_x start_y goal_x
  goal_y optimal_length`` (tab-separated). x is the column and y the row counted from the top-left cell; the
  optimal length is that of the 8-connected path with cost 1 straight and sqrt(2) diagonal, no corner cutting.

Coordinates: benchmr's grids have y up, so file row r becomes grid row H-1-r (pictures look like the map) and a
cell (x, y) of the files has its centre at ((x + 0.5)·cell_size, (H - 1 - y + 0.5)·cell_size) metres. With
``border=True`` the map is padded by one blocked cell on each side (every map cell stays as it is) and all
positions shift by one cell.

Selecting scenarios: ``env.scenario=N`` takes row N of the ``.scen`` file, counted from 0 after the version
line, negative from the end (-1 is the last row); with ``env.bucket=B`` N counts within that bucket. Several
rows are a sweep over ``env.scenario``, e.g. Bench-MR's last five rows of Berlin_0_256::

    benchmr --multirun env=moving_ai env.scenario='range(-5,0)'

Maps shipped without a scenario file (Boston_2_512, NewYork_1_512) need explicit ``env.start`` and
``env.goal`` poses; they then have no reference length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from benchmr.data_files import checked_data_file, resolve_data_file
from benchmr.environments.grid import GridEnvironment
from benchmr.geometry import Pose

DATA_FOLDER = "moving_ai_scenarios"

#: terrain characters of the Moving AI format and whether a ground robot may drive on them
TERRAIN_PASSABLE: dict[str, bool] = {
    ".": True,
    "G": True,
    "S": True,
    "@": False,
    "O": False,
    "T": False,
    "W": False,
}


@dataclass(frozen=True, eq=False)
class MovingAiMap:
    """A parsed ``.map`` file.

    Attributes:
        path: the file read.
        terrain: ``(H, W)`` array of terrain characters (``"U1"``), in file order (row 0 = top line).
        passable: ``(H, W)`` bool array, in file order, True where a ground robot may drive.
    """

    path: Path
    terrain: np.ndarray
    passable: np.ndarray

    @property
    def height(self) -> int:
        return int(self.passable.shape[0])

    @property
    def width(self) -> int:
        return int(self.passable.shape[1])

    def occupancy(self) -> np.ndarray:
        """The ``(H, W)`` occupancy grid with row 0 at y = 0 (the file's bottom line first), True = blocked."""
        return np.ascontiguousarray(~self.passable[::-1])


@dataclass(frozen=True)
class MovingAiScenario:
    """One row of a ``.scen`` file: ``index`` counts the rows from 0 after the version line, ``line`` is its
    line number in the file (from 1)."""

    index: int
    line: int
    bucket: int
    map_name: str
    width: int
    height: int
    start_x: int
    start_y: int
    goal_x: int
    goal_y: int
    optimal_length: float


def read_map(path: str | Path) -> MovingAiMap:
    """Parse a Moving AI ``.map`` file strictly; raises ``ValueError`` naming the file and the problem."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such Moving AI map file")
    lines = path.read_text(encoding="ascii", errors="replace").splitlines()
    header = _read_map_header(path, lines)
    height, width = header
    rows = lines[4 : 4 + height]
    if len(rows) < height:
        raise ValueError(f"{path}: truncated map: the header says height {height} but only {len(rows)} rows follow")
    extra = [number for number, line in enumerate(lines[4 + height :], start=5 + height) if line.strip()]
    if extra:
        raise ValueError(f"{path}: line {extra[0]}: more map rows than the header's height {height}")
    for number, row in enumerate(rows, start=5):
        if len(row) != width:
            raise ValueError(f"{path}: line {number}: a map row of {len(row)} characters, expected width {width}")
    terrain = np.array([list(row) for row in rows], dtype="U1").reshape(height, width)
    known = np.isin(terrain, list(TERRAIN_PASSABLE))
    if not known.all():
        bad_row, bad_col = (int(v) for v in np.argwhere(~known)[0])
        raise ValueError(
            f"{path}: line {bad_row + 5}, column {bad_col + 1}: unknown terrain character "
            f"(expected one of {' '.join(TERRAIN_PASSABLE)})"
        )
    passable_chars = [char for char, passable in TERRAIN_PASSABLE.items() if passable]
    return MovingAiMap(path=path, terrain=terrain, passable=np.isin(terrain, passable_chars))


def _read_map_header(path: Path, lines: list[str]) -> tuple[int, int]:
    """Check the four header lines; returns (height, width)."""
    if len(lines) < 4:
        raise ValueError(f"{path}: truncated map header: expected 'type', 'height', 'width' and 'map' lines")
    expected = ("type", "height", "width", "map")
    fields = [line.split() for line in lines[:4]]
    for number, (words, key) in enumerate(zip(fields, expected, strict=True), start=1):
        arity = 1 if key == "map" else 2
        if len(words) != arity or words[0] != key:
            wanted = key if key == "map" else f"{key} <value>"
            raise ValueError(f"{path}: line {number}: expected '{wanted}'")
    if fields[0][1] != "octile":
        raise ValueError(f"{path}: line 1: expected 'type octile' (benchmr reads octile maps only)")
    sizes = []
    for number, key in ((2, "height"), (3, "width")):
        value = fields[number - 1][1]
        if not value.isdigit() or int(value) <= 0:
            raise ValueError(f"{path}: line {number}: {key} must be a positive integer")
        sizes.append(int(value))
    return sizes[0], sizes[1]


def read_scenarios(path: str | Path) -> list[MovingAiScenario]:
    """Parse a Moving AI ``.scen`` file (version 1) strictly; raises ``ValueError`` naming file and line."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such Moving AI scenario file")
    lines = path.read_text(encoding="ascii", errors="replace").splitlines()
    if not lines or lines[0].split() not in (["version", "1"], ["version", "1.0"]):
        raise ValueError(f"{path}: line 1: expected 'version 1'")
    scenarios: list[MovingAiScenario] = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.split("\t") if "\t" in line else line.split()
        fields = [field.strip() for field in fields]
        if len(fields) != 9:
            raise ValueError(
                f"{path}: line {number}: expected 9 fields (bucket map width height start_x start_y goal_x "
                f"goal_y optimal_length), got {len(fields)}"
            )
        try:
            integers = [int(fields[i]) for i in (0, 2, 3, 4, 5, 6, 7)]
            optimal = float(fields[8])
        except ValueError:
            raise ValueError(f"{path}: line {number}: expected numbers in every field but the map name") from None
        if not (math.isfinite(optimal) and optimal >= 0):
            raise ValueError(f"{path}: line {number}: optimal_length must be finite and >= 0")
        bucket, width, height, start_x, start_y, goal_x, goal_y = integers
        scenarios.append(
            MovingAiScenario(
                index=len(scenarios),
                line=number,
                bucket=bucket,
                map_name=fields[1],
                width=width,
                height=height,
                start_x=start_x,
                start_y=start_y,
                goal_x=goal_x,
                goal_y=goal_y,
                optimal_length=optimal,
            )
        )
    if not scenarios:
        raise ValueError(f"{path}: the scenario file holds no scenario rows")
    return scenarios


def check_scenarios_match(scenarios: list[MovingAiScenario], grid: MovingAiMap, source: str | Path) -> None:
    """Raise ``ValueError`` if a row of ``source`` names another map or other dimensions than ``grid``."""
    for scenario in scenarios:
        line = scenario.line
        if Path(scenario.map_name).name != grid.path.name:
            raise ValueError(f"{source}: line {line}: the row is for another map, not {grid.path.name!r}")
        if (scenario.width, scenario.height) != (grid.width, grid.height):
            raise ValueError(
                f"{source}: line {line}: the row gives a {scenario.width} x {scenario.height} map, but "
                f"{grid.path.name} is {grid.width} x {grid.height} (width x height)"
            )


def select_scenario(
    scenarios: list[MovingAiScenario], scenario: int, bucket: int | None, source: str | Path
) -> MovingAiScenario:
    """Row ``scenario`` (negative from the end), among the rows of ``bucket`` when given."""
    rows = scenarios if bucket is None else [s for s in scenarios if s.bucket == bucket]
    if not rows:
        buckets = sorted({s.bucket for s in scenarios})
        raise ValueError(f"{source}: no scenario in bucket {bucket} (buckets {buckets[0]}..{buckets[-1]})")
    where = "" if bucket is None else f" of bucket {bucket}"
    if not -len(rows) <= scenario < len(rows):
        raise ValueError(
            f"{source}: scenario index {scenario} is out of range: the file has {len(rows)} rows{where}, "
            f"valid indices are {-len(rows)}..{len(rows) - 1}"
        )
    return rows[scenario]


def cell_centre(x: int, y: int, height: int, cell_size: float, offset_cells: int = 0) -> tuple[float, float]:
    """World position (m) of the centre of Moving AI cell (column x, row y from the top) of a map of ``height``."""
    return (
        (x + offset_cells + 0.5) * cell_size,
        (height - 1 - y + offset_cells + 0.5) * cell_size,
    )


def scenario_cells(scenario: MovingAiScenario, height: int, offset_cells: int = 0) -> tuple[tuple[int, int], ...]:
    """The ``(row, col)`` indices of the start and goal cells in the y-up occupancy grid."""
    return (
        (height - 1 - scenario.start_y + offset_cells, scenario.start_x + offset_cells),
        (height - 1 - scenario.goal_y + offset_cells, scenario.goal_x + offset_cells),
    )


def scenarios_path(map_path: Path, scenarios: str | None) -> Path | None:
    """The scenario file to use: ``scenarios`` (path or shipped name), else ``<map>.scen`` beside the map or
    shipped; ``None`` when no such default exists."""
    if scenarios is not None:
        return resolve_data_file(scenarios, DATA_FOLDER, "scenarios")
    beside = map_path.with_name(map_path.name + ".scen")
    if beside.is_file():
        return checked_data_file(beside, "scenarios", str(beside))
    try:
        return resolve_data_file(map_path.name + ".scen", DATA_FOLDER)
    except FileNotFoundError:
        return None


class MovingAiGrid(GridEnvironment):
    """A Moving AI street map with one start/goal problem of its scenario file (env ``moving_ai``).

    Args:
        map: the ``.map`` file, by path or shipped name (``Berlin_0_256.map``).
        scenarios: the ``.scen`` file, by path or shipped name; default ``<map>.scen`` beside the map or shipped.
        scenario: the row to take, counted from 0 (negative from the end); within ``bucket`` if given.
        bucket: restrict the rows to this bucket.
        cell_size: edge length (m) of one map cell.
        border: pad the map with one blocked cell on each side (so the map's edge counts as a wall for
            clearance; positions shift by one cell).
        start_yaw, goal_yaw: headings (rad) given to the scenario's start and goal (the files have none).
        start, goal: explicit ``[x, y, yaw]`` poses (m, m, rad) replacing the scenario's; both or neither.
            With them no scenario file is read and there is no reference length.
    """

    def __init__(
        self,
        map: str = "Berlin_0_256.map",
        scenarios: str | None = None,
        scenario: int = -1,
        bucket: int | None = None,
        cell_size: float = 1.0,
        border: bool = False,
        start_yaw: float = 0.0,
        goal_yaw: float = 0.0,
        start: list[float] | None = None,
        goal: list[float] | None = None,
    ) -> None:
        if not (math.isfinite(cell_size) and cell_size > 0):
            raise ValueError(f"env.cell_size must be a positive length (m), got {cell_size!r}")
        for key, value in (("scenario", scenario), ("bucket", bucket)):
            if not (value is None and key == "bucket") and (isinstance(value, bool) or not isinstance(value, int)):
                raise ValueError(f"env.{key} must be an integer (a row index or a bucket number), got {value!r}")
        if (start is None) != (goal is None):
            raise ValueError("env.start and env.goal: give both explicit poses or neither")
        map_path = resolve_data_file(map, DATA_FOLDER, "map")
        grid = read_map(map_path)
        offset = 1 if border else 0
        occupied = grid.occupancy()
        if border:
            occupied = np.pad(occupied, 1, constant_values=True)
        parameters: dict[str, Any] = {
            "map": str(map),
            "cell_size": float(cell_size),
            "border": bool(border),
        }
        row: MovingAiScenario | None = None
        start_pose: Pose | list[float] | None = start
        goal_pose: Pose | list[float] | None = goal
        if start is None or goal is None:
            scen_path = scenarios_path(map_path, scenarios)
            if scen_path is None:
                raise FileNotFoundError(
                    f"{map_path}: no scenario file {map_path.name}.scen beside the map or shipped; give one "
                    f"with env.scenarios=<path> or explicit env.start and env.goal poses"
                )
            rows = read_scenarios(scen_path)
            check_scenarios_match(rows, grid, scen_path)
            row = select_scenario(rows, scenario, bucket, scen_path)
            for label, x, y in (("start", row.start_x, row.start_y), ("goal", row.goal_x, row.goal_y)):
                if not (0 <= x < grid.width and 0 <= y < grid.height):
                    raise ValueError(f"{scen_path}: line {row.line}: the {label} cell ({x}, {y}) is off the map")
                if not grid.passable[y, x]:
                    raise ValueError(
                        f"{scen_path}: line {row.line}: the {label} cell ({x}, {y}) is not passable"
                    )
            start_pose = Pose(*cell_centre(row.start_x, row.start_y, grid.height, cell_size, offset), start_yaw)
            goal_pose = Pose(*cell_centre(row.goal_x, row.goal_y, grid.height, cell_size, offset), goal_yaw)
            parameters.update(
                scenarios=str(scenarios if scenarios is not None else scen_path.name),
                scenario=scenario,
                bucket=bucket,
                row=row.index,
                row_bucket=row.bucket,
                start_cell=[row.start_x, row.start_y],
                goal_cell=[row.goal_x, row.goal_y],
                optimal_length_cells=row.optimal_length,
            )
        super().__init__(
            occupied,
            cell_size=cell_size,
            start=start_pose,
            goal=goal_pose,
            name=map_path.stem,
            parameters=parameters,
        )
        #: the selected ``.scen`` row, ``None`` with explicit poses
        self.scenario_row = row
        self.moving_ai_map = grid
        self.reference_length = None if row is None else row.optimal_length * cell_size
