"""OMPL's PathSimplifier operations as benchmr smoothers: shortcut, simplify_max, bspline, reduce_vertices.

Each smoother builds a fresh SpaceInformation from the problem (the planner's state space, bounds, validity test,
motion check, goal and objective; see :func:`benchmr.backends.ompl.setup.make_setup`), runs one simplifier
operation on a copy of the path and re-validates the result with OMPL's ``PathGeometric.check()`` (every state
and every motion, with the planner's motion check). With a steer function that is not an OMPL space, the
simplifier places new waypoints along the curves of the nearest-metric space and checks every motion along the
steer function's own curve. The result is returned even when that check fails, and the message
says so, so the record shows the failure instead of hiding it. Parameter defaults are Bench-MR's. Creates OMPL
objects: call ``smooth`` only in the run's child process.
"""

from __future__ import annotations

import math
import time
from abc import abstractmethod
from typing import Any

import numpy as np
from ompl import geometric as og

from benchmr.backends.ompl import OMPL
from benchmr.backends.ompl.setup import array_to_path, make_setup, path_to_array
from benchmr.geometry import as_path
from benchmr.planners.base import Problem
from benchmr.smoothers.base import Smoother, SmoothResult


class OmplSmoother(Smoother):
    """A smoother that applies one OMPL ``PathSimplifier`` operation (named by :attr:`operation`)."""

    operation = "abstract"
    backend = OMPL

    @abstractmethod
    def _apply(self, simplifier: Any, path: Any) -> None:
        """Run the simplifier operation on ``path`` in place."""

    def smooth(self, waypoints: np.ndarray, problem: Problem) -> SmoothResult:
        """Smooth ``waypoints`` with OMPL; the time (s) covers the simplifier operation only.

        The result's counters are the operation's checks and steer calls (not the re-check's).
        """
        waypoints = as_path(waypoints)
        if len(waypoints) < 2:
            return SmoothResult(waypoints.copy(), 0.0, f"{self.operation}: fewer than two waypoints, nothing to smooth")
        setup = make_setup(problem, f"smoother {self.name}")
        setup.space_information.setup()
        simplifier = og.PathSimplifier(setup.space_information, setup.simple_setup.getGoal(), setup.objective)
        path = array_to_path(setup, waypoints)
        length_before = path.cost(setup.objective).value()
        problem.reset_counters()
        started = time.perf_counter()
        self._apply(simplifier, path)
        elapsed = time.perf_counter() - started
        counters = problem.counters()
        valid = path.check()
        verdict = "valid" if valid else "INVALID (a state or motion collides at the planner's resolution)"
        message = (
            f"{self.operation}: {len(waypoints)} -> {path.getStateCount()} waypoints, cost "
            f"{length_before:.4g} -> {path.cost(setup.objective).value():.4g}; re-validated with path.check(): "
            f"{verdict}"
        )
        return SmoothResult(path_to_array(path), elapsed, message, counters)


def _count(value: int, key: str, who: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ValueError(
            f"smoother {who}: {key} must be an integer >= 0 (0: as many as the path has states), got {value!r}"
        )
    return int(value)


def _fraction(value: float, key: str, who: str, upper: float = 1.0) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (0 <= value <= upper):
        raise ValueError(f"smoother {who}: {key} must be a number in [0, {upper}], got {value!r}")
    return float(value)


class ShortcutSmoother(OmplSmoother):
    """OMPL ``partialShortcutPath`` (OMPL 1.5's ``shortcutPath``), with Bench-MR's defaults.

    Args:
        max_steps: shortcut attempts; 0 means as many as the path has states.
        max_empty_steps: attempts without improvement before stopping; 0 means as many as the path has states.
        range_ratio: the largest shortcut as a fraction of the path's states, in [0, 1].
        snap_to_vertex: a shortcut end closer than this fraction of the path length snaps to a vertex.
    """

    name = "shortcut"
    operation = "partialShortcutPath"

    def __init__(self, max_steps: int = 0, max_empty_steps: int = 0, range_ratio: float = 0.33,
                 snap_to_vertex: float = 0.005) -> None:
        self.max_steps = _count(max_steps, "max_steps", self.name)
        self.max_empty_steps = _count(max_empty_steps, "max_empty_steps", self.name)
        self.range_ratio = _fraction(range_ratio, "range_ratio", self.name)
        self.snap_to_vertex = _fraction(snap_to_vertex, "snap_to_vertex", self.name)

    def _apply(self, simplifier: Any, path: Any) -> None:
        simplifier.partialShortcutPath(path, self.max_steps, self.max_empty_steps, self.range_ratio,
                                       self.snap_to_vertex)


class SimplifyMaxSmoother(OmplSmoother):
    """OMPL ``simplifyMax``: shortcuts, better goals, B-spline (metric spaces), vertex reduction, until no change."""

    name = "simplify_max"
    operation = "simplifyMax"

    def _apply(self, simplifier: Any, path: Any) -> None:
        simplifier.simplifyMax(path)


class BSplineSmoother(OmplSmoother):
    """OMPL ``smoothBSpline``, with Bench-MR's defaults.

    Args:
        max_steps: subdivision and smoothing rounds.
        min_change: stop once a round moves the path by less than this (state-space distance, m).
    """

    name = "bspline"
    operation = "smoothBSpline"

    def __init__(self, max_steps: int = 5, min_change: float = 0.005) -> None:
        self.max_steps = _count(max_steps, "max_steps", self.name)
        self.min_change = _fraction(min_change, "min_change", self.name, upper=math.inf)

    def _apply(self, simplifier: Any, path: Any) -> None:
        simplifier.smoothBSpline(path, self.max_steps, self.min_change)


class ReduceVerticesSmoother(OmplSmoother):
    """OMPL ``reduceVertices``: drop vertices whose neighbours connect directly, with Bench-MR's defaults.

    Args:
        max_steps: attempts; 0 means as many as the path has states.
        max_empty_steps: attempts without improvement before stopping; 0 means as many as the path has states.
        range_ratio: the largest jump as a fraction of the path's states, in [0, 1].
    """

    name = "reduce_vertices"
    operation = "reduceVertices"

    def __init__(self, max_steps: int = 0, max_empty_steps: int = 0, range_ratio: float = 0.33) -> None:
        self.max_steps = _count(max_steps, "max_steps", self.name)
        self.max_empty_steps = _count(max_empty_steps, "max_empty_steps", self.name)
        self.range_ratio = _fraction(range_ratio, "range_ratio", self.name)

    def _apply(self, simplifier: Any, path: Any) -> None:
        simplifier.reduceVertices(path, self.max_steps, self.max_empty_steps, self.range_ratio)
