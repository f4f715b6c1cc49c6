# SST, Stable Sparse RRT (Li, Littlefield & Bekris 2016), benchmr's own compiled planner, following OMPL's geometric
# SST (ompl::geometric::SST): best-first selection among the active nodes within selection_radius of a sample,
# extension towards it by at most range or, half of the time, a random propagation (OMPL's monteCarloProp: towards
# another state sample by a length uniform in [0, range)), witnesses of radius pruning_radius with one active node
# each. One difference from OMPL (2.0): OMPL's SST never marks a replaced representative inactive (its linkRep only
# relinks), so it prunes nothing; benchmr follows the paper: the replaced node becomes inactive (no longer selected)
# and inactive leaves are pruned up the tree. Any compiled steer function (distances are its own, m). Keeps improving
# until the time limit (or the objective's cost threshold); records each improvement of its best cost.
# Parameters: OMPL's SST names and defaults (SST.h: goalBias_ .05, selectionRadius_ 5, pruningRadius_ 3), but for
# range: OMPL's SST keeps a fixed maxDistance_ of 5 (it does not self-configure it as RRT's do); benchmr self-
# configures it as for its other planners (0: 0.2 x the diagonal, 14 m on the 50 m maps): at 2 s on random_indoor
# (car, Reeds-Shepp, seeds 0-19, load 12-16) range 5 solved 17/20 (median 62.8 m), the self-configured 20/20 (56.0 m).
_target_: benchmr.planners.native_optimal.NativeSST
range: 0.0              # m of steer distance per extension (OMPL's maxDistance_); 0: 0.2 x the diagonal of the bounds
goal_bias: 0.05         # probability of drawing the goal pose
sampler: uniform        # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
selection_radius: 5.0   # delta_BN (m, steer distance)
pruning_radius: 3.0     # delta_s (m, steer distance)
max_nodes: 500000       # capacity of the tree (its arrays start small and double); the planner stops when it is full
