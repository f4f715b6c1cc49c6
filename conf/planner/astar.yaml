# A* on the environment's raster: 8-connected, no corner cutting, octile heuristic (the Moving AI optimal
# lengths with a point robot); benchmr's own compiled code. Ignores the run's steer function: the path runs
# straight through cell centres with headings along the direction of travel (turns in place at vertices).
_target_: benchmr.planners.grid.GridSearchPlanner
any_angle: false
cell_size: null    # m; null: a grid environment's own cells, a polygon world's resolution
