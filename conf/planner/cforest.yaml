# CForest (Otte & Correll, T-RO 2013), native: num_threads of benchmr's compiled RRT* trees, one thread each of
# the run's process, sharing each improved solution's states (every other tree samples them next) and, with
# focus_search, sampling, rejecting and pruning on the informed set of the shared best cost (OMPL's CForest with
# its default RRTstar instances). Records the threads it ran (provenance.resources.threads) and the run's CPU time.
# Parameters named and defaulted as OMPL's CForest and RRTstar where they mean the same.
_target_: benchmr.planners.cforest.CForest
num_threads: 0        # trees (threads); 0: one per core this process may run on (os.sched_getaffinity)
focus_search: true    # informed sampling, new-state rejection and tree pruning on the shared best cost
prune_threshold: 0.05 # prune when the best cost improved by more than this fraction since the last pruning
range: 0.0            # m of steer distance per extension; 0: 0.2 x the diagonal of the environment's bounds
goal_bias: 0.05       # probability of drawing the goal pose
sampler: uniform      # uniform or halton (tree i: index offset from the seed + 2^24 i)
rewire_factor: 1.1    # k = ceil(rewire_factor * e * (1 + 1/3) * log n) neighbours (OMPL's k_rrt)
max_nodes: 500000     # capacity of each tree; a tree stops when it is full
shared_states: 1024   # room for a shared path's states on each tree's slot of the board
