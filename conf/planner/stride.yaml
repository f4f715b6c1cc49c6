# benchmr's own STRIDE (Gipson, Moll & Kavraki 2013), compiled, as OMPL's ompl::geometric::STRIDE: EST whose node
# to expand is drawn from a GNAT of the tree with probability inversely proportional to its local density; steer
# function's own distance and curve (any compiled steer function). Stops at its first solution. Parameters: OMPL's
# names and defaults.
_target_: benchmr.planners.stride.NativeSTRIDE
range: 0.0                     # m of steer distance per extension; 0: 0.2 x the diagonal of the bounds
goal_bias: 0.05                # probability of drawing the goal pose
use_projected_distance: false  # GNAT metric: (x, y) distance; false: max(|dp|, rho |dtheta|), rho the turning radius
degree: 16                     # children of a GNAT node
max_degree: 18                 # most children of a GNAT node after a split
min_degree: 12                 # fewest children of a GNAT node after a split
max_pts_per_leaf: 6            # elements of a GNAT leaf before it splits
estimated_dimension: 3.0       # d of the density weight r^d / subtree size (SE(2): 3)
min_valid_path_fraction: 0.2   # a colliding motion's free part is kept when it is more than this fraction
sampler: uniform               # uniform or halton (Bench-MR's deterministic sampling, index offset from the seed)
max_nodes: 500000              # the planner stops (and says so) at this many nodes; its arrays grow as needed
max_iterations: 0              # stop after this many iterations (0: no limit)
