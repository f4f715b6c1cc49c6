# benchmr's own SBL (Sanchez & Latombe 2003), compiled, as OMPL's ompl::geometric::SBL: two trees (start, goal)
# expanded in turn by their (x, y) projection grids' density, lazy edge checks resolved from the roots out when the
# trees meet in a cell (a colliding edge is removed with its subtree); every edge of the returned path is checked.
# Steer function's own distance and curve (any compiled steer function; goal-tree edges driven node -> parent).
# Stops at its first solution. Parameters named and defaulted as OMPL's SBL where they mean the same.
_target_: benchmr.planners.sbl.NativeSBL
range: 0.0            # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
cell_size: 0.0        # m, side of the (x, y) projection grid's cells; 0: 1/20 of the bounds' larger side
sampler: uniform      # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
max_nodes: 500000     # the planner stops (and says so) at this many nodes in both trees; arrays grow as needed
max_iterations: 0     # stop after this many iterations (0: no limit)
