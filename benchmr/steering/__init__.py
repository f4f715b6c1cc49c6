"""Steer functions (extend functions): the curve a planner draws between two poses."""

from benchmr.steering.base import SteerFunction

__all__ = ["SteerFunction"]
