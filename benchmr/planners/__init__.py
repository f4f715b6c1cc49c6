"""Motion planners."""

from benchmr.planners.base import PlanResult, Planner, Problem

__all__ = ["PlanResult", "Planner", "Problem"]
