"""Continuous-curvature Dubins curves (forward only; Fraichard & Scheuer 2004): Dubins' six words with CC turns.

The words and their closed-form solution are in :mod:`benchmr.steering.clothoid`; the shortest solved word is
the curve, its length the distance (m). Start and goal have curvature 0: benchmr's poses carry no curvature
(Bench-MR also tried start and goal curvature ±κ and kept the shortest; those variants are not built here).
"""

from __future__ import annotations

from benchmr.steering.clothoid import ContinuousCurvatureSteer, dubins_words


class CCDubinsSteer(ContinuousCurvatureSteer):
    """Continuous-curvature Dubins curves of maximum curvature ``kappa`` (1/m) and sharpness ``sigma`` (1/m²)."""

    name = "cc_dubins"
    reverses = False
    symmetric = False
    words = dubins_words()
