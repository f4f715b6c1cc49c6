"""Post-smoothers."""

from benchmr.smoothers.base import SmoothResult, Smoother

__all__ = ["SmoothResult", "Smoother"]
