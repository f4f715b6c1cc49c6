"""Optimization objectives."""

from benchmr.objectives.base import Objective

__all__ = ["Objective"]
