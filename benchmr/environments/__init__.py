"""Navigation environments and their collision checkers."""

from benchmr.environments.base import Bounds, CollisionChecker, Environment

__all__ = ["Bounds", "CollisionChecker", "Environment"]
