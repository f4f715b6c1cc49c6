"""Planning backends: benchmr's own compiled code (native) and OMPL (``benchmr.backends.ompl``, the only
package that imports ``ompl``)."""

from benchmr.backends.base import NATIVE, Backend

__all__ = ["NATIVE", "Backend"]
