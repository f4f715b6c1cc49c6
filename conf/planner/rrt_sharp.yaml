# RRT# (Arslan & Tsiotras 2013), benchmr's own compiled planner, following OMPL's RRTsharp (RRTXstatic family)
# with k-nearest neighbours: RRT*'s graph of checked edges (both ways) to the k nearest vertices, and replanning
# that keeps every promising vertex consistent. Any compiled steer function (its own distance and curve). Keeps
# improving until the time limit (or the objective's cost threshold); records each improvement of its best cost.
# Parameters named and defaulted as OMPL's RRTsharp where they mean the same (not offered: informed sampling,
# sample rejection, tree pruning, the variants 1 and 2, the epsilon of RRTX).
_target_: benchmr.planners.native_optimal.NativeRRTSharp
range: 0.0            # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
goal_bias: 0.05       # probability of drawing the goal pose
sampler: uniform      # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
rewire_factor: 1.1    # k = ceil(rewire_factor * e * (1 + 1/3) * log n) neighbours (OMPL's k_rrt)
max_nodes: 500000     # capacity of the tree (its arrays start small and double); the planner stops when it is full
