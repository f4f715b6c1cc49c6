# RRT# (Arslan & Tsiotras 2013), benchmr's own compiled planner, following the paper's Extend and Replan with
# OMPL's RRTsharp (RRTXstatic family, k-nearest) for the parameters: RRT*'s graph of edges to the k nearest vertices,
# both ways, and replanning that keeps every promising vertex consistent (g = lmc, least key first; promising: lmc
# plus a lower bound of the cost to the goal region below the best goal cost). Any compiled steer function (its own
# distance and curve). Keeps improving until the time limit (or the objective's cost threshold); records each
# improvement of its best cost.
# Edge checks: eager, as the paper's Extend (an edge joins the graph only when ObstacleFree). OMPL's RRTsharp checks
# lazily instead (a neighbour's edge only when it would lower a cost, the verdict cached), and its k_rrt is
# RRTXstatic's 2^(d+1)·e·(1 + 1/d), 16 x RRT*'s for d = 3; benchmr's k is RRT*'s (below), since with eager checks
# 16 x the edges would be checked. Not offered: informed sampling, sample rejection, tree pruning, the variants 1
# and 2, RRTX's epsilon.
_target_: benchmr.planners.native_optimal.NativeRRTSharp
range: 0.0            # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
goal_bias: 0.05       # probability of drawing the goal pose
sampler: uniform      # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
rewire_factor: 1.1    # k = ceil(rewire_factor * e * (1 + 1/3) * log n) neighbours (OMPL's RRTstar k_rrt)
max_nodes: 500000     # capacity of the tree (its arrays start small and double); the planner stops when it is full
