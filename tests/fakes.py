"""Planners that misbehave on purpose, to test that a run survives them (importable as ``fakes``)."""

from __future__ import annotations

import ctypes
import os
import time

from benchmr.planners.base import Planner, PlanResult, Problem


class CrashingPlanner(Planner):
    """Dies from a segmentation fault, as a buggy C++ planner would."""

    def solve(self, problem: Problem) -> PlanResult:
        ctypes.string_at(0)
        raise AssertionError("unreachable")


class AbortingPlanner(Planner):
    """Aborts the process (std::terminate in a C++ planner)."""

    def solve(self, problem: Problem) -> PlanResult:
        os.abort()


class HangingPlanner(Planner):
    """Ignores its time limit."""

    def solve(self, problem: Problem) -> PlanResult:
        time.sleep(3600)
        raise AssertionError("unreachable")


class RaisingPlanner(Planner):
    """Raises an exception."""

    def solve(self, problem: Problem) -> PlanResult:
        raise RuntimeError("planner exploded")
