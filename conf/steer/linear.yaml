# Straight lines in (x, y) with the heading turned along the shortest arc (OMPL SE2StateSpace). Its distance is
# OMPL's SE(2) metric ‖Δp‖ + 0.5·|Δθ| (m + 0.5 m/rad × rad). Ignores the robot's turning radius.
_target_: benchmr.steering.ompl_spaces.LinearSteer
