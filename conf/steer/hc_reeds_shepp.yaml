# Hybrid-curvature Reeds-Shepp curves (Banzhaf et al. 2017): CC turns, but full curvature (+-kappa) on both
# sides of each cusp, where the car stands still; curvature 0 at start and goal (Bench-MR's hc00).
# The distance is the curve's length (m); planners search neighbours in Reeds-Shepp/Dubins of radius 1/kappa
# (a lower bound of it). Bench-MR fixed kappa = 0.2 (a 5 m radius) while its car turned at 4 m: here kappa
# defaults to 1 / the robot's turning radius; kappa=0.2 reproduces Bench-MR.
_target_: benchmr.steering.hc_reeds_shepp.HCReedsSheppSteer
turning_radius: ${robot.turning_radius}   # m, from the robot config; used when kappa is null
kappa: null                               # maximum curvature (1/m); null: 1 / turning_radius
sigma: 0.2                                # maximum sharpness dkappa/ds (1/m^2), Bench-MR's steer.hc_cc.sigma
start_curvature: 0                        # curvature at the start: 0, +max (+kappa) or -max (-kappa); see hcpm/hcmp/hcpp
goal_curvature: 0                         # curvature at the goal: 0, +max or -max
