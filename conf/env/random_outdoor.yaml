# Bench-MR's random ("outdoor") grid: single-cell obstacles scattered uniformly inside a 1-cell border.
_target_: benchmr.environments.random_outdoor.RandomOutdoorGrid
width: 50             # cells
height: 50            # cells
cell_size: 1.0        # m
obstacle_ratio: 0.1   # fraction of the interior cells that are blocked
border: true          # occupied 1-cell border
seed: ${seed}         # the run's seed drives the grid unless env.seed is fixed
start: null           # [x, y, yaw] (m, m, rad) overrides the drawn start
goal: null            # [x, y, yaw] (m, m, rad) overrides the drawn goal
start_yaw: 0.0        # rad, heading of the drawn start
goal_yaw: 0.0         # rad, heading of the drawn goal
