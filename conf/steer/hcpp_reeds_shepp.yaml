# Hybrid-curvature Reeds-Shepp curves (Banzhaf et al. 2017) with curvature at the ends:
# +kappa at start and goal (left turns),
# Bench-MR's hcpp variant (steering_functions' HCpmpm state space with those curvature signs). Like
# hc_reeds_shepp otherwise: CC turns, full curvature (+-kappa) beside each cusp, where the car stands still.
# The distance is the curve's length (m); not symmetric (the curve b->a starts with the goal's curvature).
_target_: benchmr.steering.hc_reeds_shepp.HCReedsSheppSteer
turning_radius: ${robot.turning_radius}   # m, from the robot config; used when kappa is null
kappa: null                               # maximum curvature (1/m); null: 1 / turning_radius
sigma: 0.2                                # maximum sharpness dkappa/ds (1/m^2), Bench-MR's steer.hc_cc.sigma
start_curvature: "+max"                   # curvature at the start: 0, +max (+kappa) or -max (-kappa)
goal_curvature: "+max"                    # curvature at the goal: 0, +max or -max
