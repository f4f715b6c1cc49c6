# SST, Stable Sparse RRT (Li, Littlefield & Bekris 2016), benchmr's own compiled planner, following OMPL's geometric
# SST: best-first selection among the active nodes within selection_radius of a sample, extension by at most
# range, witnesses of radius pruning_radius with one active node each, pruning of inactive leaves. Any compiled
# steer function (distances are its own, m). Keeps improving until the time limit (or the objective's cost
# threshold); records each improvement of its best cost. Parameters: OMPL's SST names and defaults.
_target_: benchmr.planners.native_optimal.NativeSST
range: 0.0              # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
goal_bias: 0.05         # probability of drawing the goal pose
sampler: uniform        # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
selection_radius: 0.2   # delta_BN (m, steer distance)
pruning_radius: 0.1     # delta_s (m, steer distance)
max_nodes: 500000       # capacity of the tree (its arrays start small and double); the planner stops when it is full
