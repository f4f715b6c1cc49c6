"""Motion planners."""

from benchmr.planners.base import Planner, PlanResult, Problem

__all__ = ["PlanResult", "Planner", "Problem"]
