# Bench-MR's default robot: the car footprint of polygon_mazes/car.svg (a rounded rectangle of
# 4.25 m × 2.43 m, centred on the mean of its vertices), with Bench-MR's steer.car_turning_radius and
# forwardpropagation.car_length.
_target_: benchmr.robots.polygon_robot
footprint: car.svg
turning_radius: 4.0
wheelbase: 1.1
scale: 1.0
