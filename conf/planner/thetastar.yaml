# Theta* (Nash et al. 2007): any-angle A* on the environment's raster, line of sight with the robot's collision
# model (a footprint as its circumscribed disc); benchmr's own compiled code. Ignores the run's steer function:
# the path runs straight between cell centres with headings along the direction of travel.
_target_: benchmr.planners.grid.GridSearchPlanner
any_angle: true
cell_size: null    # m; null: a grid environment's own cells, a polygon world's resolution
