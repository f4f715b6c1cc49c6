"""The one table of metrics: every field of a record's metric block, defined once.

Everything that lists metrics is derived from :data:`METRICS`: the record schema
(:data:`benchmr.records.METRIC_BLOCK`, :func:`benchmr.records.validate_record`,
:func:`benchmr.records.empty_metrics`), the keys :func:`benchmr.metrics.evaluate` and ``benchmr-metrics`` return
(the metrics whose ``source`` is ``"path"``), the report's columns, labels and the metrics of its figures and
summary tables (``shown_in``), and the README's metric table (``python -m benchmr.metrics.table --readme``).

The derived views read :data:`METRICS` when they are used, not when they are imported, so a definition added
here (or patched in by a test) appears in all of them. To add a metric:

1. add a :class:`Metric` to :data:`METRICS` (the position is its position in records, tables and figures);
2. compute it: a ``"path"`` metric in :func:`benchmr.metrics.evaluate` (and document its formula in the
   docstring of :mod:`benchmr.metrics.formulas`), a ``"run"`` metric where :mod:`benchmr.run` fills the block;
3. regenerate the README's table: ``python -m benchmr.metrics.table --readme``;
4. bump :data:`benchmr.records.SCHEMA_VERSION` (records of the old version lack the field).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Literal, TypeVar, get_args

MetricType = Literal["bool", "int", "number"]
#: ``outcome``: did the run reach the goal, safely; ``quality``: properties of the path; ``effort``: the time and
#: work it took to produce the path
MetricKind = Literal["outcome", "quality", "effort"]
#: ``path``: computed from the path's states by :func:`benchmr.metrics.evaluate`; ``run``: measured by the run
#: (the planner's and the smoother's time and work)
MetricSource = Literal["path", "run"]
#: the report's views that pick metrics by their ``shown_in``: the box plots of the ``distributions`` figure, the
#: ``metric_vs_parameter`` figure (over exact solutions) and the summary tables (mean ± std)
ReportView = Literal["distributions", "metric_vs_parameter", "summary"]
REPORT_VIEWS: tuple[str, ...] = get_args(ReportView)
#: units that a label does not repeat in parentheses
UNITLESS = ("", "1", "count")


@dataclass(frozen=True)
class Metric:
    """One field of the metric block.

    Attributes:
        name: the key in the metric block, the runs table's column name.
        type: the JSON type of a value (``bool``, ``int`` or ``number``).
        unit: SI unit of a value (``""`` for booleans, ``"1"`` for dimensionless numbers, ``"count"``).
        label: what figures and tables call it, with the unit in parentheses (``"path length (m)"``).
        meaning: one line: what the value is.
        kind: ``outcome``, ``quality`` or ``effort`` (see :data:`MetricKind`).
        lower_is_better: True if lower values are better, False if higher ones (or True, for booleans) are,
            None where neither is (counts of checks, where the time went).
        source: ``path`` or ``run`` (see :data:`MetricSource`).
        nullable: whether a value may be null (where the metric does not apply or cannot be measured).
        shown_in: the report views that show it (see :data:`ReportView`).
        decimals: the decimals a value gets in the report's tables.
        note: one line the report's figures print beside the metric where its definition surprises a reader
            (``""`` for none).
    """

    name: str
    type: MetricType
    unit: str
    label: str
    meaning: str
    kind: MetricKind
    lower_is_better: bool | None
    source: MetricSource = "path"
    nullable: bool = True
    shown_in: tuple[ReportView, ...] = ()
    decimals: int = 2
    note: str = ""

    @property
    def schema_type(self) -> str:
        """The record schema's type declaration: ``"number|null"``, ``"bool"``, ..."""
        return self.type + ("|null" if self.nullable else "")

    @property
    def better(self) -> str:
        """Which values are better, in words: ``lower``, ``higher``, ``true`` or ``""`` (neither)."""
        if self.lower_is_better is None:
            return ""
        if self.lower_is_better:
            return "lower"
        return "true" if self.type == "bool" else "higher"


#: every metric of the metric block, in the block's order
METRICS: tuple[Metric, ...] = (
    Metric("found", "bool", "", "found",
           "the planner returned a path of at least 2 states (approximate solutions count)",
           "outcome", False, nullable=False),
    Metric("exact", "bool", "", "exact",
           "the path ends within the goal tolerance, in position and in heading",
           "outcome", False),
    Metric("collision_free", "bool", "", "collision-free",
           "no point of the robot at any pose along the path touches an obstacle: the poses, at most 0.1 cell "
           "of motion apart, re-checked with the footprint inflated by half that (the record's "
           "scenario.collision_margin), which covers every pose between them",
           "outcome", False),
    Metric("path_length", "number", "m", "path length (m)",
           "sum of the distances between consecutive evaluated states",
           "quality", True, shown_in=("distributions", "metric_vs_parameter", "summary"), decimals=2),
    Metric("max_curvature", "number", "1/m", "max curvature (1/m)",
           "largest curvature of a circle through state triples >= 0.3 m apart (Bench-MR's rule)",
           "quality", True, shown_in=("distributions", "summary"), decimals=3,
           note="a cusp (a change of driving direction) counts as a large curvature: Bench-MR's definition"),
    Metric("normalized_curvature", "number", "1", "normalized curvature",
           "sum over the same triples of curvature times the triple's two side lengths (Bench-MR)",
           "quality", True, shown_in=("distributions", "metric_vs_parameter", "summary"), decimals=2,
           note="a cusp (a change of driving direction) adds a large curvature: Bench-MR's definition"),
    Metric("aol", "number", "rad/m", "AOL (rad/m)",
           "angle over length: sum of absolute heading changes over the path length",
           "quality", True, shown_in=("distributions", "summary"), decimals=3),
    Metric("cusps", "int", "count", "cusps",
           "heading changes above 60 degrees between consecutive segments",
           "quality", True, shown_in=("distributions", "metric_vs_parameter", "summary")),
    Metric("mean_clearance", "number", "m", "mean clearance (m)",
           "mean distance to the nearest obstacle over the evaluated states",
           "quality", False, shown_in=("distributions", "summary")),
    Metric("min_clearance", "number", "m", "min clearance (m)",
           "smallest distance to the nearest obstacle over the evaluated states",
           "quality", False),
    Metric("max_clearance", "number", "m", "max clearance (m)",
           "largest distance to the nearest obstacle over the evaluated states",
           "quality", None),
    Metric("planning_time", "number", "s", "planning time (s)",
           "wall-clock time of the planner's solve call",
           "effort", True, source="run", shown_in=("distributions", "summary"), decimals=3),
    Metric("smoothing_time", "number", "s", "smoothing time (s)",
           "time of the smoother (null for the raw path)",
           "effort", True, source="run", decimals=3),
    Metric("nodes", "int", "count", "nodes",
           "vertices in the planner's graph or tree",
           "effort", None, source="run", decimals=0),
    Metric("collision_checks", "int", "count", "collision checks",
           "poses tested for collision while producing this path (sampled states and every pose of every motion check)",
           "effort", None, source="run", decimals=0),
    Metric("collision_time", "number", "s", "collision checking time (s)",
           "time spent in those checks; null where not measured",
           "effort", None, source="run", decimals=3),
    Metric("steer_calls", "int", "count", "steer calls",
           "steer-function curves computed (one per motion checked, one per distance asked); null where not measured",
           "effort", None, source="run", decimals=0),
    Metric("steer_time", "number", "s", "steering time (s)",
           "time spent computing those curves and distances; null where not measured",
           "effort", None, source="run", decimals=3),
)


def metric(name: str) -> Metric:
    """The definition of the metric called ``name``; a ``KeyError`` listing the names for an unknown one."""
    for definition in METRICS:
        if definition.name == name:
            return definition
    raise KeyError(f"unknown metric {name!r}; the metrics are: {', '.join(m.name for m in METRICS)}")


def select(
    *,
    kind: MetricKind | None = None,
    source: MetricSource | None = None,
    type: MetricType | None = None,
    shown_in: ReportView | None = None,
) -> tuple[Metric, ...]:
    """The metrics (in table order) with the given kind, source, type and report view (None: any)."""
    return tuple(
        m
        for m in METRICS
        if (kind is None or m.kind == kind)
        and (source is None or m.source == source)
        and (type is None or m.type == type)
        and (shown_in is None or shown_in in m.shown_in)
    )


def names(
    *,
    kind: MetricKind | None = None,
    source: MetricSource | None = None,
    type: MetricType | None = None,
    shown_in: ReportView | None = None,
) -> tuple[str, ...]:
    """The names of :func:`select`'s metrics."""
    return tuple(m.name for m in select(kind=kind, source=source, type=type, shown_in=shown_in))


V = TypeVar("V")


class MetricMapping(Mapping[str, V]):
    """A read-only mapping from metric names to a value of each definition, computed from :data:`METRICS` at
    every access (so that it follows the table), over the metrics ``where`` accepts, in table order.

    >>> labels = MetricMapping(lambda m: m.label, where=lambda m: m.kind == "outcome")
    >>> dict(labels)
    {'found': 'found', 'exact': 'exact', 'collision_free': 'collision-free'}
    """

    def __init__(self, value: Callable[[Metric], V], where: Callable[[Metric], bool] = lambda _: True) -> None:
        self._value = value
        self._where = where

    def _selected(self) -> dict[str, Metric]:
        return {m.name: m for m in METRICS if self._where(m)}

    def __getitem__(self, name: str) -> V:
        return self._value(self._selected()[name])

    def __iter__(self) -> Iterator[str]:
        return iter(self._selected())

    def __len__(self) -> int:
        return len(self._selected())

    def __repr__(self) -> str:
        return f"MetricMapping({dict(self)!r})"


def check_definitions(definitions: tuple[Metric, ...] | None = None) -> None:
    """Raise ``ValueError`` naming the first inconsistent definition (duplicate name, unknown type, kind, source
    or view, a label without its unit, a negative number of decimals)."""
    seen: set[str] = set()
    for m in METRICS if definitions is None else definitions:
        problems = []
        if not m.name.isidentifier() or m.name in seen:
            problems.append("the name must be a unique identifier")
        if m.type not in get_args(MetricType):
            problems.append(f"type {m.type!r} is not one of {get_args(MetricType)}")
        if m.kind not in get_args(MetricKind):
            problems.append(f"kind {m.kind!r} is not one of {get_args(MetricKind)}")
        if m.source not in get_args(MetricSource):
            problems.append(f"source {m.source!r} is not one of {get_args(MetricSource)}")
        unknown_views = [view for view in m.shown_in if view not in REPORT_VIEWS]
        if unknown_views:
            problems.append(f"shown_in {unknown_views} are not report views {REPORT_VIEWS}")
        if m.unit not in UNITLESS and not m.label.endswith(f"({m.unit})"):
            problems.append(f"the label must end with the unit in parentheses, ({m.unit})")
        if (m.type == "bool") != (m.unit == ""):
            problems.append("booleans, and only they, have no unit")
        if not m.meaning or "\n" in m.meaning or "|" in m.meaning:
            problems.append("the meaning must be one line without '|'")
        if m.decimals < 0:
            problems.append("decimals must be >= 0")
        if "\n" in m.note:
            problems.append("the note must be one line")
        if problems:
            raise ValueError(f"metric {m.name!r}: " + "; ".join(problems))
        seen.add(m.name)
