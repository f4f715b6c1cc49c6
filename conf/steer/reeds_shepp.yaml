# Reeds-Shepp curves (OMPL ReedsSheppStateSpace): shortest paths of bounded curvature, forward and reverse.
_target_: benchmr.steering.reeds_shepp.ReedsSheppSteer
turning_radius: ${robot.turning_radius}   # m, from the robot config
