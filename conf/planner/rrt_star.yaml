# RRT* (Karaman & Frazzoli 2011): asymptotically optimal; keeps rewiring until the time limit
# or the objective's cost threshold.
# params: every parameter OMPL declares for this planner, at its OMPL 2.0.1 default (numbers and booleans,
# not strings); only values that differ from the default are set. A misspelt key fails at composition.
_target_: benchmr.backends.ompl.planners.OmplPlanner
ompl_name: RRTstar
sampler: uniform             # the only choice: this planner draws from OMPL's state sampler, which the wheel cannot replace
params:
  delay_collision_checking: true
  focus_search: false
  goal_bias: 0.05                 # probability of sampling the goal
  informed_sampling: false
  new_state_rejection: false
  number_sampling_attempts: 100
  ordered_sampling: false
  ordering_batch_size: 1
  prune_threshold: 0.05
  pruned_measure: false
  range: 0.0                      # state-space distance (m) of one extension; 0: chosen at setup (0.2 × the space's extent)
  rewire_factor: 1.1              # scales the rewiring radius / k
  sample_rejection: false
  tree_pruning: false
  use_admissible_heuristic: true
  use_k_nearest: true
