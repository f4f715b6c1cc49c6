"""Continuous-curvature Reeds-Shepp curves (Fraichard & Scheuer 2004): curvature 0 at both ends and at every cusp.

The words (every family the ``steering_functions`` library searches, also a cusp beside the straight) and their
closed-form solution are in :mod:`benchmr.steering.clothoid`; the shortest solved word is the curve, its length
the distance (m). Start and goal have curvature 0, as in the library's CC00 (its only CC-Reeds-Shepp); every cusp
is at curvature 0 (where the library's curve has a cusp at full curvature, it is not a CC curve).
"""

from __future__ import annotations

from benchmr.steering.clothoid import ContinuousCurvatureSteer, reeds_shepp_words


class CCReedsSheppSteer(ContinuousCurvatureSteer):
    """Continuous-curvature Reeds-Shepp curves of maximum curvature ``kappa`` (1/m) and sharpness ``sigma`` (1/m²)."""

    name = "cc_reeds_shepp"
    reverses = True
    symmetric = True
    words = reeds_shepp_words(hybrid=False)
