# benchmr's own RRT* (Karaman & Frazzoli 2011), compiled, k-nearest as OMPL's default: nearest neighbours,
# extension, parent choice and rewiring all by the steer function's own distance and curve. Keeps improving
# until the time limit (or the objective's cost threshold); records each improvement of its best cost.
# Parameters named and defaulted as OMPL's RRTstar where they mean the same.
_target_: benchmr.planners.native_rrt.NativeRRTStar
range: 0.0            # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
goal_bias: 0.05       # probability of drawing the goal pose
sampler: uniform      # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
rewire_factor: 1.1    # k = ceil(rewire_factor * e * (1 + 1/3) * log n) neighbours (OMPL's k_rrt)
max_nodes: 500000     # capacity of the tree; the planner stops (and says so) when it is full
