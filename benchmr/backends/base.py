"""Backends: the libraries that components plan with. A backend prepares the run's forked child process
(seeds its library's random generator before any of its objects exists) and the parent (pre-imports, so that
children inherit the loaded modules instead of importing them again).

The native backend is benchmr's own compiled code: it needs no preparation, since native components draw their
random numbers from generators seeded with the problem's seed.
"""

from __future__ import annotations

from collections.abc import Callable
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


class WarmedBackend(Backend):
    """benchmr's own compiled code whose planners are run once in the parent (on a tiny problem) so that every
    compiled loop is loaded (or compiled) before a run's child forks. Each planner module registers its own
    warm-up with :meth:`serves`, so the backend imports no planner (imports go one way: planner -> backend).

    Args:
        first: what to prepare before the planners' warm-ups (shared kernels), or None.
    """

    def __init__(self, first: Callable[[], None] | None = None) -> None:
        self._first = first
        self._warm_ups: list[Callable[[], None]] = []
        self._done: set[int] = set()

    def serves(self, warm_up: Callable[[], None]) -> None:
        """Register a planner module's warm-up (run once per process by :meth:`prepare_parent`)."""
        self._warm_ups.append(warm_up)

    def prepare_parent(self) -> None:
        if self._first is not None:
            self._first()
        for warm_up in self._warm_ups:
            if id(warm_up) not in self._done:
                warm_up()
                self._done.add(id(warm_up))


#: benchmr's own compiled code
NATIVE = Backend()
