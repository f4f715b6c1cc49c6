"""The OMPL backend: OMPL's planners and smoothers through the ``ompl`` wheel, with any benchmr steer function.

The only package of benchmr that imports ``ompl`` (a test enforces it). Importing it creates no OMPL object:
the parent process may import it, so that the runs' forked children inherit the loaded modules; every OMPL
object is created in a child, after :meth:`OmplBackend.prepare_child` seeded OMPL.
"""

from __future__ import annotations

from types import ModuleType

from benchmr.backends.base import Backend


class OmplBackend(Backend):
    """Seeds OMPL (seed + 1: OMPL cannot use 0) and quiets its console in the run's child."""

    name = "ompl"

    def prepare_parent(self) -> None:
        from benchmr.backends.ompl import setup  # noqa: F401 - loads ompl.base, ompl.geometric, ompl.util
        from benchmr.sampling.halton import warm_up

        warm_up()  # PRM's Halton sampler (planner.sampler=halton): compiled here, not in a run's child

    def prepare_child(self, seed: int) -> None:
        from benchmr.backends.ompl.setup import seed_ompl

        seed_ompl(seed, log_level="error")

    def measure(self) -> ModuleType:
        """The backend's measurements of OMPL itself (:mod:`benchmr.backends.ompl.measure`), for benchmr-bench."""
        from benchmr.backends.ompl import measure

        return measure


#: the OMPL backend (components name it as their ``backend``)
OMPL = OmplBackend()
