# Forward-only Dubins curves (OMPL DubinsStateSpace, asymmetric): shortest forward paths of bounded curvature.
# Planners that validate edges backwards (bfmt, prm, prm_star, bkpiece, lbkpiece) are refused with it.
_target_: benchmr.steering.dubins.DubinsSteer
turning_radius: ${robot.turning_radius}   # m, from the robot config
