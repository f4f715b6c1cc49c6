"""benchmr's deterministic sampler in OMPL: a ValidStateSampler drawing Halton poses (PRM and PRM* only).

The wheel binds ``SpaceInformation.setValidStateSamplerAllocator`` (a Python ``ValidStateSampler`` works), but
neither ``StateSpace.setStateSamplerAllocator`` nor ``SpaceInformation.setStateSamplerAllocator``: the planners
that draw from the space's StateSampler (the RRT family, BIT*, FMT, BFMT, the KPIECE family) cannot take another
sampler (ompl-wheel-notes §7). Only PRM and PRM* draw their roadmap's samples from the valid-state sampler.
"""

from __future__ import annotations

from typing import Any

from ompl import base as ob

from benchmr.backends.ompl.steering import set_pose
from benchmr.sampling.halton import HaltonSequence

#: OMPL planners whose samples come from the valid-state sampler, so that a sampler choice reaches them
VALID_STATE_SAMPLER_PLANNERS = frozenset({"PRM", "PRMstar"})
#: attempts per sample before a sampler reports failure
ATTEMPTS = 100


class HaltonValidStateSampler(ob.ValidStateSampler):
    """Draws the next free pose of a :class:`HaltonSequence`; ``sampleNear`` draws the same way."""

    def __init__(self, space_information: Any, sequence: HaltonSequence, is_free: Any) -> None:
        super().__init__(space_information)
        self.sequence = sequence
        self._is_free = is_free

    def sample(self, state: Any) -> bool:
        for _ in range(ATTEMPTS):
            pose = self.sequence.next()
            if self._is_free(pose[0], pose[1], pose[2]):
                set_pose(state, pose)
                return True
        return False

    def sampleNear(self, state: Any, near: Any, distance: float) -> bool:
        return self.sample(state)


def install_halton(space_information: Any, sequence: HaltonSequence, is_free: Any) -> list[Any]:
    """Make ``space_information`` allocate Halton valid-state samplers; returns the list that keeps them alive."""
    alive: list[Any] = []

    def allocate(si: Any) -> Any:
        sampler = HaltonValidStateSampler(si, sequence, is_free)
        alive.append(sampler)
        return sampler

    space_information.setValidStateSamplerAllocator(allocate)
    return alive
