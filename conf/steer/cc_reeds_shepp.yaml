# Continuous-curvature Reeds-Shepp curves (Fraichard & Scheuer 2004): Reeds and Shepp's families with CC turns,
# curvature 0 at start, goal and every cusp.
# The distance is the curve's length (m); planners search neighbours in Reeds-Shepp/Dubins of radius 1/kappa
# (a lower bound of it). Bench-MR fixed kappa = 0.2 (a 5 m radius) while its car turned at 4 m: here kappa
# defaults to 1 / the robot's turning radius; kappa=0.2 reproduces Bench-MR.
_target_: benchmr.steering.cc_reeds_shepp.CCReedsSheppSteer
turning_radius: ${robot.turning_radius}   # m, from the robot config; used when kappa is null
kappa: null                               # maximum curvature (1/m); null: 1 / turning_radius
sigma: 0.2                                # maximum sharpness dkappa/ds (1/m^2), Bench-MR's steer.hc_cc.sigma
