# A point robot: collision-checked at its position only.
_target_: benchmr.robots.point_robot
turning_radius: 4.0   # m, for curvature-bounded steer functions
wheelbase: 1.1        # m, for forward-propagation models
