"""Optimization objectives: what an optimizing planner minimises, and when it may stop early."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from benchmr.environments.base import Environment


class Objective(ABC):
    """A path cost.

    Attributes:
        cost_threshold: an optimizing planner stops as soon as its best cost is at or below this value;
            ``None`` (the default) means never, so the planner uses its whole time limit. Bench-MR's default of
            100 silently ended optimizing planners at their first solution on small maps.
        stop_at_first_solution: stop as soon as any solution is found (overrides ``cost_threshold``).
    """

    name: str = "abstract"

    def __init__(self, cost_threshold: float | None = None, stop_at_first_solution: bool = False) -> None:
        if cost_threshold is not None and not cost_threshold >= 0:
            raise ValueError(f"objective: cost_threshold must be >= 0 or null, got {cost_threshold}")
        self.cost_threshold = cost_threshold
        self.stop_at_first_solution = bool(stop_at_first_solution)

    @abstractmethod
    def path_cost(self, states: np.ndarray) -> float:
        """The cost of a densely sampled ``(N, 3)`` path."""

    def bind(self, environment: Environment) -> None:  # noqa: B027 - optional hook
        """Called with the problem's environment before anything plans (objectives measured in the world keep
        it: clearance); the default needs none."""
