"""Metrics: one table of definitions, Bench-MR's formulas, and the ``benchmr-metrics`` command.

- :mod:`benchmr.metrics.definitions`: every field of a record's metric block (name, unit, type, label,
  meaning, kind, which values are better), the one place a metric is defined;
- :mod:`benchmr.metrics.formulas`: :func:`evaluate`, the path metrics as Bench-MR computes them;
- :mod:`benchmr.metrics.cli`: ``benchmr-metrics FILE.json``;
- :mod:`benchmr.metrics.table`: the README's metric table (``python -m benchmr.metrics.table --readme``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from benchmr.metrics.definitions import METRICS, Metric, metric, names, select

if TYPE_CHECKING:
    from benchmr.metrics.formulas import (
        CUSP_ANGLE_THRESHOLD,
        TRIPLE_SPACING,
        curvature_triples,
        densify_straight,
        evaluate,
        path_metric_names,
    )

#: the names :mod:`benchmr.metrics.formulas` gives, imported on first use (it compiles numba kernels: reading
#: records and drawing reports, which need only the definitions, do not import numba)
_FORMULAS = ("CUSP_ANGLE_THRESHOLD", "TRIPLE_SPACING", "curvature_triples", "densify_straight", "evaluate",
             "path_metric_names")


def __getattr__(name: str) -> Any:
    if name in _FORMULAS:
        from benchmr.metrics import formulas

        return getattr(formulas, name)
    raise AttributeError(f"module 'benchmr.metrics' has no attribute {name!r}")

__all__ = [
    "CUSP_ANGLE_THRESHOLD",
    "METRICS",
    "TRIPLE_SPACING",
    "Metric",
    "curvature_triples",
    "densify_straight",
    "evaluate",
    "main",
    "metric",
    "names",
    "path_metric_names",
    "select",
]


def main(argv: Sequence[str] | None = None) -> int:
    """``benchmr-metrics`` (see :func:`benchmr.metrics.cli.main`; imported on use, the command's imports are
    heavier). Kept here for console scripts installed before the command moved to :mod:`benchmr.metrics.cli`."""
    from benchmr.metrics.cli import main as cli_main

    return cli_main(argv)
