"""Hybrid-curvature Reeds-Shepp curves (Banzhaf et al. 2017): continuous curvature between cusps, full curvature
±κ at each cusp; curvature 0, +κ or −κ at start and goal (the ``steering_functions`` library's HC00, HC0pm,
HCpm0 and HCpmpm variants, Bench-MR's hc00/hcpm/hcmp/hcpp).

The words and their closed-form solution are in :mod:`benchmr.steering.clothoid`; the shortest solved word is
the curve, its length the distance (m). A turn between two poses of curvature 0 may reverse on its arc (c|A|c:
two cusps at full curvature, legal in HC), which the library also does.
"""

from __future__ import annotations

from benchmr.steering.clothoid import ContinuousCurvatureSteer, reeds_shepp_words

#: the YAML's names of the end curvatures: 0, +κ (a left turn ends there) and −κ (a right turn)
END_CURVATURES = {"0": 0, "+max": 1, "-max": -1}


def end_curvature(value: object, key: str) -> int:
    """``value`` (``0``, ``+max`` or ``-max``) as 0, +1 or −1; ``ValueError`` naming ``key`` otherwise."""
    name = "0" if value == 0 and not isinstance(value, bool) else value
    if not isinstance(name, str) or name not in END_CURVATURES:
        raise ValueError(f"steer hc_reeds_shepp: {key} must be one of 0, +max, -max (curvature at that end, "
                         f"1/m), got {value!r}")
    return END_CURVATURES[name]


class HCReedsSheppSteer(ContinuousCurvatureSteer):
    """Hybrid-curvature Reeds-Shepp curves of maximum curvature ``kappa`` (1/m) and sharpness ``sigma`` (1/m²).

    Args:
        start_curvature: the curvature at the start: ``0``, ``+max`` (+κ, turning left) or ``-max`` (−κ).
        goal_curvature: the curvature at the goal, the same names.
    """

    name = "hc_reeds_shepp"
    reverses = True
    symmetric = True
    hybrid = True

    def __init__(self, turning_radius: float | None = None, kappa: float | None = None, sigma: float = 0.2,
                 start_curvature: object = 0, goal_curvature: object = 0) -> None:
        self.start_curvature = end_curvature(start_curvature, "start_curvature")
        self.goal_curvature = end_curvature(goal_curvature, "goal_curvature")
        if self.start_curvature or self.goal_curvature:  # the YAML's name, e.g. hcpm_reeds_shepp (+κ, then −κ)
            code = {0: "0", 1: "p", -1: "m"}
            self.name = f"hc{code[self.start_curvature]}{code[self.goal_curvature]}_reeds_shepp"
        # with curvature at the ends the curve b->a is not the reversed curve a->b in general
        self.symmetric = self.start_curvature == 0 and self.goal_curvature == 0
        self.words = reeds_shepp_words(True, self.start_curvature, self.goal_curvature)
        super().__init__(turning_radius, kappa, sigma)
