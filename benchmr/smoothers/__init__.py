"""Post-smoothers."""

from benchmr.smoothers.base import Smoother, SmoothResult

__all__ = ["SmoothResult", "Smoother"]
