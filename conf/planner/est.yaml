# benchmr's own EST (Hsu, Latombe & Motwani 1997), compiled: expands the tree where it is sparse, by OMPL's
# ProjEST density estimate (ompl::geometric::ProjEST: a cell of the (x, y) projection grid drawn with probability
# 1/(nodes in it), then one of its nodes); nearest states, extension and motions by the steer function's own
# distance and curve (any compiled steer function). Stops at its first solution. Parameters named and defaulted as
# OMPL's EST where they mean the same.
_target_: benchmr.planners.est.NativeEST
range: 0.0            # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
goal_bias: 0.05       # probability of drawing the goal pose
cell_size: 0.0        # m, side of the (x, y) projection grid's cells; 0: 1/20 of the bounds' larger side
sampler: uniform      # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
max_nodes: 500000     # the planner stops (and says so) at this many nodes; its arrays grow as needed
max_iterations: 0     # stop after this many iterations (0: no limit)
