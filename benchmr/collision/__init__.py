"""Exact collision checking: the checker interface, its compiled kernels, and the grid and polygon kernels."""

from benchmr.collision.base import CollisionChecker, CollisionKernel

__all__ = ["CollisionChecker", "CollisionKernel"]
