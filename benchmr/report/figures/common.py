"""What the figures share: the data they are drawn from (:class:`ReportData`), :class:`FigureSkipped`, planner
colours, grouping and axis helpers, metric labels (from :mod:`benchmr.metrics.definitions`) and
:func:`save_figure`."""

from __future__ import annotations

import json
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
from matplotlib import colormaps, rc_context
from matplotlib.axis import Axis, XAxis
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullFormatter, ScalarFormatter

from benchmr.metrics import definitions
from benchmr.records import read_record
from benchmr.report.runs_table import planner_choices, swept_parameters, variant_view, varying

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from benchmr.environments.base import Environment


#: the most panels, rows of panels or groups of boxes a figure draws along one dimension (the rest: a note)
MAX_FACETS = 6
#: resolution of the PNG files (dots per inch); the PDF files are vector graphics
PNG_DPI = 120


def metric_label(name: str) -> str:
    """The axis or legend label of a metric, with its unit (from :mod:`benchmr.metrics.definitions`)."""
    return definitions.metric(name).label


def is_count(name: str) -> bool:
    """Whether a metric is a whole number (drawn with integer ticks)."""
    return definitions.metric(name).type == "int"


class FigureSkipped(Exception):
    """The data cannot support a figure; the message says why."""


@dataclass
class ReportData:
    """What a figure is drawn from: the runs and progress tables and the sweep folder the records are in.

    ``notes`` collects remarks a figure makes about itself (what it pooled, what it could not draw), for the
    report's index. Environments rebuilt from a record's config are cached per distinct environment config.
    """

    runs: pd.DataFrame
    progress: pd.DataFrame
    sweep_dir: Path
    notes: list[str] = field(default_factory=list)
    width: float | None = None  # in: the width the figure is drawn for (one or two columns); None: its own
    _environments: dict[str, tuple[Environment | None, str]] = field(default_factory=dict, repr=False)

    def record(self, relative_path: str) -> dict[str, Any]:
        """The record at ``relative_path`` (relative to the sweep folder), read and validated."""
        return read_record(self.sweep_dir / relative_path)

    def environment(self, record: dict[str, Any]) -> tuple[Environment | None, str]:
        """The environment a record ran in, rebuilt from its config, or ``(None, why it could not be)``."""
        config = record["config"]
        key = json.dumps(config.get("env"), sort_keys=True, default=str)
        if key not in self._environments:
            self._environments[key] = _rebuild_environment(record)
        return self._environments[key]


def _rebuild_environment(record: dict[str, Any]) -> tuple[Environment | None, str]:
    """Build the record's environment from its ``config.env`` node, as :func:`benchmr.run.compose_scenario` does
    (the start and goal are taken from the record, so the robot and the start/goal search are not needed)."""
    from omegaconf import OmegaConf

    from benchmr.components import build

    try:
        environment = build(OmegaConf.create(record["config"]["env"]), "env", record["components"]["env"]["name"])
    except Exception as exc:  # any failure to rebuild only costs the map backdrop
        return None, f"{type(exc).__name__}: {exc}"
    return environment, ""


FigureFunction = Callable[[ReportData], Figure]
#: the narrowest a panel is made when a figure's panels are reflowed to a column's width (inches)
MIN_PANEL_WIDTH = 1.7


def legend_columns(data: ReportData, wanted: int, entries: Sequence[str] = ()) -> int:
    """Columns of a legend: ``wanted`` for the figure's own width; for ``data.width`` (a paper column), as many as
    fit that width, at a generous 0.075 in per character of the longest entry plus 0.5 in for its mark."""
    if data.width is None:
        return wanted
    longest = max((len(entry) for entry in entries), default=12)
    return max(1, min(wanted, int(data.width // (0.075 * longest + 0.5))))


def panel_columns(data: ReportData, wanted: int, panel_width: float,
                  least: float = MIN_PANEL_WIDTH) -> tuple[int, float]:
    """(columns of panels, each panel's width in inches): ``wanted`` columns of ``panel_width`` for the figure's own
    width; for ``data.width`` (a paper column), as many columns of at least ``least`` inches as fit (at most
    ``wanted``), sharing that width."""
    if data.width is None:
        return wanted, panel_width
    columns = max(1, min(wanted, int(data.width // min(panel_width, least))))
    while columns > 1 and data.width / columns < least:
        columns -= 1
    return columns, data.width / columns


@contextmanager
def quiet_seaborn() -> Iterator[None]:
    """Silence the deprecation warnings seaborn 0.13 triggers in newer matplotlib (boxplot's ``vert=``)."""
    with warnings.catch_warnings():
        for category in (DeprecationWarning, PendingDeprecationWarning):
            warnings.filterwarnings("ignore", message=r".*\bvert\b", category=category)
        yield


#: an RGBA colour
Colour = tuple[float, float, float, float]


def planner_colours(planners: Sequence[str]) -> dict[str, Colour]:
    """One colour per planner (sorted by name), the same in every figure of a report."""
    names = sorted(set(planners))
    cmap = colormaps["tab10" if len(names) <= 10 else "tab20"]
    return {name: _rgba(cmap(i % cmap.N)) for i, name in enumerate(names)}


def _rgba(value: Sequence[float]) -> Colour:
    red, green, blue, alpha = (float(v) for v in value)
    return (red, green, blue, alpha)


def planner_handles(colours: dict[str, Colour]) -> list[Patch]:
    return [Patch(facecolor=colour, edgecolor="black", linewidth=0.5, label=name) for name, colour in colours.items()]


def require_runs(data: ReportData) -> pd.DataFrame:
    raw = variant_view(data.runs, "raw")
    if raw.empty:
        raise FigureSkipped("no run counts (every run ended invalid_scenario or error)")
    return raw


def found_rows(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["found"].fillna(False).astype(bool)]


def grouped(frame: pd.DataFrame, keys: list[str]) -> dict[tuple[Any, ...], pd.DataFrame]:
    """The rows of ``frame`` by the values of ``keys`` (always tuples)."""
    return {key if isinstance(key, tuple) else (key,): rows for key, rows in frame.groupby(keys)}


def both_true(frame: pd.DataFrame, first: str, second: str) -> pd.Series:
    """Rows where two nullable boolean columns are both true (missing counts as false)."""
    return frame[first].fillna(False).astype(bool) & frame[second].fillna(False).astype(bool)


def value_text(value: Any) -> str:
    """A parameter value, short: ``50`` for 50.0, ``0.1`` for 0.1, ``True`` for True."""
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, int | float | np.integer | np.floating):
        number = float(value)
        return str(int(number)) if number.is_integer() else f"{number:g}"
    return str(value)


def tidy_value_axis(ax: Axes, values: np.ndarray, integer: bool = False) -> None:
    """Readable value ticks: no offset notation, a visible range for a constant metric, integers for counts."""
    finite = values[np.isfinite(values)]
    if len(finite) and np.ptp(finite) <= 1e-9 * max(1.0, float(np.abs(finite).max())):
        centre = float(np.median(finite))
        if integer:  # integer ticks either side (0 and 1 for a constant 0)
            ax.set_ylim(*((-0.5, 1.5) if centre == 0.0 else (centre - 1.0, centre + 1.0)))
        else:
            half = 0.5 if centre == 0.0 else 0.05 * abs(centre)
            ax.set_ylim(centre - half, centre + half)
    formatter = ax.yaxis.get_major_formatter()
    if isinstance(formatter, ScalarFormatter):
        formatter.set_useOffset(False)
    if integer:
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))


def choose_facet(rows: pd.DataFrame) -> tuple[str | None, list[str]]:
    """The column to facet by (the first that varies of steer, smoother, objective, a planner's categorical
    parameter such as its sampler, env, a swept env parameter, robot) and the other varying ones (pooled in each
    facet)."""
    candidates = ["steer", "smoother", "objective", *planner_choices(rows), "env", *swept_parameters(rows), "robot"]
    varied = [c for c in candidates if varying(rows, c)]
    return (varied[0] if varied else None), varied[1:]


#: figure widths of an IEEE paper (inches), by the name ``benchmr-report --width`` takes: one column, two columns
COLUMN_WIDTHS = {"one": 3.5, "two": 7.16}
#: the least a figure's height is scaled by when it is narrowed to a column (its panels keep room for their labels)
MIN_HEIGHT_SCALE = 0.6
#: matplotlib settings every figure file is written with (one place): TrueType (Type 42) fonts in PDF and
#: PostScript, never Type 3 (which IEEE's PDF checker refuses)
FILE_SETTINGS: dict[Any, Any] = {"pdf.fonttype": 42, "ps.fonttype": 42}


def log_time_axis(axis: Axis) -> None:
    """A logarithmic axis of times: major ticks labelled as plain numbers (``0.01``, ``0.1``, ``1``: no mathtext,
    which costs a second to set up per drawing process), minor ticks at 2 and 5 × 10^k only and unlabelled (labels
    of 2, 3, ... 9 × 10^k crowd a narrow panel, and each tick costs drawing time)."""
    if isinstance(axis, XAxis):
        axis.axes.set_xscale("log")
    else:
        axis.axes.set_yscale("log")
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    axis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
    axis.set_minor_formatter(NullFormatter())


def fit_width(figure: Figure, width: float) -> None:
    """Set ``figure``'s width to ``width`` (inches), its height scaled with it (at most its own, at least
    :data:`MIN_HEIGHT_SCALE` of it); the layout engine redistributes the panels, fonts keep their sizes."""
    natural_width, natural_height = figure.get_size_inches()
    scale = min(1.0, max(width / natural_width, MIN_HEIGHT_SCALE))
    figure.set_size_inches(width, natural_height * scale)


def save_figure(figure: Figure, folder: Path, name: str, width: float | None = None) -> list[Path]:
    """Write ``figure`` as ``<name>.png`` (:data:`PNG_DPI`) and ``<name>.pdf`` into ``folder`` with
    :data:`FILE_SETTINGS` (TrueType fonts); ``width`` (inches, e.g. a :data:`COLUMN_WIDTHS` value) resizes it
    first. Return the paths.

    The layout is computed once, for the PNG; the PDF reuses it (the layout engine is switched off after the
    first save), which saves a third of the time of writing both.
    """
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / f"{name}.png", folder / f"{name}.pdf"]
    if width is not None:
        from benchmr.report.figures.fitting import fit_texts

        fit_width(figure, width)
        fit_texts(figure)  # narrowed: labels wrapped or made smaller until none overlaps or leaves the figure
    with rc_context(FILE_SETTINGS):
        figure.savefig(paths[0], dpi=PNG_DPI)
        figure.set_layout_engine("none")
        figure.savefig(paths[1])
    return paths


#: units a config file's comment may start with (``corridor_radius: 5    # cells; ...``)
PARAMETER_UNITS = ("m", "s", "rad", "cells", "cell", "1/m", "m/s", "deg", "m²")
#: comment words that mean a dimensionless quantity
DIMENSIONLESS_WORDS = ("fraction", "probability", "share", "ratio")


def parameter_unit(column: str, options: Sequence[str]) -> str | None:
    """The unit of a component parameter ``<group>.<key>`` (``env.corridor_radius``), read from the comment after
    the key in the YAML file of each option of the group (``conf/env/random_indoor.yaml``: ``# cells``): the
    first unit found, ``"1"`` for a fraction or probability, ``None`` where no file says."""
    from benchmr.components import config_file

    group, _, key = column.partition(".")
    for option in options:
        path = config_file(group, str(option))
        if path is None:
            continue
        for line in path.read_text().splitlines():
            if not line.startswith(f"{key}:") or "#" not in line:
                continue
            comment = line.split("#", 1)[1].strip()
            first = comment.replace(",", " ").replace(";", " ").split()
            if first and first[0] in PARAMETER_UNITS:
                return first[0]
            if first and first[0] in DIMENSIONLESS_WORDS:
                return "1"
    return None


def parameter_label(column: str, runs: pd.DataFrame) -> str:
    """An axis label for a swept parameter with its unit: ``env.corridor_radius (cells)``."""
    group = column.partition(".")[0]
    options = sorted(runs[group].dropna().astype(str).unique()) if group in runs.columns else []
    unit = parameter_unit(column, options)
    return column if unit in (None, "1") else f"{column} ({unit})"
