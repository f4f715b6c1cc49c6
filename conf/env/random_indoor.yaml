# Bench-MR's corridor ("indoor") grid: an RRT-like tree of axis-parallel corridors.
_target_: benchmr.environments.random_indoor.RandomIndoorGrid
width: 50             # cells
height: 50            # cells
cell_size: 1.0        # m
corridor_radius: 5    # cells; every corridor is 2 * corridor_radius + 1 cells wide
branches: 50          # corridors carved
seed: ${seed}         # the run's seed drives the grid unless env.seed is fixed
border: true          # occupied 1-cell border
start: null           # [x, y, yaw] (m, m, rad) overrides the chosen start
goal: null            # [x, y, yaw] (m, m, rad) overrides the chosen goal
