# benchmr's own RRT (LaValle 1998), compiled: nearest neighbours and extension by the steer function's own
# distance and curve (any compiled steer function), so that steer functions compare cleanly. Stops at its first
# solution. Parameters named and defaulted as OMPL's RRT where they mean the same.
_target_: benchmr.planners.native_rrt.NativeRRT
range: 0.0            # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
goal_bias: 0.05       # probability of drawing the goal pose
sampler: uniform      # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
max_nodes: 500000     # capacity of the tree; the planner stops (and says so) when it is full
