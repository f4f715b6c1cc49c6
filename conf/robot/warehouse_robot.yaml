# The warehouse robot of polygon_mazes/warehouse_robot.svg (a rounded square of about 3.79 m × 3.62 m,
# centred on the mean of its vertices). Turning radius 2 m, as Bench-MR's "Polygon Worlds Testing" notebook
# and its documentation used when designing the warehouse poses: a near-square robot turns tighter than the
# car, and with the default 4 m the warehouse's 8-10 m aisles leave little room for a turn.
_target_: benchmr.robots.polygon_robot
footprint: warehouse_robot.svg
turning_radius: 2.0
wheelbase: 1.1
scale: 1.0
