# Straight lines in (x, y) with the heading turned along the shortest arc: benchmr's compiled twin of OMPL's
# SE2StateSpace. Its distance is the SE(2) metric ‖Δp‖ + 0.5·|Δθ| (m + 0.5 m/rad × rad), not a path length.
# Ignores the robot's turning radius.
_target_: benchmr.steering.linear.LinearSteer
