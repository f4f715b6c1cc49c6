# Reeds-Shepp curves (OMPL ReedsSheppStateSpace): shortest paths of bounded curvature, forward and reverse.
_target_: benchmr.backends.ompl.steering.OmplReedsSheppSteer
turning_radius: ${robot.turning_radius}   # m, from the robot config
