"""Deterministic sampling: the Halton sequence (radical inverses in the first prime bases)."""

from benchmr.sampling.halton import HaltonSequence, halton_points, radical_inverse

#: the sampler choices of planners that sample states
SAMPLERS = ("uniform", "halton")

__all__ = ["SAMPLERS", "HaltonSequence", "halton_points", "radical_inverse"]
