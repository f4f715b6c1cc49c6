"""Deterministic sampling: the Halton sequence (radical inverses in the first prime bases)."""

from benchmr.sampling.halton import HaltonSequence, halton_points, radical_inverse

#: the sampler choices of planners that sample states
SAMPLERS = ("uniform", "halton")


def check_sampler(planner: str, sampler: object) -> str:
    """``sampler`` if it is one of :data:`SAMPLERS`, else ``ValueError`` with one line naming the planner and key."""
    if not isinstance(sampler, str) or sampler not in SAMPLERS:
        raise ValueError(f"planner {planner}: sampler must be one of {', '.join(SAMPLERS)}, got {sampler!r}")
    return sampler


__all__ = ["SAMPLERS", "HaltonSequence", "check_sampler", "halton_points", "radical_inverse"]
