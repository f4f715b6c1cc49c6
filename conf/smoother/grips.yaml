# GRIPS (Heiden et al., ICRA 2018): gradient descent of the waypoints on the distance field, node insertion where a
# steered segment collides, pruning rounds that keep the path collision free; start and goal poses (headings
# included) never change; works with any steer function on grids and polygon worlds. Bench-MR's names and defaults.
# The record's smoother message gives the inserted nodes and pruning rounds.
_target_: benchmr.smoothers.grips.GripsSmoother
min_node_distance: 3.0        # m; an inserted node lies at least this far (along the curve) from both segment ends
eta: 0.9                      # first gradient step scale: a node moves by eta·∇d/max(d, 0.1 m)
eta_discount: 0.8             # eta is multiplied by this after every round
gradient_descent_rounds: 5    # rounds of gradient descent and node insertion
max_pruning_rounds: 100       # pruning stops once the node count stops changing, or after this many rounds
