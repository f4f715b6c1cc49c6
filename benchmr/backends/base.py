"""Backends: the libraries that components plan with. A backend prepares the run's forked child process
(seeds its library's random generator before any of its objects exists) and the parent (pre-imports, so that
children inherit the loaded modules instead of importing them again).

The native backend is benchmr's own compiled code: it needs no preparation, since native components draw their
random numbers from generators seeded with the problem's seed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from benchmr.scenario import Scenario
    from benchmr.steering.base import SteerFunction


class Backend:
    """A planning library seen from the run: what to do in the parent and first thing in the child."""

    name = "native"

    def prepare_parent(self) -> None:
        """Called in the parent before it forks a run's child (import what children should inherit)."""

    def prepare_problem(self, scenario: Scenario, steer: SteerFunction, motion_check_step: float) -> None:
        """Called in the parent before each fork with the run's scenario and steer function: compile (or load)
        what the child would otherwise compile inside its time limit (planner loops specialised per kernel)."""

    def prepare_child(self, seed: int) -> None:
        """Called first thing in the run's child, before any component plans (seed the library)."""


#: benchmr's own compiled code
NATIVE = Backend()
